# %% [markdown]
# # 5. Desensitized and range-robust design
#
# A feedforward input built for the nominal spring leaves vibration when the
# spring is stiffer or softer.  Sensitivity states `s = k dx/dk` (Eqs. 17-23)
# are added to the model and forced to zero at the final time.

# %%
import matplotlib.pyplot as plt
import numpy as np

import ctrlfric as cf

sys = cf.mass_spring_chain([1, 1], 1.0)
aug = cf.augment_sensitivity(sys, "k")
print(aug.sys.state_labels)
regular = cf.design_rest_to_rest(sys, [1, 1, 0, 0], umax=1)
robust = cf.design_rest_to_rest(sys, [1, 1, 0, 0], umax=1, desensitize="k")
print(f"regular:      t_f = {regular.tf:.4f} s, {len(regular.switch_times)} switches")
print(f"desensitized: t_f = {robust.tf:.4f} s, {len(robust.switch_times)} switches")

# %%
f = np.linspace(0.7, 1.3, 13)
for res, name in ((regular, "regular"), (robust, "desensitized")):
    _, e = cf.residual_energy_sweep(res, "k", f)
    plt.semilogy(100 * (f - 1), e, "o-", label=name)
plt.xlabel("error in k (%)")
plt.ylabel("residual energy (J)")
plt.legend()
plt.show()

# %% [markdown]
# ## Robust over a range
#
# Instead of derivatives, bound the residual at sampled stiffness values:

# %%
spec = cf.RangeRobustness("k", (0.8, 0.9, 1.1, 1.2), tolerance=0.01)
ranged = cf.design_rest_to_rest(sys, [1, 1, 0, 0], umax=1, robust=spec)
print(f"range-robust: t_f = {ranged.tf:.4f} s")
print(cf.residual_energy_sweep(ranged, "k", spec.factors)[1])

# %% [markdown]
# ## Exercises
#
# 1. Add `sensitivity_order=2`. How much longer is the manoeuvre and how much
#    flatter is the energy curve?
# 2. Desensitize the paper's two-mass example (`cf.paper.two_mass_example()`)
#    at d = 0.1 m: count the switches (the paper reports 9).
# 3. Which is cheaper in t_f for the same worst-case energy over ±20 %: the
#    sensitivity design or a range-robust one? Use `cf.robust_tradeoff`.
