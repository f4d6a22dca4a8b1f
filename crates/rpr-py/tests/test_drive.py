"""The joints' drive terms (the robot file's `armature` and `friction`): the properties read
the file back, and each dynamics call is the rigid robot's (the same file without the drive
fields) plus exactly the terms rpr_dyn::drive tabulates, computed here independently:

    rnea = rigid rnea + Ia qdd + b qd + fc sign(qd)     crba = rigid crba + diag(Ia)
    coriolis, gravity = the rigid robot's               forward_dynamics inverts rnea

on the report's arm (planar, a prismatic joint) and the UR5 (spatial), singly and batched."""

import numpy as np
import pytest

import rpr
from conftest import CONFIGS, random_states

# Per joint (armature Ia, viscous b, Coulomb fc): kg m^2 or kg, N m s/rad or N s/m, N m or N.
DRIVES = {
    "rpr.toml": [(0.12, 0.8, 1.5), (0.3, 2.0, 4.0), (0.05, 0.1, 0.25)],
    "ur5.toml": [(0.4, 1.2, 3.0), (0.0, 0.9, 2.5), (0.25, 0.0, 1.75), (0.06, 0.3, 0.0), (0.05, 0.2, 0.4),
                 (0.03, 0.15, 0.35)],
}


def with_drives(text, drives):
    """The robot file `text` with `armature` and `friction` added to each [[joint]] table."""
    parts = text.split("[[joint]]\n")
    assert len(parts) == len(drives) + 1, "one [[joint]] header per joint"
    out = parts[0]
    for (ia, b, fc), rest in zip(drives, parts[1:]):
        out += f"[[joint]]\narmature = {ia!r}\nfriction = {{ viscous = {b!r}, coulomb = {fc!r} }}\n" + rest
    return out


@pytest.fixture(params=sorted(DRIVES), scope="module")
def pair(request, tmp_path_factory):
    """(robot with drive terms, the same robot without them, Ia, b, fc)."""
    file = request.param
    text = (CONFIGS / file).read_text()
    path = tmp_path_factory.mktemp("drive") / file
    path.write_text(with_drives(text, DRIVES[file]))
    ia, b, fc = (np.array(c) for c in zip(*DRIVES[file]))
    return rpr.Robot.from_toml(path), rpr.Robot.from_toml(CONFIGS / file), ia, b, fc


def states_with_zeros(robot, count, seed):
    """Random states whose qd has exact zeros (+0 and -0) in about a third of its entries,
    and one state (row 1) entirely at rest."""
    q, qd, qdd = random_states(robot, count, seed)
    mask = np.random.default_rng(seed + 100).integers(0, 6, size=qd.shape)
    qd = np.where(mask == 0, 0.0, np.where(mask == 1, -0.0, qd))
    qd[1] = 0.0
    return q, qd, qdd


def friction(b, fc, qd):
    """b qd + fc sign(qd), sign(0) = 0 (numpy's sign(-0.0) is -0.0, which is 0 too)."""
    return b * qd + fc * np.sign(qd)


def test_properties_read_the_file(pair):
    robot, rigid, ia, b, fc = pair
    for name, want in [("armature", ia), ("viscous_friction", b), ("coulomb_friction", fc)]:
        got = getattr(robot, name)
        assert got.shape == (robot.dof,) and got.dtype == np.float64, name
        np.testing.assert_array_equal(got, want, err_msg=name)
        np.testing.assert_array_equal(getattr(rigid, name), np.zeros(robot.dof), err_msg=name)
    # A fresh array each time (not a view of the robot).
    a = robot.armature
    a[0] = 99.0
    assert robot.armature[0] == ia[0]
    with pytest.raises(AttributeError):
        robot.armature = ia


