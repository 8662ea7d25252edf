"""Time the general designs of issue 24: the voice-coil motor, forward only against any
motion, and the paper chain in a modal basis.

Run: ``python benchmarks/bench_motion.py [--samples 100] [--milp-samples 20]``.  Prints

* the motor (Christiansen, Maurer and Zirn, CDC 2008) at 2.1 N: frictionless, forward-only
  and any-motion designs (t_f, switches, stuck intervals, reversals, LPs, seconds), and the
  sign MILP's global bound on its own grid against the forward design on that grid;
* forward-only against any motion over the Coulomb friction (how much reversing saves);
* exact switch and reversal times (``cf.refine``) of the any-motion designs at several N
  against the published solution (the published input run through the same model);
* the paper's two-mass chain in a random modal-like basis against the paper engine
  (frictionless; t_f to 1e-10 relative brackets).
"""

import argparse
import time

import control as ct
import numpy as np

import ctrlfric as cf


def motor_plant():
    m1, m2, k, KF, KS, L, R = 1.03, 0.56, 2400.0, 12.0, 12.0, 2e-3, 2.0
    A = np.array([[0, 1, 0, 0, 0], [-k / m1, 0, k / m1, 0, KF / m1], [0, 0, 0, 1, 0],
                  [k / m2, 0, -k / m2, 0, 0], [0, -KS / L, 0, 0, -R / L]])
    B = np.array([[0, 0], [0, 1 / m1], [0, 0], [0, 0], [1 / L, 0]])
    return ct.ss(A, B, np.eye(5), 0, states=["x1", "v1", "x2", "v2", "I"], inputs=["U", "Ff"])


def _row(name, r):
    stuck = ", ".join(f"{1e3 * a:.2f}-{1e3 * b:.2f}" for a, b in r.stuck_intervals) or "-"
    rev = ", ".join(f"{1e3 * t:.3f}" for t in r.reversal_times) or "-"
    print(f"{name:14s} {1e3 * r.tf:10.4f} {len(r.switch_times):4d} {stuck:>14s} {rev:>16s} "
          f"{r.lp_solves:5d} {r.design_seconds:8.2f} {str(r.success):>6s}  {r.method}")


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--samples", type=int, default=100)
    parser.add_argument("--milp-samples", type=int, default=20)
    args = parser.parse_args()
    N, Nm = args.samples, args.milp_samples
    motor, target = motor_plant(), [0.01, 0, 0.01, 0, 0]
    friction = cf.Friction(2.1, 2.1, velocity="v1", input="Ff")
    print(f"voice-coil motor, |U| <= 3 V, 10 mm, N = {N}")
    print(f"{'design':14s} {'t_f (ms)':>10s} {'sw':>4s} {'stuck (ms)':>14s} "
          f"{'reversals (ms)':>16s} {'LPs':>5s} {'seconds':>8s} {'ok':>6s}  method")
    free = cf.design_motion(motor, target, umax=3, num_samples=N,
                            friction=cf.Friction(0, 0, velocity="v1", input="Ff"))
    _row("no friction", free)
    forward = cf.design_motion(motor, target, umax=3, friction=friction, num_samples=N)
    _row("forward", forward)
    anymotion = cf.design_motion(motor, target, umax=3, friction=friction, num_samples=N,
                                 motion="any", milp_samples=Nm)
    _row("any motion", anymotion)
    if anymotion.milp is not None:
        coarse = cf.design_motion(motor, target, umax=3, friction=friction, num_samples=Nm)
        m = anymotion.milp
        print(f"sign MILP on {Nm} intervals: no schedule by {1e3 * m['tf_lower']:.4f} ms, "
              f"best {1e3 * m['tf']:.4f} ms, {m['solves']} MILPs in {m['seconds']:.1f} s; "
              f"forward on that grid {1e3 * coarse.tf:.4f} ms")
    print()
    print("forward only against any motion, N = 40 (no MILP)")
    print(f"{'f_c (N)':>8s} {'forward (ms)':>13s} {'any (ms)':>10s} {'saved %':>8s} "
          f"{'reversals':>9s} {'s fwd':>6s} {'s any':>6s}")
    for fc in (0.05, 0.1, 0.2, 0.5, 1.0, 2.1):
        fr = cf.Friction(fc, fc, velocity="v1", input="Ff")
        f = cf.design_motion(motor, target, umax=3, friction=fr, num_samples=40, tf_rtol=1e-6)
        a = cf.design_motion(motor, target, umax=3, friction=fr, num_samples=40, tf_rtol=1e-6,
                             motion="any", milp=False)
        print(f"{fc:8.2f} {1e3 * f.tf:13.4f} {1e3 * a.tf:10.4f} {100 * (1 - a.tf / f.tf):8.2f} "
              f"{len(a.reversal_times):9d} {f.design_seconds:6.1f} {a.design_seconds:6.1f}"
              f"{'' if f.success and a.success else '  NOT VERIFIED'}")
    print()
    print("exact switch times (cf.refine of the any-motion designs, no MILP) against the "
          "published solution")
    published = {"switches": [0.0416854, 0.0525894, 0.0786491, 0.0878590], "tf": 0.0886180}
    pub = cf.friction_response(motor, [0, *published["switches"], published["tf"]],
                               [3, -3, 3, -3, 3], friction)
    miss = np.abs(pub.final_state - np.asarray(target))[[0, 2]].max() / 0.01
    pub_rev = [t for t, kind in pub.events if kind == "reversal"]
    print(f"{'published':>10s} t_f {1e3 * published['tf']:.5f} ms, switches "
          f"{np.round(1e3 * np.array(published['switches']), 5)} ms, reversals on this model "
          f"{np.round(1e3 * np.array(pub_rev), 5)} ms, positions miss by {miss:.1e} L")
    for N3 in (30, 40, 60, 100):
        a = cf.design_motion(motor, target, umax=3, friction=friction, num_samples=N3,
                             motion="any", milp=False)
        r = cf.refine(a)
        print(f"{'N = ' + str(N3):>10s} t_f {1e3 * r.tf:.5f} ms, switches "
              f"{np.round(1e3 * r.switch_times[0], 5)} ms, reversals "
              f"{np.round(1e3 * np.array(r.reversal_times), 5)} ms; sampled {1e3 * a.tf:.4f} ms "
              f"({a.method}, {a.design_seconds:.1f} s), refined in {r.seconds:.1f} s "
              f"({r.iterations} simulations, {r.method}), {r.message}")
    print()
    ex = cf.paper.two_mass_example()
    chain = ex.sys
    T = np.random.default_rng(7).normal(size=(4, 4))
    xf = cf.rigid_translation(chain, 0.01)
    for N2 in (200, 400):
        t0 = time.perf_counter()
        paper = cf.design_rest_to_rest(chain, xf, umax=ex.umax, num_samples=N2, tf_rtol=1e-10)
        t1 = time.perf_counter()
        modal = cf.design_rest_to_rest(ct.similarity_transform(chain, T), T @ xf, umax=ex.umax,
                                       num_samples=N2, tf_rtol=1e-10)
        t2 = time.perf_counter()
        print(f"paper chain 10 mm frictionless, N = {N2}: paper engine t_f = {paper.tf:.10f} "
              f"({t1 - t0:.2f} s), random basis {modal.tf:.10f} ({t2 - t1:.2f} s), relative "
              f"difference {modal.tf / paper.tf - 1:.1e}, verified {modal.success}")


if __name__ == "__main__":
    main()
