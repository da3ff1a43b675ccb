# ---
# jupyter:
#   kernelspec:
#     display_name: Python 3
#     language: python
#     name: python3
# ---

# %% [markdown]
# # 8. Kalman filter
#
# Formula sheet: *Kalman-Filter*. Model $\vec x_k = A\vec x_{k-1} + B\vec u_{k-1} + \vec w_k$,
# $\vec z_k = H\vec x_k + \vec v_k$ (ERRATA: the sheet writes $H\vec x_{k-1}$).
#
# | step | sheet | robotik |
# |---|---|---|
# | prediction | $\hat x_k = A\hat x_{k-1} + B u_{k-1}$, $P_k = A P_{k-1} A^T + Q$ | `kf_predict(x, P, A, Q, B, u)` |
# | gain | $K_k = P_k H^T (H P_k H^T + R)^{-1}$ | `kf_correct(...)` (solves, never inverts) |
# | correction | $\hat x_{k,korr} = \hat x_k + K_k(z_k - H\hat x_k)$ | `kf_correct(x, P, z, H, R)` |
# | covariance | $P = (I - KH)P$ | Joseph form $(I-KH)P(I-KH)^T + KRK^T$ |

# %%
# %matplotlib inline
import numpy as np

import robotik.plotting as rplt
from robotik.estimation import (
    KalmanFilter,
    kf_correct,
    kf_predict,
    measurement_noise,
    white_noise_acceleration,
)

np.set_printoptions(precision=4, suppress=True)

# %% [markdown]
# ## Exercise 8.1: one step by hand
#
# State (position, velocity), $\Delta t = 1$ s, position measured with $\sigma = 1$ m.
# Start at $\hat x = (0, 1)$, $P = I$; the measurement is $z = 1.3$ m. Compute the
# prediction and the correction with the sheet's formulas, then with robotik.

# %%
dt = 1.0
A = np.array([[1.0, dt], [0.0, 1.0]])
H = np.array([[1.0, 0.0]])
Q = white_noise_acceleration(dt, 0.1, 2)
R = measurement_noise([1.0])
x, P = np.array([0.0, 1.0]), np.eye(2)

x_pred = A @ x
P_pred = A @ P @ A.T + Q
K = P_pred @ H.T @ np.linalg.inv(H @ P_pred @ H.T + R)
x_corr = x_pred + K @ (np.array([1.3]) - H @ x_pred)   # innovation z_k - H x_k (not x_{k-1})
I2 = np.eye(2)
P_sheet = (I2 - K @ H) @ P_pred                                        # the sheet's form
P_joseph = (I2 - K @ H) @ P_pred @ (I2 - K @ H).T + K @ R @ K.T         # Joseph form
print("by hand: x =", x_corr)
print("P (sheet)  =\n", P_sheet)
print("P (Joseph) =\n", P_joseph)

# %% [markdown]
# The two covariance forms agree here (exact arithmetic would make them equal); the Joseph
# form stays symmetric positive definite when rounding errors accumulate, so robotik uses
# it. **Check yourself:**

# %%
pred = kf_predict(x, P, A, Q)
corr = kf_correct(pred.x, pred.P, [1.3], H, R)
np.testing.assert_allclose(corr.x, x_corr, atol=1e-12)
np.testing.assert_allclose(corr.P, P_joseph, atol=1e-12)
np.testing.assert_allclose(corr.P, P_sheet, atol=1e-12)
print("robotik: x =", corr.x, " gain K =", corr.K.ravel())

# %% [markdown]
# ## Exercise 8.2: a noisy constant-velocity track
#
# Simulate 60 s of a target moving at 1 m/s with random accelerations, measure its position
# with $\sigma = 2$ m, and filter it. A dropped sensor sample (`None`) skips the correction.

# %%
rng = np.random.default_rng(3)
n = 60
truth = np.zeros((n, 2))
truth[0] = [0.0, 1.0]
for k in range(1, n):
    truth[k] = A @ truth[k - 1] + rng.multivariate_normal(np.zeros(2), Q)
