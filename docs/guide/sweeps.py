# %% [markdown]
# # Sweeps: switching maps and parameter studies
#
# {func}`ctrlfric.switching_map` designs positive-pulse inputs over a range of
# displacements and classifies them into the paper's Regions I, II, III
# (Figure 10).  Any {class}`concurrent.futures.Executor` spreads the designs
# (a process pool, or `client.get_executor()` of a dask cluster); a progress
# bar appears on stderr when a sweep takes more than a second.

# %%
from concurrent.futures import ThreadPoolExecutor

import numpy as np

import ctrlfric as cf

ex = cf.paper.two_mass_example()
with ThreadPoolExecutor(2) as pool:
    m = cf.switching_map(ex.sys, ex.friction, ex.umax, np.logspace(-4, -1, 12),
                         num_samples=150, executor=pool, progress=False)
print(m.table())
print(f"{m.design_seconds.sum():.2f} s of design time for {len(m.tf)} manoeuvres")
cplt = m.plot()

# %% [markdown]
# {func}`ctrlfric.residual_energy_sweep` is the parameter study of Figure 12.
