"""Command-line interface: ``ctrlfric design | baseline | map | paper``.

Run ``ctrlfric --help`` (or ``python -m ctrlfric --help``).
"""

import argparse
import json
import os
import re
import sys
import warnings

import numpy as np

from .baseline import rigid_body_pulse
from .chain import MassSpringChain
from .design import design_rest_to_rest, rigid_translation
from .exceptions import CtrlfricError, InfeasibleError, SolverError
from .friction import Friction
from .paper import FIGURE_DESIGNS, two_mass_example
from .switching import switching_map

__all__ = ["main"]


def _chain_args(p):
    p.add_argument("--masses", type=float, nargs="+", required=True, metavar="M",
                   help="masses in kg, m1 .. mn")
    p.add_argument("--springs", type=float, nargs="+", default=None, metavar="K",
                   help="spring constants in N/m: one for every link, or one per link")
    p.add_argument("--dampers", type=float, nargs="+", default=[0.0], metavar="C",
                   help="damping in N s/m (default 0)")
    p.add_argument("--actuated", type=int, default=0, metavar="I",
                   help="index of the mass the input pushes (friction acts on it), counted "
                        "from 0 as in cf.mass_spring_chain(actuated=I): 0 is the first "
                        "mass, whose states are x1 and v1")


#: negative numbers in any notation (``-1``, ``-.5``, ``-1e-3``) are values, not options
_NEGATIVE_NUMBER = re.compile(r"^-(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?$")

#: the sample count: num_samples in Python, --samples here
SAMPLES_HELP = ("number of LP samples N per design (num_samples in Python; default "
                "config 'design.num_samples', 400)")

#: exit codes
EXIT_BAD_INPUT, EXIT_NOT_VERIFIED, EXIT_INFEASIBLE, EXIT_SOLVER = 2, 3, 4, 5


def _numbers_as_values(parser):
    parser._negative_number_matcher = _NEGATIVE_NUMBER
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            for sub in action.choices.values():
                _numbers_as_values(sub)
    return parser


def _parser():
    parser = argparse.ArgumentParser(
        prog="ctrlfric",
        description="Friction-aware minimum-time rest-to-rest inputs for spring-mass chains.",
        epilog="exit codes: 0 verified, 2 bad input, 3 a design failed its verification, "
               "4 no solution (infeasible), 5 the LP solver failed")
    sub = parser.add_subparsers(dest="command", required=True)
    d = sub.add_parser("design", help="design one rest-to-rest manoeuvre")
    _chain_args(d)
    d.add_argument("--static", type=float, default=0.0, help="static friction f_s in N")
    d.add_argument("--coulomb", type=float, default=0.0, help="Coulomb friction f_c in N")
    d.add_argument("--umax", type=float, required=True, help="largest input force in N")
    d.add_argument("--umin", type=float, default=None, help="smallest input (default -umax)")
    d.add_argument("--distance", type=float, required=True,
                   help="every mass moves by this distance in m, rest to rest")
    d.add_argument("--samples", type=int, default=None, metavar="N", help=SAMPLES_HELP)
    d.add_argument("--positive", action="store_true",
                   help="positive-pulse design, 0 <= u <= umax (Eq. 16)")
    d.add_argument("--desensitize", default=None, metavar="P",
                   help="parameters to be insensitive to: k (all springs), k1, m2, c1 "
                        "or a comma-separated list (Section 5)")
    d.add_argument("--order", type=int, default=1, choices=[1, 2],
                   help="sensitivity order with --desensitize (default 1)")
    d.add_argument("--solver", choices=["clarabel", "highs"], default=None)
    d.add_argument("--refine", action=argparse.BooleanOptionalAction, default=True,
                   help="refine the switch times in continuous time (default: on)")
    d.add_argument("--refine-seconds", type=float, default=None, metavar="S",
                   help="time budget of the refinement in s (default 5)")
    d.add_argument("--json", action="store_true", help="print one JSON object")
    b = sub.add_parser("baseline", help="rigid-body pulse width of Eq. 26")
    b.add_argument("--masses", type=float, nargs="+", required=True, metavar="M",
                   help="masses in kg (their sum is the rigid body)")
    b.add_argument("--coulomb", type=float, required=True, help="Coulomb friction f_c in N")
    b.add_argument("--force", type=float, required=True, help="pulse force f_p in N")
    b.add_argument("--distance", type=float, required=True, help="move in m")
    b.add_argument("--json", action="store_true")
    mp = sub.add_parser("map", help="switching map of positive-pulse designs (Figure 10)")
    _chain_args(mp)
    mp.add_argument("--static", type=float, required=True)
    mp.add_argument("--coulomb", type=float, required=True)
    mp.add_argument("--umax", type=float, required=True)
    mp.add_argument("--dmin", type=float, default=1e-4, help="smallest displacement (m)")
    mp.add_argument("--dmax", type=float, default=0.1, help="largest displacement (m)")
    mp.add_argument("--points", type=int, default=24)
    mp.add_argument("--samples", type=int, default=None, metavar="N", help=SAMPLES_HELP)
    mp.add_argument("--out", default=None, help="PNG file for the plot")
    p = sub.add_parser("paper", help="reproduce the designs of the paper's Figures 3-9")
    p.add_argument("--out", default=None, help="folder for the PNG figures")
    p.add_argument("--samples", type=int, default=None, metavar="N", help=SAMPLES_HELP)
    return _numbers_as_values(parser)


