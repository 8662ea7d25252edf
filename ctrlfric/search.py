"""Search of the minimum final time for a fixed sample count.

The reach value ``phi(t_f)`` of :class:`ctrlfric.lp.RestToRestLP` rises
through 1 at the minimum final time.  The search

1. brackets the root on a coarse grid (few samples, cheap LPs) starting from
   the rigid-body estimate, stepping as if ``phi`` grew like ``t_f^2`` (at
   most doubling or halving);
2. brackets it again with the requested ``N``, by secant steps from the coarse
   root that use the coarse grid's slope and aim just past the root;
3. narrows the bracket by regula falsi with the Anderson-Bjorck correction and
   a guard step, on ``sign(phi) sqrt|phi| - 1`` (nearly linear in ``t_f``), until ``(hi - lo) <= rtol * hi``, where ``phi(lo) < 1 + margin``
   and ``phi(hi) >= 1 + margin`` were both computed, not extrapolated.

The design is then taken at ``hi``: the reported ``t_f`` exceeds the sampled
minimum by at most ``rtol * t_f``.
"""

from dataclasses import dataclass, field

import numpy as np

from .exceptions import InfeasibleError

__all__ = ["MinimumTimeSearch", "minimum_time"]

#: reach margin: phi(hi) >= 1 + margin leaves room for the exact LP at hi
REACH_MARGIN = 1e-7


@dataclass
class MinimumTimeSearch:
    """Record of a minimum-time search.

    Attributes
    ----------
    tf : float
        Smallest final time found feasible (the bracket's upper end).
    lower : float
        Largest final time found infeasible.
    solution : SampledSolution
        Reach LP solution at ``tf``.
    lp_solves : int
        Number of LPs solved, coarse and fine.
    history : list of (N, tf, phi)
    """

    tf: float
    lower: float
    solution: object
    lp_solves: int
    history: list = field(default_factory=list)


class _Counter:
    def __init__(self, lp, budget):
        self.lp, self.budget, self.count, self.history = lp, budget, 0, []

    def __call__(self, tf, N):
        if self.count >= self.budget:
            raise InfeasibleError(f"the minimum-time search used its budget of "
                                  f"{self.budget} LPs without converging; raise "
                                  "max_lp_solves or loosen tf_rtol")
        self.count += 1
        sol = self.lp.solve(tf, N)
        self.history.append((N, tf, sol.phi))
        # phi grows about like t_f^2 (a rigid body covers a t_f^2 / 4 fraction), so its
        # signed square root is nearly linear in t_f: regula falsi converges faster
        return np.sign(sol.phi) * np.sqrt(abs(sol.phi)) - np.sqrt(1.0 + REACH_MARGIN), sol


def _bracket(g, N, guess, tf_max):
    """Find lo < hi with g(lo) < 0 <= g(hi) by doubling or halving from guess."""
    tf = guess
    val, sol = g(tf, N)
    if val >= 0:
        hi, ghi, shi = tf, val, sol
        for _ in range(60):
            tf = hi * _growth(shi.phi, down=True)
            val, sol = g(tf, N)
            if val < 0:
                return tf, val, hi, ghi, shi
            hi, ghi, shi = tf, val, sol
        raise InfeasibleError("the manoeuvre appears feasible at any final time; "
                              "check that initial_state and final_state differ")
    lo, glo, slo = tf, val, sol
    while True:
        tf = lo * _growth(slo.phi, down=False)
        if tf > tf_max:
            raise InfeasibleError(
                f"the target cannot be reached with t_f up to {tf_max:.4g} s "
                f"(searched from {guess:.4g} s, N = {N}); check the input bounds, "
                "the friction and the final state")
        val, sol = g(tf, N)
        if val >= 0:
            return lo, glo, tf, val, sol
        lo, glo, slo = tf, val, sol


def _growth(phi, down):
    """Step factor towards phi = 1, assuming phi ~ t_f^2, with 10 % overshoot."""
    if down:
        return float(np.clip(0.9 / np.sqrt(phi), 0.5, 0.95)) if phi > 0 else 0.5
    return float(np.clip(1.1 / np.sqrt(phi), 1.05, 2.0)) if phi > 0 else 2.0


