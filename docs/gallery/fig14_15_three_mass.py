# %% [markdown]
# # Figures 14-15: three-mass desensitized designs
#
# Three 100 kg masses, both springs `k` (Eq. 25), desensitized against the
# common stiffness.  Figure 14: bipolar; Figure 15: positive.

# %%
import ctrlfric as cf

ex = cf.paper.three_mass_example()
sys = ex.sys
for positive in (False, True):
    for d in (0.001, 0.01, 0.1):
        res = cf.design_rest_to_rest(sys, cf.rigid_translation(sys, d), umax=ex.umax,
                                     friction=ex.friction, positive=positive, desensitize="k")
        name = "Figure 15 (positive)" if positive else "Figure 14 (bipolar)"
        print(f"{name}: d = {d} m, t_f = {res.tf:.5f} s, {len(res.switch_times)} switches, "
              f"{len(res.pulses.pulses())} pulses, verified: {res.success}")
        res.plot(title=f"{name}, d = {d} m")
