"""The result bundle returned by the design functions."""

import warnings

import control as ct
import numpy as np
from scipy.optimize import OptimizeResult

from .exceptions import VerificationWarning
from .pulses import PulseSequence

__all__ = ["DesignResult"]


class DesignResult(OptimizeResult):
    """Result of :func:`ctrlfric.design_rest_to_rest`.

    Like python-control's ``OptimalControlResult`` this is a
    :class:`scipy.optimize.OptimizeResult` (a dict with attribute access).

    Attributes
    ----------
    success : bool
        True when the design passed its independent verification.
    message : str
    tf, dt : float
        Final time and sample interval.
    num_samples : int
    time : ndarray, shape (N + 1,)
        Sample times ``0, dt, ..., tf``.
    inputs : ndarray, shape (N,)
        Raw LP input samples (held on each interval).
    inputs_equivalent : ndarray, shape (N,)
        Equivalent input of Eq. (15): Coulomb friction removed while stuck,
        zero inside the stiction band.
    states : ndarray, shape (nstates, N + 1)
        LP-predicted states at the samples.
    frictional_velocity : ndarray, shape (N + 1,)
        LP velocity of the frictional body.
    stuck : ndarray of bool, shape (N,)
        Intervals on which the LP holds the body at ``eps`` (stiction).
    pulses : PulseSequence
        The equivalent input grouped into bang, off and compensation segments.
    switch_times : ndarray
        Interior switch times of :attr:`pulses`.
    lp_solves : int
        LPs solved (search and final exact LP).
    tf_lower : float
        Largest final time shown infeasible: the sampled minimum lies in
        ``[tf_lower, tf]``.
    tf_certified : bool
        ``tf - tf_lower <= tf_rtol * tf``; False when solver trouble or the
        LP budget left a wider bracket (``tf`` is then a verified, feasible
        time, not certified minimal to ``tf_rtol``).
    cut_rounds : int
        Rounds of intersample-velocity and breakaway cuts added to the LP
        (:mod:`ctrlfric.intersample`).
    design_seconds, verify_seconds : float
        Wall time of the design and of its verification.
    final_state_error : float
        Largest final-state error of an independent ZOH propagation of the LP
        input, relative to the move length (positions) and length / tf
        (velocities).
    nonlinear_final_state_error : ndarray
        Final state of the equivalent input in the stick-slip simulator minus
        the target.
    residual_energy : float or None
        Kinetic plus spring energy left at ``tf`` in that simulation (J).
    verification : dict
        Every figure of :func:`ctrlfric.verify.verify_input`.
    nonlinear_response : FrictionResponseData
        The stick-slip simulation of the equivalent input.

    Examples
    --------
    >>> import ctrlfric as cf
    >>> res = cf.design_rest_to_rest(cf.mass_spring_chain([1, 1], 1.0), [1, 1, 0, 0],
    ...                              umax=1, num_samples=60)
    >>> res.success, res.inputs.shape, res.states.shape
    (True, (60,), (4, 61))
    >>> t, y = res.response()
    """

    @classmethod
    def build(cls, **fields):
        """Assemble the result and run the acceptance test."""
        res = cls(**fields)
        N = res.num_samples
        res.dt = res.tf / N
        plant = res.plant
        res.frictional_velocity = res.states[plant.velocity_index]
        ver = res.verification
        res.final_state_error = ver["linear_error"]
        res.nonlinear_final_state_error = ver["nonlinear_final_state_error"]
        res.nonlinear_position_error = ver["nonlinear_position_error"]
        res.residual_energy = ver["residual_energy"]
        res.nonlinear_response = ver["response"]
        res.pulses = PulseSequence.from_samples(res.time, res.inputs_equivalent, res.umin,
                                                res.umax, stops=res.get("arriving"))
        res.switch_times = res.pulses.switch_times
        res.success = bool(ver["passed"])
        res.status = 0 if res.success else 1
        if res.success:
            res.message = "design verified"
        else:
            res.message = ("design failed its independent verification: "
                           + "; ".join(ver["failures"]))
            warnings.warn(res.message, VerificationWarning, stacklevel=3)
        return res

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
                                   title="Rest-to-rest design (LP prediction)")

    def refine(self, **kwargs):
        """Exact switch times for this design (see :func:`ctrlfric.refine`)."""
        from .refine import refine

        return refine(self, **kwargs)

    def summary(self):
        """Readable multi-line summary."""
        v = self.verification
        lines = [
            f"rest-to-rest design: {'verified' if self.success else 'FAILED verification'}",
            f"  t_f = {self.tf:.6f} s   (N = {self.num_samples}, dt = {self.dt:.3e} s)"
            + ("" if self.get("tf_certified", True) else
               f"   minimum only bracketed: >= {self.tf_lower:.6f} s"),
            f"  LP solves = {self.lp_solves}, design time = {self.design_seconds:.3f} s "
            f"({self.solver})",
            "  switch times (s): " + ", ".join(f"{t:.5f}" for t in self.switch_times),
            f"  stuck intervals: {int(np.sum(self.stuck))} of {self.num_samples}",
            f"  linear final-state error (relative): {self.final_state_error:.2e}",
            f"  nonlinear final position error (relative): {v['nonlinear_position_error']:.2e}",
            f"  nonlinear backward travel (relative): {v['nonlinear_backward_travel']:.2e}",
        ]
        if self.residual_energy is not None:
            lines.append(f"  nonlinear residual energy: {self.residual_energy:.3e} J")
        return "\n".join(lines)

    def to_dict(self):
        """JSON-ready summary (the CLI's ``--json`` output)."""
        return {
            "success": self.success,
            "tf": self.tf,
            "dt": self.dt,
            "samples": self.num_samples,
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

        Returns the :class:`matplotlib.figure.Figure`; ``plt.show()`` is not
        called.  Keyword arguments go to :func:`ctrlfric.plots.design_plot`.
        """
        from .plots import design_plot

        return design_plot(self, **kwargs)

    def __repr__(self):
        return (f"DesignResult(success={self.success}, tf={self.tf:.6g}, "
                f"num_samples={self.num_samples}, switches={len(self.switch_times)}, "
                f"lp_solves={self.lp_solves})")

    __str__ = summary
