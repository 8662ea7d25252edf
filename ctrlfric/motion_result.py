"""The result of a general plant's design (:func:`ctrlfric.motion_design.design_motion`)."""

import numpy as np

from .io.export import with_units
from .io.protocol import Result
from .plots import motion_plot
from .refine_motion import refine_motion

__all__ = ["MotionDesign", "MOTION_UNITS"]

#: units of :meth:`MotionDesign.to_dict`
MOTION_UNITS = {"tf": "s", "tf_lower": "s", "dt": "s", "reversal_times": "s",
                "stuck_intervals": "s", "milp_tf_lower": "s", "design_seconds": "s"}


class MotionDesign(Result):
    """A verified minimum-time input of a general plant, with the body's motion schedule.

    Attributes
    ----------
    success : bool
        The design passed its verification.
    message : str
    tf, tf_lower : float
        Final time, and a time at which the design's schedule cannot reach
        the target (its certified bracket).
    tf_certified : bool
        The bracket is within ``tf_rtol`` and the design passed its verification.
    num_samples, dt : int, float
    time : ndarray, shape (N + 1,)
    inputs : ndarray, shape (ncontrols, N)
        The controls on each interval; after ``t_f`` they hold ``hold_input``.
    hold_input : ndarray
        The controls that hold the final state.
    control_labels : list of str
    states : ndarray, shape (nstates, N + 1)
        The LP's states at the samples.
    schedule : MotionSchedule or None
        The frictional body's mode per interval (None without friction).
    reversal_times : list of float
        Times at which the body starts sliding against its previous sense.
    stuck_intervals : list of (float, float)
    method : str
        Which candidate gave the schedule (``'lp'`` without friction,
        ``'forward'``, ``'milp'``, ``'frictionless signs'``, with ``' + moves'``
        when mode changes were moved).
    proof : str
        What was proved (global for the sampled MILP, or local).
    milp_tf_lower : float or None
        The MILP's global lower bound on its own grid.
    milp : dict or None
        Its samples, ``tf``, ``tf_lower``, solves and seconds.
    tried : list of (str, float)
        Every candidate schedule's minimum time.
    verification : MotionVerification
    lp_solves : int
    design_seconds : float

    Examples
    --------
    >>> import ctrlfric as cf
    >>> res = cf.design_motion(cf.mass_spring_chain([1.0], []), [1.0, 0.0], umax=1,
    ...                        num_samples=20)
    >>> round(res.tf, 6), res.inputs.shape, res.control_labels  # bang-bang: 2 sqrt(1)
    (2.0, (1, 20), ['u'])
    """

    def __init__(self, *, manoeuvre, design, verification, method, proof, milp, tried,
                 lp_solves, seconds, tf_rtol):
        self.manoeuvre = manoeuvre
        plant = manoeuvre.plant
        sol = design.solution
        self.tf = float(design.tf)
        self.tf_lower = float(design.tf_lower)
        # a design that fails its verification certifies nothing (a frictionless 3-mass
        # chain in a random basis was "certified" at 23,032 s with success False)
        self.tf_certified = verification.passed and bool(
            design.tf - design.tf_lower <= tf_rtol * design.tf * (1 + 1e-9))
        self.num_samples = sol.inputs.shape[1]
        self.dt = self.tf / self.num_samples
        self.time = np.linspace(0.0, self.tf, self.num_samples + 1)
        self.inputs = sol.inputs
        self.hold_input = manoeuvre.hold_final
        self.control_labels = list(plant.control_labels)
        self.states = sol.states
        self.schedule = design.schedule if plant.frictional else None
        self.reversal_times = self.schedule.reversal_times(self.tf) if self.schedule else []
        self.stuck_intervals = self.schedule.stuck_intervals(self.tf) if self.schedule else []
        self.method = method
        self.proof = proof
        self.milp = milp
        self.milp_tf_lower = None if milp is None else float(milp["tf_lower"])
        self.tried = list(tried)
        self.verification = verification
        self.lp_solves = int(lp_solves)
        self.design_seconds = float(seconds)
        self.success = bool(verification.passed)
        self.message = ("verified" if self.success else
                        "failed verification: " + "; ".join(verification.failures))

    @property
    def switch_times(self):
        """Sample times at which a control changes by more than ``1e-6`` of its span."""
        du = np.abs(np.diff(self.inputs, axis=1)) / self.manoeuvre.span[:, None]
        return self.time[1:-1][np.any(du > 1e-6, axis=0)]

    def refine(self, **kwargs):
        """Exact switch, reversal and stuck times
        (:func:`ctrlfric.refine_motion.refine_motion`, as :func:`ctrlfric.refine`)."""
        return refine_motion(self, **kwargs)

    @property
    def response(self):
        """The stick-slip simulation of the design (``FrictionResponseData``)."""
        return self.verification.response

    def summary_rows(self):
        """The figures of the notebook table."""
        rows = [("t_f [s]", self.tf), ("certified bracket [s]",
                                       f"{self.tf_lower:.7g} .. {self.tf:.7g}"),
                ("N, dt [s]", f"{self.num_samples}, {self.dt:.4g}"),
                ("controls", ", ".join(self.control_labels)),
                ("method", self.method), ("proof", self.proof)]
        if self.schedule is not None:
            rows += [("schedule", self.schedule.describe(self.tf)),
                     ("reversal times [s]", ", ".join(f"{t:.5g}" for t in self.reversal_times)
                      or "none")]
        rows += [("LP solves, design time [s]", f"{self.lp_solves}, {self.design_seconds:.3f}"),
                 ("linear final-state error (scaled)", self.verification.linear_error),
                 ("stick-slip final-state error (scaled)",
                  self.verification.nonlinear_scaled_error),
                 ("verified", self.success)]
        return rows

    def to_dict(self):
        """JSON-ready fields with a ``'units'`` map."""
        return with_units({
            "success": self.success, "message": self.message, "tf": self.tf,
            "tf_lower": self.tf_lower, "tf_certified": self.tf_certified, "dt": self.dt,
            "num_samples": self.num_samples, "controls": self.control_labels,
            "u": self.inputs.tolist(), "hold_input": self.hold_input.tolist(),
            "modes": None if self.schedule is None else list(self.schedule.modes),
            "reversal_times": self.reversal_times,
            "stuck_intervals": [list(i) for i in self.stuck_intervals],
            "method": self.method, "proof": self.proof, "milp_tf_lower": self.milp_tf_lower,
            "lp_solves": self.lp_solves, "design_seconds": self.design_seconds,
            "linear_error": self.verification.linear_error,
            "nonlinear_scaled_error": self.verification.nonlinear_scaled_error,
        }, MOTION_UNITS)

    def plot(self, **kwargs):
        """Controls, and the body's velocity with the stick-slip simulation
        (:func:`ctrlfric.motion_plot`)."""
        return motion_plot(self, **kwargs)

    def __repr__(self):
        return (f"<MotionDesign tf={self.tf:.6g} s, N={self.num_samples}, "
                f"method={self.method!r}, success={self.success}>")
