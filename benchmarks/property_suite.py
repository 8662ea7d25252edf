"""The property suite at full size: hundreds of random chains, counted.

Run: ``python benchmarks/property_suite.py --cases 300``.  Draws chains like
``tests/test_property.py`` but larger (1 to 6 masses, N = 60 to 400; set
``--max-masses`` and ``--samples MIN MAX``; ``--large`` is the profile of 1 to
12 masses; ``--bases`` designs each chain in a random state basis through the general
path and judges it in the chain's coordinates), checks every answer against the
independent references of ``tests/oracles.py`` and prints the counts: verified,
unverified (returned with ``success=False``: honest, but no design), wrong successes,
certified designs
that are not minimal (the reference LP is feasible below ``tf_lower``),
refusals (justified, or false when the reference LP solves the problem),
crashes, calls over the time limit and seconds.  The reference LP keeps the
velocity (and any bound) in continuous time: a fine-grid check adds the points
where its answer passes them.  A refusal whose reference LP hits
``--reference-seconds`` without an answer counts as undecided.  ``--show``
prints every case that is not verified, ``--progress`` one line per case.
Six-mass chains with 1000:1 mass and stiffness ratios are slow: a design that
struggles may use its whole time limit (``design.max_seconds``, 60 s) and the
references add dense LPs and a solve_ivp simulation per case, so 300 such cases
take hours on 2 cores.
"""

import argparse
import os
import sys
import time
from collections import Counter

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "tests"))

from hypothesis import HealthCheck, given, seed, settings  # noqa: E402
from oracles import classify, classify_in_basis, refusal_is_false, rigid_time  # noqa: E402
from test_property import cases  # noqa: E402

import ctrlfric as cf  # noqa: E402


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--cases", type=int, default=300)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--show", action="store_true")
    parser.add_argument("--progress", action="store_true", help="one line per case")
    parser.add_argument("--max-masses", type=int, default=6)
    parser.add_argument("--large", action="store_true",
                        help="the large profile: 1 to 12 masses (--max-masses 12)")
    parser.add_argument("--samples", type=int, nargs=2, default=(60, 400), metavar=("MIN", "MAX"))
    parser.add_argument("--bases", action="store_true",
                        help="design every chain in a random state basis through the "
                             "general path (cf.design_motion), judged in the chain's own "
                             "coordinates (no desensitizing, no certificate test)")
    parser.add_argument("--no-minimal", dest="minimal", action="store_false",
                        help="skip the test of certified t_f against a faster reference input")
    parser.add_argument("--reference-seconds", type=float, default=60.0,
                        help="time limit of each reference LP (a refusal whose reference "
                             "neither finds nor rules out an input counts as undecided)")
    args = parser.parse_args()
    if args.large:
        args.max_masses = max(args.max_masses, 12)
    counts = Counter()
    seconds = []
    shown = []

    @seed(args.seed)  # the same --seed draws the same cases
    @settings(max_examples=args.cases, deadline=None, database=None, derandomize=False,
              suppress_health_check=list(HealthCheck))
    @given(cases(max_masses=args.max_masses, samples=tuple(args.samples)))
    def run(case):
        if args.progress:
            print(f"     {case}", flush=True)
        t0 = time.perf_counter()
        if args.bases:
            outcome, detail, res, case = classify_in_basis(case, seed=len(seconds))
        else:
            outcome, detail, res = classify(case, minimal=args.minimal)
        seconds.append(time.perf_counter() - t0)
        if outcome == "refused":
            tf = refusal_is_false(case, rigid_time(case), time_limit=args.reference_seconds)
            if tf == "undecided":
                outcome, tf = "refusal (reference undecided)", None
            else:
                outcome = "false refusal" if tf is not None else "justified refusal"
            if tf is not None and "fastest mode" in detail:
                outcome = "false refusal (coarse)"  # the message names the N that resolves it
            if tf is not None:
                detail += f" (reference LP feasible at {tf:.4g} s)"
        counts[outcome] += 1
        if outcome != "verified":
            shown.append((outcome, case, detail))
        if args.progress:
            print(f"{sum(counts.values()):4d} {outcome:<18} {seconds[-1]:7.2f} s  "
                  f"n={len(case.masses)} N={case.num_samples} d={case.distance:.3g} "
                  f"{'friction' if case.friction else 'frictionless'}"
                  f"{' positive' if case.positive else ''}"
                  f"{' desensitized' if case.desensitize else ''}", flush=True)

    started = time.perf_counter()
    run()
    total = time.perf_counter() - started
    limit = cf.config.get("design.max_seconds")
    over = sum(s > 1.05 * limit for s in seconds) if limit is not None else 0
    false = counts["false refusal"] + counts["false refusal (coarse)"]
    undecided = counts["refusal (reference undecided)"]
    solvable = counts["verified"] + counts["unverified"] + false + counts["wrong"]
    print(f"cases {sum(counts.values())}  verified {counts['verified']}  "
          f"unverified {counts['unverified']}  wrong successes {counts['wrong']}  "
          f"certified but not minimal {counts['not minimal']}  "
          f"refusals {counts['justified refusal'] + false + undecided} (false {false}, "
          f"undecided {undecided}, "
          f"{100 * false / max(solvable, 1):.1f} % of solvable; of them "
          f"{counts['false refusal (coarse)']} at a sample interval above half the fastest "
          f"period, whose message names the N that resolves it)  "
          f"crashes {counts['crash']}  calls over the time limit {over}  seconds {total:.0f} "
          f"(per design: median {sorted(seconds)[len(seconds) // 2]:.2f}, max {max(seconds):.1f})")
    if args.show:
        for outcome, case, detail in shown:
            print(f"{outcome}: {case}\n    {detail}")


if __name__ == "__main__":
    main()
