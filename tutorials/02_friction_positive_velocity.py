# %% [markdown]
# # 2. Friction and the positive-velocity constraint
#
# Coulomb friction `f_c sgn(v)` is not linear.  If the velocity of the body
# that the input pushes stays positive, the friction is just the constant
# bias `f_c` and the model is linear again (paper Section 2, Eq. 4).  The LP
# then adds `v >= eps` at every sample (Eq. 10) and a first input that breaks
# the body away from static friction (Eq. 11).

# %%
import matplotlib.pyplot as plt

import ctrlfric as cf

ex = cf.paper.two_mass_example()          # m1 = 80, m2 = 100, k = 111111.1111
sys, friction = ex.sys, ex.friction        # f_s = 137 N, f_c = 111 N
print(friction)

# %%
res = cf.design_rest_to_rest(sys, cf.rigid_translation(sys, 0.1), umax=ex.umax,
                             friction=friction)
print(res.summary())
print("smallest sampled velocity of mass 1:", res.frictional_velocity[1:-1].min())
print("first input:", res.inputs[0], ">= static friction", friction.static)

# %% [markdown]
# The nonlinear stick-slip simulator agrees with the LP's linear prediction
# because the velocity never reaches zero:

# %%
sim = cf.simulate_friction(sys, res.time, res.inputs_equivalent, friction)
print("events:", sim.events)
print("LP final state:        ", res.states[:, -1])
print("stick-slip final state:", sim.final_state)
cplt = res.plot()
plt.show()

# %% [markdown]
# ## Exercises
#
# 1. Remove the friction (`friction=None`). Is the manoeuvre faster or slower?
#    Explain with the bias in Eq. (4).
# 2. Lower `umax` towards the static friction. What error do you get at
#    `umax = 130`, and why can the LP not start then?
# 3. Try `distance = -0.1`: how does ctrlfric treat a move in the negative
#    direction?
