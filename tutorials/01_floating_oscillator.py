# %% [markdown]
# # 1. The floating oscillator and time-optimal control by LP
#
# Two unit masses joined by a unit spring, pushed on the first mass with
# |u| <= 1.  The time-optimal rest-to-rest move of both masses by 1 is a
# bang-bang input with 3 switches and t_f = 4.2179 s (a published benchmark).
# ctrlfric samples the input on N intervals and solves a linear program for
# the smallest t_f (paper Eqs. 4-7, 13).

# %%
import matplotlib.pyplot as plt

import ctrlfric as cf

sys = cf.mass_spring_chain([1.0, 1.0], 1.0)
print(sys)

# %%
res = cf.design_rest_to_rest(sys, [1, 1, 0, 0], umax=1, num_samples=400)
print(res.summary())
print(res.pulses.table())

# %% [markdown]
# The LP's switch times sit near 1.00268, 2.10893 and 3.21519 s.  Refine the
# grid and watch t_f approach 4.21787 s from above:

# %%
for N in (50, 100, 200, 400):
    print(N, cf.design_rest_to_rest(sys, [1, 1, 0, 0], umax=1, num_samples=N).tf)

# %%
cplt = res.plot()
plt.show()

# %% [markdown]
# ## Exercises
#
# 1. Double the spring constant. Does t_f go up or down, and why?
# 2. Ask for a desensitized input with `desensitize='k'`: how many switches
#    does it have, and how much longer does it take (benchmark: 5.8660 s)?
# 3. Use `cf.residual_energy_sweep(res, 'k')` to compare both inputs under a
#    +-20 % stiffness error.