def test_joint_friction(pair):
    robot, rigid, _, b, fc = pair
    _, qd, _ = states_with_zeros(robot, 40, seed=11)
    for v in qd:
        f = robot.joint_friction(v)
        assert f.shape == (robot.dof,)
        np.testing.assert_allclose(f, friction(b, fc, v), rtol=1e-15, atol=0)
        assert np.all(f[v == 0.0] == 0.0)
        np.testing.assert_array_equal(rigid.joint_friction(v), np.zeros(robot.dof))
    with pytest.raises(rpr.ArgumentError, match="qd"):
        robot.joint_friction(np.zeros(robot.dof + 1))


def test_rnea_adds_the_drive_terms(pair):
    robot, rigid, ia, b, fc = pair
    q, qd, qdd = states_with_zeros(robot, 60, seed=12)
    for k in range(len(q)):
        want = rigid.rnea(q[k], qd[k], qdd[k]) + ia * qdd[k] + friction(b, fc, qd[k])
        got = robot.rnea(q[k], qd[k], qdd[k])
        np.testing.assert_allclose(got, want, rtol=1e-12, atol=1e-12 * np.max(np.abs(want)))
    # At rest the Coulomb term is absent (no stiction): rnea(q, 0, qdd) = rigid + Ia qdd.
    z = np.zeros(robot.dof)
    np.testing.assert_allclose(robot.rnea(q[0], z, qdd[0]), rigid.rnea(q[0], z, qdd[0]) + ia * qdd[0],
                               rtol=1e-12, atol=1e-12)
    # And a small qd feels the full Coulomb level, of its sign.
    tiny = np.full(robot.dof, 1e-300)
    np.testing.assert_allclose(robot.rnea(q[0], tiny, z) - robot.rnea(q[0], -tiny, z), 2 * fc, rtol=1e-12, atol=1e-9)


def test_crba_adds_the_armature_and_the_rest_is_rigid(pair):
    robot, rigid, ia, _, _ = pair
    q, qd, qdd = states_with_zeros(robot, 30, seed=13)
    for k in range(len(q)):
        m = robot.crba(q[k])
        np.testing.assert_allclose(m, rigid.crba(q[k]) + np.diag(ia), rtol=1e-14, atol=1e-14)
        # The decomposition rnea = crba qdd + C qd + G + F holds with the drive robot's parts.
        parts = m @ qdd[k] + robot.coriolis(q[k], qd[k]) @ qd[k] + robot.gravity(q[k]) + robot.joint_friction(qd[k])
        tau = robot.rnea(q[k], qd[k], qdd[k])
        np.testing.assert_allclose(parts, tau, rtol=1e-9, atol=1e-9 * max(1.0, np.max(np.abs(tau))))
        # Gravity and Coriolis are the rigid links' only.
        np.testing.assert_array_equal(robot.gravity(q[k]), rigid.gravity(q[k]))
        np.testing.assert_array_equal(robot.coriolis(q[k], qd[k]), rigid.coriolis(q[k], qd[k]))


