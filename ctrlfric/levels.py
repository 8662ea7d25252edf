"""Bang levels and durations read from a sampled input (for the exact refinements).

Both refinements, :func:`ctrlfric.refine.refine` (the paper's designs) and
:func:`ctrlfric.refine_motion.refine_motion` (general plants), start from the
structure of the sampled input: which level it sits at, for how long.
"""

import numpy as np

__all__ = ["level_pieces"]


def level_pieces(u, dt, levels, span):
    """Levels and durations of a sampled input (samples ``u``, interval ``dt``).

    A sample within ``1e-3 span`` of a level belongs to it.  A run of at most
    two samples between levels is resolved by its impulse: between two
    different levels it is the switch between them, between equal levels a
    short pulse at the bound in its direction.  Longer runs (interior arcs)
    go sample by sample to the nearest level.  So samples at a switch and
    interior-point round-off create no segments, and the structure is the
    same for any ``N`` that resolves the input.

    Returns
    -------
    levels, durations : ndarray
        One entry a piece, in order (neighbours may repeat a level).

    Examples
    --------
    A bang-bang input whose switch falls a quarter into the middle sample:

    >>> levels, widths = level_pieces([1, 1, 0.5, -1], 0.1, [-1, 1], 1.0)
    >>> levels.tolist(), [round(float(w), 3) for w in widths]
    ([1.0, 1.0, 1.0, -1.0, -1.0], [0.1, 0.1, 0.075, 0.025, 0.1])
    """
    u = np.asarray(u, float)
    levels = np.array(sorted(set(float(a) for a in levels)))
    gap = np.abs(u[:, None] - levels[None, :])
    label = np.where(gap.min(axis=1) <= 1e-3 * span, levels[np.argmin(gap, axis=1)], np.nan)
    pieces = []  # (level, duration)
    k = 0
    while k < u.size:
        if not np.isnan(label[k]):
            pieces.append((float(label[k]), dt))
            k += 1
            continue
        end = k
        while end < u.size and np.isnan(label[end]):
            end += 1
        a = label[k - 1] if k > 0 else np.nan
        b = label[end] if end < u.size else np.nan
        width = (end - k) * dt
        impulse = float(np.sum(u[k:end]) * dt)
        if end - k <= 2 and not np.isnan(a) and not np.isnan(b) and a != b:
            f = float(np.clip((impulse - b * width) / ((a - b) * width), 0.0, 1.0))
            pieces += [(float(a), f * width), (float(b), (1 - f) * width)]
        elif end - k <= 2 and not np.isnan(a) and a == b:
            top = levels[-1] if impulse > a * width else levels[0]
            f = float(np.clip((impulse - a * width) / ((top - a) * width), 0.0, 1.0))
            pieces += [(float(a), 0.5 * (1 - f) * width), (float(top), f * width),
                       (float(a), 0.5 * (1 - f) * width)]
        else:
            for j in range(k, end):
                pieces.append((float(levels[np.argmin(gap[j])]), dt))
        k = end
    return tuple(np.array(col, float) for col in zip(*pieces, strict=True))