zs = truth[:, 0] + rng.normal(0.0, 2.0, n)
kf = KalmanFilter(A=A, H=H, Q=Q, R=measurement_noise([2.0]), x0=[0.0, 0.0], P0=10 * np.eye(2))
run = kf.run([[z] if k % 10 != 5 else None for k, z in enumerate(zs)])
rms_meas = np.sqrt(np.mean((zs - truth[:, 0]) ** 2))
rms_kf = np.sqrt(np.mean((run.x[:, 0] - truth[:, 0]) ** 2))
print(f"RMS error: measurements {rms_meas:.2f} m, Kalman filter {rms_kf:.2f} m")

# %%
t = np.arange(n) * dt
z_seen = zs.copy()
z_seen[5::10] = np.nan                       # the dropped samples: the filter never saw them
rplt.plot_filter(t, truth, run.x, run.P, z=z_seen[:, None], labels=["x (m)", "v (m/s)"]);

# %% [markdown]
# **Check yourself:** the filter must beat the raw measurements.

# %%
assert rms_kf < rms_meas
print("filtered track is closer to the truth")

# %% [markdown]
# ## Exercise 8.3: is the filter well tuned?
#
# The sheet's *Tuning* paragraph: R from the sensors' standard deviations, Q estimated. A
# filter is *consistent* when its covariance P matches its actual errors. Over independent
# Monte Carlo runs the normalized error $\epsilon = (x - \hat x)^T P^{-1} (x - \hat x)$
# averages to the number of states. Run 100 tracks at once (a batch of filters) with the
# right Q and R, and once with Q and R 100 times too small.

# %%
from robotik.testing import assert_estimate_consistent


def monte_carlo(q_scale, r_scale, runs=100, steps=40, seed=11):
    gen = np.random.default_rng(seed)
    R_true = measurement_noise([2.0])
    x = gen.multivariate_normal([0.0, 1.0], 10 * np.eye(2), runs)    # drawn from x0, P0
    x_est, P = np.tile([0.0, 1.0], (runs, 1)), np.tile(10 * np.eye(2), (runs, 1, 1))
    xs, xes, Ps = [], [], []
    for _ in range(steps):
        x = x @ A.T + gen.multivariate_normal(np.zeros(2), Q, runs)
        z = x @ H.T + gen.normal(0.0, 2.0, (runs, 1))
        pred = kf_predict(x_est, P, A, q_scale * Q)
        corr = kf_correct(pred.x, pred.P, z, H, r_scale * R_true)
        x_est, P = corr.x, corr.P
        xs.append(x)
        xes.append(x_est)
        Ps.append(P)
    return np.stack(xs, 1), np.stack(xes, 1), np.stack(Ps, 1)


# %% [markdown]
# **Check yourself:** the tuned filter passes the NEES test; the mistuned one fails, and the
# message says what to change.

# %%
assert_estimate_consistent(*monte_carlo(1.0, 1.0))
print("tuned filter: consistent")
try:
    assert_estimate_consistent(*monte_carlo(0.01, 0.01))
except AssertionError as err:
    print("mistuned filter:", err)

# %% [markdown]
# ## Your turn: tune Q yourself
#
# The true target's acceleration changes randomly with a standard deviation of
# 0.5 m/s² per step (dt = 1 s). Pick a **scale** of the process noise `Q` used above (1.0 is
# the true value) so small that the NEES test says "overconfident", and one so large that it
# says "too pessimistic". Then explain which way the Kalman gain moves in each case: does
# the filter trust the model or the measurements more?

# %%
q_scale_overconfident = None   # your turn, e.g. a factor like 0.01
q_scale_pessimistic = None     # your turn

# %%
if q_scale_overconfident is None or q_scale_pessimistic is None:
    print("your turn: fill in the two scales above, then run this cell")
else:
    for scale, verdict in ((q_scale_overconfident, "overconfident"),
                           (q_scale_pessimistic, "too pessimistic")):
        try:
            assert_estimate_consistent(*monte_carlo(scale, 1.0))
        except AssertionError as err:
            assert verdict in str(err), f"scale {scale}: {err}"
            print(f"scale {scale}: {verdict}, as intended")
        else:
            raise AssertionError(f"scale {scale} still gives a consistent filter")
