# %% [markdown]
# # 7. Constraints and fuel: beyond the minimum-time LP
#
# **You will learn to**
#
# * limit the deflection of a flexible stage during a move, and see what it
#   costs in time;
# * say why a bound must hold *between* the samples, not only at them;
# * trade time for fuel: the minimum-fuel input at a fixed final time.
#
# **The physics.** In the paper's two-mass stage the spring stretches while
# the first mass pushes the second: `x2 - x1` is the deflection of the
# flexure.  A flexure has a limit.  The constraint `|x2 - x1| <= limit` is
# linear in the states, so it is one more row of the LP at every sample:
# the minimum-time problem stays a linear program.  Between two samples the
# states follow `x(t_k + tau) = e^{A tau} x_k + Gamma(tau) (u_k - f_c)`, so
# the bound between samples is linear too; ctrlfric adds such rows where a
# solution passes the bound (a *cut*) and solves again.

# %%
import matplotlib.pyplot as plt
import numpy as np

import ctrlfric as cf

ex = cf.paper.two_mass_example()
target = cf.rigid_translation(ex.sys, 0.01)
free = cf.design_rest_to_rest(ex.sys, target, umax=ex.umax, friction=ex.friction)
limit = 2e-3  # m
limited = cf.design_rest_to_rest(ex.sys, target, umax=ex.umax, friction=ex.friction,
                                 constraints=[cf.deflection_limit(0, 1, limit)])
print(f"free:    t_f = {free.tf:.5f} s, max |x2 - x1| = "
      f"{1e3 * np.abs(free.states[1] - free.states[0]).max():.2f} mm")
print(f"limited: t_f = {limited.tf:.5f} s, max |x2 - x1| = "
      f"{1e3 * np.abs(limited.states[1] - limited.states[0]).max():.2f} mm "
      f"({limited.cut_rounds} rounds of cuts between samples)")

fig, (top, bottom) = plt.subplots(2, 1, sharex=True, figsize=(7, 5))
for res, label in ((free, "minimum time"), (limited, f"|x2 - x1| <= {1e3 * limit:g} mm")):
    top.step(res.time, np.r_[res.inputs_equivalent, res.inputs_equivalent[-1]], where="post",
             label=label)
    bottom.plot(res.time, 1e3 * (res.states[1] - res.states[0]), label=label)
bottom.axhline(1e3 * limit, color="0.5", ls="--", lw=0.8)
bottom.axhline(-1e3 * limit, color="0.5", ls="--", lw=0.8)
top.set_ylabel("input u (N)")
bottom.set_ylabel("deflection x2 - x1 (mm)")
bottom.set_xlabel("time (s)")
top.legend(fontsize="small")
fig.tight_layout()
plt.show()

# %% [markdown]
# **Answer check.** The limited design is verified, slower, and keeps the
# bound (to `1e-6` of the move) on a dense grid of the independent
# propagation:

# %%
assert limited.success and limited.tf > free.tf
assert limited.verification.constraint_violation <= 1e-6

# %% [markdown]
# ## Minimum fuel at a fixed time
#
# Given 50 % more time than the minimum, many inputs reach the target.  The
# one with the least `sum |u| dt` is a linear program too (`|u_k| <= s_k`);
# {func}`ctrlfric.design_fixed_time` solves it with every constraint of the
# design.

# %%
tf = 1.5 * free.tf
fuel = cf.design_fixed_time(ex.sys, target, tf, umax=ex.umax, friction=ex.friction,
                            objective="fuel")
used = {name: float(np.sum(np.abs(r.inputs)) * r.dt) for name, r in
        (("minimum time", free), ("minimum fuel", fuel))}
print({k: f"{v:.2f} N s" for k, v in used.items()})
fig, ax = plt.subplots(figsize=(7, 3))
for res, label in ((free, "minimum time"), (fuel, "minimum fuel, 1.5 t_min")):
    ax.step(res.time, np.r_[res.inputs_equivalent, res.inputs_equivalent[-1]], where="post",
            label=label)
ax.set_xlabel("time (s)")
ax.set_ylabel("input u (N)")
ax.legend(fontsize="small")
fig.tight_layout()
plt.show()
assert fuel.success and used["minimum fuel"] < used["minimum time"]

# %% [markdown]
# ## Exercises
#
# 1. Tighten the limit to 1 mm. How much longer is the move?  *Solution:*
#    design with `cf.deflection_limit(0, 1, 1e-3)` and compare `tf`; the
#    check below must still pass.
# 2. Repeat the minimum-fuel design without friction (`friction=None`). What
#    shape does the input take?  *Solution:* pulses at `+umax` and `-umax`
#    with the input off in between (bang-off-bang, four pulses on this plant):
#    fuel is spent only where it buys the most velocity change.  The check
#    below counts the samples at `0` or `+-umax`.
# 3. Replace `'fuel'` by `'peak'`. Why does the peak force fall below `umax`?
#    *Solution:* with time to spare the smallest force that arrives in time is
#    enough; the check below compares it with `umax`.

# %%
tighter = cf.design_rest_to_rest(ex.sys, target, umax=ex.umax, friction=ex.friction,
                                 constraints=[cf.deflection_limit(0, 1, 1e-3)])
assert tighter.success and tighter.tf > limited.tf
peak = cf.design_fixed_time(ex.sys, target, tf, umax=ex.umax, friction=ex.friction,
                            objective="peak")
assert peak.success and np.abs(peak.inputs).max() < ex.umax
frictionless = cf.design_fixed_time(ex.sys, target, tf, umax=ex.umax, objective="fuel")
u = frictionless.inputs_equivalent
on_or_off = np.isclose(np.abs(u), 0.0, atol=1.0) | np.isclose(np.abs(u), ex.umax, atol=1.0)
assert frictionless.success and on_or_off.mean() > 0.9
print(frictionless.pulses.table())
print(f"1 mm limit: t_f = {tighter.tf:.5f} s; peak force at 1.5 t_min: "
      f"{np.abs(peak.inputs).max():.1f} N")
