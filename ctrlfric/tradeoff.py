"""Range-robust designs against the sensitivity design: a study above the design.

:func:`robust_tradeoff` designs the regular, the desensitized (Section 5) and
range-robust inputs (:class:`ctrlfric.RangeRobustness`) of one manoeuvre and
compares their final times with their worst residual energy over the
parameter range, from the stick-slip simulator.
"""

from dataclasses import dataclass

import numpy as np

from .config import get
from .design import design_rest_to_rest
from .plots import tradeoff_plot
from .robust import RangeRobustness
from .sweep import residual_energy_sweep
from .validation import sample_count

__all__ = ["RobustTradeoff", "robust_tradeoff"]


@dataclass
class RobustTradeoff:
    """Final time against worst-case residual energy (range-robust vs sensitivity).

    Attributes
    ----------
    labels : list of str
        ``'regular'``, ``'sensitivity (k)'`` and ``'range tol=...'`` per design.
    tf : ndarray
    worst_energy : ndarray
        Largest nonlinear residual energy over the sampled factors (J).
    energies : ndarray, shape (ndesigns, nfactors)
    factors : ndarray
    designs : list of DesignResult

    Examples
    --------
    See :func:`robust_tradeoff`.

    >>> import ctrlfric as cf
    >>> tr = cf.robust_tradeoff(cf.mass_spring_chain([1, 1], 1.0), [1, 1, 0, 0], umax=1,
    ...                         tolerances=(0.05,), num_samples=60)
    >>> bool(tr.tf[0] < tr.tf[2])
    True
    """

    labels: list
    tf: np.ndarray
    worst_energy: np.ndarray
    energies: np.ndarray
    factors: np.ndarray
    designs: list

    def table(self):
        """Printable table."""
        lines = [f"{'design':<22} {'t_f (s)':>10} {'worst E (J)':>12}"]
        for lab, tf, e in zip(self.labels, self.tf, self.worst_energy, strict=True):
            lines.append(f"{lab:<22} {tf:>10.5f} {e:>12.3e}")
        return "\n".join(lines)

    def plot(self, ax=None):
        """t_f against worst residual energy (:func:`ctrlfric.plots.tradeoff_plot`)."""
        return tradeoff_plot(self, ax=ax)


def robust_tradeoff(sys, final_state, *, umax, friction=None, positive=False,
                    parameter="k", factors=(0.8, 0.9, 1.1, 1.2),
                    tolerances=(0.05, 0.02, 0.01, 0.005), num_samples=None):
    """Compare range-robust designs of several tolerances with the sensitivity design.

    Parameters
    ----------
    sys : control.StateSpace or MassSpringChain
        A spring-mass chain.
    final_state : array_like
    umax, friction, positive, num_samples
        As in :func:`ctrlfric.design_rest_to_rest` (``num_samples`` default
        ``config.defaults['design.num_samples']``, 400).
    parameter : str
        Uncertain chain parameter.
    factors : sequence of float
        Parameter multipliers of the range (and of the evaluation).
    tolerances : sequence of float
        Residual boxes of the range-robust designs.

    Returns
    -------
    RobustTradeoff
        Residual energies come from the stick-slip simulator
        (:func:`ctrlfric.residual_energy_sweep`).

    Examples
    --------
    >>> import ctrlfric as cf
    >>> sys = cf.mass_spring_chain([1, 1], 1.0)
    >>> tr = cf.robust_tradeoff(sys, [1, 1, 0, 0], umax=1, tolerances=(0.05,),
    ...                         num_samples=80)
    >>> tr.labels
    ['regular', 'sensitivity (k)', 'range tol=0.05']
    """
    num_samples = sample_count(get("design.num_samples", num_samples))
    kw = dict(umax=umax, friction=friction, positive=positive, num_samples=num_samples)
    designs = [design_rest_to_rest(sys, final_state, **kw),
               design_rest_to_rest(sys, final_state, desensitize=parameter, **kw)]
    labels = ["regular", f"sensitivity ({parameter})"]
    for tol in tolerances:
        designs.append(design_rest_to_rest(
            sys, final_state, robust=RangeRobustness(parameter, tuple(factors), tol), **kw))
        labels.append(f"range tol={tol:g}")
    energies = np.array([residual_energy_sweep(d, parameter, factors)[1] for d in designs])
    return RobustTradeoff(labels=labels, tf=np.array([d.tf for d in designs]),
                          worst_energy=energies.max(axis=1), energies=energies,
                          factors=np.asarray(factors, float), designs=designs)
