"""Command-line interface: ``ctrlfric design | baseline | map | paper``.

Run ``ctrlfric --help`` (or ``python -m ctrlfric --help``).
"""

import argparse
import json
import os
import re
import sys
import warnings
from importlib.metadata import version

import matplotlib
import matplotlib.pyplot as plt
import numpy as np

from .baseline import rigid_body_pulse
from .design import SOLVERS, design_rest_to_rest, rigid_translation
from .exceptions import CtrlfricError, InfeasibleError, SolverError
from .io.progress import progress_bar
from .model.chain import MassSpringChain
from .model.friction import Friction
from .studies.paper import FIGURE_DESIGNS, two_mass_example
from .studies.switching import switching_map

__all__ = ["main"]


class _HelpFormatter(argparse.RawDescriptionHelpFormatter):
    """Epilogs kept as written; ``(default: X)`` after every option that has one."""

    def _get_help_string(self, action):
        text = action.help or ""
        if ("default" not in text and not action.required and action.option_strings
                and not any(action.default is v for v in (None, False, True, argparse.SUPPRESS))):
            text += " (default: %(default)s)"
        return text


def _chain_args(p):
    p.add_argument("--masses", type=float, nargs="+", required=True, metavar="M",
                   help="masses in kg, m1 .. mn")
    p.add_argument("--springs", type=float, nargs="+", default=None, metavar="K",
                   help="spring constants in N/m: one value for every link, or one per link "
                        "(required for more than one mass)")
    p.add_argument("--dampers", type=float, nargs="+", default=[0.0], metavar="C",
                   help="damping of the links in N s/m: one value for every link, or one per "
                        "link (default: 0)")
    p.add_argument("--actuated", type=int, default=0, metavar="I",
                   help="index of the mass the input pushes (friction acts on it), counted "
                        "from 0 as in cf.mass_spring_chain(actuated=I): 0 is the first "
                        "mass, whose states are x1 and v1")


def _friction_args(p, required=False):
    p.add_argument("--static", type=float, default=None if required else 0.0,
                   required=required, metavar="F_S",
                   help="static friction f_s on the pushed mass in N (Eq. 2)")
    p.add_argument("--coulomb", type=float, default=None if required else 0.0,
                   required=required, metavar="F_C",
                   help="Coulomb friction f_c on the pushed mass in N (Eq. 3)")


def _umax_arg(p):
    p.add_argument("--umax", "--force", dest="umax", type=float, required=True, metavar="U",
                   help="largest input force in N (--force is the same option)")


def _samples_arg(p):
    p.add_argument("--samples", "--num-samples", dest="samples", type=int, default=None,
                   metavar="N", help=SAMPLES_HELP)


def _quiet_arg(p):
    p.add_argument("--quiet", "-q", action="store_true",
                   help="no progress bar (it is shown only when stderr is a terminal anyway)")


#: negative numbers in any notation (``-1``, ``-.5``, ``-1e-3``) are values, not options
_NEGATIVE_NUMBER = re.compile(r"^-(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?$")

#: the sample count: num_samples in Python, --samples here
SAMPLES_HELP = ("number of LP samples N per design (num_samples in Python; --num-samples "
                "is the same option; default: config 'design.num_samples', 400)")

#: exit codes
EXIT_BAD_INPUT, EXIT_NOT_VERIFIED, EXIT_INFEASIBLE, EXIT_SOLVER = 2, 3, 4, 5

EXIT_CODES = ("exit codes: 0 verified, 2 bad input, 3 a design failed its verification, "
              "4 no solution (infeasible), 5 the LP solver failed")

PAPER_PLANT = "--masses 80 100 --springs 111111.1111 --static 137 --coulomb 111 --umax 500"

EPILOGS = {
    "design": f"""examples:
  # the paper's two-mass plant (Section 6), a 1 cm bipolar move, with exact switch times
  ctrlfric design {PAPER_PLANT} --distance 0.01
  # positive pulses (Figure 9), JSON for a script, the pulse table as CSV
  ctrlfric design {PAPER_PLANT} --distance 0.01 --positive --json --csv pulses.csv
  # desensitized to the spring constant (Section 5), on a 1 kHz servo clock
  ctrlfric design {PAPER_PLANT} --distance 0.001 --desensitize k --period 0.001

{EXIT_CODES}""",
    "baseline": """examples:
  # the rigid-body pulse width of Eq. 26 for the paper's plant and a 1 mm move
  ctrlfric baseline --masses 80 100 --coulomb 111 --umax 500 --distance 0.001
  ctrlfric baseline --masses 80 100 --coulomb 111 --umax 500 --distance 0.001 --json""",
    "map": f"""examples:
  # the switching map of Figure 10 (positive pulses, 24 moves from 0.1 mm to 10 cm)
  ctrlfric map {PAPER_PLANT} --out map.png
  # 60 moves as CSV, no progress bar
  ctrlfric map {PAPER_PLANT} --points 60 --csv map.csv --quiet

{EXIT_CODES}""",
    "paper": f"""examples:
  # the designs of Figures 3-9 as a table, and their plots as PNG files in figs/
  ctrlfric paper --out figs
  ctrlfric paper --json --samples 200

{EXIT_CODES}""",
}


