# %% [markdown]
# # Figures 11-13: desensitized two-mass designs
#
# Figure 11: desensitized bipolar inputs (the input is switched off where the
# body is held by stiction); Figure 12: residual energy against stiffness
# error, regular and desensitized, from the stick-slip simulation;
# Figure 13: desensitized positive inputs.

# %%
import numpy as np

import ctrlfric as cf

ex = cf.paper.two_mass_example()
sys = ex.sys
for positive in (False, True):
    for d in (0.001, 0.01, 0.1):
        res = cf.design_rest_to_rest(sys, cf.rigid_translation(sys, d), umax=ex.umax,
                                     friction=ex.friction, positive=positive, desensitize="k")
        kind = "positive (Figure 13)" if positive else "bipolar (Figure 11)"
        print(f"{kind}: d = {d} m, t_f = {res.tf:.5f} s, {len(res.switch_times)} switches, "
              f"{len(res.pulses.pulses())} pulses")
        res.plot(title=f"desensitized {kind}, d = {d} m")

# %%
target = cf.rigid_translation(sys, 0.001)
regular = cf.design_rest_to_rest(sys, target, umax=500, friction=ex.friction)
desens = cf.design_rest_to_rest(sys, target, umax=500, friction=ex.friction, desensitize="k")
cplt = cf.residual_energy_plot([regular, desens], "k", np.linspace(0.8, 1.2, 17))
cplt.axes[0, 0].set_title("Figure 12: residual energy, d = 0.001 m")
