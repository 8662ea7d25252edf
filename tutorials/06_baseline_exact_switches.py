# %% [markdown]
# # 6. The pulse-width baseline, exact switch times and the comparison
#
# A classic pulse-width controller treats the plant as one rigid body and
# uses one pulse (Eq. 26).  We compare it with the LP designs, and then make
# the LP's switch times exact.

# %%
import matplotlib.pyplot as plt

import ctrlfric as cf

ex = cf.paper.two_mass_example()
p = cf.rigid_body_pulse(0.001, mass=180.0, coulomb=111.0, force=500.0)
print(f"t_p = {p.durations[0]:.5f} s, the rigid body stops at {p.tf:.5f} s")

# %%
cmp = cf.compare_pulse_designs(distance=0.001, stiffness_error=0.2)
print(cmp.table())
cplt = cmp.plot()
plt.show()

# %% [markdown]
# ## Exact switch times
#
# The LP switches only on its sample grid.  `refine` keeps the pulse structure
# and solves for the switch times in continuous time:

# %%
sys = cf.mass_spring_chain([1, 1], 1.0)
res = cf.design_rest_to_rest(sys, [1, 1, 0, 0], umax=1, num_samples=50)
ref = cf.refine(res)
print("LP:    ", res.switch_times, res.tf)
print("exact: ", ref.switch_times, ref.tf)

# %% [markdown]
# ## Exercises
#
# 1. Refine the positive-pulse design of tutorial 4. How does the residual
#    energy of the stick-slip simulation change?
# 2. Why is the refined `t_f` never larger than the LP's (for designs that never
#    stick), and why may it be smaller only by about one sample per switch?
