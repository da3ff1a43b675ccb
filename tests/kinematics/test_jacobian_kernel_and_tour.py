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
