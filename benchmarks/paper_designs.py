"""The paper's designs (Figures 3-9, 11, 13-15) at N = 400: t_f, switch times, LP
count and verification figures, as JSON; ``--compare OLD.json`` prints a
before/after table against an earlier run.

Run: ``python benchmarks/paper_designs.py --out new.json [--compare old.json]``.
A change of the engine that keeps users' numbers shows every ``t_f`` and switch
time equal (the table gives the largest relative change).
"""

import argparse
import json

import numpy as np

import ctrlfric as cf

#: (label, plant, distance in m, positive, desensitize)
CASES = ([(f"Fig {f.split()[-1]}", "two", d, p, None) for f, d, p in cf.paper.FIGURE_DESIGNS]
         + [(f"Fig 11 d={d:g}", "two", d, False, "k") for d in (0.001, 0.01, 0.1)]
         + [(f"Fig 13 d={d:g}", "two", d, True, "k") for d in (0.001, 0.01, 0.1)]
         + [(f"Fig 14 d={d:g}", "three", d, False, "k") for d in (0.001, 0.01, 0.1)]
         + [(f"Fig 15 d={d:g}", "three", d, True, "k") for d in (0.001, 0.01, 0.1)])


def run(num_samples):
    """Design every case; a dict of the figures that a refactoring must keep."""
    plants = {"two": cf.paper.two_mass_example(), "three": cf.paper.three_mass_example()}
    out = {}
    for label, which, d, positive, des in CASES:
        ex = plants[which]
        res = cf.design_rest_to_rest(ex.sys, cf.rigid_translation(ex.sys, d), umax=ex.umax,
                                     friction=ex.friction, positive=positive,
                                     num_samples=num_samples, desensitize=des)
        out[label] = {"tf": res.tf, "tf_lower": res.tf_lower,
                      "switch_times": [float(t) for t in res.switch_times],
                      "lp_solves": res.lp_solves, "success": bool(res.success),
                      "final_state_error": res.final_state_error,
                      "nonlinear_position_error": res.nonlinear_position_error,
                      "residual_energy": res.residual_energy,
                      "design_seconds": res.design_seconds}
    return out


def compare(old, new):
    """Before/after rows: t_f both, largest relative change of t_f and switch times."""
    print(f"{'case':<16} {'t_f before':>14} {'t_f after':>14} {'d t_f':>9} {'switches':>8} "
          f"{'d switch':>9} {'LPs':>7} {'verified':>8}")
    for label, b in old.items():
        a = new[label]
        dtf = abs(a["tf"] - b["tf"]) / b["tf"]
        same = len(a["switch_times"]) == len(b["switch_times"])
        dsw = (max((abs(x - y) / b["tf"] for x, y in
                    zip(a["switch_times"], b["switch_times"], strict=True)), default=0.0)
               if same else np.inf)
        print(f"{label:<16} {b['tf']:>14.9f} {a['tf']:>14.9f} {dtf:>9.1e} "
              f"{len(b['switch_times']):>3}/{len(a['switch_times']):<4} {dsw:>9.1e} "
              f"{b['lp_solves']:>3}/{a['lp_solves']:<3} "
              f"{str(b['success'])[0]}/{str(a['success'])[0]:>6}")


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--samples", type=int, default=400)
    parser.add_argument("--out", default=None)
    parser.add_argument("--compare", default=None)
    args = parser.parse_args()
    new = run(args.samples)
    if args.out:
        with open(args.out, "w") as f:
            json.dump(new, f, indent=1)
    if args.compare:
        with open(args.compare) as f:
            compare(json.load(f), new)
    else:
        for label, row in new.items():
            print(f"{label:<16} tf={row['tf']:.9f} switches={len(row['switch_times'])} "
                  f"LPs={row['lp_solves']} verified={row['success']}")


if __name__ == "__main__":
    main()
