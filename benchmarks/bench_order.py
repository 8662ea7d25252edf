"""Cost of a design against the plant's order: chains of 2 to 50 masses.

Run: ``python benchmarks/bench_order.py`` (``--masses``, ``--samples``,
``--friction``, ``--seeds``, ``--basis``).  Draws chains as issue 25 describes them: masses
0.5-2 kg, springs 2e3-2e4 N/m, ``umax`` 50 N, a 1 cm rigid translation, with
or without friction 8 / 6 N on the first mass.  Prints, per case, the
outcome (verified, ``success=False`` with its first failure, or the exception),
``t_f``, whether it is certified, the backend of the design's LP, the LP
count and the seconds of the design and of its verification.  Each design
runs under ``design.max_seconds`` (default 60 s, ``--max-seconds``).  With
``--basis SEED`` the chain is given in a random basis ``z = T x`` (condition
number below 50), friction named by the first mass's velocity output and a
friction input column, so that the design takes the general path
(:func:`ctrlfric.design_motion`); its final state is judged in that basis.
"""

import argparse
import os
import sys
import time
import warnings

import numpy as np

import ctrlfric as cf

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "tests"))
from oracles import chain_in_random_basis  # noqa: E402


def chain(n, seed):
    """A random chain of ``n`` masses of the issue's kind."""
    rng = np.random.default_rng(seed)
    return cf.mass_spring_chain(rng.uniform(0.5, 2.0, n), rng.uniform(2e3, 2e4, n - 1))


def run(n, N, friction, seed, basis=None):
    """One design: a row of the table."""
    sys = chain(n, seed)
    xf = cf.rigid_translation(sys, 0.01)
    friction = cf.Friction(8, 6) if friction else None
    if basis is not None:
        sys, T, friction = chain_in_random_basis(sys, friction, 0, basis)
        xf = T @ xf
    t0 = time.perf_counter()
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            res = cf.design_rest_to_rest(sys, xf, umax=50, friction=friction,
                                         num_samples=N)
    except cf.CtrlfricError as err:
        return (f"{type(err).__name__}: {str(err)[:60]}", np.nan, "-", "-", 0, np.nan,
                np.nan, time.perf_counter() - t0)
    outcome = "verified" if res.success else f"unverified: {res.verification.failures[0]}"
    if isinstance(res, cf.MotionDesign):  # the general path: one figure for the design
        return (outcome, res.tf, "yes" if res.tf_certified else "no", res.method,
                res.lp_solves, res.design_seconds, np.nan, time.perf_counter() - t0)
    return (outcome, res.tf, "yes" if res.tf_certified else "no", res.solver, res.lp_solves,
            res.design_seconds, res.verify_seconds, time.perf_counter() - t0)


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--masses", type=int, nargs="+", default=[2, 5, 10, 20, 50])
    parser.add_argument("--samples", type=int, nargs="+", default=[400, 1600, 3200])
    parser.add_argument("--friction", choices=["no", "yes", "both"], default="both")
    parser.add_argument("--seeds", type=int, nargs="+", default=[1])
    parser.add_argument("--max-seconds", type=float, default=60.0)
    parser.add_argument("--basis", type=int, default=None,
                        help="seed of a random basis: the general path")
    args = parser.parse_args()
    cf.config.defaults["design.max_seconds"] = args.max_seconds
    frictions = {"no": [False], "yes": [True], "both": [False, True]}[args.friction]
    cf.design_rest_to_rest(chain(2, 0), cf.rigid_translation(chain(2, 0), 0.01), umax=50,
                           num_samples=60)  # warm-up imports
    print(f"{'n':>3} {'N':>5} {'friction':>8} {'seed':>4} {'t_f (s)':>10} {'cert':>4} "
          f"{'backend':>15} {'LPs':>4} {'design s':>9} {'verify s':>9} {'total s':>8}  outcome")
    for n in args.masses:
        for N in args.samples:
            for friction in frictions:
                for seed in args.seeds:
                    outcome, tf, cert, backend, lps, ds, vs, total = run(n, N, friction, seed,
                                                                     args.basis)
                    print(f"{n:>3} {N:>5} {'yes' if friction else 'no':>8} {seed:>4} "
                          f"{tf:>10.6f} {cert:>4} {backend:>15} {lps:>4} {ds:>9.2f} "
                          f"{vs:>9.2f} {total:>8.2f}  {outcome}", flush=True)


if __name__ == "__main__":
    main()