def _numbers_as_values(parser):
    parser._negative_number_matcher = _NEGATIVE_NUMBER
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            for sub in action.choices.values():
                _numbers_as_values(sub)
    return parser


def _subparser(sub, name, help_text):
    return sub.add_parser(name, help=help_text, description=help_text[0].upper() + help_text[1:]
                          + ".", epilog=EPILOGS[name], formatter_class=_HelpFormatter)


def _parser():
    parser = argparse.ArgumentParser(
        prog="ctrlfric", formatter_class=_HelpFormatter,
        description="Friction-aware minimum-time rest-to-rest inputs for spring-mass chains "
                    "(a python-control extension). Run 'ctrlfric COMMAND --help' for the "
                    "options and examples of a command.",
        epilog=EXIT_CODES)
    parser.add_argument("--version", action="version", version=f"ctrlfric {version('ctrlfric')}")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    d = _subparser(sub, "design", "design one rest-to-rest manoeuvre")
    _chain_args(d)
    _friction_args(d)
    _umax_arg(d)
    d.add_argument("--umin", type=float, default=None,
                   help="smallest input in N (default: -umax)")
    d.add_argument("--distance", type=float, required=True, metavar="D",
                   help="every mass moves by this distance in m, rest to rest")
    _samples_arg(d)
    d.add_argument("--positive", action="store_true",
                   help="positive-pulse design, 0 <= u <= umax (Eq. 16); needs Coulomb "
                        "friction to stop the body")
    d.add_argument("--desensitize", default=None, metavar="P",
                   help="parameters to be insensitive to: k (all springs), k1, m2, c1 "
                        "or a comma-separated list (Section 5)")
    d.add_argument("--order", type=int, default=1, choices=[1, 2],
                   help="sensitivity order with --desensitize")
    d.add_argument("--solver", choices=list(SOLVERS), default=None,
                   help="LP solver: auto (condensed LP by HiGHS where the frictional body "
                        "slides, banded LP by Clarabel where it sticks), clarabel or highs "
                        "(default: config 'design.solver', auto)")
    d.add_argument("--refine", action=argparse.BooleanOptionalAction, default=True,
                   help="refine the switch times in continuous time (default: on)")
    d.add_argument("--refine-seconds", type=float, default=None, metavar="S",
                   help="time budget of the refinement in s (default: 5)")
    d.add_argument("--period", type=float, default=None, metavar="P",
                   help="servo period in s: quantise the switch times to it, verify again "
                        "and report the residual energy")
    d.add_argument("--csv", default=None, metavar="FILE",
                   help="write the pulse table as CSV (the controller table of --period "
                        "when given)")
    d.add_argument("--json", action="store_true",
                   help="print one JSON object (with a 'units' map) instead of the summary")
    b = _subparser(sub, "baseline", "rigid-body pulse width of Eq. 26")
    b.add_argument("--masses", type=float, nargs="+", required=True, metavar="M",
                   help="masses in kg (their sum is the rigid body)")
    b.add_argument("--coulomb", type=float, required=True, metavar="F_C",
                   help="Coulomb friction f_c in N (Eq. 3)")
    _umax_arg(b)
    b.add_argument("--distance", type=float, required=True, metavar="D", help="move in m")
    b.add_argument("--json", action="store_true",
                   help="print one JSON object (with a 'units' map)")
    mp = _subparser(sub, "map", "switching map of positive-pulse designs (Figure 10)")
    _chain_args(mp)
    _friction_args(mp, required=True)
    _umax_arg(mp)
    mp.add_argument("--dmin", type=float, default=1e-4, metavar="D",
                    help="smallest move in m, > 0")
    mp.add_argument("--dmax", type=float, default=0.1, metavar="D", help="largest move in m")
    mp.add_argument("--points", type=int, default=24, metavar="K",
                    help="number of moves, log-spaced from dmin to dmax")
    _samples_arg(mp)
    mp.add_argument("--out", default=None, metavar="FILE.png", help="PNG file for the plot")
    mp.add_argument("--csv", default=None, metavar="FILE", help="write the map as CSV")
    mp.add_argument("--json", action="store_true",
                    help="print one JSON object (with a 'units' map) instead of the table")
    _quiet_arg(mp)
    p = _subparser(sub, "paper", "reproduce the designs of the paper's Figures 3-9")
    p.add_argument("--out", default=None, metavar="FOLDER",
                   help="folder for the PNG figures (made when missing)")
    _samples_arg(p)
    p.add_argument("--json", action="store_true",
                   help="print one JSON object (with a 'units' map) instead of the table")
    _quiet_arg(p)
    return _numbers_as_values(parser)