def test_nonlinear_effects_velocity_terms_and_energy(pair):
    """h = rnea(q, qd, 0) with the friction, V = C qd of the rigid links, T = qd^T crba qd / 2
    with the armature, dU/dq = G (central differences), and dE/dt = tau . qd - F . qd along
    a short rnea-driven motion."""
    robot, rigid, ia, b, fc = pair
    q, qd, qdd = states_with_zeros(robot, 20, seed=15)
    z = np.zeros(robot.dof)
    for k in range(len(q)):
        h = robot.nonlinear_effects(q[k], qd[k])
        np.testing.assert_allclose(h, robot.rnea(q[k], qd[k], z), rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(h, rigid.nonlinear_effects(q[k], qd[k]) + friction(b, fc, qd[k]),
                                   rtol=1e-12, atol=1e-12)
        v = robot.velocity_terms(q[k], qd[k])
        np.testing.assert_allclose(v, robot.coriolis(q[k], qd[k]) @ qd[k], rtol=1e-9, atol=1e-9)
        np.testing.assert_array_equal(v, rigid.velocity_terms(q[k], qd[k]))
        np.testing.assert_allclose(h, v + robot.gravity(q[k]) + robot.joint_friction(qd[k]), rtol=1e-12, atol=1e-12)
        t = robot.kinetic_energy(q[k], qd[k])
        assert isinstance(t, float)
        assert t == pytest.approx(0.5 * qd[k] @ robot.crba(q[k]) @ qd[k], rel=1e-12, abs=1e-12)
        assert t - rigid.kinetic_energy(q[k], qd[k]) == pytest.approx(0.5 * ia @ qd[k] ** 2, rel=1e-9, abs=1e-12)
        assert robot.potential_energy(q[k]) == rigid.potential_energy(q[k])
        step = 1e-6
        grad = [(robot.potential_energy(q[k] + step * e) - robot.potential_energy(q[k] - step * e)) / (2 * step)
                for e in np.eye(robot.dof)]
        np.testing.assert_allclose(grad, robot.gravity(q[k]), rtol=1e-6, atol=1e-6)
    # Power balance along q(t) = q0 + qd0 t + qdd0 t^2 / 2 with tau = rnea: dE/dt = (tau - F) . qd.
    q0, qd0, qdd0 = q[0], qd[0], qdd[0]
    energy = lambda t: (robot.kinetic_energy(q0 + qd0 * t + qdd0 * t * t / 2, qd0 + qdd0 * t)
                        + robot.potential_energy(q0 + qd0 * t + qdd0 * t * t / 2))
    dt = 1e-5
    tau = robot.rnea(q0, qd0, qdd0)
    want = (tau - robot.joint_friction(qd0)) @ qd0
    assert (energy(dt) - energy(-dt)) / (2 * dt) == pytest.approx(want, rel=1e-6, abs=1e-6)


def test_energy_of_the_report_arm(arm):
    """PHYSICS.md's arm: at rest at theta1 = pi/2, d2 = 0, the COMs are at y = 0.4, 0.8 and
    1.2 m (l1 = l3 = 0.8 m, 1 kg each, g = 9.81): U = 9.81 (0.4 + 0.8 + 1.2) J, T = 0."""
    q = [np.pi / 2, 0.0, 0.0]
    assert arm.potential_energy(q) == pytest.approx(9.81 * 2.4, rel=1e-12)
    assert arm.kinetic_energy(q, [0.0, 0.0, 0.0]) == 0.0
    # only d2 moving: the prismatic link and the last one translate, T = (m2 + m3) d2dot^2 / 2
    assert arm.kinetic_energy(q, [0.0, 0.5, 0.0]) == pytest.approx(0.5 * 2.0 * 0.25, rel=1e-12)
    with pytest.raises(rpr.ArgumentError, match="qd"):
        arm.kinetic_energy(q, [0.0, 0.5])


def test_forward_dynamics_inverts_rnea(pair):
    robot, rigid, ia, b, fc = pair
    q, qd, qdd = states_with_zeros(robot, 40, seed=14)
    for k in range(len(q)):
        tau = robot.rnea(q[k], qd[k], qdd[k])
        np.testing.assert_allclose(robot.forward_dynamics(q[k], qd[k], tau), qdd[k], rtol=1e-9, atol=1e-9)
        # Independently: (M + diag(Ia))^-1 (tau - C qd - G - F) from the rigid robot's parts.
        bias = rigid.rnea(q[k], qd[k], np.zeros(robot.dof)) + friction(b, fc, qd[k])
        want = np.linalg.solve(rigid.crba(q[k]) + np.diag(ia), tau - bias)
        np.testing.assert_allclose(robot.forward_dynamics(q[k], qd[k], tau), want, rtol=1e-9, atol=1e-9)
        # The rigid robot accelerates differently under the same torques (the terms matter).
        assert not np.allclose(rigid.forward_dynamics(q[k], qd[k], tau), qdd[k], atol=1e-6)


def test_batches_equal_loops_with_drive_terms(pair):
    robot, rigid, ia, b, fc = pair
    # 2501 states: several rayon chunks of 1024 and a ragged last one (not a multiple of 4 lanes).
    q, qd, qdd = states_with_zeros(robot, 2501, seed=15)
    tau = robot.rnea_batch(q, qd, qdd)
    loop = np.array([robot.rnea(q[k], qd[k], qdd[k]) for k in range(len(q))])
    scale = np.max(np.abs(loop))
    np.testing.assert_allclose(tau, loop, rtol=1e-12, atol=1e-12 * scale)
    want = rigid.rnea_batch(q, qd, qdd) + ia * qdd + friction(b, fc, qd)
    np.testing.assert_allclose(tau, want, rtol=1e-12, atol=1e-12 * scale)
    # The per-state batches: bit for bit the single calls.
    q, qd, qdd = q[:600], qd[:600], qdd[:600]
    m = robot.crba_batch(q)
    np.testing.assert_array_equal(m, np.array([robot.crba(x) for x in q]))
    np.testing.assert_allclose(m, rigid.crba_batch(q) + np.diag(ia), rtol=1e-14, atol=1e-14)
    np.testing.assert_array_equal(robot.coriolis_batch(q, qd), np.array([robot.coriolis(a, v) for a, v in zip(q, qd)]))
    np.testing.assert_array_equal(robot.coriolis_batch(q, qd), rigid.coriolis_batch(q, qd))
    np.testing.assert_array_equal(robot.gravity_batch(q), np.array([robot.gravity(x) for x in q]))
    np.testing.assert_array_equal(robot.gravity_batch(q), rigid.gravity_batch(q))
    t = tau[:600]
    acc = robot.forward_dynamics_batch(q, qd, t)
    np.testing.assert_array_equal(acc, np.array([robot.forward_dynamics(a, v, x) for a, v, x in zip(q, qd, t)]))
    np.testing.assert_allclose(acc, qdd, rtol=1e-8, atol=1e-8)


def test_to_toml_round_trips_the_drive_terms(pair, tmp_path):
    robot, rigid, ia, b, fc = pair
    text = robot.to_toml()
    assert "armature" in text and "viscous" in text and "coulomb" in text
    assert "armature" not in rigid.to_toml() and "friction" not in rigid.to_toml()
    path = tmp_path / "back.toml"
    path.write_text(text)
    back = rpr.Robot.from_toml(path)
    np.testing.assert_array_equal(back.armature, ia)
    np.testing.assert_array_equal(back.viscous_friction, b)
    np.testing.assert_array_equal(back.coulomb_friction, fc)
    q, qd, qdd = states_with_zeros(robot, 5, seed=16)
    for k in range(len(q)):
        np.testing.assert_allclose(back.rnea(q[k], qd[k], qdd[k]), robot.rnea(q[k], qd[k], qdd[k]),
                                   rtol=1e-12, atol=1e-12)


def test_partial_drive_fields_default_to_zero(tmp_path):
    """Only `friction.coulomb` on the wrist: every other coefficient reads 0."""
    text = (CONFIGS / "rpr.toml").read_text()
    head, sep, wrist = text.rpartition("[[joint]]\n")
    path = tmp_path / "wrist.toml"
    path.write_text(head + sep + "friction = { coulomb = 0.5 }\n" + wrist)
    robot = rpr.Robot.from_toml(path)
    np.testing.assert_array_equal(robot.armature, [0.0, 0.0, 0.0])
    np.testing.assert_array_equal(robot.viscous_friction, [0.0, 0.0, 0.0])
    np.testing.assert_array_equal(robot.coulomb_friction, [0.0, 0.0, 0.5])
    np.testing.assert_array_equal(robot.joint_friction([1.0, -2.0, -3.0]), [0.0, 0.0, -0.5])


def test_negative_coefficient_is_refused(tmp_path):
    text = (CONFIGS / "rpr.toml").read_text()
    path = tmp_path / "bad.toml"
    path.write_text(with_drives(text, [(0.1, 0.0, 0.0), (-0.2, 0.0, 0.0), (0.0, 0.0, 0.0)]))
    with pytest.raises(rpr.RobotFileError, match=r'joint 2 \("d2"\), field `armature`: value -0.2 is negative'):
        rpr.Robot.from_toml(path)
