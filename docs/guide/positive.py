# %% [markdown]
# # Positive pulses
#
# Friction acts against the motion, so the input need not be negative to stop
# the system (Section 4).  `positive=True` asks for `0 <= u <= umax`
# (Eq. 16).  For small moves the equivalent input becomes two positive pulses
# of different widths (Figure 8).

# %%
import ctrlfric as cf

ex = cf.paper.two_mass_example()
sys = ex.sys
for d in (0.001, 0.01, 0.1):
    res = cf.design_rest_to_rest(sys, cf.rigid_translation(sys, d), umax=ex.umax,
                                 friction=ex.friction, positive=True)
    print(f"d = {d:5g} m: t_f = {res.tf:.5f} s, region {cf.classify_region(res)}, "
          f"{len(res.pulses.pulses())} pulses")

# %% [markdown]
# Larger moves take much longer with positive pulses, because only friction
# brakes: see the switching map ({doc}`sweeps`).

# %%
res = cf.design_rest_to_rest(sys, cf.rigid_translation(sys, 0.001), umax=ex.umax,
                             friction=ex.friction, positive=True)
print(res.pulses.table())
cplt = res.plot()