def _chain(args):
    n = len(args.masses)
    springs = args.springs or []
    if n > 1 and not springs:
        raise CtrlfricError("--springs is required for more than one mass")
    if not 0 <= args.actuated < n:
        raise CtrlfricError(f"--actuated must be a mass index from 0 to {n - 1} (counted "
                            "from 0: 0 is the first mass)")
    if n == 1:  # a single body has no links
        return MassSpringChain(args.masses, [], [], actuated=0)
    scalar = lambda values: values[0] if len(values) == 1 else values  # noqa: E731
    return MassSpringChain(args.masses, scalar(springs), scalar(args.dampers),
                           actuated=args.actuated)


def _design(args, out):
    chain = _chain(args)
    friction = Friction(args.static, args.coulomb)
    sys_ = chain.statespace()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        res = design_rest_to_rest(sys_, rigid_translation(sys_, args.distance), umax=args.umax,
                                  umin=args.umin, friction=friction, positive=args.positive,
                                  num_samples=args.samples, solver=args.solver,
                                  desensitize=args.desensitize, sensitivity_order=args.order)
    data = res.to_dict()
    refined = None
    if args.refine and res.robust is None:
        if args.refine_seconds is not None and not args.refine_seconds > 0:
            raise CtrlfricError("--refine-seconds must be positive")
        refined = res.refine(max_seconds=args.refine_seconds)
        data["refined"] = {"success": refined.success, "reason": refined.message,
                           "seconds": refined.seconds, "method": refined.method,
                           "stopped": refined.stopped,
                           "switch_times": refined.switch_times.tolist() if refined.success
                           else None,
                           "tf": refined.tf if refined.success else None,
                           "residual": refined.residual if refined.success else None}
    else:
        data["refined"] = None
    if args.json:
        out.write(json.dumps(data) + "\n")
    else:
        out.write(res.summary() + "\n\n" + res.pulses.table() + "\n")
        if refined is not None and refined.success:
            out.write(f"\nexact switch times ({refined.method}): "
                      + ", ".join(f"{t:.6f}" for t in refined.switch_times)
                      + f"\nexact t_f = {refined.tf:.6f} s, residual {refined.residual:.1e}, "
                      f"residual energy {refined.residual_energy:.2e} J\n")
        elif refined is not None:
            out.write(f"\nrefinement failed: {refined.message}\n")
    return 0 if res.success else EXIT_NOT_VERIFIED


