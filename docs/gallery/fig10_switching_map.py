# %% [markdown]
# # Figure 10: switching and final times against displacement
#
# **What the paper shows.**  Positive-pulse designs (Eq. 16) of the two-mass
# example for displacements from 0.1 mm to 10 cm, with the switch times
# `t1, t2, ...` and the final time `t_f` against `d`, and the input profile of
# each region:
#
# * **Region I** (short moves): the spring force during stiction is too weak
#   to overcome static friction, so **two positive pulses** suffice;
# * **Region II**: the spring force on the stuck first mass must be
#   **compensated between `t2` and `t3`** to keep it stuck;
# * **Region III** (long moves): the first mass never stops and the input is
#   again **two positive pulses**; the time from the last switch to `t_f`
#   grows with `d`, because only friction brakes the body.
#
# Below: the map at 20 displacements (`N = 200` per design), then one design
# of each region drawn as the paper does.

# %%
import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

import ctrlfric as cf

ex = cf.paper.two_mass_example()
distances = np.logspace(-4, -1, 20)
m = cf.switching_map(ex.sys, ex.friction, ex.umax, distances, num_samples=200)
cplt = m.plot()

# %% [markdown]
# The map as a table (`m.to_pandas()`); missing switches are empty:

# %%
m.to_pandas()

# %% [markdown]
# ## The input profile of each region
#
# One design from the middle of each region, with its switch times marked.

# %%
examples = {}
for region in ("I", "II", "III"):
    idx = [i for i, r in enumerate(m.regions) if r == region]
    d = float(distances[idx[len(idx) // 2]])
    examples[region] = cf.design_rest_to_rest(
        ex.sys, cf.rigid_translation(ex.sys, d), umax=ex.umax, friction=ex.friction,
        positive=True, num_samples=200)

fig, axes = plt.subplots(1, 3, figsize=(11, 3.2))
for ax, (region, res) in zip(axes, examples.items(), strict=True):
    res.pulses.plot(ax=ax, color="C0")
    for t in res.pulses.without_transitions().switch_times:
        ax.axvline(t, color="0.6", lw=0.8, ls=":")
    ax.set_title(f"Region {region}: d = {res.manoeuvre.move:.3g} m")
    ax.set_xlabel("time (s)")
    ax.set_ylabel("input u (N)")
fig.tight_layout()

# %% [markdown]
# ## The paper's structure beside ctrlfric's

# %%
paper_says = {"I": "2 positive pulses", "II": "2 pulses, compensation between t2 and t3",
              "III": "2 positive pulses, no stiction"}
rows = []
for region in ("I", "II", "III"):
    idx = [i for i, r in enumerate(m.regions) if r == region]
    res = examples[region]
    s = res.structure()
    rows.append({"region": region, "paper reports": paper_says[region],
                 "d range [m]": f"{distances[idx[0]]:.2g} - {distances[idx[-1]]:.2g}",
                 "bang pulses": s["bang_pulses"], "compensation": s["compensation"],
                 "stuck samples": s["stuck_intervals"],
                 "t_f - last switch [s]": res.tf - res.pulses.without_transitions()
                 .switch_times[-1],
                 "verified": bool(m.verified[idx].all())})
pd.DataFrame(rows)

# %% [markdown]
# ctrlfric finds the paper's three regions in the same order.  Regions I and
# III have two bang pulses and no compensation; Region II has the
# compensation segment between the pulses.  The last column grows from
# Region I to III: the body coasts against friction for longer on longer
# moves, as the paper notes.  A region boundary lies between two grid points
# of the map, so it moves a little with the grid, and near the boundary of
# Regions I and II a single point can fall on the other side (its
# compensation is then only a sample or two long).
