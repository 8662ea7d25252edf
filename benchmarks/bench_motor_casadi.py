"""The voice-coil motor (issue 24) by the nonlinear-programming peer: CasADi + IPOPT.

Run: ``python benchmarks/bench_motor_casadi.py [--samples 40 100] [--delta 1e-2 1e-3 1e-4]
[--out FILE]`` (needs ``pip install -e ".[bench]"``).

The motor of Christiansen, Maurer and Zirn (CDC 2008) at 2.1 N, 10 mm rest to rest,
``|U| <= 3 V``, as the NLP a user would write: ``N`` piecewise-constant voltages, the
free final time by time scaling, RK4 multiple shooting (4 steps an interval, for the
1000 1/s electrical mode), and the Coulomb friction smoothed to ``-F_R tanh(v1 /
delta)`` (an NLP cannot take the sign; ``delta`` from 1e-2 to 1e-4 m/s against a peak
velocity of 0.24 m/s: the smaller, the closer to the friction model and the stiffer the
NLP).  IPOPT starts from a naive guess (``+3 V`` for the first half, ``-3 V`` after,
``t_f`` = 0.1 s, states on the straight line) and from ctrlfric's sampled design on
the same grid (a warm start).  Each answer's input is run through ctrlfric's
stick-slip simulation (stiction and the exact sign), whose final positions are
reported against ``L``; ctrlfric's sampled design and its exact refinement
(``cf.refine``) are printed beside it.
"""

import argparse
import os
import platform
import sys
import time

import casadi
import numpy as np
from bench_motion import motor_plant

import ctrlfric as cf

#: RK4 steps an interval
STEPS = 4


def ipopt_minimum_time(sys_, xf, umax, fr, N, guess_tf, guess_u, guess_x, delta):
    """Minimum time by IPOPT: (tf, U, seconds, status)."""
    A, B = np.asarray(sys_.A), np.asarray(sys_.B)
    opti = casadi.Opti()
    X = opti.variable(5, N + 1)
    U = opti.variable(N)
    T = opti.variable()
    h = T / N / STEPS

    def f(x, u):
        return (casadi.mtimes(casadi.DM(A), x) + casadi.DM(B[:, 0]) * u
                + casadi.DM(B[:, 1]) * (-fr * casadi.tanh(x[1] / delta)))

    for k in range(N):
        x = X[:, k]
        for _ in range(STEPS):
            k1 = f(x, U[k])
            k2 = f(x + h / 2 * k1, U[k])
            k3 = f(x + h / 2 * k2, U[k])
            k4 = f(x + h * k3, U[k])
            x = x + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        opti.subject_to(X[:, k + 1] == x)
    opti.subject_to(X[:, 0] == 0)
    opti.subject_to(X[:, N] == xf)
    opti.subject_to(opti.bounded(-umax, U, umax))
    opti.subject_to(T >= 1e-3)
    opti.minimize(T)
    opti.set_initial(T, guess_tf)
    opti.set_initial(U, guess_u)
    opti.set_initial(X, guess_x)
    opti.solver("ipopt", {"print_time": False},
                {"print_level": 0, "max_iter": 3000, "tol": 1e-10, "sb": "yes"})
    start = time.perf_counter()
    try:
        sol = opti.solve()
        status, tf, u = "converged", float(sol.value(T)), np.asarray(sol.value(U)).ravel()
    except RuntimeError:
        status = opti.stats().get("return_status", "failed")
        tf, u = float(opti.debug.value(T)), np.asarray(opti.debug.value(U)).ravel()
    return tf, u, time.perf_counter() - start, status


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--samples", type=int, nargs="+", default=[40, 100])
    parser.add_argument("--delta", type=float, nargs="+", default=[1e-2, 1e-3, 1e-4])
    parser.add_argument("--out", default=None)
    args = parser.parse_args()
    sys_ = motor_plant()
    xf = np.array([0.01, 0, 0.01, 0, 0])
    friction = cf.Friction(2.1, 2.1, velocity="v1", input="Ff")
    lines = [f"# {time.strftime('%Y-%m-%d %H:%M')}, {platform.node()} "
             f"({len(os.sched_getaffinity(0))} cores), Python {sys.version.split()[0]}, "
             f"ctrlfric {cf.__version__}, casadi {casadi.__version__} (IPOPT); friction "
             "smoothed by tanh(v1 / delta) in the NLP, exact in the simulation",
             f"{'N':>4} {'method':<34} {'t_f (ms)':>10} {'s':>7} {'status':<24} "
             "stick-slip miss (L)"]
    for line in lines:
        print(line)

    def report(N, name, tf, secs, status, u):
        sim = cf.friction_response(sys_, np.linspace(0, tf, N + 1), u, friction)
        miss = np.abs(sim.final_state - xf)[[0, 2]].max() / 0.01
        line = f"{N:>4} {name:<34} {1e3 * tf:>10.4f} {secs:>7.2f} {status:<24} {miss:.1e}"
        print(line, flush=True)
        lines.append(line)

    for N in args.samples:
        start = time.perf_counter()
        res = cf.design_motion(sys_, xf, umax=3, friction=friction, num_samples=N,
                               motion="any", milp=False)
        ours = time.perf_counter() - start
        report(N, f"ctrlfric sampled ({res.method})", res.tf, ours, "verified"
               if res.success else "NOT VERIFIED", res.inputs[0])
        ref = cf.refine(res)
        line = (f"{N:>4} {'ctrlfric exact (cf.refine)':<34} {1e3 * ref.tf:>10.4f} "
                f"{ref.seconds:>7.2f} {ref.message[:24]:<24} {ref.residual:.1e} (scaled)")
        print(line)
        lines.append(line)
        t = np.linspace(0, 0.1, N + 1)
        naive_u = np.where(t[:-1] < 0.05, 3.0, -3.0)
        naive_x = np.outer(xf, t / 0.1)
        for delta in args.delta:
            tf, u, secs, status = ipopt_minimum_time(sys_, xf, 3.0, 2.1, N, 0.1, naive_u,
                                                     naive_x, delta)
            report(N, f"IPOPT, delta {delta:g}, naive start", tf, secs, status, u)
            tf, u, secs, status = ipopt_minimum_time(sys_, xf, 3.0, 2.1, N, res.tf,
                                                     res.inputs[0], res.states, delta)
            report(N, f"IPOPT, delta {delta:g}, from ctrlfric", tf, secs, status, u)
    if args.out:
        with open(args.out, "w", encoding="utf-8") as out:
            out.write("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
