"""Design time with user constraints against the unconstrained design.

Run: ``python benchmarks/bench_constraints.py``.  For the paper's two-mass
plant (N = 400, friction, bipolar) and three move lengths, a deflection limit
``|x2 - x1|`` and a speed limit ``|v2|`` at ``factor`` times the unconstrained
design's largest values (1.5: inactive; 0.9 and 0.5: binding): t_f, LP
count, cut rounds, design seconds and the ratio to the unconstrained design,
each the fastest of ``--repeat`` runs that alternate with the unconstrained
design's.
"""

import argparse

import numpy as np

import ctrlfric as cf


def timed_pairs(repeat, sys, target, limits, **kw):
    """``repeat`` unconstrained and constrained designs, alternating (this VM's speed
    drifts by up to 2x over a minute: pairs see the same drift); the fastest of each."""
    free, limited = [], []
    for _ in range(repeat):
        free.append(cf.design_rest_to_rest(sys, target, **kw))
        limited.append(cf.design_rest_to_rest(sys, target, constraints=limits, **kw))
    return (min(free, key=lambda r: r.design_seconds),
            min(limited, key=lambda r: r.design_seconds))


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--repeat", type=int, default=5)
    parser.add_argument("--samples", type=int, default=400)
    args = parser.parse_args()
    ex = cf.paper.two_mass_example()
    kw = dict(umax=ex.umax, friction=ex.friction, num_samples=args.samples)
    print(f"{'d (m)':>6} {'factor':>6} {'t_f (s)':>10} {'LPs':>4} {'cuts':>4} {'design s':>9} "
          f"{'free s':>7} {'x free':>7} ok")
    for d in (0.1, 0.01, 0.001):
        target = cf.rigid_translation(ex.sys, d)
        free = cf.design_rest_to_rest(ex.sys, target, **kw)
        print(f"{d:>6g} {'-':>6} {free.tf:>10.6f} {free.lp_solves:>4d} {free.cut_rounds:>4d} "
              f"{'':>9} {'':>7} {'':>7} {free.success}")
        stretch = np.abs(free.states[1] - free.states[0]).max()
        speed = np.abs(free.states[3]).max()
        for factor in (1.5, 0.9, 0.5):
            limits = [cf.deflection_limit(0, 1, factor * stretch),
                      cf.velocity_limit(1, factor * speed)]
            base, res = timed_pairs(args.repeat, ex.sys, target, limits, **kw)
            print(f"{d:>6g} {factor:>6g} {res.tf:>10.6f} {res.lp_solves:>4d} "
                  f"{res.cut_rounds:>4d} {res.design_seconds:>9.3f} {base.design_seconds:>7.3f} "
                  f"{res.design_seconds / base.design_seconds:>7.2f} {res.success}")


if __name__ == "__main__":
    main()
