# %% [markdown]
# # Figure 16: comparison of pulse-width inputs
#
# Rigid-body single pulse (Eq. 26), LP positive pulses and desensitized
# positive pulses for `d = 0.001 m`, on the nominal plant and with +20 % error
# in the spring constant (stick-slip simulation).

# %%
import ctrlfric as cf

cmp = cf.compare_pulse_designs(distance=0.001, stiffness_error=0.2)
print(cmp.table())
cplt = cmp.plot()
