"""The result of a design: manoeuvre, search, input, verification."""


import control as ct
import numpy as np

from .exceptions import VerificationWarning, warn_caller
from .io.export import with_units
from .io.protocol import Result
from .model.intersample import fastest_period, spans_half_period
from .model.robust import MultiModel
from .model.sensitivity import SensitivityModel
from .plots import design_plot
from .pulses import PulseSequence
from .quantize import QuantizedInput
from .refine import refine

__all__ = ["DesignResult", "UNITS"]

#: units of the fields of :meth:`DesignResult.to_dict` (relative errors are fractions of L)
UNITS = {"tf": "s", "tf_lower": "s", "dt": "s", "u": "N", "u_equivalent": "N", "switch_times": "s",
         "pulses": "start, end: s; amplitude: N", "design_seconds": "s",
         "final_state_error": "1 (relative to L and L / tf)",
         "nonlinear_final_state_error": "m (positions), m/s (velocities)",
         "nonlinear_position_error": "1 (relative to L)", "residual_energy": "J",
         "velocity_epsilon": "m/s"}


class DesignResult(Result):
    """Result of :func:`ctrlfric.design_rest_to_rest`.

    The input is sampled: ``inputs[k]`` is held on ``[time[k], time[k + 1])``,
    so ``time`` has ``N + 1`` entries and ``inputs`` ``N`` (the states are
    given at the ``N + 1`` sample times).  :meth:`response` repeats the last
    input at ``t_f`` for python-control's equal-length convention.

    Attributes
    ----------
    success : bool
        True when the design passed its independent verification.
    status : int
        0 when verified, 1 otherwise.
    message : str
        ``'design verified'`` or what missed.
    manoeuvre : Manoeuvre
        The validated problem: plant, friction, end states, bounds, ``L``,
        ``T`` (:mod:`ctrlfric.model.manoeuvre`).
    augmentation : Augmentation
        What the LP added to the plant: :class:`~ctrlfric.model.augmentation.NoAugmentation`,
        a :class:`~ctrlfric.SensitivityModel` or a
        :class:`~ctrlfric.model.robust.MultiModel`.
    search : MinimumTimeSearch
        Record of the minimum-time search (bracket, LP history).
    verification : Verification
        Every figure of :func:`ctrlfric.simulation.verify.verify_input`.
    tf, dt : float
        Final time and sample interval.
    num_samples : int
        ``N``.
    time : ndarray, shape (N + 1,)
        Sample times ``0, dt, ..., tf``.
    inputs : ndarray, shape (N,)
        Raw LP input samples (held on each interval).
    inputs_equivalent : ndarray, shape (N,)
        Equivalent input of Eq. (15): Coulomb friction removed while stuck,
        zero inside the stiction band; under a :class:`~ctrlfric.SlewRate`,
        the LP input itself on the stuck intervals where it holds the body
        (:func:`~ctrlfric.equivalent_control`, ``keep_holding``).
    states : ndarray, shape (nstates, N + 1)
        LP-predicted physical states at the samples.
    augmented_states : ndarray, shape (nextra, N + 1)
        LP-predicted states of the augmentation (sensitivity states, model
        copies; condensed sensitivity states are only known at the ends).
    frictional_velocity : ndarray, shape (N + 1,)
        LP velocity of the frictional body.
    stuck : ndarray of bool, shape (N,)
        Intervals on which the LP holds the body at ``eps`` (stiction).
    arriving : ndarray of bool, shape (N,)
        Intervals within which the body comes to rest.
    pulses : PulseSequence
        The equivalent input grouped into bang, off and compensation segments.
    switch_times : ndarray
        Interior switch times of ``pulses``.
    lp_solves : int
        LPs solved (search, cut rounds and the exact LP).
    resampled_from : tuple of int
        Sample counts tried before ``num_samples``, whose designs missed the
        verification (a frictional design is designed again at twice ``N``, up
        to ``config.defaults['design.resample']`` times); empty when the
        requested ``N`` served.
    tf_lower : float
        Largest final time shown infeasible: the sampled minimum lies in
        ``[tf_lower, tf]``.  Where the design has breakaway rows (stiction),
        the lower end of the LP without them, which every input meets
        whether it stops or not; NaN where no lower bound was established.
    tf_certified : bool
        ``tf - tf_lower <= tf_rtol * tf`` with the sample interval at most
        half the fastest period (feasibility is monotone in ``t_f``) and the
        design passed its verification; False when the verification failed, or
        when solver trouble, the LP budget or the breakaway rows left a
        wider bracket (``tf`` is then a verified, feasible time, not
        certified minimal to ``tf_rtol``).
    cut_rounds : int
        Rounds of intersample-velocity, breakaway and state-bound cuts added
        to the LP, during the search and after it (``ctrlfric._lp.cuts``).
    design_seconds, verify_seconds : float
        Wall time of the design and of its verification.
    solver, solver_status : str
        LP backend and the status of the exact LP.
    velocity_epsilon : float
        ``eps`` of Eq. (10) in m/s.
    constraints : list
        The user's constraints (:mod:`ctrlfric.model.constraints`).
    objective : str
        ``'time'`` (minimum time, :func:`~ctrlfric.design_rest_to_rest`) or the
        objective of :func:`~ctrlfric.design_fixed_time` (``'fuel'``,
        ``'peak'``, ``'energy'``).
    final_state_error : float
        Largest final-state error of an independent ZOH propagation of the LP
        input, relative to the move length (positions) and length / tf
        (velocities).
    nonlinear_final_state_error : ndarray
        Final state of the equivalent input in the stick-slip simulator minus
        the target.
    nonlinear_position_error : float
        Largest final position error of that simulation relative to ``L``.
    residual_energy : float or None
        Kinetic plus spring energy left at ``tf`` in that simulation (J).
    nonlinear_response : FrictionResponseData
        The stick-slip simulation of the equivalent input.
    sys, plant, friction, initial_state, final_state, umin, umax, positive, direction
        The manoeuvre's (see :class:`~ctrlfric.Manoeuvre`).
    sensitivity : SensitivityModel or None
        The augmentation of a desensitized design.
    sensitivity_states : ndarray or None
        :attr:`augmented_states` of a desensitized design.
    robust : RangeRobustness or None
        The range of a range-robust design.

    Examples
    --------
    >>> import ctrlfric as cf
    >>> res = cf.design_rest_to_rest(cf.mass_spring_chain([1, 1], 1.0), [1, 1, 0, 0],
    ...                              umax=1, num_samples=60)
    >>> res.success, res.inputs.shape, res.states.shape
    (True, (60,), (4, 61))
    >>> t, y = res.response()
    """

    def __init__(self, *, manoeuvre, augmentation, search, verification, num_samples,
                 inputs, inputs_equivalent, states, augmented_states, stuck, arriving,
                 lp_solves, cut_rounds, tf_certified, design_seconds, verify_seconds, solver,
                 velocity_epsilon, constraints=(), objective="time"):
        self.manoeuvre = manoeuvre
        self.augmentation = augmentation
        self.search = search
        self.verification = verification
        self.num_samples = int(num_samples)
        self.tf = float(search.tf)
        self.dt = self.tf / self.num_samples
        self.time = np.linspace(0.0, self.tf, self.num_samples + 1)
        self.inputs = inputs
        self.inputs_equivalent = inputs_equivalent
        self.states = states
        self.augmented_states = augmented_states
        self.frictional_velocity = states[manoeuvre.plant.velocity_index]
        self.stuck = stuck
        self.arriving = arriving
        self.lp_solves = int(lp_solves)
        self.cut_rounds = int(cut_rounds)
        self.tf_lower = float(search.lower)
        self.tf_certified = bool(tf_certified)
        self.design_seconds = design_seconds
        self.verify_seconds = verify_seconds
        self.solver = solver
        self.solver_status = search.solution.solver_status
        self.velocity_epsilon = velocity_epsilon
        self.constraints = list(constraints)
        self.objective = objective
        #: sample counts whose designs missed the verification before this one
        #: (:func:`~ctrlfric.design_rest_to_rest` doubles ``N``, ``design.resample``)
        self.resampled_from = ()
        self.pulses = PulseSequence.from_samples(self.time, inputs_equivalent, self.umin,
                                                 self.umax, stops=arriving)
        self.switch_times = self.pulses.switch_times
        self.success = bool(verification.passed)
        self.status = 0 if self.success else 1
        if self.success:
            self.message = "design verified"
        else:
            self.message = ("design failed its independent verification: "
                            + "; ".join(verification.failures))
            warn_caller(self.message, VerificationWarning)

    # ---- the manoeuvre's and the verification's figures -----------------
    sys = property(lambda self: self.manoeuvre.sys, doc="The plant (control.StateSpace).")
    plant = property(lambda self: self.manoeuvre.plant, doc="The plant's analysis.")
    friction = property(lambda self: self.manoeuvre.friction, doc="Friction or None.")
    initial_state = property(lambda self: self.manoeuvre.initial_state, doc="x(0).")
    final_state = property(lambda self: self.manoeuvre.final_state, doc="Target x(t_f).")
    umin = property(lambda self: self.manoeuvre.umin, doc="Lower input bound.")
    umax = property(lambda self: self.manoeuvre.umax, doc="Upper input bound.")
    positive = property(lambda self: self.manoeuvre.positive, doc="Positive pulses.")
    direction = property(lambda self: self.manoeuvre.direction, doc="+1 or -1.")
    final_state_error = property(lambda self: self.verification.linear_error,
                                 doc="Scaled final-state error of the ZOH propagation.")
    nonlinear_final_state_error = property(
        lambda self: self.verification.nonlinear_final_state_error,
        doc="Stick-slip final state minus the target.")
    nonlinear_position_error = property(
        lambda self: self.verification.nonlinear_position_error,
        doc="Stick-slip final position error relative to L.")
    residual_energy = property(lambda self: self.verification.residual_energy,
                               doc="Residual energy of the stick-slip simulation (J).")
    nonlinear_response = property(lambda self: self.verification.response,
                                  doc="The stick-slip simulation.")

    @property
    def sensitivity(self):
        """The :class:`~ctrlfric.SensitivityModel` of a desensitized design, else None."""
        return self.augmentation if isinstance(self.augmentation, SensitivityModel) else None

    @property
    def robust(self):
        """The :class:`~ctrlfric.RangeRobustness` of a range-robust design, else None."""
        return self.augmentation.spec if isinstance(self.augmentation, MultiModel) else None

    @property
    def sensitivity_states(self):
        """Sensitivity states at the samples of a desensitized design, else None."""
        return self.augmented_states if self.sensitivity is not None else None

    # ------------------------------------------------------------------
    def response(self):
        """LP-predicted response as :class:`control.TimeResponseData`.

        The inputs are the raw LP samples (the last one repeated at ``tf``),
        the states the LP's predictions at the sample times.
        """
        sys = self.sys
        u = np.r_[self.inputs, self.inputs[-1]][None, :]
        y = np.asarray(sys.C) @ self.states + np.asarray(sys.D) @ u
        return ct.TimeResponseData(self.time, y, self.states, u, issiso=False,
                                   output_labels=sys.output_labels,
                                   state_labels=sys.state_labels,
                                   input_labels=sys.input_labels,
                                   sysname=f"{sys.name} (LP design)",
                                   title="Rest-to-rest design (LP prediction)")

    def refine(self, **kwargs):
        """Exact switch times for this design (see :func:`ctrlfric.refine`)."""
        return refine(self, **kwargs)

    def _bracket_note(self):
        """Why ``tf`` is not certified, for :meth:`summary`."""
        if not np.isfinite(self.tf_lower):
            return "   not certified minimal: no lower bound established"
        note = (f"   minimum only bracketed: >= {self.tf_lower:.9g} s "
                f"({(self.tf - self.tf_lower) / self.tf:.1e} of t_f)")
        if spans_half_period(self.dt, fastest_period(self.plant.A)):
            note += " (and the sample interval spans half the fastest period)"
        return note

    def summary(self):
        """Readable multi-line summary."""
        v = self.verification
        lines = [
            f"rest-to-rest design: {'verified' if self.success else 'FAILED verification'}",
            f"  t_f = {self.tf:.6f} s   (N = {self.num_samples}, dt = {self.dt:.3e} s)"
            + (f"   fixed, minimum {self.objective}" if self.objective != "time" else
               "" if self.tf_certified else self._bracket_note()),
            f"  LP solves = {self.lp_solves}, design time = {self.design_seconds:.3f} s "
            f"({self.solver})",
            "  switch times (s): " + ", ".join(f"{t:.5f}" for t in self.switch_times),
            f"  stuck intervals: {int(np.sum(self.stuck))} of {self.num_samples}",
            f"  linear final-state error (relative): {self.final_state_error:.2e}",
            f"  nonlinear final position error (relative): {v.nonlinear_position_error:.2e}",
            f"  nonlinear backward travel (relative): {v.nonlinear_backward_travel:.2e}",
        ]
        if self.residual_energy is not None:
            lines.append(f"  nonlinear residual energy: {self.residual_energy:.3e} J")
        return "\n".join(lines)

    def structure(self):
        """The pulse structure the paper reports: switch and pulse counts.

        Counted on ``pulses.without_transitions()`` (the sampled LP's
        one-sample transitions are not switches).

        Returns
        -------
        dict
            ``switches`` (interior switch times), ``pulses`` (bang and
            compensation segments), ``bang_pulses`` (at an input bound),
            ``compensation`` (segments holding a stuck body) and
            ``stuck_intervals``.

        Examples
        --------
        >>> import ctrlfric as cf
        >>> res = cf.design_rest_to_rest(cf.mass_spring_chain([1, 1], 1.0), [1, 1, 0, 0],
        ...                              umax=1, num_samples=60)
        >>> res.structure()['switches']   # bang-bang with three switches
        3
        """
        seq = self.pulses.without_transitions()
        kinds = [seg.kind for seg in seq.segments()]
        return {"switches": len(seq.switch_times), "pulses": len(seq.pulses()),
                "bang_pulses": kinds.count("bang"), "compensation": kinds.count("compensation"),
                "stuck_intervals": int(np.sum(self.stuck))}

    def quantize(self, period):
        """The design's pulses on a servo clock of period ``period``, verified again.

        The switch times of ``pulses`` are rounded to multiples of the
        period (:meth:`ctrlfric.PulseSequence.quantize`) and the rounded
        input is run through the stick-slip simulator; the result says
        whether it still meets the design's thresholds and what residual
        energy the rounding leaves.  ``pulses`` places switches that
        fell between two samples by keeping the sample's impulse, which
        describes the verified samples only approximately; for exact switch
        times quantise the refined design, ``res.refine().quantize(period)``
        (the result reports the unrounded input's figures too).

        Parameters
        ----------
        period : float
            Servo period in s.

        Returns
        -------
        QuantizedInput
            With :meth:`ctrlfric.QuantizedInput.controller_table`
            and :meth:`ctrlfric.QuantizedInput.to_csv`.
        """
        return QuantizedInput(self.manoeuvre, self.pulses, period)

    def columns(self):
        """Column names of ``rows()`` (units in brackets)."""
        n = self.plant.npositions
        units = ["m"] * n + ["m/s"] * n if n is not None else [""] * self.states.shape[0]
        labels = [f"{name} [{unit}]" if unit else name
                  for name, unit in zip(self.sys.state_labels, units, strict=False)]
        return ["t [s]", "u [N]", "u_equivalent [N]", "stuck"] + labels

    def rows(self):
        """The sampled design, one row per sample time ``t_k`` (``to_csv()``, ``to_pandas()``).

        A row holds the LP input and the equivalent input held on
        ``[t_k, t_{k+1})`` (zero in the last row: at rest after ``t_f``),
        whether the body is stuck there, and the LP's states.  For a servo
        table of switch times use :meth:`quantize` and its ``to_csv``, or
        ``pulses.to_csv()``.  ``res.response().to_pandas()`` gives
        python-control's own table of the LP response.
        """
        u = np.r_[self.inputs, 0.0]
        ueq = np.r_[self.inputs_equivalent, 0.0]
        stuck = np.r_[self.stuck, False]
        return [[float(self.time[k]), float(u[k]), float(ueq[k]), bool(stuck[k])]
                + [float(x) for x in self.states[:, k]] for k in range(self.time.size)]

    title = "ctrlfric rest-to-rest design"

    def summary_rows(self):
        """The figures of the notebook table (:meth:`summary` says more)."""
        rows = [("t_f [s]", self.tf), ("N, dt [s]", f"{self.num_samples}, {self.dt:.4g}"),
                ("switch times [s]", ", ".join(f"{t:.5f}" for t in self.switch_times)),
                ("pulses", len(self.pulses.pulses())),
                ("stuck intervals", int(np.sum(self.stuck))),
                ("LP solves, design time [s]", f"{self.lp_solves}, {self.design_seconds:.3f}"),
                ("linear final-state error (rel.)", self.final_state_error),
                ("nonlinear position error (rel.)", self.nonlinear_position_error)]
        if self.residual_energy is not None:
            rows.append(("residual energy [J]", self.residual_energy))
        return rows

    def to_dict(self):
        """JSON-ready summary (the CLI's ``--json`` output), with a ``'units'`` map."""
        return with_units(self._fields(), UNITS)

    def _fields(self):
        return {
            "success": self.success,
            "tf": self.tf,
            "tf_lower": self.tf_lower if np.isfinite(self.tf_lower) else None,
            "tf_certified": self.tf_certified,
            "dt": self.dt,
            "num_samples": self.num_samples,
            "resampled_from": list(self.resampled_from),
            "u": self.inputs.tolist(),
            "u_equivalent": self.inputs_equivalent.tolist(),
            "stuck": [bool(s) for s in self.stuck],
            "switch_times": self.switch_times.tolist(),
            "pulses": [{"start": p["start"], "end": p["end"], "amplitude": p["amplitude"]}
                       for p in self.pulses.pulses()],
            "lp_solves": self.lp_solves,
            "design_seconds": self.design_seconds,
            "final_state_error": self.final_state_error,
            "nonlinear_final_state_error": np.asarray(self.nonlinear_final_state_error).tolist(),
            "nonlinear_position_error": self.nonlinear_position_error,
            "residual_energy": self.residual_energy,
        }

    def plot(self, **kwargs):
        """Plot input, displacements and velocities (paper Figures 3-9).

        Keyword arguments go to :func:`ctrlfric.design_plot`; returns
        its :class:`control.ControlPlot`.  ``plt.show()`` is not called.
        """
        return design_plot(self, **kwargs)

    def __repr__(self):
        return (f"DesignResult(success={self.success}, tf={self.tf:.6g}, "
                f"num_samples={self.num_samples}, switches={len(self.switch_times)}, "
                f"lp_solves={self.lp_solves})")

