"""ctrlfric's whole design against the paper's method done plainly: dense LP, bisection.

Run: ``python benchmarks/bench_reference.py [--samples 400 1600] [--repeat 3]``.

The reference is the paper's LP as written (Eqs. 7, 12, 13, 16): the ``N``
inputs are the only variables, the final-state equalities and the sampled
velocity rows are dense, and HiGHS (``scipy.optimize.linprog``) decides
feasibility at each ``t_f`` of a bisection, from the rigid-body time
doubled until feasible, down to a bracket of ``1e-7`` relative (ctrlfric's
``tf_rtol``).  It is written here, independently of ctrlfric's LP.

Printed per case: the reference's ``t_f``, LP count and seconds; ctrlfric's
``t_f``, LP count and seconds for the design *plus* its verification; the
speed-up.  Where the body sticks, ctrlfric's ``t_f`` is a little longer
than the reference's: it also keeps the velocity positive between the
samples and makes every restart break away (Eq. 11 again), rows the paper's
LP does not have.  The issue's targets: 30x at N = 400, 150x at N = 1600.
"""

import argparse
import time

import numpy as np
from scipy.linalg import expm
from scipy.optimize import linprog

import ctrlfric as cf

RTOL = 1e-7


def zoh(A, B, dt):
    n = A.shape[0]
    M = np.zeros((n + 1, n + 1))
    M[:n, :n], M[:n, n] = A * dt, B * dt
    E = expm(M)
    return E[:n, :n], E[:n, n]


def dense_feasible(A, B, vel, xf, umin, umax, fs, fc, eps, tf, N):
    """Is the paper's dense LP (from rest at 0) feasible at ``tf``?"""
    Ad, Bd = zoh(A, B, tf / N)
    n = A.shape[0]
    # columns G[:, i] = Ad^(N-1-i) Bd; velocity rows: v_{k+1} = sum_{i<=k} C Ad^(k-i) Bd (u_i - fc)
    powers = np.empty((N, n))
    p = Bd.copy()
    for j in range(N):
        powers[j] = p
        p = Ad @ p
    G = powers[::-1].T                        # Eq. 7: G u = xf + fc G 1
    vrow = powers[:, vel]                     # C Ad^j Bd
    V = np.zeros((N - 1, N))
    for k in range(N - 1):
        V[k, :k + 1] = vrow[k::-1]
    b_eq = xf + fc * G.sum(axis=1)
    A_ub = -V                                 # Eq. 12: -V u <= -(eps + fc V 1)
    b_ub = -(eps + fc * V.sum(axis=1))
    bounds = [(max(umin, fs + eps), umax)] + [(umin, umax)] * (N - 1)   # Eq. 11, 13/16
    out = linprog(np.zeros(N), A_ub=A_ub, b_ub=b_ub, A_eq=G, b_eq=b_eq, bounds=bounds,
                  method="highs")
    return out.status == 0


def dense_bisection(A, B, vel, xf, umin, umax, fs, fc, eps, N, t0):
    """Minimum t_f by bisection; (tf, LPs)."""
    count = 0

    def ok(tf):
        nonlocal count
        count += 1
        return dense_feasible(A, B, vel, xf, umin, umax, fs, fc, eps, tf, N)

    hi = t0
    while not ok(hi):
        hi *= 2
    lo = hi / 2
    while lo > 1e-9 and ok(lo):
        hi, lo = lo, lo / 2
    while hi - lo > RTOL * hi:
        mid = 0.5 * (lo + hi)
        if ok(mid):
            hi = mid
        else:
            lo = mid
    return hi, count


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--samples", type=int, nargs="+", default=[400, 1600])
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()
    ex = cf.paper.two_mass_example()
    sys_ = ex.sys
    A, B = np.asarray(sys_.A), np.asarray(sys_.B).ravel()
    vel = int(np.flatnonzero(B)[0])
    mass = float(ex.chain.masses.sum())
    fs, fc = ex.friction.static, ex.friction.coulomb
    print(f"{'N':>5} {'case':<22} {'ref t_f':>11} {'LPs':>4} {'ref s':>7} "
          f"{'ctrlfric t_f':>12} {'LPs':>4} {'s':>6} {'speed-up':>8}")
    for N in args.samples:
        for figure, d, positive in cf.paper.FIGURE_DESIGNS:
            target = cf.rigid_translation(sys_, d)
            best = None
            for _ in range(args.repeat):
                start = time.perf_counter()
                res = cf.design_rest_to_rest(sys_, target, umax=ex.umax, friction=ex.friction,
                                             positive=positive, num_samples=N)
                total = time.perf_counter() - start        # search plus verification
                if best is None or total < best[1]:
                    best = (res, total)
            res, ours = best
            umin = 0.0 if positive else -ex.umax
            t0 = 2 * np.sqrt(mass * d / (ex.umax - fc))
            start = time.perf_counter()
            tf, lps = dense_bisection(A, B, vel, target, umin, ex.umax, fs, fc,
                                      res.velocity_epsilon, N, t0)
            ref = time.perf_counter() - start
            case = f"{figure}, {'pos' if positive else 'bip'} {d:g}"
            print(f"{N:>5} {case:<22} {tf:>11.7f} {lps:>4} {ref:>7.2f} {res.tf:>12.7f} "
                  f"{res.lp_solves:>4} {ours:>6.3f} {ref / ours:>7.1f}x", flush=True)


if __name__ == "__main__":
    main()
