# %% [markdown]
# # Figure 10: switching and final times against displacement
#
# Positive-pulse designs of the two-mass example.  Region I: static friction
# holds the stuck body, two pulses.  Region II: the spring force must be
# compensated during stiction.  Region III: the velocity stays positive.

# %%
import numpy as np

import ctrlfric as cf

ex = cf.paper.two_mass_example()
m = cf.switching_map(ex.sys, ex.friction, ex.umax, np.logspace(-4, -1, 20),
                     num_samples=200, progress=False)
print(m.table())
cplt = m.plot()
