"""The stateful linear Kalman filter and the Rauch-Tung-Striebel smoother."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any, NamedTuple, cast

import numpy as np
from numpy.typing import ArrayLike, NDArray

from robotik._columns import single
from robotik._validation import all_finite, bool_entry, check_array

from ._base import _FLOAT64, FilterBase, measurement_or_nan, new_history
from ._checks import (
    check_batch,
    check_covariance,
    check_matrix,
    check_not_column,
    check_state,
)
from ._history import FilterRun, FilterStep
from ._linalg import mv, sandwich_matrix, solve_spd, tr
from ._linear import (
    Correction,
    JosephForm,
    Prediction,
    correct_kernel,
    innovation_update,
    predict_kernel,
)

__all__ = ["KalmanFilter", "SmoothedRun", "rts_smoother"]

FloatArray = NDArray[np.float64]
_tuple_new = tuple.__new__
_PRIOR_HINT = ("the predicted covariance P_(k+1)^-", "(the smoother needs Q or the "
               "posterior covariance positive definite)")


def _frozen(a: FloatArray) -> FloatArray:
    a = np.array(a, dtype=np.float64)
    a.setflags(write=False)
    return a


class KalmanFilter(FilterBase):
    """Linear Kalman filter: a thin stateful wrapper of :func:`kf_predict`/:func:`kf_correct`.

    Model (the sheet's, with the measurement model corrected, see ERRATA):

    .. math::

        x_k = A x_{k-1} + B u_{k-1} + w_k, \\quad w_k \\sim N(0, Q); \\qquad
        z_k = H x_k + v_k, \\quad v_k \\sim N(0, R)

    Parameters
    ----------
    A : array_like, shape (..., n, n)
        State transition matrix (filterpy calls it ``F``).
    H : array_like, shape (..., m, n)
        Measurement matrix.
    Q : array_like, shape (..., n, n)
        Process noise covariance (symmetric positive semi-definite).
    R : array_like, shape (..., m, m)
        Measurement noise covariance (symmetric positive semi-definite).
    x0 : array_like, shape (..., n)
        Initial state estimate, a 1-D vector (not a column: an (n, 1) array raises a
        ``ValueError`` naming ``x0``). Leading axes make a batch of independent filters that
        are stepped together (all arrays broadcast).
    P0 : array_like, shape (..., n, n)
        Initial covariance (symmetric positive semi-definite).
    B : array_like, shape (..., n, p), optional
        Input matrix; then ``predict(u)`` takes a control input.
    record_history : bool
        Keep every step in ``history`` (default). False keeps it empty, for long runs of
        large batches (``run`` still returns all steps).

    Attributes
    ----------
    x : ndarray, shape (..., n)
        Current estimate.
    P : ndarray, shape (..., n, n)
        Its covariance.
    K : ndarray or None
        Gain of the last correction.
    history : list of FilterStep
        Every predict, correct and skipped correction, in order (empty with
        ``record_history=False``).

    Raises
    ------
    ValueError
        At construction, on any inconsistent shape, non-finite entry, or a Q, R or P0 that
        is not symmetric positive semi-definite (the message names the argument, the expected
        and the actual value), and for an ``x0`` given as a column (n, 1).

    Notes
    -----
    All inputs are validated once here; ``predict`` and ``correct`` then only check the
    shapes of ``u`` and ``z``, so a step costs little more than its matrix products. Models
    given for one step (``predict(u, A=, Q=, B=)``, ``correct(z, H=, R=)``) are validated at
    that call.

    Examples
    --------
    A constant-velocity track measured in position:

    >>> from robotik.estimation import KalmanFilter
    >>> dt = 1.0
    >>> kf = KalmanFilter(A=[[1, dt], [0, 1]], H=[[1, 0]], Q=0.01 * np.eye(2), R=[[1.0]],
    ...                   x0=[0.0, 0.0], P0=100 * np.eye(2))
    >>> for z in [1.1, 1.9, 3.2, 3.9, None, 6.1]:
    ...     _ = kf.predict()
    ...     _ = kf.correct(z)
    >>> kf.x.round(2)
    array([6.05, 1.  ])
    >>> [step.kind for step in kf.history[-4:]]
    ['predict', 'skip', 'predict', 'correct']
    """

    def __init__(
        self,
        A: ArrayLike,
        H: ArrayLike,
        Q: ArrayLike,
        R: ArrayLike,
        x0: ArrayLike,
        P0: ArrayLike,
        *,
        B: ArrayLike | None = None,
        record_history: bool = True,
    ) -> None:
        x = check_state(x0, "x0")
        check_not_column(x, "x0", A, "A")
        n = x.shape[-1]
        A_ = check_matrix(A, "A", n, n)
        H_ = check_matrix(H, "H", None, n)
        m = H_.shape[-2]
        Q_ = check_covariance(Q, "Q", n)
        R_ = check_covariance(R, "R", m)
        P = check_covariance(P0, "P0", n)
        B_ = None if B is None else check_matrix(B, "B", n, None)
        batch = (x.shape[:-1], P.shape[:-2], A_.shape[:-2], H_.shape[:-2], Q_.shape[:-2],
                 R_.shape[:-2]) + (() if B_ is None else (B_.shape[:-2],))
        try:
            shape = np.broadcast_shapes(*batch)
        except ValueError:
            raise ValueError(
                f"Expected A, H, Q, R, x0, P0 (and B) with broadcastable batch shapes, got "
                f"{', '.join(str(b) for b in batch)}"
            ) from None
        self._A, self._H, self._Q, self._R = (_frozen(M) for M in (A_, H_, Q_, R_))
        self._B = None if B_ is None else _frozen(B_)
        self._At, self._Ht = _frozen(tr(self._A)), _frozen(tr(self._H))
        # a batch of states with one A (one H): A P A^T (H P H^T) in the Kronecker form
        self._AA = sandwich_matrix(self._A) if shape else None
        self._HH = sandwich_matrix(self._H) if shape else None
        self._zshape = (*shape, m)
        self._joseph = JosephForm(self._H, self._R, shape)
        self._n, self._m = n, m
        self._x = np.broadcast_to(x, (*shape, n)).copy()
        self._P = np.broadcast_to(P, (*shape, n, n)).copy()
        self.K: FloatArray | None = None
        self.y: FloatArray | None = None
        self.S: FloatArray | None = None
        self.history: list[FilterStep] = new_history(record_history)

    # read-only model
    @property
    def A(self) -> FloatArray:
        """State transition matrix (read-only)."""
        return self._A

    @property
    def H(self) -> FloatArray:
        """Measurement matrix (read-only)."""
        return self._H

    @property
    def Q(self) -> FloatArray:
        """Process noise covariance (read-only)."""
        return self._Q

    @property
    def B(self) -> FloatArray | None:
        """Input matrix or None (read-only)."""
        return self._B

    def _Bu(self, u: ArrayLike | None, B: FloatArray | None = None) -> FloatArray | None:
        """``B u`` with the filter's B (or the checked ``B`` of this step), None without u."""
        if u is None:
            return None
        if B is None:
            B = self._B
            if B is None:
                raise ValueError("Expected no control input u: the filter was built without B "
                                 "and none was given for this step")
        p = B.shape[-1]
        # (check_state refuses bools and text, which numpy would read as numbers)
        u_ = u if type(u) is np.ndarray and u.dtype is _FLOAT64 else check_state(u, "u", p)
        if u_.ndim == 0 or u_.shape[-1] != p or not all_finite(u_):
            check_state(u_, "u", p)  # raises the standard message
        if u_.shape[:-1] != self._x.shape[:-1]:  # (a stack of u would grow x alone)
            check_batch(u_.shape, self._x.shape[:-1], "u")
        return mv(B, u_)

    def predict(
        self,
        u: ArrayLike | None = None,
        *,
        A: ArrayLike | None = None,
        Q: ArrayLike | None = None,
        B: ArrayLike | None = None,
    ) -> Prediction:
        """Predict one step (the sheet's Prädiktion), see :func:`kf_predict`.

        Parameters
        ----------
        u : array_like, shape (..., p), optional
            Control input :math:`u_{k-1}` (needs ``B``); omitted, the step has no input
            (u = 0, e.g. a time step without a command).
        A, Q, B : array_like, optional
            Models for this step only, shapes (..., n, n), (..., n, n) and (..., n, p): a
            time-varying step (a varying dt, a model linearised at each step). Validated as
            the constructor validates them (finite, Q symmetric positive semi-definite), and
            their leading axes must fit the filter's batch. The filter's own ``A``, ``Q`` and
            ``B`` stay unchanged (:meth:`run` takes a model for each step as ``As``, ``Qs``,
            ``Bs``). A ``B`` given here needs ``u``. The result equals :func:`kf_predict`
            with the same matrices.

        Returns
        -------
        Prediction
            The new ``(x, P)``, also stored in ``self.x``, ``self.P``.

        Raises
        ------
        ValueError
            On a ``u`` without ``B``, a ``B`` given without ``u``, or an ``A``, ``Q``, ``B``
            or ``u`` of the wrong shape (or batch), with non-finite entries, or a ``Q`` that
            is not symmetric positive semi-definite (the message names the argument, the
            expected and the actual value). The filter is left unchanged.

        Examples
        --------
        A cart pushed by a known acceleration u (B maps it into position and velocity):

        >>> from robotik.estimation import KalmanFilter
        >>> kf = KalmanFilter(A=[[1, 1], [0, 1]], H=[[1, 0]], Q=np.zeros((2, 2)), R=[[1.0]],
        ...                   x0=[0.0, 0.0], P0=np.eye(2), B=[[0.5], [1.0]])
        >>> x, P = kf.predict([2.0])
        >>> x, P
        (array([1., 2.]), array([[2., 1.],
               [1., 1.]]))

        Samples at irregular times: each step gets the A and Q of its own dt.

        >>> from robotik.estimation import white_noise_acceleration
        >>> kf = KalmanFilter(A=[[1, 0.1], [0, 1]], H=[[1, 0]],
        ...                   Q=white_noise_acceleration(0.1, 0.5, 2), R=[[0.01]],
        ...                   x0=[0.0, 1.0], P0=np.eye(2))
        >>> t = 0.0
        >>> for t_k, z in [(0.1, 0.11), (0.35, 0.34), (0.4, 0.41), (0.9, 0.92)]:
        ...     dt, t = t_k - t, t_k
        ...     _ = kf.predict(A=[[1, dt], [0, 1]], Q=white_noise_acceleration(dt, 0.5, 2))
        ...     _ = kf.correct([z])
        >>> kf.x.round(3)
        array([0.916, 1.023])
        >>> kf.A  # the filter's own model is unchanged
        array([[1. , 0.1],
               [0. , 1. ]])
        """
        if A is not None or Q is not None or B is not None:
            return self._predict_with(u, A, Q, B)
        Bu = None if u is None else self._Bu(u)
        x, P = predict_kernel(self._x, self._P, self._A, self._Q, Bu, self._At, self._AA)
        self._x, self._P = x, P
        # tuple.__new__ skips the NamedTuples' Python-level __new__ (hot path)
        self.history.append(_tuple_new(FilterStep, ("predict", x, P, None, None, None)))
        return _tuple_new(Prediction, (x, P))

    def _predict_with(
        self,
        u: ArrayLike | None,
        A: ArrayLike | None,
        Q: ArrayLike | None,
        B: ArrayLike | None,
    ) -> Prediction:
        """``predict`` with models for this step: checked as in the constructor, then the
        kernel run as :func:`kf_predict` runs it (so the results agree exactly)."""
        n, batch = self._n, self._x.shape[:-1]
        A_ = self._A if A is None else check_matrix(A, "A", n, n)
        Q_ = self._Q if Q is None else check_covariance(Q, "Q", n)
        B_ = self._B if B is None else check_matrix(B, "B", n, None)
        for name, M, given in (("A", A_, A), ("Q", Q_, Q), ("B", B_, B)):
            # (a stack would grow x alone, as in correct)
            if given is not None and M is not None and M.shape[:-2] != batch:
                check_batch(M.shape, batch, name, core=2)
        return self._predict_checked(u, A_, Q_, B_, B is not None)

    def _predict_checked(self, u: ArrayLike | None, A: FloatArray, Q: FloatArray,
                         B: FloatArray | None, b_given: bool) -> Prediction:
        """The prediction with models already checked (``_predict_with``, or ``run``, which
        checks each model once for all steps)."""
        Bu = self._Bu(u, B)
        if u is None and b_given:
            raise ValueError("Expected a control input u with the B of this step, got "
                             "u=None (omit B for a step without input)")
        x, P = predict_kernel(self._x, self._P, A, Q, Bu)
        self._x, self._P = x, P
        self.history.append(FilterStep("predict", x, P))
        return Prediction(x, P)

    def correct(
        self, z: ArrayLike | None, *, H: ArrayLike | None = None, R: ArrayLike | None = None
    ) -> Correction:
        """Correct with a measurement (the sheet's Korrektur), see :func:`kf_correct`.

        Parameters
        ----------
        z : array_like, shape (..., m), or None
            Measurement. ``None`` or all-NaN skips the correction explicitly (a dropped
            sensor sample): x and P stay, the step is recorded as ``"skip"``. NaN components
            are left out. A scalar is accepted when m = 1.
            Bools, text and None entries are refused (numpy would read them as 1, the number
            they spell and NaN).
        H, R : array_like, optional
            A different sensor for this correction only, shapes (..., m', n) and
            (..., m', m') (validated). Several sensors of one time step may be fused one after
            the other: with independent noises that equals one joint correction.

        Returns
        -------
        Correction
            ``(x, P, K, y, S)``.

        Examples
        --------
        >>> from robotik.estimation import KalmanFilter
        >>> kf = KalmanFilter([[1.0]], [[1.0]], [[0.0]], [[1.0]], x0=[0.0], P0=[[1.0]])
        >>> c = kf.correct([2.0])  # prior and measurement equally certain: halfway
        >>> c.x, c.K, c.y, c.S
        (array([1.]), array([[0.5]]), array([2.]), array([[2.]]))
        >>> kf.correct(None).x  # a dropped sample: nothing changes
        array([1.])
        """
        if H is not None or R is not None:
            H_ = self._H if H is None else check_matrix(H, "H", None, self._n)
            m = H_.shape[-2]
            R_ = self._R if R is None else check_covariance(R, "R", m)
            if R_.shape[-1] != m:
                raise ValueError(f"Expected R with shape (..., {m}, {m}) to match H, got "
                                 f"shape {R_.shape}")
            batch = self._x.shape[:-1]
            for name, M in (("H", H_), ("R", R_)):  # (a stack would grow x alone)
                if M.shape[:-2] != batch:
                    check_batch(M.shape, batch, name, core=2)
            return self._correct_checked(z, H_, R_)
        complete = self._complete_measurement(z)
        if complete is not None:  # the common case, kept lean: nothing is missing
            Hx = self._H.dot(self._x) if self._x.ndim == 1 else mv(self._H, self._x)
            result = innovation_update(self._x, self._P, complete - Hx,
                                       self._H, self._R, self._Ht, False, self._HH, self._joseph)
            self._x, self._P, self.K, self.y, self.S = result
            self.history.append(_tuple_new(FilterStep, ("correct", *result)))
            return result
        z_ = measurement_or_nan(z, self._m, self._x.shape[:-1])
        result = correct_kernel(self._x, self._P, z_, self._H, self._R, self._Ht, None,
                                self._HH, self._joseph)
        self._record_correction(result, z_)
        return result

    def _correct_checked(self, z: ArrayLike | None, H: FloatArray, R: FloatArray
                         ) -> Correction:
        """The correction with a sensor already checked (``correct(H=, R=)`` or ``run``)."""
        z_ = measurement_or_nan(z, H.shape[-2], self._x.shape[:-1])
        result = correct_kernel(self._x, self._P, z_, H, R)
        self._record_correction(result, z_)
        return result

    def _predict_step(self, u: Any, models: dict[str, FloatArray]) -> Prediction:
        """One prediction of :meth:`run` with this step's slices of the checked models."""
        A, Q, B = models.get("A"), models.get("Q"), models.get("B")
        return self._predict_checked(u, self._A if A is None else A,
                                     self._Q if Q is None else Q,
                                     self._B if B is None else B, B is not None)

    def _correct_step(self, z: ArrayLike | None, models: dict[str, FloatArray]
                      ) -> Correction:
        """One correction of :meth:`run` with this step's slices of the checked models."""
        H, R = models.get("H"), models.get("R")
        return self._correct_checked(z, self._H if H is None else H,
                                     self._R if R is None else R)

    def run(
        self,
        zs: ArrayLike | Sequence[ArrayLike | None],
        us: ArrayLike | Sequence[Any] | None = None,
        *,
        As: ArrayLike | None = None,
        Qs: ArrayLike | None = None,
        Bs: ArrayLike | None = None,
        Hs: ArrayLike | None = None,
        Rs: ArrayLike | None = None,
    ) -> FilterRun:
        """Filter a whole sequence: for each step, ``predict(u_k)`` then ``correct(z_k)``,
        optionally with models for each step.

        Parameters
        ----------
        zs : array_like, shape (T, ..., m), or a sequence with None entries
            Measurements; NaN or None entries are skipped corrections. A 1-D array of
            length T is accepted when m = 1.
        us : array_like, shape (T, ..., p), optional
            Control inputs; ``us[k]`` is applied in the prediction before ``zs[k]``.
        As, Qs, Bs : array_like, shapes (T, ..., n, n), (T, ..., n, n), (T, ..., n, p), optional
            The models of each prediction: step k runs ``predict(us[k], A=As[k], Q=Qs[k],
            B=Bs[k])`` (a varying dt, a model linearised along a path). ``Bs`` needs ``us``.
        Hs, Rs : array_like, shapes (T, ..., m, n), (T, ..., m, m), optional
            The sensor of each correction, ``correct(zs[k], H=Hs[k], R=Rs[k])``, with the
            filter's m rows. Each given model is checked before the first step (finite, Qs
            and Rs symmetric positive semi-definite, T steps, the filter's batch); the
            filter's own ``A``, ``Q``, ``B``, ``H``, ``R`` stay unchanged.

        Returns
        -------
        FilterRun
            Priors, posteriors, gains, innovations and skip flags, stacked over time (the
            filter's own ``x``, ``P`` and ``history`` advance as well). Equal to filterpy's
            ``batch_filter(zs, Fs=As, Qs=Qs, Hs=Hs, Rs=Rs, Bs=Bs, us=us)``; smooth it with
            ``rts_smoother(run, As=As)``.

        Raises
        ------
        ValueError
            On measurements, inputs or models of the wrong shape, length or batch, non-finite
            models, a ``Qs`` or ``Rs`` that is not symmetric positive semi-definite, or
            ``Bs`` without ``us`` (naming the argument, the expected and the actual value).

        Examples
        --------
        >>> from robotik.estimation import KalmanFilter
        >>> kf = KalmanFilter([[1.0]], [[1.0]], [[0.0]], [[1.0]], [0.0], [[1e6]])
        >>> run = kf.run([2.0, 4.0, 3.0])  # estimating a constant: the running mean
        >>> run.x[:, 0].round(4)
        array([2., 3., 3.])

        Samples at irregular times, each step with the A and Q of its own dt:

        >>> from robotik.estimation import white_noise_acceleration
        >>> t = np.array([0.1, 0.35, 0.4, 0.9])
        >>> dt = np.diff(t, prepend=0.0)
        >>> As = np.array([[[1.0, d], [0.0, 1.0]] for d in dt])
        >>> Qs = np.array([white_noise_acceleration(d, 0.5, 2) for d in dt])
        >>> kf = KalmanFilter(A=np.eye(2), H=[[1, 0]], Q=np.zeros((2, 2)), R=[[0.01]],
        ...                   x0=[0.0, 1.0], P0=np.eye(2))
        >>> kf.run([0.11, 0.34, 0.41, 0.92], As=As, Qs=Qs).x[-1].round(3)
        array([0.916, 1.023])
        """
        n, m, batch = self._n, self._m, self._x.shape[:-1]
        models: dict[str, FloatArray] = {}
        for name, given, rows, cols in (("A", As, n, n), ("Q", Qs, n, n), ("B", Bs, n, None),
                                        ("H", Hs, m, n), ("R", Rs, m, m)):
            if given is None:
                continue
            M = (check_covariance(given, f"{name}s", rows) if name in ("Q", "R")
                 else check_matrix(given, f"{name}s", rows, cols))
            if M.ndim < 3:
                raise ValueError(f"Expected {name}s with one {name} per step, shape (T, ..., "
                                 f"{rows}, {cols if cols is not None else 'p'}), got shape "
                                 f"{M.shape}")
            check_batch(M.shape[1:], batch, f"{name}s[k]", core=2)
            models[name] = M
        if "B" in models and us is None:
            raise ValueError("Expected us with Bs (the inputs that the B of each step maps), "
                             "got us=None")
        return self._run(zs, us, models)

    def _complete_measurement(self, z: ArrayLike | None) -> FloatArray | None:
        """``z`` as a float array if it is complete and finite with the filter's shape, else
        None (then :func:`measurement_or_nan` validates it and marks missing components)."""
        if not self._x.ndim == 1:
            if z is None:  # (a skipped correction)
                return None
            # (check_array refuses bools, also among numbers in a list, text and None entries)
            zf = z if type(z) is np.ndarray and z.dtype is _FLOAT64 else check_array(
                z, "z", finite=False)
            return zf if zf.shape == self._zshape and zf.size and all_finite(zf) else None
        values = single(z, self._zshape)
        if not values:  # (also m = 0: no measurement, recorded as a skip)
            return None
        if type(z) is np.ndarray:
            return z if z.dtype == np.float64 else np.array(values)
        # (single reads a 0-d bool array entry, [np.array(True), 1.0], as a number)
        return None if bool_entry(cast(list[Any], z)) is not None else np.array(values)


class SmoothedRun(NamedTuple):
    """Result of :func:`rts_smoother`: smoothed ``x`` (T, ..., n), ``P`` (T, ..., n, n) and
    the smoother gains ``G`` (T, ..., n, n) (the last one zero)."""

    x: FloatArray
    P: FloatArray
    G: FloatArray


def rts_smoother(run: FilterRun, A: ArrayLike | None = None, *,
                 As: ArrayLike | None = None) -> SmoothedRun:
    """Rauch-Tung-Striebel smoother for a finished run of a linear Kalman filter.

    Parameters
    ----------
    run : FilterRun
        The result of :meth:`KalmanFilter.run` (priors and posteriors of every step).
    A : array_like, shape (..., n, n)
        The state transition matrix used in the run.
    As : array_like, shape (T, ..., n, n)
        Instead of ``A``: the one of each step, as given to ``KalmanFilter.run(..., As=)``
        (``As[k]`` led to the prior of step k; the smoother uses ``As[k + 1]`` between steps
        k and k + 1, as the method ``rts_smoother(Xs, Ps, Fs)`` of filterpy's
        ``KalmanFilter`` does; filterpy's module-level ``rts_smoother`` uses ``Fs[k]``
        there, one step off from the lists its ``batch_filter`` takes).

    Returns
    -------
    SmoothedRun
        ``(x, P, G)``: smoothed means and covariances (each step conditioned on all
        measurements) and the smoother gains.

    Notes
    -----
    Backwards from the last step, with the filter's posteriors :math:`x_k, P_k` and the
    recorded priors :math:`x_{k+1}^-, P_{k+1}^-`:

    .. math::

        G_k = P_k A_{k+1}^T (P_{k+1}^-)^{-1}, \\quad
        x_k^s = x_k + G_k (x_{k+1}^s - x_{k+1}^-), \\quad
        P_k^s = P_k + G_k (P_{k+1}^s - P_{k+1}^-) G_k^T

    with :math:`G_k` obtained by a linear solve. Using the recorded priors makes the
    smoother correct with control inputs too; filterpy's ``rts_smoother`` recomputes the
    prior as :math:`A x_k` and so assumes ``B u = 0``.

    References
    ----------
    Rauch, Tung, Striebel (1965); Särkkä, *Bayesian Filtering and Smoothing*, sec. 8.2.

    Examples
    --------
    >>> from robotik.estimation import KalmanFilter, rts_smoother
    >>> kf = KalmanFilter([[1.0]], [[1.0]], [[0.0]], [[1.0]], [0.0], [[1e6]])
    >>> smooth = rts_smoother(kf.run([2.0, 4.0, 3.0]), kf.A)
    >>> smooth.x[:, 0].round(4)  # a constant: every step gets the mean of all three
    array([3., 3., 3.])
    """
    if not isinstance(run, FilterRun):
        raise ValueError(f"Expected run to be a FilterRun, got {type(run).__name__}")
    n, T = run.x.shape[-1], len(run)
    if A is not None and As is None:
        A_ = check_matrix(A, "A", n, n)[None]  # (the same A at every step)
    elif As is not None and A is None:
        A_ = check_matrix(As, "As", n, n)
        if A_.ndim < 3 or A_.shape[0] != T:
            raise ValueError(f"Expected As with one A per step of the run, shape ({T}, ..., "
                             f"{n}, {n}), got shape {A_.shape}")
    else:
        raise ValueError("Expected exactly one of A (one model) and As (one per step), got "
                         + ("neither" if A is None else "both"))
    xs = run.x.copy()
    Ps = run.P.copy()
    G = np.zeros_like(run.P)
    for k in range(len(run) - 2, -1, -1):
        # G_k^T = (P_{k+1}^-)^{-1} A P_k   (P^- symmetric)
        Ak = A_[min(k + 1, len(A_) - 1)]
        Gk = solve_spd(run.P_prior[k + 1], Ak @ run.P[k], _PRIOR_HINT).swapaxes(-1, -2)
        G[k] = Gk
        xs[k] = run.x[k] + mv(Gk, xs[k + 1] - run.x_prior[k + 1])
        Pk = run.P[k] + Gk @ (Ps[k + 1] - run.P_prior[k + 1]) @ Gk.swapaxes(-1, -2)
        Ps[k] = 0.5 * (Pk + Pk.swapaxes(-1, -2))
    return SmoothedRun(xs, Ps, G)
