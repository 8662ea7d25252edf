# %% [markdown]
# # 3. Stiction and the equivalent control
#
# For small moves the LP keeps the body at the velocity floor `eps` for a
# while: it is really stuck, and the LP input compensates Coulomb friction
# and the spring force.  Coulomb friction does not act on a stuck body, so the
# equivalent input subtracts it, and where static friction alone holds the
# body the input can be switched off (Eq. 15).  ctrlfric switches it off only
# where the spring force stays inside `(1 - 1e-3) f_s` over the whole sample
# interval: near the bound a slight change of friction would let the body move
# (the paper's own caution).

# %%
import matplotlib.pyplot as plt
import numpy as np

import ctrlfric as cf

ex = cf.paper.two_mass_example()
sys, friction = ex.sys, ex.friction
res = cf.design_rest_to_rest(sys, cf.rigid_translation(sys, 0.001), umax=ex.umax,
                             friction=friction)
print(f"stuck on {res.stuck.sum()} of {res.num_samples} samples")
print(res.pulses.table())     # bang - off - bang: Figure 5

# %%
k = ex.chain.springs[0]
x1, x2 = res.states[0, :-1], res.states[1, :-1]
hold = friction.coulomb - k * (x2 - x1)   # force that keeps the body stuck (Figure 6)
plt.plot(res.time[:-1], res.inputs, label="LP input")
plt.plot(res.time[:-1], np.where(res.stuck, hold, np.nan), "--", label="f_c - k (x2 - x1)")
plt.plot(res.time[:-1], res.inputs_equivalent, label="equivalent input")
plt.legend()
plt.xlabel("time (s)")
plt.show()

# %% [markdown]
# The stick-slip simulator shows the stick and breakaway events of the
# equivalent input:

# %%
sim = res.nonlinear_response
print(sim.events)
print("residual energy:", res.residual_energy, "J")

# %% [markdown]
# ## Exercises
#
# 1. Repeat with `d = 0.01`. Where is the input not switched off during
#    stiction, and why (compare the holding force with the band
#    `f_c - f_s < u < f_c + f_s`)?
# 2. What does `cf.equivalent_control` do to an input sample of 300 N on a
#    stuck interval? Check by hand.
