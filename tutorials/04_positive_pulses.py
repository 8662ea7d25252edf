# %% [markdown]
# # 4. Positive pulses
#
# Friction brakes the motion, so the input need not be negative to stop
# (Section 4): with `0 <= u <= umax` (Eq. 16) the design becomes a sequence of
# positive pulses, attractive for pulse-width control of precision stages.

# %%
import matplotlib.pyplot as plt
import numpy as np

import ctrlfric as cf

ex = cf.paper.two_mass_example()
sys, friction = ex.sys, ex.friction
res = cf.design_rest_to_rest(sys, cf.rigid_translation(sys, 0.001), umax=ex.umax,
                             friction=friction, positive=True)
print(res.pulses.table())     # two positive pulses of different widths (Figure 8)
cplt = res.plot()
plt.show()

# %% [markdown]
# ## The switching map (Figure 10)
#
# Small moves stay in Region I (static friction holds the body between the
# pulses); then the spring force must be compensated (Region II); large moves
# never stick (Region III) but take much longer.

# %%
m = cf.switching_map(sys, friction, ex.umax, np.logspace(-4, -1, 10), num_samples=150,
                     progress=False)
print(m.table())
cplt = m.plot()
plt.show()

# %% [markdown]
# ## Exercises
#
# 1. Compare the final times of the bipolar and the positive designs for
#    d = 0.001, 0.01 and 0.1 m. When would you accept the longer manoeuvre?
# 2. Find the displacement where Region I ends, to two digits.