def _output_file(path, option, suffix=None):
    """Check an output file before any work starts."""
    if path is None:
        return None
    if os.path.isdir(path):
        raise CtrlfricError(f"{option} {path!r} is a folder: give a file name")
    folder = os.path.dirname(os.path.abspath(path))
    if not os.path.isdir(folder):
        raise CtrlfricError(f"{option} {path!r}: the folder {folder!r} does not exist; "
                            "create it first")
    if not os.access(folder, os.W_OK):
        raise CtrlfricError(f"{option} {path!r}: the folder {folder!r} is not writable")
    if suffix and not path.lower().endswith(suffix):
        raise CtrlfricError(f"{option} {path!r} must end in {suffix}")
    return path


def _output_folder(path, option):
    """Check (and make) an output folder before any work starts."""
    if path is None:
        return None
    if os.path.exists(path) and not os.path.isdir(path):
        raise CtrlfricError(f"{option} {path!r} is a file: give a folder (it is made when "
                            "missing)")
    try:
        os.makedirs(path, exist_ok=True)
    except OSError as err:
        raise CtrlfricError(f"{option} {path!r} cannot be made: {err.strerror}") from None
    if not os.access(path, os.W_OK):
        raise CtrlfricError(f"{option} {path!r} is not writable")
    return path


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
    _output_file(args.csv, "--csv")
    if args.refine_seconds is not None and not args.refine_seconds > 0:
        raise CtrlfricError("--refine-seconds must be positive")
    if args.period is not None and not args.period > 0:
        raise CtrlfricError("--period must be a positive servo period in s")
    chain = _chain(args)
    friction = Friction(args.static, args.coulomb)
    sys_ = chain.statespace()
    res = design_rest_to_rest(sys_, rigid_translation(sys_, args.distance), umax=args.umax,
                              umin=args.umin, friction=friction, positive=args.positive,
                              num_samples=args.samples, solver=args.solver,
                              desensitize=args.desensitize, sensitivity_order=args.order)
    data = res.to_dict()
    refined = None
    if args.refine and res.robust is None:
        refined = res.refine(max_seconds=args.refine_seconds)
    data["refined"] = None if refined is None else refined.to_dict()
    final = refined if refined is not None and refined.success else res
    quantized = final.quantize(args.period) if args.period is not None else None
    data["quantized"] = None if quantized is None else quantized.to_dict()
    if args.csv:
        (quantized or final.pulses).to_csv(args.csv)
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
        if quantized is not None:
            out.write(f"\non a {quantized.period:g} s servo clock: switch times "
                      + ", ".join(f"{t:.6f}" for t in quantized.sequence.switch_times)
                      + f"; t_f = {quantized.tf:.6f} s, residual energy "
                      f"{quantized.residual_energy:.2e} J, position error "
                      f"{quantized.position_error:.1e} of the move "
                      f"({'verified' if quantized.success else 'not within the design tolerances'})"
                      "\n")
        if args.csv:
            out.write(f"wrote {args.csv}\n")
    return 0 if res.success else EXIT_NOT_VERIFIED


def _baseline(args, out):
    p = rigid_body_pulse(args.distance, sum(args.masses), args.coulomb, umax=args.umax)
    if args.json:
        out.write(json.dumps({"pulse_width": float(p.durations[0]), "stop_time": p.tf,
                              "force": float(p.amplitudes[0]), "distance": args.distance,
                              "units": {"pulse_width": "s", "stop_time": "s", "force": "N",
                                        "distance": "m"}}) + "\n")
    else:
        out.write(f"rigid-body pulse (Eq. 26): width {p.durations[0]:.6f} s at "
                  f"{p.amplitudes[0]:g} N, the body stops at {p.tf:.6f} s\n")
    return 0


