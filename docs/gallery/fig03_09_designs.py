# %% [markdown]
# # Figures 3-9: two-mass designs
#
# The floating oscillator with friction of Section 3 (`m1 = 80 kg`,
# `m2 = 100 kg`, `k = 111111.1111 N/m`, `f_s = 137 N`, `f_c = 111 N`,
# `u^p = 500 N`), for the three displacements of the paper, bipolar
# (Figures 3-7) and positive (Figures 8-9).  Dashed lines: the stick-slip
# simulation of the equivalent input.

# %%
import ctrlfric as cf

ex = cf.paper.two_mass_example()
sys = ex.sys
for figure, d, positive in cf.paper.FIGURE_DESIGNS:
    res = cf.design_rest_to_rest(sys, cf.rigid_translation(sys, d), umax=ex.umax,
                                 friction=ex.friction, positive=positive)
    print(f"{figure}: d = {d} m, {'positive' if positive else 'bipolar'}, "
          f"t_f = {res.tf:.5f} s, {len(res.switch_times)} switches, "
          f"{int(res.stuck.sum())} stuck samples, verified: {res.success}")
    res.plot(title=f"{figure}: d = {d} m, {'positive' if positive else 'bipolar'}")
