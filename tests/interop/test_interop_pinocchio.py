"""to_pinocchio: kinematics and dynamics of the converted model against robotik and URDFs."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
from example_robot_data.robots_loader import ROBOTS, getModelPath

import robotik.interop
from robotik.kinematics import Chain
from robotik.models import irb1100, planar, puma560, scara, ur3, ur5, ur10
from robotik.robots import SerialRobot

RZ_PI = np.diag([-1.0, -1.0, 1.0, 1.0])


def urdf_model(name):
    """Pinocchio model of an example-robot-data URDF (without loading meshes)."""
    loader = ROBOTS[name]
    root = getModelPath(loader.path)
    return pin.buildModelFromUrdf(f"{root}/{loader.path}/{loader.urdf_subpath}/"
                                  f"{loader.urdf_filename}")
MODELS = [irb1100, ur5, ur3, ur10, puma560, scara, lambda: planar([0.4, 0.3])]


def random_robot(rng, n):
    placements = []
    for _ in range(n + 2):
        A = np.linalg.qr(rng.normal(size=(3, 3)))[0]
        A[:, 0] *= np.sign(np.linalg.det(A))
        P = np.eye(4)
        P[:3, :3], P[:3, 3] = A, rng.normal(size=3)
        placements.append(P)
    axes = rng.normal(size=(n, 3))
    axes[0] = [0, 1, 0]
    axes /= np.linalg.norm(axes, axis=1, keepdims=True)
    inertias = []
    for _ in range(n):
        B = rng.normal(size=(3, 3))
        inertias.append(B @ B.T + np.eye(3) * 0.1)  # positive definite
    chain = Chain(placements=placements[:n], axes=axes, prismatic=rng.random(n) < 0.4,
                  offsets=rng.normal(size=n), flange=placements[n], base=placements[n + 1],
                  tool=placements[0], masses=rng.uniform(0.5, 2, n),
                  coms=rng.normal(size=(n, 3)), inertias=inertias,
                  viscous=rng.uniform(0, 1, n), coulomb=rng.uniform(0, 1, n))
    return SerialRobot(chain=chain, name="random", lower=-np.ones(n), upper=np.ones(n))


def test_interop_init_needs_no_pinocchio():
    assert robotik.interop.__all__ == []


def _check_kinematics(robot, rng, count=20):
    from robotik.interop.pinocchio import to_pinocchio

    model, tcp = to_pinocchio(robot)
    data = model.createData()
    assert model.nq == robot.n_joints
    for q in rng.uniform(-2, 2, (count, robot.n_joints)):
        pin.framesForwardKinematics(model, data, q)
        F = robot.link_frames(q)
        for i in range(1, robot.n_joints + 1):
            np.testing.assert_allclose(data.oMi[i].homogeneous, F[i], atol=1e-12)
        np.testing.assert_allclose(data.oMf[tcp].homogeneous, F[-1], atol=1e-12)
        flange = data.oMf[model.getFrameId("flange")].homogeneous
        np.testing.assert_allclose(flange @ robot.tool, F[-1], atol=1e-12)
        np.testing.assert_allclose(data.oMf[model.getFrameId("base")].homogeneous, F[0],
                                   atol=1e-15)


@pytest.mark.parametrize("model", MODELS)
def test_models_kinematics(model, rng):
    _check_kinematics(model(), rng)


@pytest.mark.parametrize("n", [1, 3, 6])
def test_general_axes_prismatic_base_and_tool(n, rng):
    _check_kinematics(random_robot(rng, n), rng)


def test_limits_friction_and_inertias_are_copied(rng):
    from robotik.interop.pinocchio import to_pinocchio

    robot = random_robot(rng, 4)
    model, _ = to_pinocchio(robot)
    np.testing.assert_array_equal(model.lowerPositionLimit, robot.lower)
    np.testing.assert_array_equal(model.upperPositionLimit, robot.upper)
    np.testing.assert_array_equal(model.damping, robot.chain.viscous)
    np.testing.assert_array_equal(model.friction, robot.chain.coulomb)
    r = irb1100()
    m, _ = to_pinocchio(r)
    np.testing.assert_allclose(m.velocityLimit, r.velocity_limits)
    assert [m.names[i] for i in range(1, 7)] == list(r.joint_names)
    assert m.name == r.name
    arm = ur5()
    m5, _ = to_pinocchio(arm)
    np.testing.assert_array_equal(m5.effortLimit, arm.effort_limits)  # 150, 150, 150, 28, ...
    for i in range(4):
        Y = model.inertias[i + 1]
        assert Y.mass == robot.chain.masses[i]
        np.testing.assert_allclose(Y.lever, robot.chain.coms[i])
        np.testing.assert_allclose(Y.inertia, robot.chain.inertias[i], atol=1e-15)


def test_gravity_torque_by_hand_planar():
    # 2R planar arm, rods of 1 kg: with the arm along x and gravity -z, the base joint
    # axis z is vertical so gravity gives no torque; turn the base so the arm hangs in a
    # vertical plane: base = Rx(90 deg) makes the joint axes horizontal.
    from robotik.interop.pinocchio import to_pinocchio

    base = np.array([[1, 0, 0, 0], [0, 0, -1, 0], [0, 1, 0, 0], [0, 0, 0, 1.0]])
    robot = planar([1.0, 0.5], masses=[2.0, 1.0]).with_base(base)
    model, _ = to_pinocchio(robot)
    data = model.createData()
    tau = pin.rnea(model, data, np.zeros(2), np.zeros(2), np.zeros(2))
    g = 9.81
    # arm horizontal: tau1 = g (m1 l1/2 + m2 (l1 + l2/2)), tau2 = g m2 l2/2 (exact up to
    # rounding: the lever arms and masses are binary fractions)
    np.testing.assert_allclose(tau, [g * (2.0 * 0.5 + 1.0 * 1.25), g * 1.0 * 0.25],
                               rtol=1e-14)


@pytest.mark.parametrize(("factory", "name"), [(ur5, "ur5"), (ur3, "ur3_limited"),
                                               (ur10, "ur10")])
def test_ur_urdf_inertials_match_example_robot_data_dynamics(factory, name, rng):
    """ur5("urdf") etc. carry the URDF's inertials: dynamics match the URDF model's."""
    from robotik.interop.pinocchio import to_pinocchio

    urdf = urdf_model(name)
    urdf_data = urdf.createData()
    model, _ = to_pinocchio(factory("urdf").with_base(RZ_PI))
    data = model.createData()
    for _ in range(10):
        q, v, a = rng.uniform(-3, 3, (3, 6))
        tau_ref = pin.rnea(urdf, urdf_data, q, v, a)
        np.testing.assert_allclose(pin.rnea(model, data, q, v, a), tau_ref, atol=1e-8)
        # crba fills the upper triangle (at least)
        M_ref = np.triu(pin.crba(urdf, urdf_data, q))
        np.testing.assert_allclose(np.triu(pin.crba(model, data, q)), M_ref, atol=1e-8)


def test_published_ur5_differs_from_urdf_only_by_documented_inertials(rng):
    # the published set moves the centres of mass: same masses, other gravity torques
    from robotik.interop.pinocchio import to_pinocchio

    published, _ = to_pinocchio(ur5())
    urdf, _ = to_pinocchio(ur5("urdf"))
    q = rng.uniform(-3, 3, 6)
    z = np.zeros(6)
    g_pub = pin.rnea(published, published.createData(), q, z, z)
    g_urdf = pin.rnea(urdf, urdf.createData(), q, z, z)
    assert not np.allclose(g_pub, g_urdf, atol=1e-3)
    np.testing.assert_allclose(sum(published.inertias[i].mass for i in range(1, 7)),
                               3.7 + 8.393 + 2.33 + 1.219 + 1.219 + 0.1879)


@pytest.mark.parametrize("model", MODELS)
def test_gravity_torques_from_world_centres_of_mass(model, rng):
    """tau_j = -z_j . sum_{k >= j} (c_k - p_j) x m_k g, with c_k from link_frames."""
    from robotik.interop.pinocchio import to_pinocchio

    robot = model()
    pm, _ = to_pinocchio(robot)
    data = pm.createData()
    n = robot.n_joints
    g = np.array([0.0, 0.0, -9.81])
    for q in rng.uniform(-2, 2, (5, n)):
        F = robot.link_frames(q)
        coms = np.einsum("kij,kj->ki", F[1:n + 1, :3, :3], robot.chain.coms) + F[1:n + 1, :3, 3]
        forces = robot.chain.masses[:, None] * g
        tau = np.empty(n)
        for j in range(n):
            z = F[j + 1, :3, :3] @ robot.chain.axes[j]
            if robot.chain.prismatic[j]:
                tau[j] = -z @ forces[j:].sum(axis=0)
            else:
                tau[j] = -z @ np.cross(coms[j:] - F[j + 1, :3, 3], forces[j:]).sum(axis=0)
        np.testing.assert_allclose(pin.computeGeneralizedGravity(pm, data, q), tau, atol=1e-10)


def test_core_imports_need_neither_pinocchio_nor_sympy():
    import subprocess
    import sys

    code = ("import sys, robotik.robots, robotik.models, robotik.interop, robotik.symbolic\n"
            "import robotik.kinematics\n"
            "print(sorted(m for m in ('pinocchio', 'sympy') if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout
    assert out.strip() == "[]"


def test_pinocchio_module_all_resolves():
    import robotik.interop.pinocchio as rpin

    assert rpin.__all__ == ["to_pinocchio"]
    assert callable(rpin.to_pinocchio)
