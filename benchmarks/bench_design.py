"""Time the paper's two- and three-mass designs, regular and desensitized.

Run: ``python benchmarks/bench_design.py`` (prints N, LP count and seconds;
``x reg`` is a desensitized design's time over the regular design's at the
same N).  Targets on a 2-core machine: <= 0.15 s at N = 400 (t_f to 1e-7
relative here; the issue asks 1e-6), <= 3 s at N = 3200, desensitized <= 2x
regular.  ``design_seconds`` covers the t_f search, the exact LP and the
equivalent control, not the verification (reported separately).
"""

import argparse
import time

import ctrlfric as cf


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--samples", type=int, nargs="+", default=[400, 1600, 3200])
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()
    ex = cf.paper.two_mass_example()
    sys = ex.sys
    parser_cases = [(0.1, False), (0.01, False), (0.001, False), (0.001, True), (0.01, True)]
    cases = [(d, p, None) for d, p in parser_cases] + [(0.1, False, "k"), (0.001, True, "k")]
    cf.design_rest_to_rest(sys, cf.rigid_translation(sys, 0.1), umax=500,
                           friction=ex.friction, num_samples=50)  # warm-up imports
    print(f"{'N':>5} {'plant':>6} {'d (m)':>6} {'input':>8} {'desens':>6} {'t_f (s)':>12} "
          f"{'LPs':>4} {'design s':>9} {'verify s':>9} {'total s':>8} {'x reg':>6}")
    three = cf.paper.three_mass_example()
    plants = [("2-mass", sys, ex.friction, cases),
              ("3-mass", three.sys, three.friction, [(0.001, True, None), (0.001, True, "k"),
                                                     (0.1, False, None), (0.1, False, "k")])]
    regular = {}
    for N in args.samples:
        for pname, psys, fric, pcases in plants:
            for d, positive, des in pcases:
                best = None
                for _ in range(args.repeat):
                    t0 = time.perf_counter()
                    res = cf.design_rest_to_rest(psys, cf.rigid_translation(psys, d), umax=500,
                                                 friction=fric, positive=positive,
                                                 num_samples=N, desensitize=des)
                    total = time.perf_counter() - t0
                    if best is None or res.design_seconds < best[0].design_seconds:
                        best = (res, total)
                res, total = best
                if des is None:
                    regular[N, pname, d, positive] = res.design_seconds
                ratio = f"{'-':>6}"
                if des is not None:
                    ratio = f"{res.design_seconds / regular[N, pname, d, positive]:>6.2f}"
                print(f"{N:>5} {pname:>6} {d:>6g} {'positive' if positive else 'bipolar':>8} "
                      f"{des or '-':>6} {res.tf:>12.7f} "
                      f"{res.lp_solves:>4} {res.design_seconds:>9.3f} {res.verify_seconds:>9.3f} "
                      f"{total:>8.3f} {ratio}")


if __name__ == "__main__":
    main()
