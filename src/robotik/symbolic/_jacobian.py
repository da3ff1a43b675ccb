"""The geometric Jacobian of a serial chain and the factors of its determinant, in sympy."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

from robotik._validation import check_flag
from robotik.symbolic._forward import chain_of, joint_frames, joint_symbols, number

if TYPE_CHECKING:
    from robotik.kinematics import Chain
    from robotik.robots import SerialRobot

__all__ = ["JacobianDeterminant", "jacobian_determinant", "symbolic_jacobian"]


def _axes_and_origins(chain: Chain, frames: list[Any]) -> tuple[list[Any], list[Any]]:
    """Joint axes z_i and joint origins p_i in the world frame (sympy 3-vectors)."""
    import sympy as sp

    axes, origins = [], []
    for i, T in enumerate(frames):
        axis = sp.Matrix([number(float(a)) for a in chain.axes[i]])
        axes.append(T[:3, :3] * axis)
        origins.append(T[:3, 3])
    return axes, origins


def _relative_axes_and_origins(chain: Chain, q: tuple[Any, ...],
                               start: int) -> tuple[list[Any], list[Any]]:
    """Axes and origins of joints ``start..n-1`` in joint frame ``start`` (after its motion).

    Entries before ``start`` are None.
    """
    import sympy as sp

    from robotik.symbolic._forward import _matrix, _motion

    axes: list[Any] = [None] * chain.n_joints
    origins: list[Any] = [None] * chain.n_joints
    T = sp.eye(4)
    for i in range(start, chain.n_joints):
        if i > start:
            x = q[i] + number(float(chain.offsets[i]))
            T = T * _matrix(chain.placements[i]) * _motion(chain.axes[i],
                                                            bool(chain.prismatic[i]), x)
        axes[i] = T[:3, :3] * sp.Matrix([number(float(a)) for a in chain.axes[i]])
        origins[i] = T[:3, 3]
    return axes, origins


def _float_form(M: Any) -> Any:
    import sympy as sp

    return M.applyfunc(lambda e: e.xreplace({r: sp.Float(r) for r in e.atoms(sp.Rational)
                                             if r.q != 1}))


def symbolic_jacobian(robot: SerialRobot | Chain, *, simplify: bool = True,
                      frame: str = "world") -> Any:
    """The geometric Jacobian ``[J_v; J_w]`` of the TCP as a sympy 6 x n matrix.

    Parameters
    ----------
    robot : SerialRobot or Chain
        Any serial robot; its constants become exact sympy numbers as in
        :func:`symbolic_forward_kinematics`.
    simplify : bool
        Apply ``sympy.trigsimp`` to every entry (a 6R arm takes some seconds).
    frame : {"world", "tool"}
        ``"world"``: both halves in the world (base-aligned) frame; ``"tool"``: both in the
        TCP frame, :math:`\\operatorname{diag}(R^T, R^T) J_{world}`, as
        ``robot.jacobian(q, frame="tool")``.

    Returns
    -------
    J : sympy.Matrix, shape (6, n)
        Linear rows first, in the symbols ``joint_symbols(n)``: the same matrix as
        ``robot.jacobian(q, frame=frame)``.

    Raises
    ------
    TypeError
        If ``robot`` is neither a robot nor a Chain.
    ValueError
        If ``frame`` is neither ``"world"`` nor ``"tool"``, or ``simplify`` is not True or
        False.

    Notes
    -----
    Column i, with the joint axis :math:`z_i` and origin :math:`p_i` in the world frame and
    the TCP position :math:`p` (the sheet: :math:`\\hat\\omega_i^b` picks the column of the
    joint frame's rotation):

    .. math::

        J_i = \\begin{bmatrix} z_i \\times (p - p_i) \\\\ z_i \\end{bmatrix}
        \\text{ (revolute)}, \\qquad
        J_i = \\begin{bmatrix} z_i \\\\ 0 \\end{bmatrix} \\text{ (prismatic)},

    which equals the sheet's :math:`J_v = \\partial x / \\partial \\theta` for the linear part.

    Examples
    --------
    >>> from robotik.models import planar
    >>> J = symbolic_jacobian(planar([1.0, 1.0]))
    >>> J[:2, :]
    Matrix([
    [-sin(q1) - sin(q1 + q2), -sin(q1 + q2)],
    [ cos(q1) + cos(q1 + q2),  cos(q1 + q2)]])
    >>> J[5, :]
    Matrix([[1, 1]])

    In the tool frame the lever of joint 2 no longer turns with q1:

    >>> symbolic_jacobian(planar([1.0, 1.0]), frame="tool")[:2, :]
    Matrix([
    [    sin(q2), 0],
    [cos(q2) + 1, 1]])
    """
    import sympy as sp

    if frame not in ("world", "tool"):
        raise ValueError(f"Expected frame 'world' or 'tool', got {frame!r}")
    simplify = check_flag(simplify, "simplify")
    chain = chain_of(robot)
    q = joint_symbols(chain.n_joints)
    if frame == "tool":
        J = _tool_jacobian(chain, q)
    else:
        frames, T_tcp = joint_frames(chain, q)
        axes, origins = _axes_and_origins(chain, frames)
        p = T_tcp[:3, 3]
        columns = []
        for i, (z, o) in enumerate(zip(axes, origins, strict=True)):
            if chain.prismatic[i]:
                columns.append(sp.Matrix.vstack(z, sp.zeros(3, 1)))
            else:
                columns.append(sp.Matrix.vstack(z.cross(p - o), z))
        J = sp.Matrix.hstack(*columns)
    if simplify:
        J = J.applyfunc(sp.trigsimp)
    return _float_form(J)


def _tool_jacobian(chain: Chain, q: tuple[Any, ...]) -> Any:
    """The Jacobian in the TCP frame, column i from the pose ``T_Ji_TCP`` alone.

    ``T_Ji_TCP`` is the product of the placements and motions after joint i (base and the
    joints before i drop out), so the entries stay short for ``trigsimp``.
    """
    import sympy as sp

    from robotik.symbolic._forward import _matrix, _motion

    n = chain.n_joints
    columns: list[Any] = [None] * n
    T = _matrix(chain.flange @ chain.tool)  # T_Ji_TCP, from the last joint backwards
    for i in range(n - 1, -1, -1):
        Rt = T[:3, :3].T
        a = sp.Matrix([number(float(v)) for v in chain.axes[i]])
        if chain.prismatic[i]:
            columns[i] = sp.Matrix.vstack(Rt * a, sp.zeros(3, 1))
        else:
            columns[i] = sp.Matrix.vstack(Rt * a.cross(T[:3, 3]), Rt * a)
        x = q[i] + number(float(chain.offsets[i]))
        T = _matrix(chain.placements[i]) * _motion(chain.axes[i], bool(chain.prismatic[i]),
                                                   x) * T
    return sp.Matrix.hstack(*columns)


@dataclass(frozen=True)
class JacobianDeterminant:
    """``det J`` of a six-axis arm, as a product of named factors when it factorises.

    Attributes
    ----------
    factors : dict of str to sympy.Expr
        ``{"shoulder": ..., "elbow": ..., "wrist": ...}`` for an arm with parallel axes 2
        and 3 and a spherical wrist (empty when not factorised).
    determinant : sympy.Expr
        The product of the factors (or the full determinant when not factorised).
    """

    determinant: Any
    factors: dict[str, Any] = field(default_factory=dict)

    def latex(self) -> str:
        """``\\det J = ...`` as LaTeX (for a notebook's Markdown or ``IPython.display.Math``).

        Examples
        --------
        >>> import sympy as sp
        >>> q5 = sp.Symbol("q5")
        >>> JacobianDeterminant(sp.sin(q5), {"wrist": sp.sin(q5)}).latex()
        '\\\\det J = \\\\underbrace{\\\\sin{\\\\left(q_{5} \\\\right)}}_{\\\\text{wrist}}'
        """
        import sympy as sp

        if not self.factors:
            return "\\det J = " + str(sp.latex(self.determinant))
        parts = [f"\\underbrace{{{sp.latex(e)}}}_{{\\text{{{name}}}}}"
                 for name, e in self.factors.items()]
        return "\\det J = " + " \\cdot ".join(parts)


def jacobian_determinant(robot: SerialRobot | Chain, *, factor: bool = True,
                         simplify: bool = True) -> JacobianDeterminant:
    """The determinant of a six-axis arm's geometric Jacobian, factorised by singularity.

    Parameters
    ----------
    robot : SerialRobot or Chain
        A six-joint revolute arm (e.g. ``robotik.models.irb1100()``).
    factor : bool
        Split ``det J`` into its shoulder, elbow and wrist factors (needs parallel axes 2
        and 3 and a spherical wrist, the arms with an analytic IK); if False, the plain
        determinant of :func:`symbolic_jacobian` (slow for a 6R arm).
    simplify : bool
        ``sympy.trigsimp`` each factor.

    Returns
    -------
    JacobianDeterminant
        ``factors`` and their product ``determinant`` (the exact ``det J``).

    Raises
    ------
    ValueError
        If the robot does not have six revolute joints, or (``factor=True``) its axes 2 and
        3 are not parallel or axes 4, 5, 6 do not meet in one point, or ``factor`` or
        ``simplify`` is not True or False.

    Notes
    -----
    The determinant does not change when the Jacobian's reference point moves from the TCP
    to the wrist centre :math:`p_w` (a block-triangular factor of determinant 1). There the
    wrist columns have no linear part, so
    :math:`\\det J = \\det[J_{v,1..3}] \\cdot \\det[z_4\\, z_5\\, z_6]`, and with
    :math:`z_2 \\parallel z_3`,
    :math:`(z_2 \\times a) \\times (z_2 \\times b) = z_2\\,(z_2 \\cdot (a \\times b))` splits
    the first determinant once more (:math:`z_3 = \\pm z_2`; writing :math:`z_3` in the
    elbow factor keeps the sign right for antiparallel axes):

    .. math::

        \\det J = \\underbrace{z_2 \\cdot (z_1 \\times (p_w - p_1))}_{\\text{shoulder}}
        \\cdot \\underbrace{z_3 \\cdot ((p_3 - p_2) \\times (p_w - p_3))}_{\\text{elbow}}
        \\cdot \\underbrace{\\det[z_4\\; z_5\\; z_6]}_{\\text{wrist}} .

    The shoulder factor vanishes when the wrist centre is on axis 1, the elbow factor when
    joint 2, joint 3 and the wrist centre are in line (Strecklage), the wrist factor when
    axes 4 and 6 are aligned (:math:`\\sin q_5 = 0`, Handwurzelsingularität).

    Examples
    --------
    >>> from robotik.models import irb1100
    >>> d = jacobian_determinant(irb1100())
    >>> sorted(d.factors)
    ['elbow', 'shoulder', 'wrist']
    >>> d.factors["wrist"]
    -sin(q5)
    """
    import sympy as sp

    factor, simplify = check_flag(factor, "factor"), check_flag(simplify, "simplify")
    chain = chain_of(robot)
    if chain.n_joints != 6 or np.any(chain.prismatic):
        raise ValueError(f"Expected a robot with six revolute joints, got "
                         f"{chain.n_joints} joints (prismatic: {chain.prismatic.tolist()})")
    if not factor:
        return JacobianDeterminant(symbolic_jacobian(chain, simplify=simplify).det())
    q = joint_symbols(6)
    # triple products do not change under a common rotation: write the arm's vectors in
    # joint frame 1 and the wrist's in joint frame 4, so q1 (and the base) drop out of the
    # first two factors and q1..q4 out of the third before anything is simplified
    z, p = _relative_axes_and_origins(chain, q, 0)
    zw, _ = _relative_axes_and_origins(chain, q, 3)
    pw = p[4]
    _check_shape(z, p, q)
    factors = {"shoulder": z[1].dot(z[0].cross(pw - p[0])),
               "elbow": z[2].dot((p[2] - p[1]).cross(pw - p[2])),  # z3 = -z2 flips it
               "wrist": sp.Matrix.hstack(zw[3], zw[4], zw[5]).det()}
    if simplify:
        factors = {k: sp.trigsimp(sp.expand(v)) for k, v in factors.items()}
    factors = {k: _float_form(sp.Matrix([v]))[0] for k, v in factors.items()}
    return JacobianDeterminant(sp.Mul(*factors.values()), factors)


def _check_shape(z: list[Any], p: list[Any], q: tuple[Any, ...]) -> None:
    """Axes 2, 3 parallel and axes 4, 5, 6 through the wrist centre, at random joints."""
    rng = np.random.default_rng(0)
    for _ in range(3):
        subs = dict(zip(q, rng.uniform(-3.0, 3.0, 6).tolist(), strict=True))

        def num(v: Any, subs: dict[Any, float] = subs) -> np.ndarray:
            return np.array([float(e) for e in v.subs(subs)])

        if np.linalg.norm(np.cross(num(z[1]), num(z[2]))) > 1e-9:
            raise ValueError("factor=True needs parallel axes 2 and 3 (an OPW-shaped arm); "
                             "use factor=False for the plain determinant")
        pw = num(p[4])
        for k in (3, 5):
            if np.linalg.norm(np.cross(num(z[k]), pw - num(p[k]))) > 1e-9:
                raise ValueError("factor=True needs a spherical wrist: axes 4, 5 and 6 must "
                                 "meet in one point; use factor=False")
