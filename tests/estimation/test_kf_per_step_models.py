"""KalmanFilter.predict with per-step A, Q, B: against filterpy and kf_predict, laws, errors."""

from __future__ import annotations

import numpy as np
import pytest
from filterpy.kalman import KalmanFilter as FilterpyKF

from robotik.estimation import (
    KalmanFilter,
    kf_correct,
    kf_predict,
    white_noise_acceleration,
)

N, M, P_IN = 2, 1, 1  # constant velocity (position, velocity), position measured, one input


def cv_model(dt: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """A, Q and B (acceleration input) of a constant-velocity model with step dt."""
    A = np.array([[1.0, dt], [0.0, 1.0]])
    B = np.array([[0.5 * dt**2], [dt]])
    return A, white_noise_acceleration(dt, 0.7, 2), B


def make_filter(batch: tuple[int, ...] = (), *, with_B: bool = True) -> KalmanFilter:
    A, Q, B = cv_model(0.1)
    x0 = np.broadcast_to([0.3, -0.2], (*batch, N))
    return KalmanFilter(A, [[1.0, 0.0]], Q, [[0.04]], x0=x0, P0=np.diag([2.0, 3.0]),
                        B=B if with_B else None)


def test_varying_dt_matches_filterpy(rng):
    dts = rng.uniform(0.01, 0.5, size=60)
    zs = np.cumsum(dts) * 1.5 + rng.normal(scale=0.2, size=dts.size)
    us = rng.normal(size=(dts.size, P_IN))
    ours = make_filter()
    ref = FilterpyKF(dim_x=N, dim_z=M, dim_u=P_IN)
    ref.F, ref.H, ref.Q, ref.R = ours.A, ours.H, ours.Q, ours.R
    ref.x, ref.P = ours.x.copy(), ours.P.copy()
    for k, dt in enumerate(dts):
        A, Q, B = cv_model(dt)
        xp, Pp = ours.predict(us[k], A=A, Q=Q, B=B)
        ref.predict(us[k], B=B, F=A, Q=Q)
        np.testing.assert_allclose(xp, ref.x, rtol=0, atol=1e-12)
        np.testing.assert_allclose(Pp, ref.P, rtol=0, atol=1e-12)
        if k % 7 != 3:  # with some dropped samples
            ours.correct([zs[k]])
            ref.update([zs[k]])
        np.testing.assert_allclose(ours.x, ref.x, rtol=0, atol=1e-12)
        np.testing.assert_allclose(ours.P, ref.P, rtol=0, atol=1e-12)


def test_linearised_model_per_step_matches_filterpy_without_input(rng):
    # A and Q of a model linearised at each step, no control input (filterpy: F, Q only)
    ours = make_filter(with_B=False)
    ref = FilterpyKF(dim_x=N, dim_z=M)
    ref.F, ref.H, ref.Q, ref.R = ours.A, ours.H, ours.Q, ours.R
    ref.x, ref.P = ours.x.copy(), ours.P.copy()
    for _ in range(30):
        A = np.eye(N) + 0.1 * rng.normal(size=(N, N))
        G = rng.normal(size=(N, N))
        Q = 0.05 * G @ G.T
        z = rng.normal(size=M)
        ours.predict(A=A, Q=Q)
        ref.predict(F=A, Q=Q)
        np.testing.assert_allclose(ours.P, ref.P, rtol=0, atol=1e-12)
        ours.correct(z)
        ref.update(z)
        np.testing.assert_allclose(ours.x, ref.x, rtol=0, atol=1e-12)
        np.testing.assert_allclose(ours.P, ref.P, rtol=0, atol=1e-12)


OVERRIDES = ["A", "Q", "B", "AQ", "AB", "QB", "AQB"]


@pytest.mark.parametrize("which", OVERRIDES)
@pytest.mark.parametrize("batch", [(), (1,), (3, 1, 2)])
@pytest.mark.parametrize("per_filter", [False, True])
def test_equals_kf_predict_exactly(rng, which, batch, per_filter):
    kf = make_filter(batch)
    kf.x = kf.x + rng.normal(size=kf.x.shape)  # each filter its own state
    lead = batch if per_filter else ()
    A = np.eye(N) + 0.2 * rng.normal(size=(*lead, N, N))
    G = rng.normal(size=(*lead, N, N))
    Q = G @ G.swapaxes(-1, -2)
    B = rng.normal(size=(*lead, N, 3))  # another input than the filter's own
    u_own = rng.normal(size=(*batch, P_IN))
    u_new = rng.normal(size=(*batch, 3))
    given = {name: value for name, value in (("A", A), ("Q", Q), ("B", B)) if name in which}
    u = u_new if "B" in which else u_own
    expected = kf_predict(kf.x, kf.P, given.get("A", kf.A), given.get("Q", kf.Q),
                          given.get("B", kf.B), u)
    x, P = kf.predict(u, **given)
    assert np.array_equal(x, expected.x) and np.array_equal(P, expected.P)
    assert x.shape == (*batch, N) and P.shape == (*batch, N, N)
    assert np.array_equal(kf.x, x) and np.array_equal(kf.P, P)


def test_step_without_input_equals_kf_predict_exactly(rng):
    kf = make_filter((4,))
    A, Q, _ = cv_model(0.37)
    expected = kf_predict(kf.x, kf.P, A, Q)
    x, P = kf.predict(A=A, Q=Q)
    assert np.array_equal(x, expected.x) and np.array_equal(P, expected.P)


def test_own_models_unchanged_and_used_again(rng):
    kf = make_filter()
    A0, Q0, B0 = kf.A.copy(), kf.Q.copy(), kf.B.copy()
    A, Q, B = cv_model(0.45)
    kf.predict([1.0], A=A, Q=Q, B=B)
    assert np.array_equal(kf.A, A0) and np.array_equal(kf.Q, Q0)
    assert kf.B is not None and np.array_equal(kf.B, B0)
    assert not kf.A.flags.writeable  # still the frozen model
    # the next default step is the filter's own model again
    expected = kf_predict(kf.x, kf.P, A0, Q0, B0, [0.5])
    x, P = kf.predict([0.5])
    np.testing.assert_allclose(x, expected.x, rtol=1e-15, atol=1e-15)
    np.testing.assert_allclose(P, expected.P, rtol=1e-15, atol=1e-15)


def test_overrides_equal_to_own_models_give_the_default_step(rng):
    a, b = make_filter((5,)), make_filter((5,))
    u = rng.normal(size=(5, P_IN))
    xa, Pa = a.predict(u)
    xb, Pb = b.predict(u, A=b.A, Q=b.Q, B=b.B)
    np.testing.assert_allclose(xb, xa, rtol=1e-15, atol=1e-15)
    np.testing.assert_allclose(Pb, Pa, rtol=1e-15, atol=1e-15)


def test_history_and_correct_after_override():
    kf = make_filter()
    A, Q, _ = cv_model(0.25)
    x, P = kf.predict(A=A, Q=Q)
    step = kf.history[-1]
    assert step.kind == "predict" and step.K is None
    assert np.array_equal(step.x, x) and np.array_equal(step.P, P)
    c = kf.correct([0.4])
    expected = kf_correct(x, P, [0.4], kf.H, kf.R)
    np.testing.assert_allclose(c.x, expected.x, rtol=1e-14, atol=1e-15)
    assert [s.kind for s in kf.history] == ["predict", "correct"]


def test_input_matrix_for_a_filter_built_without_B():
    kf = make_filter(with_B=False)
    _, _, B = cv_model(0.2)
    x, _ = kf.predict([2.0], B=B)
    # the filter's own A (dt = 0.1) with this step's B (dt = 0.2): x = A x0 + B u
    np.testing.assert_allclose(x, [0.3 + 0.1 * -0.2 + 0.5 * 0.2**2 * 2.0, -0.2 + 0.2 * 2.0],
                               rtol=1e-15)
    assert kf.B is None
    with pytest.raises(ValueError, match="built without B"):
        kf.predict([2.0])  # the override was for that step only


def constructor_error(**bad: object) -> str:
    """The constructor's message for one bad model matrix (the others the filter's own)."""
    A, Q, B = cv_model(0.1)
    args: dict[str, object] = {"A": A, "Q": Q, "B": B}
    args.update(bad)
    with pytest.raises(ValueError) as info:
        KalmanFilter(args["A"], [[1.0, 0.0]], args["Q"], [[0.04]], x0=[0.3, -0.2],
                     P0=np.diag([2.0, 3.0]), B=args["B"])
    return str(info.value)


BAD = [
    ("A", np.eye(3), "Expected A (matrix) with shape (..., 2, 2), got shape (3, 3)"),
    ("A", [[1.0, np.nan], [0.0, 1.0]], "A"),
    ("A", [[True, False], [False, True]], "Expected A to be a numeric array"),
    ("A", "eye", "Expected A"),
    ("Q", [[1.0, 0.5], [0.0, 1.0]], "Expected Q to be symmetric"),
    ("Q", [[1.0, 0.0], [0.0, -1.0]], "Expected Q to be positive semi-definite, got eigenvalue -1"),
    ("Q", np.eye(3), "Expected Q (covariance matrix) with shape (..., 2, 2)"),
    ("Q", [[1.0, np.inf], [np.inf, 1.0]], "Q"),
    ("B", np.ones((3, 1)), "Expected B (matrix) with shape (..., 2, n), got shape (3, 1)"),
    ("B", [[np.nan], [1.0]], "B"),
]


@pytest.mark.parametrize(("name", "value", "fragment"), BAD)
def test_errors_are_the_constructors(name, value, fragment):
    kf = make_filter()
    x0, P0, steps = kf.x.copy(), kf.P.copy(), len(kf.history)
    expected = constructor_error(**{name: value})
    assert fragment in expected
    with pytest.raises(ValueError) as info:
        kf.predict([1.0], **{name: value})
    assert str(info.value) == expected
    # nothing changed
    assert np.array_equal(kf.x, x0) and np.array_equal(kf.P, P0) and len(kf.history) == steps


@pytest.mark.parametrize("name", ["A", "Q", "B"])
def test_batch_must_fit_the_filter(name):
    A, Q, B = cv_model(0.1)
    matrix = {"A": A, "Q": Q, "B": B}[name]
    stack = np.broadcast_to(matrix, (3, *matrix.shape))
    one = make_filter()  # one filter: a stack would turn x alone into a batch
    with pytest.raises(ValueError, match=rf"Expected {name} with shape \(2, \d\) \(the "
                                         rf"filter's batch shape \(\), then \(2, \d\)\), got "
                                         rf"shape \(3, 2, \d\)"):
        one.predict([1.0], **{name: stack})
    four = make_filter((4,))
    with pytest.raises(ValueError, match=rf"Expected {name} with shape \(4, 2, \d\) "):
        four.predict(np.ones((4, 1)), **{name: stack})
    # a batch of one, or of the filter's size, fits
    three = make_filter((3,))
    x, P = three.predict(np.ones((3, 1)), **{name: stack[:1]})
    assert x.shape == (3, N) and P.shape == (3, N, N)


def test_input_errors():
    kf = make_filter(with_B=False)
    _, _, B = cv_model(0.1)
    with pytest.raises(ValueError, match="Expected a control input u with the B of this step, "
                                         "got u=None"):
        kf.predict(B=B)
    with pytest.raises(ValueError, match="Expected no control input u: the filter was built "
                                         "without B and none was given for this step"):
        kf.predict([1.0], A=np.eye(N))
    with pytest.raises(ValueError, match=r"Expected u with shape \(\.\.\., 1\), got shape "
                                         r"\(2,\)"):
        kf.predict([1.0, 2.0], B=B)
    with pytest.raises(ValueError, match=r"Expected u with shape \(1,\) \(the filter's batch "
                                         r"shape \(\), then \(1,\)\), got shape \(3, 1\)"):
        kf.predict(np.ones((3, 1)), B=B)
    with pytest.raises(ValueError, match="Expected u to be a numeric array"):
        kf.predict([True], B=B)
    with pytest.raises(TypeError):
        kf.predict(None, np.eye(N))  # type: ignore[call-arg]  # keyword-only
    assert len(kf.history) == 0


def test_run_keeps_the_filters_models(rng):
    # run steps with the filter's own models, unaffected by an earlier per-step override
    a, b = make_filter(), make_filter()
    A, Q, _ = cv_model(0.3)
    a.predict(A=A, Q=Q)
    b.predict(A=A, Q=Q)
    zs = rng.normal(size=(5, M))
    run = a.run(zs)
    for k in range(5):
        b.predict()
        b.correct(zs[k])
        np.testing.assert_allclose(run.x[k], b.x, rtol=0, atol=0)
    assert np.array_equal(a.A, make_filter().A)


def test_a_stack_of_u_for_one_filter_is_refused_on_the_default_path() -> None:
    # x of one filter became (3, 2) while P stayed (2, 2): a silent batch of states
    kf = KalmanFilter(A=np.eye(2), H=[[1.0, 0.0]], Q=np.eye(2), R=[[1.0]], x0=[0.0, 0.0],
                      P0=np.eye(2), B=[[1.0], [0.0]])
    with pytest.raises(ValueError, match=r"Expected u with shape \(1,\) \(the filter's batch "
                                         r"shape \(\), then \(1,\)\), got shape \(3, 1\)"):
        kf.predict(np.ones((3, 1)))
    assert kf.x.shape == (2,) and len(kf.history) == 0
    # a shared u for a batch of filters, and one u per filter, still work
    batch = KalmanFilter(A=np.eye(2), H=[[1.0, 0.0]], Q=np.eye(2), R=[[1.0]],
                         x0=np.zeros((4, 2)), P0=np.eye(2), B=[[1.0], [0.0]])
    np.testing.assert_array_equal(batch.predict([2.0]).x, np.tile([2.0, 0.0], (4, 1)))
    np.testing.assert_array_equal(batch.predict(np.arange(4.0)[:, None]).x[:, 0],
                                  2.0 + np.arange(4.0))
