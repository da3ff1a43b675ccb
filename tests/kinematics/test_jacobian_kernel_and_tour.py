"""The generated Jacobian kernel (source, caching, edge cases) and the "jacobians" tour chapter."""

from __future__ import annotations

import io
import math
from pathlib import Path

import numpy as np
import pytest

from robotik.kinematics import Chain, jacobian, kernel_source
from robotik.models import irb1100, scara, ur5
from robotik.tour import run_tour


def test_kernel_source_folds_constants_and_is_cached() -> None:
    chain = ur5().chain
    source = kernel_source(chain, "world", None)
    assert source.startswith("def jacobian(q, sin, cos):")
    assert "0.425" in source and "cos(" in source
    assert " * 0.0" not in source and " * 1.0 " not in source  # folded away
    kernels = chain.kernels  # generated once per chain, kept on it
    assert kernels.jacobian("world", None) is kernels.jacobian("world", None)
    assert kernels.jacobian("tool", None) is not kernels.jacobian("world", None)


def test_kernel_runs_on_floats_and_columns() -> None:
    chain = scara().chain
    kernel = chain.kernels.jacobian("tool", 3)
    q = [0.3, -0.2, 0.1, 0.5]
    single = np.array(kernel(q, math.sin, math.cos)).reshape(6, 3)
    cols = [np.full(4, v) for v in q]
    batch = np.array([np.broadcast_to(e, (4,)) for e in kernel(cols, np.sin, np.cos)])
    np.testing.assert_allclose(batch.T.reshape(4, 6, 3), np.broadcast_to(single, (4, 6, 3)),
                               atol=1e-15)
    np.testing.assert_allclose(jacobian(chain, q, frame="tool", link=3)[:, :3], single,
                               atol=1e-15)


def test_int_and_list_inputs_take_the_checked_path() -> None:
    robot = irb1100()
    J = jacobian(robot, [0, 0, 0, 0, 1, 0])
    np.testing.assert_allclose(J, jacobian(robot, np.array([0.0, 0, 0, 0, 1, 0])), atol=0)
    assert J.shape == (6, 6) and not np.signbit(J[J == 0]).any()


def test_one_joint_chain_with_unaligned_axis() -> None:
    axis = np.array([1.0, 2.0, 2.0]) / 3.0
    T = np.eye(4)
    T[:3, 3] = [0.0, 0.0, 0.5]
    chain = Chain(placements=[np.eye(4)], axes=[axis], prismatic=[False], flange=T)
    J = jacobian(chain, [0.4])
    np.testing.assert_allclose(J[3:, 0], axis, atol=1e-15)
    tip = np.array([0.0, 0.0, 0.5])
    # the tip rotates about the axis through the origin: v = axis x p(q)
    from robotik.kinematics import chain_frames

    p = chain_frames(chain, [0.4])[-1, :3, 3]
    np.testing.assert_allclose(J[:3, 0], np.cross(axis, p), atol=1e-15)
    assert np.linalg.norm(p) == pytest.approx(np.linalg.norm(tip), abs=1e-15)


def test_tour_chapter_prints_the_singularity_check(tmp_path: Path) -> None:
    out = io.StringIO()
    ctx = run_tour(out, chapters=["jacobians"], plots_dir=tmp_path)
    text = out.getvalue()
    assert "columns of J_w = joint axes z_i in the base frame: True" in text
    assert "elbow" in text and "wrist" in text
    assert "peak: exact" in text
    assert [p.name for p in ctx.saved] == ["jacobians_stretched.png"]
    assert (tmp_path / "jacobians_stretched.png").stat().st_size > 10_000



def test_single_use_values_are_written_inline_with_the_same_results(rng) -> None:
    """compile_kernel writes a variable used once into the expression that uses it: the same
    operations in the same order, so floats and columns give the step-by-step results."""
    from robotik._columns import Emitter, compile_kernel

    em = Emitter()
    x = [em.new(f"x[{i}]") for i in range(3)]
    a = em.new(f"{x[0]} * {x[1]}")      # used once
    b = em.new(f"{a} + {x[2]}")         # used twice
    c = em.new(f"sin({b}) - {b}")       # used once, by the result
    kernel = compile_kernel("k", ("x", "sin"), em.lines, [c, f"-{b}"])
    assert f"{a} =" not in kernel.source and f"{c} =" not in kernel.source
    assert f"{b} = (x[0] * x[1]) + x[2]" in kernel.source
    x0, x1, x2 = rng.uniform(-2, 2, 3).tolist()
    b_ref = x0 * x1 + x2
    assert kernel([x0, x1, x2], math.sin) == (math.sin(b_ref) - b_ref, -b_ref)
    cols = [rng.uniform(-2, 2, 5) for _ in range(3)]
    b_col = cols[0] * cols[1] + cols[2]
    out = kernel(cols, np.sin)
    np.testing.assert_array_equal(out[0], np.sin(b_col) - b_col)
    np.testing.assert_array_equal(out[1], -b_col)


def test_a_long_chain_of_single_use_values_still_compiles() -> None:
    """Inlining stops at a fixed depth, far below the parser's limit on nested parentheses."""
    from robotik._columns import _INLINE_DEPTH, Emitter, compile_kernel

    em = Emitter()
    v = em.new("x[0]")
    for _ in range(2000):
        v = em.new(f"{v} * 1.0001 + 0.5")
    kernel = compile_kernel("chain", ("x",), em.lines, [v])
    expected = 0.25
    for _ in range(2000):
        expected = expected * 1.0001 + 0.5
    assert kernel([0.25]) == (expected,)
    # (the return line adds its own tuple parenthesis)
    assert max(line.count("(") for line in kernel.source.splitlines()[1:]) <= _INLINE_DEPTH + 1
    assert kernel.source.count("\n") < 2000 // _INLINE_DEPTH + 5


def test_generated_kernels_equal_the_step_by_step_code_bit_for_bit(rng, monkeypatch) -> None:
    """Real kernels (the UR5's Jacobian and its traced forward dynamics) give exactly the
    results of the same lines without inlining, on floats and on columns."""
    import robotik._columns as columns
    from robotik.dynamics import forward_dynamics

    inlined = ur5().chain
    monkeypatch.setattr(columns, "_INLINE_DEPTH", 0)  # nothing is inlined
    plain = ur5().chain
    J_plain = plain.kernels.jacobian("world", None)
    q, qd, tau = rng.uniform(-2, 2, (3, 6))
    fd_plain = forward_dynamics(plain, q, qd, tau)
    monkeypatch.undo()
    J_inlined = inlined.kernels.jacobian("world", None)
    assert J_inlined.source.count("\n") < J_plain.source.count("\n")
    ql = q.tolist()
    assert J_inlined(ql, math.sin, math.cos) == J_plain(ql, math.sin, math.cos)
    cols = [rng.uniform(-3, 3, 7) for _ in range(6)]
    for a, b in zip(J_inlined(cols, np.sin, np.cos), J_plain(cols, np.sin, np.cos),
                    strict=True):
        np.testing.assert_array_equal(a, b)
    np.testing.assert_array_equal(forward_dynamics(inlined, q, qd, tau), fd_plain)