def _baseline(args, out):
    p = rigid_body_pulse(args.distance, sum(args.masses), args.coulomb, args.force)
    if args.json:
        out.write(json.dumps({"pulse_width": float(p.durations[0]), "stop_time": p.tf,
                              "force": float(p.amplitudes[0]), "distance": args.distance})
                  + "\n")
    else:
        out.write(f"rigid-body pulse (Eq. 26): width {p.durations[0]:.6f} s at "
                  f"{p.amplitudes[0]:g} N, the body stops at {p.tf:.6f} s\n")
    return 0


def _map(args, out):
    chain = _chain(args)
    distances = np.logspace(np.log10(args.dmin), np.log10(args.dmax), args.points)
    m = switching_map(chain.statespace(), Friction(args.static, args.coulomb), args.umax,
                      distances, num_samples=args.samples)
    out.write(m.table() + "\n")
    if args.out:
        import matplotlib

        matplotlib.use("Agg")
        m.plot().figure.savefig(args.out, dpi=90)
        out.write(f"wrote {args.out}\n")
    return 0 if m.success.all() else EXIT_NOT_VERIFIED


def _paper(args, out):
    ex = two_mass_example()
    sys_ = ex.sys
    if args.out:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        os.makedirs(args.out, exist_ok=True)
    out.write(f"{'figure':<12} {'d (m)':>7} {'input':>8} {'t_f (s)':>10} {'switches':>8} "
              f"{'pulses':>6} {'stuck':>5} {'LPs':>4} {'s':>6} {'E_res (J)':>10} ok\n")
    ok = True
    for fig, d, positive in FIGURE_DESIGNS:
        res = design_rest_to_rest(sys_, rigid_translation(sys_, d), umax=ex.umax,
                                  friction=ex.friction, positive=positive,
                                  num_samples=args.samples)
        ok &= res.success
        out.write(f"{fig:<12} {d:>7g} {'positive' if positive else 'bipolar':>8} "
                  f"{res.tf:>10.6f} {len(res.switch_times):>8d} {len(res.pulses.pulses()):>6d} "
                  f"{int(res.stuck.sum()):>5d} {res.lp_solves:>4d} {res.design_seconds:>6.3f} "
                  f"{res.residual_energy:>10.2e} {'yes' if res.success else 'NO'}\n")
        if args.out:
            f = res.plot(title=f"{fig}: d = {d} m, {'positive' if positive else 'bipolar'}")
            name = fig.lower().replace(" ", "").replace("figures", "fig").replace("figure", "fig")
            f.figure.savefig(os.path.join(args.out, f"{name}_{'pos' if positive else 'bip'}.png"),
                             dpi=90)
            plt.close(f.figure)
    return 0 if ok else EXIT_NOT_VERIFIED


def main(argv=None, out=None):
    """Run the command line; return the exit code.

    Examples
    --------
    >>> import io, json, ctrlfric.cli as cli
    >>> buf = io.StringIO()
    >>> cli.main(['design', '--masses', '1', '1', '--springs', '1', '--umax', '1',
    ...           '--distance', '1', '--samples', '100', '--json'], out=buf)
    0
    >>> round(json.loads(buf.getvalue())['tf'], 1)
    4.2
    """

    out = out or sys.stdout
    args = _parser().parse_args(argv)
    try:
        if args.command == "design":
            return _design(args, out)
        if args.command == "baseline":
            return _baseline(args, out)
        if args.command == "map":
            return _map(args, out)
        return _paper(args, out)
    except (CtrlfricError, TypeError) as err:
        msg = str(err).splitlines()[0] if str(err) else type(err).__name__
        if isinstance(err, SolverError):
            sys.stderr.write(f"ctrlfric: solver failure: {msg}\n")
            return EXIT_SOLVER
        if isinstance(err, InfeasibleError):
            sys.stderr.write(f"ctrlfric: no solution: {msg}\n")
            return EXIT_INFEASIBLE
        sys.stderr.write(f"ctrlfric: error: {msg}\n")
        return EXIT_BAD_INPUT


def entry_point():
    """Console-script entry point."""
    try:
        code = main()
        sys.stdout.flush()
    except BrokenPipeError:  # the reader closed the pipe (``ctrlfric ... | head``)
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        code = 0
    sys.exit(code)


if __name__ == "__main__":  # pragma: no cover
    entry_point()


