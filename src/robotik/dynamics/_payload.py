"""New models with a payload at the TCP or other friction coefficients."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from robotik._validation import check_array, check_scalar, check_vector
from robotik.kinematics import Chain, ChainLike, as_chain

__all__ = ["combine_inertias", "with_friction", "with_payload"]

FloatArray = NDArray[np.float64]


def combine_inertias(m1: float, c1: ArrayLike, I1: ArrayLike, m2: float, c2: ArrayLike,
                     I2: ArrayLike) -> tuple[float, FloatArray, FloatArray]:
    """Mass, centre of mass and inertia (about the new COM) of two rigidly joined bodies.

    Parameters
    ----------
    m1, m2 : float
        Masses (kg), >= 0.
    c1, c2 : array_like, shape (3,)
        Centres of mass (m), in one common frame.
    I1, I2 : array_like, shape (3, 3)
        Inertias about the own centre of mass (kg m^2), axes of the common frame.

    Returns
    -------
    m : float
        Total mass.
    c : ndarray, shape (3,)
        Common centre of mass (the origin if both masses are zero).
    I : ndarray, shape (3, 3)
        Inertia about ``c``.

    Raises
    ------
    ValueError
        On a negative mass, NaN or inf, a bad shape, or an inertia that is not symmetric or
        not positive semi-definite (naming the argument; the tolerances of
        :func:`~robotik.kinematics.check_inertials`). An asymmetric inertia is refused, not
        averaged with its transpose.

    Notes
    -----
    Parallel-axis theorem: ``I = sum_k I_k + m_k (|d_k|^2 E - d_k d_k^T)`` with
    ``d_k = c_k - c``. As for a link, the triangle inequality of the principal moments is
    not enforced (see :func:`~robotik.kinematics.check_inertials`).

    Examples
    --------
    Two 1 kg point masses 2 m apart: 2 kg at the middle, 2 kg m^2 about y and z.

    >>> import numpy as np
    >>> m, c, I = combine_inertias(1.0, np.zeros(3), np.zeros((3, 3)),
    ...                            1.0, np.array([2.0, 0, 0]), np.zeros((3, 3)))
    >>> m, c.tolist(), np.diag(I).tolist()
    (2.0, [1.0, 0.0, 0.0], [0.0, 2.0, 2.0])
    """
    m1, m2 = check_scalar(m1, "m1", nonnegative=True), check_scalar(m2, "m2", nonnegative=True)
    c1, c2 = check_vector(c1, "c1", 3), check_vector(c2, "c2", 3)
    I1 = _check_body(m1, check_array(I1, "I1", (3, 3), batch=False), "I1")
    I2 = _check_body(m2, check_array(I2, "I2", (3, 3), batch=False), "I2")
    return _combine(m1, c1, I1, m2, c2, I2)


def _check_body(mass: float, inertia: FloatArray, label: str) -> FloatArray:
    """``inertia`` if a body of this mass and inertia passes the checks of a link's (a
    one-link chain is built for it), else ValueError naming ``label``."""
    try:
        Chain(placements=np.eye(4)[None], axes=np.array([[0.0, 0.0, 1.0]]),
              prismatic=np.array([False]), masses=np.array([mass]), coms=np.zeros((1, 3)),
              inertias=inertia[None])
    except ValueError as exc:
        raise ValueError(str(exc).replace("link 1", label)) from None
    return inertia


def _combine(m1: float, c1: FloatArray, I1: FloatArray, m2: float, c2: FloatArray,
             I2: FloatArray) -> tuple[float, FloatArray, FloatArray]:
    """:func:`combine_inertias` on checked inputs."""
    m = m1 + m2
    if m == 0.0:
        return 0.0, np.zeros(3), I1 + I2
    c = (m1 * c1 + m2 * c2) / m
    out = I1 + I2
    for mk, ck in ((m1, c1), (m2, c2)):
        d = ck - c
        out += mk * (float(d @ d) * np.eye(3) - np.outer(d, d))
    return m, c, 0.5 * (out + out.T)


def with_payload(chain: ChainLike, mass: float, com: ArrayLike = (0.0, 0.0, 0.0),
                 inertia: ArrayLike | None = None) -> Chain:
    """A chain with a payload rigidly attached at the TCP (merged into the last link).

    Parameters
    ----------
    chain : Chain or SerialRobot
        The model.
    mass : float
        Payload mass (kg), >= 0.
    com : array_like, shape (3,)
        Payload centre of mass in the TCP frame (m).
    inertia : array_like, shape (3, 3), optional
        Payload inertia about its centre of mass, in TCP-frame axes (kg m^2); default zero
        (a point mass).

    Returns
    -------
    Chain
        The same chain with the last link's mass, centre of mass and inertia replaced by the
        combination (parallel-axis theorem); the original is unchanged.

    Raises
    ------
    ValueError
        On a negative mass, NaN or inf, a bad shape, an inertia that is not symmetric or
        not positive semi-definite (the checks of a link's, so as for a link the triangle
        inequality of the principal moments is not enforced), or a chain without joints.

    Notes
    -----
    With ``T_Jn_TCP = flange @ tool`` (rotation R, origin t) the payload's centre of mass in
    the last joint frame is ``c_p = R com + t`` and its inertia ``R I_p R^T``; then

    .. math::

        m = m_n + m_p, \\quad c = \\frac{m_n c_n + m_p c_p}{m}, \\quad
        I = \\sum_k R_k I_k R_k^T + m_k (\\lVert d_k\\rVert^2 E - d_k d_k^T), \\; d_k = c_k - c.

    The payload becomes part of the last link: it stays where it was attached when the tool
    is changed afterwards (``with_payload(...)`` then ``with_tool(T2)`` keeps it at the old
    TCP). Attach it after setting the tool, and start again from the robot without payload
    to remove it.

    Examples
    --------
    >>> import numpy as np
    >>> from robotik.models import irb1100
    >>> robot = irb1100()
    >>> loaded = with_payload(robot, 4.0, [0, 0, 0.05])
    >>> float(loaded.masses[-1] - robot.chain.masses[-1])
    4.0
    """
    original = as_chain(chain)
    m_p = check_scalar(mass, "mass", nonnegative=True)
    c_p = check_vector(com, "com", 3)
    I_p = np.zeros((3, 3)) if inertia is None else check_array(inertia, "inertia", (3, 3),
                                                                 batch=False)
    _check_body(m_p, I_p, "the payload")  # the payload's inertial passes a link's checks
    n = original.n_joints
    if n == 0:  # (masses[-1] would raise an IndexError)
        raise ValueError("Expected a chain with at least one joint: the payload is merged "
                         "into the last link, and a chain without joints has none")
    T = original.flange @ original.tool
    R = T[:3, :3]
    m, c, I = _combine(float(original.masses[-1]), original.coms[-1], original.inertias[-1],
                       m_p, R @ c_p + T[:3, 3], R @ I_p @ R.T)
    masses = np.array(original.masses)
    coms = np.array(original.coms)
    inertias = np.array(original.inertias)
    masses[n - 1], coms[n - 1], inertias[n - 1] = m, c, I
    return original.replace(masses=masses, coms=coms, inertias=inertias)


def with_friction(chain: ChainLike, viscous: ArrayLike, coulomb: ArrayLike) -> Chain:
    """A chain with other joint friction coefficients.

    Parameters
    ----------
    chain : Chain or SerialRobot
        The model.
    viscous, coulomb : array_like, shape (n,) or scalar
        Viscous (N m s/rad) and Coulomb (N m) coefficients per joint, >= 0.

    Returns
    -------
    Chain
        The new chain (the original is unchanged).

    Raises
    ------
    ValueError
        On a bad shape, NaN or a negative coefficient (naming the joint).

    Examples
    --------
    >>> from robotik.models import irb1100
    >>> with_friction(irb1100(), 0.0, [1, 1, 1, 0.5, 0.5, 0.5]).coulomb.tolist()
    [1.0, 1.0, 1.0, 0.5, 0.5, 0.5]
    """
    original = as_chain(chain)
    n = original.n_joints
    values = {}
    for name, value in (("viscous", viscous), ("coulomb", coulomb)):
        arr = check_array(value, name, (), what="friction coefficients")
        if arr.ndim == 0:
            arr = np.full(n, float(arr))
        if arr.shape != (n,):
            raise ValueError(f"Expected {name} with shape ({n},), got shape {arr.shape}")
        values[name] = arr
    # the new chain checks the coefficients (naming the joint)
    return original.replace(viscous=values["viscous"], coulomb=values["coulomb"])
