"""Figures of designs and simulations; matplotlib is imported lazily."""

import numpy as np

__all__ = ["design_plot"]


def design_plot(result, *, nonlinear=True, title=None, figsize=(7, 7)):
    """Draw a design like the paper's Figures 3-9.

    Three panels: the raw LP input and the equivalent input (Eq. 15), the
    displacements, and the velocities, with the nonlinear stick-slip
    simulation of the equivalent input dashed.

    Parameters
    ----------
    result : DesignResult
    nonlinear : bool
        Overlay the stick-slip simulation.
    title : str, optional
    figsize : tuple

    Returns
    -------
    matplotlib.figure.Figure
    """
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(3, 1, sharex=True, figsize=figsize)
    t = result.time
    ax = axes[0]
    ax.step(t, np.r_[result.inputs, result.inputs[-1]], where="post", color="0.6",
            label="LP input")
    ax.step(t, np.r_[result.inputs_equivalent, result.inputs_equivalent[-1]], where="post",
            color="C0", label="equivalent input")
    ax.set_ylabel("u (N)")
    ax.legend(loc="best", fontsize="small")
    plant = result.plant
    n = plant.npositions or result.states.shape[0] // 2
    labels = result.sys.state_labels
    resp = result.nonlinear_response if nonlinear else None
    for i in range(n):
        axes[1].plot(t, result.states[i], color=f"C{i}", label=labels[i])
        axes[2].plot(t, result.states[n + i], color=f"C{i}", label=labels[n + i])
        if resp is not None:
            axes[1].plot(resp.time, resp.states[i], "--", color=f"C{i}", lw=0.8)
            axes[2].plot(resp.time, resp.states[n + i], "--", color=f"C{i}", lw=0.8)
    axes[1].set_ylabel("displacement (m)")
    axes[2].set_ylabel("velocity (m/s)")
    axes[2].set_xlabel("time (s)")
    for a in axes[1:]:
        a.legend(loc="best", fontsize="small")
    fig.suptitle(title or f"t_f = {result.tf:.4f} s, N = {result.num_samples}"
                 + (" (dashed: stick-slip simulation)" if resp is not None else ""))
    fig.tight_layout()
    return fig
