"""Filter consistency: normalized estimation and innovation errors with chi-square bounds."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from robotik._validation import check_array, check_scalar

from ._checks import check_covariance

__all__ = ["consistency_bounds", "nees", "nis"]

FloatArray = NDArray[np.float64]


def _normalized_square(e: FloatArray, C: FloatArray, name: str) -> FloatArray:
    try:
        np.broadcast_shapes(e.shape[:-1], C.shape[:-2])
    except ValueError:
        raise ValueError(f"Expected {name} with a batch shape broadcastable to the errors' "
                         f"{e.shape[:-1]}, got shape {C.shape}") from None
    # e^T C^-1 e = |L^-1 e|^2 with C = L L^T: never negative. (A solve of C itself gave a
    # negative value for a C that check_covariance lets pass as semi-definite to rounding,
    # e.g. -1e11 for diag(1, -1e-11) and e = (0, 1).)
    try:
        L = np.linalg.cholesky(C)
    except np.linalg.LinAlgError:
        low = float(np.min(np.linalg.eigvalsh(C)))
        raise ValueError(f"Expected {name} positive definite, got a singular or indefinite "
                         f"matrix (smallest eigenvalue {low:.3g})") from None
    shape = np.broadcast_shapes(e.shape[:-1], C.shape[:-2])
    L = np.broadcast_to(L, (*shape, *C.shape[-2:]))
    w = np.linalg.solve(L, np.broadcast_to(e, (*shape, e.shape[-1]))[..., None])[..., 0]
    result: FloatArray = np.sum(w * w, axis=-1)
    return result


def nees(x_true: ArrayLike, x_est: ArrayLike, P: ArrayLike) -> FloatArray:
    """Normalized estimation error squared.

    Parameters
    ----------
    x_true : array_like, shape (..., n)
        True states (from a simulation).
    x_est : array_like, shape (..., n)
        Estimates.
    P : array_like, shape (..., n, n)
        The filter's covariances of the estimates (positive definite).

    Returns
    -------
    eps : ndarray, shape (...)
        :math:`e^T P^{-1} e` with :math:`e = x - \\hat{x}` (P is solved, not inverted). For a
        consistent filter it is chi-square distributed with n degrees of freedom, mean n.

    Raises
    ------
    ValueError
        On mismatched shapes, non-finite entries, or a P that is not symmetric positive
        definite (the message names it; also a P semi-definite or indefinite only by
        rounding, whose NEES would be meaningless, even negative).

    Notes
    -----
    .. math::

        \\epsilon_k = (x_k - \\hat{x}_k)^T P_k^{-1} (x_k - \\hat{x}_k)

    Angle components must be wrapped by the caller before (compute the error, wrap it, pass
    ``x_true = error`` and ``x_est = 0``).

    References
    ----------
    Bar-Shalom, Li, Kirubarajan, *Estimation with Applications to Tracking and Navigation*,
    sec. 5.4.2.

    Examples
    --------
    >>> from robotik.estimation import nees
    >>> float(nees([1.0, 2.0], [0.0, 0.0], np.diag([1.0, 4.0])))
    2.0
    """
    xt = check_array(x_true, "x_true", (None,))
    n = xt.shape[-1]
    xe = check_array(x_est, "x_est", (n,))
    P_ = check_covariance(P, "P", n)
    return _normalized_square(xt - xe, P_, "P")


def nis(innovations: ArrayLike, S: ArrayLike) -> FloatArray:
    """Normalized innovation squared.

    Parameters
    ----------
    innovations : array_like, shape (..., m)
        Innovations :math:`y = z - H \\hat{x}^-` (``FilterRun.y``); rows with NaN give NaN.
    S : array_like, shape (..., m, m)
        Innovation covariances (``FilterRun.S``).

    Returns
    -------
    eps : ndarray, shape (...)
        :math:`y^T S^{-1} y`, chi-square with m degrees of freedom for a consistent filter.
        Unlike NEES it needs no ground truth, so it works on real data too.

    Raises
    ------
    ValueError
        On mismatched shapes, inf in the innovations, or an S that is not finite, symmetric
        and positive definite.

    Notes
    -----
    .. math::

        \\epsilon_{\\nu,k} = y_k^T S_k^{-1} y_k

    References
    ----------
    Bar-Shalom, Li, Kirubarajan, *Estimation with Applications to Tracking and Navigation*,
    sec. 5.4.2.

    Examples
    --------
    >>> from robotik.estimation import nis
    >>> nis([[2.0], [1.0]], [[[4.0]], [[1.0]]])
    array([1., 1.])
    """
    y = check_array(innovations, "innovations", (None,), finite=False)
    m = y.shape[-1]
    S_ = check_covariance(S, "S", m)
    if np.any(np.isinf(y)):
        raise ValueError("Expected innovations with finite entries or NaN, got inf")
    return _normalized_square(y, S_, "S")


def consistency_bounds(dim: int, runs: int = 1, confidence: float = 0.95) -> tuple[float, float]:
    """Two-sided chi-square acceptance interval of an averaged NEES or NIS.

    Parameters
    ----------
    dim : int
        Degrees of freedom of one value: n for NEES, m for NIS.
    runs : int
        Number of independent values averaged (Monte Carlo runs at one time step, or runs
        times steps for a time average).
    confidence : float
        Probability mass inside the interval, in (0, 1).

    Returns
    -------
    (low, high) : tuple of float
        The average of ``runs`` values of a consistent filter lies inside with probability
        ``confidence``.

    Raises
    ------
    ValueError
        If ``dim`` or ``runs`` is not a positive integer or ``confidence`` is outside (0, 1).

    Notes
    -----
    The sum of N independent chi-square(n) values is chi-square(N n), so

    .. math::

        \\bar\\epsilon \\in \\left[\\frac{\\chi^2_{Nn}((1-c)/2)}{N},\\
        \\frac{\\chi^2_{Nn}((1+c)/2)}{N}\\right]

    References
    ----------
    Bar-Shalom, Li, Kirubarajan, *Estimation with Applications to Tracking and Navigation*,
    sec. 5.4.2.

    Examples
    --------
    >>> from robotik.estimation import consistency_bounds
    >>> low, high = consistency_bounds(dim=2, runs=50)
    >>> round(low, 3), round(high, 3)
    (1.484, 2.591)
    """
    for name, value in (("dim", dim), ("runs", runs)):
        if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < 1:
            raise ValueError(f"Expected {name} to be a positive integer, got {value!r}")
    c = check_scalar(confidence, "confidence")
    if not 0.0 < c < 1.0:
        raise ValueError(f"Expected confidence in (0, 1), got {c}")
    from scipy import stats  # imported on use: it is slow to import

    dof = int(dim) * int(runs)
    low, high = stats.chi2.ppf([(1.0 - c) / 2.0, (1.0 + c) / 2.0], dof) / int(runs)
    return float(low), float(high)