def _bracket_near(g, N, start, slope, tf_max):
    """Bracket the root near ``start`` by secant steps that aim just past it.

    ``slope`` (of the coarse grid's phi) gives the first step; each step
    overshoots the predicted root by a tenth of the step so that the sign
    changes within one or two LPs.  Steps are clipped to a factor of 2.
    """
    x, gx, sx = start, *g(start, N)
    for _ in range(40):
        step = -gx / slope if slope > 0 else -0.05 * x
        step *= 1.1
        step = float(np.clip(step, -0.5 * x, x))
        if abs(step) < 1e-9 * x:
            step = 1e-9 * x * (1 if gx < 0 else -1)
        y = x + step
        if y > tf_max:
            raise InfeasibleError(f"the target cannot be reached with t_f up to "
                                  f"{tf_max:.4g} s (N = {N})")
        gy, sy = g(y, N)
        if (gy >= 0) != (gx >= 0):
            if gy >= 0:
                return x, gx, y, gy, sy
            return y, gy, x, gx, sx
        if gy != gx:
            slope = (gy - gx) / (y - x) if (gy - gx) / (y - x) > 0 else slope
        x, gx, sx = y, gy, sy
    raise InfeasibleError(f"could not bracket the minimum time near {start:.6g} s (N = {N})")


def _narrow(g, N, lo, glo, hi, ghi, shi, rtol):
    """Anderson-Bjorck regula falsi on [lo, hi] until hi - lo <= rtol * hi."""
    side = 0
    while hi - lo > rtol * hi:
        guard = 0.4 * rtol * hi
        x = hi - ghi * (hi - lo) / (ghi - glo)
        x = float(min(max(x, lo + guard), hi - guard))
        val, sol = g(x, N)
        if val >= 0:
            m = 1 - val / ghi
            hi, ghi, shi = x, val, sol
            if side == 1:
                glo *= m if m > 0 else 0.5
            side = 1
        else:
            m = 1 - val / glo
            lo, glo = x, val
            if side == -1:
                ghi *= m if m > 0 else 0.5
            side = -1
    return lo, glo, hi, ghi, shi


def minimum_time(lp, num_samples, guess, *, rtol=1e-7, coarse_samples=48,
                 max_lp_solves=80, tf_max_factor=100.0):
    """Smallest final time at which the sampled LP reaches the final state.

    Parameters
    ----------
    lp : RestToRestLP
    num_samples : int
        ``N`` of the design.
    guess : float
        Initial estimate of ``t_f`` (for instance the rigid-body time).
    rtol : float
        Relative width of the final bracket.
    coarse_samples : int
        ``N`` of the coarse pre-search (skipped when ``num_samples`` is not
        larger).
    max_lp_solves : int
        Budget of LP solves.
    tf_max_factor : float
        The search gives up above ``tf_max_factor * guess``.

    Returns
    -------
    MinimumTimeSearch

    Raises
    ------
    InfeasibleError
        No final time up to ``tf_max_factor * guess`` reaches the target.
    """
    g = _Counter(lp, max_lp_solves)
    tf_max = tf_max_factor * guess
    if num_samples > 1.5 * coarse_samples:
        lo, glo, hi, ghi, shi = _bracket(g, coarse_samples, guess, tf_max)
        lo, glo, hi, ghi, _ = _narrow(g, coarse_samples, lo, glo, hi, ghi, shi, 1e-2)
        slope = (ghi - glo) / (hi - lo)
        lo, glo, hi, ghi, shi = _bracket_near(g, num_samples, hi, slope, tf_max)
    else:
        lo, glo, hi, ghi, shi = _bracket(g, num_samples, guess, tf_max)
    lo, _, hi, _, shi = _narrow(g, num_samples, lo, glo, hi, ghi, shi, rtol)
    return MinimumTimeSearch(tf=hi, lower=lo, solution=shi, lp_solves=g.count,
                             history=g.history)
