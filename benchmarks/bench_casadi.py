"""ctrlfric against the tool most users would pick instead: CasADi + IPOPT.

Run: ``python benchmarks/bench_casadi.py [--samples 200 400] [--out FILE]``
(needs the benchmark-only extra ``pip install -e ".[bench]"``, which brings
casadi with its IPOPT).

Both solve the paper's cases (two-mass plant, Figures 3-9: three bipolar and
two positive-pulse moves) as the same problem: ``N`` piecewise-constant
inputs, the frictional velocity kept at least ``eps`` at the samples (Eq. 10,
so friction is the constant bias ``f_c``), the first input above ``f_s``
(Eq. 11), the input bounds, rest to rest, minimum ``t_f``.  CasADi's
formulation is the usual one: the free final time by time scaling (``h =
t_f / N`` a decision variable), RK4 multiple shooting (one step per
interval), IPOPT from a rigid-body initial guess (the rigid-body bang-bang
input of the total mass, its trajectory, and its final time).

Printed per case: ctrlfric's ``t_f`` with its certified bracket
``[tf_lower, tf]`` and seconds (design plus verification), IPOPT's ``t_f``,
seconds and status, and whether IPOPT found the global optimum: its ``t_f``
within ``1e-4`` of ctrlfric's certified minimum (RK4 and the exact
zero-order hold differ by far less than that at these step sizes).  A
larger IPOPT ``t_f`` is a local optimum; a converged one below ctrlfric's
bracket would be a counterexample to ctrlfric's certificate.
"""

import argparse
import os
import platform
import sys
import time

import casadi
import numpy as np

import ctrlfric as cf

#: relative agreement of the two final times that counts as the same optimum
SAME_OPTIMUM = 1e-4


def rigid_guess(d, mass, umax, fc, positive):
    """Final time and bang-bang input of the rigid body (the initial guess)."""
    if positive:  # Eq. 26: push for t_p, friction stops the body at t_p umax / f_c
        tp = np.sqrt(2 * d * mass * fc / (umax * (umax - fc)))
        return tp * umax / fc, (lambda t: np.where(t < tp, umax, 0.0))
    a1, a2 = (umax - fc) / mass, (umax + fc) / mass  # accelerate, then brake
    t1 = np.sqrt(2 * d / (a1 * (1 + a1 / a2)))
    tf = t1 * (1 + a1 / a2)
    return tf, (lambda t: np.where(t < t1, umax, -umax))


def casadi_minimum_time(sys_, x0, xf, umin, umax, friction, N, eps, guess_tf, guess_u):
    """Minimum-time rest-to-rest by IPOPT: (tf, seconds, status)."""
    A, B = np.asarray(sys_.A), np.asarray(sys_.B).ravel()
    nx = A.shape[0]
    vel = int(np.flatnonzero(B)[0])
    fc, fs = friction.coulomb, friction.static
    opti = casadi.Opti()
    X = opti.variable(nx, N + 1)
    U = opti.variable(N)
    T = opti.variable()
    h = T / N

    def f(x, u):
        return casadi.mtimes(casadi.DM(A), x) + casadi.DM(B) * (u - fc)

    for k in range(N):
        xk, uk = X[:, k], U[k]
        k1 = f(xk, uk)
        k2 = f(xk + h / 2 * k1, uk)
        k3 = f(xk + h / 2 * k2, uk)
        k4 = f(xk + h * k3, uk)
        opti.subject_to(X[:, k + 1] == xk + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4))
    opti.subject_to(X[:, 0] == x0)
    opti.subject_to(X[:, N] == xf)
    opti.subject_to(opti.bounded(umin, U, umax))
    opti.subject_to(X[vel, 1:N] >= eps)
    opti.subject_to(U[0] >= fs + eps)
    opti.subject_to(T >= 1e-3 * guess_tf)
    opti.minimize(T)
    t = np.linspace(0, guess_tf, N + 1)
    frac = t / guess_tf
    opti.set_initial(T, guess_tf)
    opti.set_initial(U, guess_u(t[:-1] + 0.5 * guess_tf / N))
    opti.set_initial(X, np.outer(x0, 1 - frac) + np.outer(xf, frac))
    opti.solver("ipopt", {"print_time": False},
                {"print_level": 0, "max_iter": 3000, "tol": 1e-10, "sb": "yes"})
    start = time.perf_counter()
    try:
        sol = opti.solve()
        status, tf = "converged", float(sol.value(T))
    except RuntimeError:
        status, tf = opti.stats().get("return_status", "failed"), float(opti.debug.value(T))
    return tf, time.perf_counter() - start, status


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--samples", type=int, nargs="+", default=[200, 400])
    parser.add_argument("--out", default=None, help="also write the table to this file")
    args = parser.parse_args()
    ex = cf.paper.two_mass_example()
    sys_ = ex.sys
    mass = float(ex.chain.masses.sum())
    lines = [f"# {time.strftime('%Y-%m-%d %H:%M')}, {platform.node()} ({platform.machine()}, "
             f"{len(os.sched_getaffinity(0))} cores), Python {sys.version.split()[0]}, "
             f"ctrlfric {cf.__version__}, casadi {casadi.__version__} (IPOPT)",
             f"{'N':>4} {'case':<25} {'ctrlfric t_f':>13} {'certified bracket':>29} "
             f"{'s':>6} {'IPOPT t_f':>11} {'s':>7} {'status':<22} global"]
    print(lines[0])
    print(lines[1])
    cf.design_rest_to_rest(sys_, cf.rigid_translation(sys_, 0.1), umax=ex.umax,
                           friction=ex.friction, num_samples=50)  # imports
    for N in args.samples:
        for figure, d, positive in cf.paper.FIGURE_DESIGNS:
            target = cf.rigid_translation(sys_, d)
            start = time.perf_counter()
            res = cf.design_rest_to_rest(sys_, target, umax=ex.umax, friction=ex.friction,
                                         positive=positive, num_samples=N)
            ours = time.perf_counter() - start
            eps = res.velocity_epsilon
            guess_tf, guess_u = rigid_guess(d, mass, ex.umax, ex.friction.coulomb, positive)
            umin = 0.0 if positive else -ex.umax
            tf, secs, status = casadi_minimum_time(sys_, np.zeros(4), target, umin, ex.umax,
                                                   ex.friction, N, eps, guess_tf, guess_u)
            same = abs(tf - res.tf) <= SAME_OPTIMUM * res.tf
            verdict = ("yes" if same and status == "converged" else
                       f"no (+{100 * (tf / res.tf - 1):.1f} %)" if tf > res.tf else "no")
            case = f"{figure}, {'pos' if positive else 'bip'} {d:g} m"
            line = (f"{N:>4} {case:<25} {res.tf:>13.7f} "
                    f"[{res.tf_lower:.9f}, {res.tf:.9f}] {ours:>6.2f} {tf:>11.7f} "
                    f"{secs:>7.2f} {status:<22} {verdict}")
            print(line, flush=True)
            lines.append(line)
    if args.out:
        with open(args.out, "w", encoding="utf-8") as out:
            out.write("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
