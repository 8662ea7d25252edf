# %% [markdown]
# # Any plant: other bases, motors, friction on any body, motion that reverses
#
# The paper designs a chain whose single input pushes the frictional body, which
# moves forward only.  {func}`ctrlfric.design_motion` (called by
# {func}`ctrlfric.design_rest_to_rest` for every plant outside that class, and for
# `motion='any'`) designs any controllable continuous-time `ct.StateSpace`:
#
# * **any state basis** (modal, identified), electrical states, springs to ground,
#   dampers, several inputs with bounds per input (`umax=[...]`, `umin=[...]`);
# * **friction on a named body**: the plant has an input column that is the
#   friction force on that body, and `cf.Friction(static, coulomb, velocity='v1',
#   input='Ff')` names it and the body's velocity (a state, or an output for a model
#   in another basis); the other inputs are the controls;
# * **motion that stops and reverses** (`motion='any'`).
#
# With the body's motion fixed on every sample interval (forward, stuck or
# backward: a {class}`ctrlfric.MotionSchedule`), friction is a known force on each
# interval and the problem stays a linear program: `-f_c` or `+f_c` while sliding
# (the bias of Eq. 7 through the friction column), and while stuck the model with
# the body clamped (its velocity held at zero, every other state moving) with the
# stiction rows `|u_s| <= f_s`.  For a collocated chain the clamped model is the
# paper's equivalent control (Eq. 15).  The schedule is searched: forward after a
# stuck start, the schedule of a mixed-integer program with a sign per interval
# (HiGHS; the global minimum of the sampled problem on a coarse grid), and the
# velocity signs of the frictionless design, each polished by moving its changes of
# mode while `t_f` falls.

# %%
import control as ct
import numpy as np

import ctrlfric as cf

# %% [markdown]
# ## A motor with its current as a state
#
# The voice-coil motor of Christiansen, Maurer and Zirn (CDC 2008): states
# `x1, v1, x2, v2, I`, the voltage `U` drives the current, the force `K_F I` acts on
# the motor mass, which has Coulomb friction of 2.1 N.  The friction force is the
# plant's second input, `Ff`, entering the motor mass's velocity equation.

# %%
m1, m2, k, KF, KS, L, R = 1.03, 0.56, 2400.0, 12.0, 12.0, 2e-3, 2.0
A = np.array([[0, 1, 0, 0, 0],
              [-k / m1, 0, k / m1, 0, KF / m1],
              [0, 0, 0, 1, 0],
              [k / m2, 0, -k / m2, 0, 0],
              [0, -KS / L, 0, 0, -R / L]])
B = np.array([[0, 0], [0, 1 / m1], [0, 0], [0, 0], [1 / L, 0]])
motor = ct.ss(A, B, np.eye(5), 0, states=["x1", "v1", "x2", "v2", "I"],
              inputs=["U", "Ff"])
friction = cf.Friction(2.1, 2.1, velocity="v1", input="Ff")
res = cf.design_rest_to_rest(motor, [0.01, 0, 0.01, 0, 0], umax=3, friction=friction,
                             num_samples=100)
print(res.summary())

# %% [markdown]
# The body is held for the first interval while the current builds up the force
# that breaks it away (its force is continuous, so it breaks away as it reaches
# `f_s`).  The stick-slip simulation of the input, which knows nothing of the
# schedule, is drawn as open markers on the LP's velocity:

# %%
cplt = res.plot(title="Voice-coil motor, 2.1 N, forward")

# %% [markdown]
# Friction given without names on the one-input motor would make its current the
# frictional "velocity"; that is refused with the names to give:

# %%
try:
    one_input = ct.ss(motor.A, motor.B[:, :1], motor.C, 0, states=motor.state_labels)
    cf.design_rest_to_rest(one_input, [0.01, 0, 0.01, 0, 0], umax=3,
                           friction=cf.Friction(2.1, 2.1), num_samples=40)
except cf.ModelError as err:
    print(str(err)[:160], "...")

# %% [markdown]
# ## Motion that reverses
#
# The motor's frictionless minimum-time input moves the motor mass backwards once
# in mid-move.  With little friction (0.1 N) that is still faster than any
# forward-only input: `motion='any'` finds the schedule (the sign MILP on a coarse
# grid, then the schedule of the frictionless design's velocity signs, its changes
# of mode moved while `t_f` falls), and the stick-slip simulation reverses where
# the schedule says:

# %%
light = cf.Friction(0.1, 0.1, velocity="v1", input="Ff")
args = dict(umax=3, friction=light, num_samples=40, tf_rtol=1e-6)
forward = cf.design_motion(motor, [0.01, 0, 0.01, 0, 0], **args)
reverse = cf.design_motion(
    motor, [0.01, 0, 0.01, 0, 0], motion="any", milp_samples=10, **args
)
for name, r in (("forward", forward), ("any", reverse)):
    print(
        f"{name:8s} t_f = {1e3 * r.tf:7.4f} ms  reversals at "
        f"{np.round(1e3 * np.array(r.reversal_times), 3)} ms  verified {r.success}"
    )