def _map(args, out):
    _output_file(args.out, "--out", suffix=".png")
    _output_file(args.csv, "--csv")
    if not (np.isfinite(args.dmin) and args.dmin > 0):
        raise CtrlfricError(f"--dmin must be a positive move in m, got {args.dmin:g}")
    if not (np.isfinite(args.dmax) and args.dmax > args.dmin):
        raise CtrlfricError(f"--dmax ({args.dmax:g}) must be larger than --dmin "
                            f"({args.dmin:g})")
    if args.points < 1:
        raise CtrlfricError(f"--points must be at least 1, got {args.points}")
    chain = _chain(args)
    distances = np.logspace(np.log10(args.dmin), np.log10(args.dmax), args.points)
    m = switching_map(chain.statespace(), Friction(args.static, args.coulomb), args.umax,
                      distances, num_samples=args.samples,
                      progress=False if args.quiet else None)
    if args.csv:
        m.to_csv(args.csv)
    if args.json:
        out.write(json.dumps(m.to_dict()) + "\n")
    else:
        out.write(m.table() + "\n")
    if args.out:
        fig = m.plot().figure
        fig.savefig(args.out, dpi=90)
        plt.close(fig)
    if not args.json:
        for path in (args.csv, args.out):
            if path:
                out.write(f"wrote {path}\n")
    return 0 if m.success else EXIT_NOT_VERIFIED


def _paper(args, out):
    _output_folder(args.out, "--out")
    ex = two_mass_example()
    sys_ = ex.sys
    rows = []
    with progress_bar(len(FIGURE_DESIGNS), "paper designs",
                      False if args.quiet else None) as bar:
        for fig, d, positive in FIGURE_DESIGNS:
            res = design_rest_to_rest(sys_, rigid_translation(sys_, d), umax=ex.umax,
                                      friction=ex.friction, positive=positive,
                                      num_samples=args.samples)
            rows.append({"figure": fig, "distance": d,
                         "input": "positive" if positive else "bipolar", "tf": res.tf,
                         "switches": len(res.switch_times),
                         "pulses": len(res.pulses.pulses()), "stuck": int(res.stuck.sum()),
                         "lp_solves": res.lp_solves, "design_seconds": res.design_seconds,
                         "residual_energy": res.residual_energy, "success": res.success})
            if args.out:
                f = res.plot(title=f"{fig}: d = {d} m, {rows[-1]['input']}")
                name = fig.lower().replace(" ", "").replace("figures", "fig") \
                    .replace("figure", "fig")
                path = os.path.join(args.out, f"{name}_{'pos' if positive else 'bip'}.png")
                f.figure.savefig(path, dpi=90)
                plt.close(f.figure)
                rows[-1]["png"] = path
            bar.update(1)
    if args.json:
        out.write(json.dumps({"designs": rows, "units": {
            "distance": "m", "tf": "s", "design_seconds": "s", "residual_energy": "J"}}) + "\n")
    else:
        out.write(f"{'figure':<12} {'d (m)':>7} {'input':>8} {'t_f (s)':>10} {'switches':>8} "
                  f"{'pulses':>6} {'stuck':>5} {'LPs':>4} {'s':>6} {'E_res (J)':>10} ok\n")
        for r in rows:
            out.write(f"{r['figure']:<12} {r['distance']:>7g} {r['input']:>8} {r['tf']:>10.6f} "
                      f"{r['switches']:>8d} {r['pulses']:>6d} {r['stuck']:>5d} "
                      f"{r['lp_solves']:>4d} {r['design_seconds']:>6.3f} "
                      f"{r['residual_energy']:>10.2e} {'yes' if r['success'] else 'NO'}\n")
        if args.out:
            out.write(f"wrote {len(rows)} figures to {args.out}\n")
    return 0 if all(r["success"] for r in rows) else EXIT_NOT_VERIFIED


def _warning_line(message, category, filename, lineno, file=None, line=None):
    """Warnings as one line on stderr, without the file and line they came from."""
    sys.stderr.write(f"ctrlfric: warning: {str(message).splitlines()[0]}\n")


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
    if getattr(args, "out", None):
        matplotlib.use("Agg")  # figures go to PNG files only
    try:
        with warnings.catch_warnings(), np.errstate(all="ignore"):
            warnings.simplefilter("always")
            warnings.showwarning = _warning_line
            return COMMANDS[args.command](args, out)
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
    except BrokenPipeError:
        raise  # the reader closed stdout: entry_point ends quietly
    except OSError as err:  # an output file that could not be written after all
        sys.stderr.write(f"ctrlfric: error: cannot write {err.filename!r}: {err.strerror}\n")
        return EXIT_BAD_INPUT


COMMANDS = {"design": _design, "baseline": _baseline, "map": _map, "paper": _paper}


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