print(
    "simulated:",
    [(round(1e3 * t, 3), kind) for t, kind in reverse.verification.nonlinear_events],
)
print(reverse.proof)

# %%
cplt = reverse.plot(title="Voice-coil motor, 0.1 N, any motion")

# %% [markdown]
# With the motor's 2.1 N the sampled search on a coarse grid finds the forward
# design the fastest; on a fine grid (N = 100) and in exact switch times the
# fastest input reverses the motor mass, as the published optimum does (next
# section, and the gallery page {doc}`../gallery/motor`).

# %% [markdown]
# ## Exact switch and reversal times
#
# `cf.refine` (or `design.refine()`) takes a `MotionDesign`, reads each control's
# bang-bang structure from its samples and solves for the switch times on the
# stick-slip model itself, so that the body breaks away, reverses and stops
# where the friction model says ({func}`ctrlfric.refine_motion.refine_motion`).
# With as many segments as states the final state gives as many equations as
# unknowns; with more, `t_f` is minimised subject to them and the segments that
# shrink to nothing are dropped.  The motor at its real 2.1 N:

# %%
real = cf.Friction(2.1, 2.1, velocity="v1", input="Ff")
sampled = cf.design_motion(
    motor,
    [0.01, 0, 0.01, 0, 0],
    umax=3,
    friction=real,
    num_samples=40,
    motion="any",
    milp=False,
)
exact = cf.refine(sampled)
print(
    f"sampled t_f = {1e3 * sampled.tf:.4f} ms ({sampled.method}), "
    f"exact t_f = {1e3 * exact.tf:.5f} ms"
)
print("switches [ms]:", np.round(1e3 * exact.switch_times[0], 4))
print("reversals [ms]:", np.round(1e3 * np.array(exact.reversal_times), 4))
print(
    "stuck [ms]:",
    [(round(1e3 * a, 4), round(1e3 * b, 4)) for a, b in exact.stuck_intervals],
)
print(exact.message)

# %% [markdown]
# The sampled design on 40 intervals does not reverse, but its structure does once
# the switch times are free: the exact input reverses the motor mass at 48.0 and
# 56.3 ms and reaches in 88.610 ms, the published optimum to 0.009 %.  The
# refined input is verified like a design: propagated in the modes of the
# simulation's events, with the sign and stiction checks, and the stick-slip
# final state within `verify.position_rtol`; its `t_f` may lie below the sampled
# one by at most one interval per switch and change of mode.  A `motion='forward'`
# design whose exact input would move the body backwards is solved again with its
# backward travel as one more condition; where its body rests in mid-move (an
# arc the sampled input holds with interior values, not bang-bang), the
# refinement fails and says so, and the sampled design stays the answer.

# %%
cplt = exact.plot()

# %% [markdown]
# ## What is proved
#
# * `tf` is certified for the design's schedule: the schedule LP at `tf_lower`
#   cannot reach the target, the one at `tf` does (to `tf_rtol`).  With a schedule
#   fixed per interval, the `t_f` that reach can form a window, so this is the lower
#   edge of the window the search found.
# * With the MILP, `milp_tf_lower` is a global lower bound for the sampled problem
#   on `milp_samples` intervals over every schedule (a stuck interval there holds
#   the body at its samples with a constant friction force).  The final schedule on
#   `N` intervals is a local optimum of the moves.
# * Every design is verified: the propagation of the input under its schedule
#   (final state within 1e-6 of the basis-free state scale: per state the size whose
#   error moves no output the move changes by more than `L` within `T`, so that a
#   position is judged by `L` and a velocity by about `L / T` in any basis; at most
#   1e-9 `L` of travel against the schedule on 64 points an interval, friction able to hold the
#   stuck body), and the stick-slip simulation, which is given the input only and
#   whose final state must be within 1e-6 (1e-3 where the body sticks after moving).
# * The schedule LP's rows hold at points of every interval and, as cuts, at the
#   extremes a solution shows between them, located on the continuous interval;
#   where those cuts close a schedule's window at the fine tolerance, the coarse
#   design (1e-3) is returned with `tf_certified=False`.
#
# A schedule can also be prescribed: `cf.design_motion(..., schedule=[0, 1, 1, ...])`
# gives its minimum time without a search.
#
# * `refine` finds the exact solution of the sampled design's structure nearest
#   its samples: a local optimum.  The stick-slip model can meet the final state
#   on several branches (the body stopping early and held while the rest settles,
#   or a brief reversal near the end), and two grids can lead to two of them; on
#   a random lagged actuator N = 24 and N = 48 gave 2.6074 and 2.5897 s.
#
# Not yet available for these plants: positive pulses, desensitized and
# range-robust designs and user constraints; the call says so.
