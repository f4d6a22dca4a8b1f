"""Results equal the Rust library's: PHYSICS.md's reference values on the report's arm, the
Robotics Toolbox fixture on the Puma 560, and the `rpr` command line (the same Rust code)
on the report's arm and on the UR5 at random states."""

import json
import math

import numpy as np
import pytest

import rpr
from conftest import CONFIGS, ROOT, random_states, run_rpr, vec_arg


def test_report_arm_model(arm):
    assert arm.dof == 3
    assert arm.joint_names == ["theta1", "d2", "theta3"]
    assert arm.joint_kinds == ["revolute", "prismatic", "revolute"]
    assert arm.is_planar
    np.testing.assert_allclose(arm.gravity_vector, [0.0, -9.81, 0.0])


def test_fk_physics_md(arm):
    t = arm.fk([0.0, 2.0, 0.0])
    assert t.shape == (4, 4)
    np.testing.assert_allclose(t[:3, 3], [1.6, -2.0, 0.0], atol=1e-12)
    assert abs(math.atan2(t[1, 0], t[0, 0])) < 1e-12  # phi = theta1 + theta3 = 0
    np.testing.assert_allclose(t[3], [0, 0, 0, 1])
    f = arm.frames([0.3, 1.2, -0.4])
    assert f.shape == (3, 4, 4)
    # PHYSICS.md: px = l3 cos(t1+t3) + l1 cos t1 + d2 sin t1, py = l3 sin(t1+t3) + l1 sin t1 - d2 cos t1
    t1, d2, t3 = 0.3, 1.2, -0.4
    p = arm.fk([t1, d2, t3])[:2, 3]
    exp = [0.8 * math.cos(t1 + t3) + 0.8 * math.cos(t1) + d2 * math.sin(t1),
           0.8 * math.sin(t1 + t3) + 0.8 * math.sin(t1) - d2 * math.cos(t1)]
    np.testing.assert_allclose(p, exp, atol=1e-12)


def test_ik_physics_md(arm):
    sols = arm.ik([1.5, 2.0, math.pi / 2], all=True)
    assert [s.branch for s in sols] == ["d2+", "d2-"]
    np.testing.assert_allclose(sols[0].q, [1.8159855, 1.7464249, -0.2451891], atol=1e-7)
    np.testing.assert_allclose(sols[1].q, [-0.4665036, -1.7464249, 2.0372999], atol=1e-7)
    assert sols[0].within_limits and not sols[1].within_limits
    assert all(s.residual < 1e-12 for s in sols)
    assert sols[0].method == "closed-form"
    # all=False: the first solution within the limits only.
    one = arm.ik([1.5, 2.0, math.pi / 2])
    assert len(one) == 1 and one[0].branch == "d2+"
    # Every solution reproduces the pose.
    for s in sols:
        t = arm.fk(s.q)
        np.testing.assert_allclose(t[:2, 3], [1.5, 2.0], atol=1e-12)
    # A 4x4 target (the tool pose itself) is accepted too.
    t = arm.fk(sols[0].q)
    assert any(np.allclose(s.q, sols[0].q, atol=1e-6) for s in arm.ik(t, all=True))


def closed_form(q, qd, qdd):
    """PHYSICS.md's M, G (l1 = l3 = 0.8, m = 1, g = 9.81) and C from the Christoffel symbols."""
    l1 = l3 = 0.8
    m1 = m2 = m3 = 1.0
    g = 9.81

    def mass(q):
        _, d2, t3 = q
        c3, s3 = math.cos(t3), math.sin(t3)
        m11 = m1 * l1**2 / 3 + (m2 + m3) * (l1**2 + d2**2) + m3 * (l3**2 / 3 + l1 * l3 * c3 - l3 * d2 * s3)
        m12 = -(m2 + m3) * l1 - m3 * l3 * c3 / 2
        m13 = m3 * l3**2 / 3 + m3 * l3 * (l1 * c3 - d2 * s3) / 2
        m22 = m2 + m3
        m23 = -m3 * l3 * c3 / 2
        m33 = m3 * l3**2 / 3
        return np.array([[m11, m12, m13], [m12, m22, m23], [m13, m23, m33]])

    t1, d2, t3 = q
    c1, s1, c13 = math.cos(t1), math.sin(t1), math.cos(t1 + t3)
    grav = np.array([g * (m1 * l1 * c1 / 2 + (m2 + m3) * (l1 * c1 + d2 * s1) + m3 * l3 * c13 / 2),
                     -(m2 + m3) * g * c1, m3 * g * l3 * c13 / 2])
    # dM/dq_k by central differences of the exact closed form (M is a trigonometric polynomial).
    h = 1e-6
    dm = []
    for k in range(3):
        e = np.zeros(3)
        e[k] = h
        dm.append((mass(np.array(q) + e) - mass(np.array(q) - e)) / (2 * h))
    c = np.zeros((3, 3))
    for i in range(3):
        for j in range(3):
            c[i, j] = sum(0.5 * (dm[k][i, j] + dm[j][i, k] - dm[i][j, k]) * qd[k] for k in range(3))
    m = mass(q)
    return m, c, grav, m @ qdd + c @ qd + grav


def test_dynamics_physics_md(arm):
    q, qd, qdd = [0.3, 2.0, -0.2], [0.1, 0.2, 0.3], [1.0, 0.0, -1.0]
    m, c, g, tau = closed_form(q, qd, qdd)
    np.testing.assert_allclose(arm.crba(q), m, atol=1e-12)
    np.testing.assert_allclose(arm.gravity(q), g, atol=1e-12)
    np.testing.assert_allclose(arm.coriolis(q, qd), c, atol=1e-8)
    np.testing.assert_allclose(arm.rnea(q, qd, qdd), tau, atol=1e-8)
    np.testing.assert_allclose(arm.forward_dynamics(q, qd, arm.rnea(q, qd, qdd)), qdd, atol=1e-10)
    # Mdot - 2C is skew-symmetric.
    h = 1e-6
    mdot = (arm.crba(np.array(q) + h * np.array(qd)) - arm.crba(np.array(q) - h * np.array(qd))) / (2 * h)
    n = mdot - 2 * arm.coriolis(q, qd)
    np.testing.assert_allclose(n, -n.T, atol=1e-7)


def test_pick_place_torques_physics_md():
    sc = rpr.load_scenario(CONFIGS / "scenarios" / "pick-place.toml")
    d = sc.traj()
    t, tau, q = d["t"], d["tau"], d["q"]
    assert tau.shape == (len(t), 3) and q.shape == (len(t), 3)
    table = [(0.0, 0, (1.815985, 1.746425, -0.245189), (11.499579, 16.403652, -2.4)),
             (0.5, 0, (1.761110, 2.190890, -0.190314), (38.533552, 3.711456, 0.0)),
             (1.0, 0, (1.725670, 2.655184, -0.154873), (65.319066, -8.829891, 2.4)),
             (1.0, 1, (1.725670, 2.655184, -0.154873), (63.682857, 3.952011, 0.0)),
             (1.5, 0, (1.815907, 2.777139, -0.245111), (48.086243, 4.761068, 0.0)),
             (2.0, 0, (1.900167, 2.915476, -0.329370), (32.573074, 4.405353, 0.0))]
    for when, side, qv, tv in table:
        idx = np.flatnonzero(np.abs(t - when) < 1e-9)
        k = idx[side]
        np.testing.assert_allclose(q[k], qv, atol=1e-6)
        np.testing.assert_allclose(tau[k], tv, atol=1e-6)
    # Each sample's torque is rnea of its state.
    robot = sc.robot
    k = len(t) // 3
    np.testing.assert_allclose(robot.rnea(q[k], d["qd"][k], d["qdd"][k]), tau[k], atol=1e-12)
    # Planar pose columns.
    np.testing.assert_allclose(d["x"][0], 1.5, atol=1e-12)
    np.testing.assert_allclose(d["phi"], math.pi / 2, atol=1e-12)


def test_puma560_against_robotics_toolbox():
    """The 6-DOF Puma 560 file against the Robotics Toolbox's values (the Rust test's fixture)."""
    with pytest.warns(UserWarning, match="triangle"):
        robot = rpr.Robot.from_toml(CONFIGS / "puma560.toml")
    fx = json.loads((ROOT / "tests" / "fixtures" / "puma560_rtb.json").read_text())
    assert robot.dof == 6
    for s in fx["states"]:
        scale = lambda a: 1e-9 * max(1.0, float(np.max(np.abs(a))))  # noqa: E731
        np.testing.assert_allclose(robot.rnea(s["q"], s["qd"], s["qdd"]), s["tau"], rtol=0, atol=scale(s["tau"]))
        np.testing.assert_allclose(robot.crba(s["q"]), s["M"], rtol=0, atol=scale(s["M"]))
        np.testing.assert_allclose(robot.gravity(s["q"]), s["G"], rtol=0, atol=scale(s["G"]))
        np.testing.assert_allclose(robot.fk(s["q"]), s["T"], rtol=0, atol=1e-9)
        np.testing.assert_allclose(robot.jacobian(s["q"]), s["J"], rtol=0, atol=1e-9)


@pytest.mark.parametrize("file", [None, "ur5.toml"])
def test_equals_the_command_line(rpr_bin, file, arm):
    """fk, jacobian, dynamics and forward against `rpr ... --format json` (full precision)."""
    robot = arm if file is None else rpr.Robot.from_toml(CONFIGS / file)
    path = None if file is None else CONFIGS / file
    q, qd, qdd = random_states(robot, 4, seed=19)
    for k in range(len(q)):
        _, fk, _ = run_rpr(rpr_bin, "fk", "--q", vec_arg(q[k]), robot=path)
        np.testing.assert_allclose(robot.fk(q[k]), fk["T"], rtol=0, atol=1e-13)
        np.testing.assert_allclose(robot.frames(q[k]), fk["frames"], rtol=0, atol=1e-13)
        _, jac, _ = run_rpr(rpr_bin, "jacobian", "--q", vec_arg(q[k]), robot=path)
        np.testing.assert_allclose(robot.jacobian(q[k]), jac["J6"], rtol=0, atol=1e-13)
        _, dy, _ = run_rpr(rpr_bin, "dynamics", "--q", vec_arg(q[k]), "--qd", vec_arg(qd[k]),
                           "--qdd", vec_arg(qdd[k]), robot=path)
        np.testing.assert_array_equal(robot.rnea(q[k], qd[k], qdd[k]), dy["tau"])
        np.testing.assert_array_equal(robot.crba(q[k]), dy["M"])
        np.testing.assert_array_equal(robot.coriolis(q[k], qd[k]), dy["C"])
        np.testing.assert_array_equal(robot.gravity(q[k]), dy["G"])
        tau = robot.rnea(q[k], qd[k], qdd[k])
        _, fw, _ = run_rpr(rpr_bin, "forward", "--q", vec_arg(q[k]), "--qd", vec_arg(qd[k]),
                           "--tau", vec_arg(tau), robot=path)
        np.testing.assert_array_equal(robot.forward_dynamics(q[k], qd[k], tau), fw["qdd"])
        np.testing.assert_allclose(fw["qdd"], qdd[k], atol=1e-8)


def test_ik_equals_the_command_line(rpr_bin, ur5):
    q = np.array([0.3, -1.2, 1.4, -0.5, 1.1, 0.2])
    t = ur5.fk(q)
    rpy = [math.atan2(t[2, 1], t[2, 2]), -math.asin(t[2, 0]), math.atan2(t[1, 0], t[0, 0])]
    pose = list(t[:3, 3]) + rpy
    _, cli, _ = run_rpr(rpr_bin, "ik", "--pose", vec_arg(pose), "--all", robot=CONFIGS / "ur5.toml")
    sols = ur5.ik(pose, all=True)
    assert [s.branch for s in sols] == [s["branch"] for s in cli["solutions"]]
    for mine, theirs in zip(sols, cli["solutions"]):
        np.testing.assert_array_equal(mine.q, theirs["q"])
        assert mine.within_limits == theirs["within_limits"]
        np.testing.assert_allclose(ur5.fk(mine.q), t, atol=1e-9)


def test_jacobian_dot_is_the_derivative(ur5):
    q, qd, _ = random_states(ur5, 1, seed=3)
    q, qd = q[0], qd[0]
    h = 1e-6
    num = (ur5.jacobian(q + h * qd) - ur5.jacobian(q - h * qd)) / (2 * h)
    np.testing.assert_allclose(ur5.jacobian_dot(q, qd), num, atol=1e-7)


def test_retime(arm):
    sc = rpr.load_scenario(CONFIGS / "scenarios" / "pick-place.toml")
    r = sc.retime(stages=100)
    assert 0 < r["duration"] < r["original_duration"] == pytest.approx(2.0)
    assert r["t"][-1] == pytest.approx(r["duration"])
    n = len(r["t"])
    assert r["q"].shape == (n, 3) and r["tau"].shape == (n, 3)
    # Within the effort limits (to the discretisation), torques equal rnea of the states.
    assert np.all(np.abs(r["tau"]) <= arm.effort_limits * 1.02)
    k = n // 2
    np.testing.assert_allclose(arm.rnea(r["q"][k], r["qd"][k], r["qdd"][k]), r["tau"][k], atol=1e-9)
    assert r["active"] and all(set(a) == {"s", "limit", "joint"} for a in r["active"])


def test_retime_equals_the_command_line(rpr_bin, tmp_path):
    sc = rpr.load_scenario(CONFIGS / "scenarios" / "pick-place.toml")
    r = sc.retime(stages=50)
    _, cli, _ = run_rpr(rpr_bin, "retime", str(CONFIGS / "scenarios" / "pick-place.toml"), "--stages", "50")
    assert cli["duration"] == r["duration"]
    rows = np.array(cli["rows"])
    np.testing.assert_array_equal(rows[:, 0], r["t"])
    np.testing.assert_array_equal(rows[:, 4:7], r["q"])
    np.testing.assert_array_equal(rows[:, 13:16], r["tau"])


def test_traj_equals_the_command_line(rpr_bin):
    path = CONFIGS / "scenarios" / "ik-circle.toml"
    d = rpr.load_scenario(path).traj()
    _, cli, _ = run_rpr(rpr_bin, "traj", str(path))
    rows = np.array(cli["rows"])
    assert rows.shape[0] == len(d["t"])
    np.testing.assert_array_equal(rows[:, 0], d["t"])
    np.testing.assert_array_equal(rows[:, 1:4], np.column_stack([d["x"], d["y"], d["phi"]]))
    n = 3
    for p, key in enumerate(["q", "qd", "qdd", "tau"]):
        np.testing.assert_array_equal(rows[:, 4 + p * n:4 + (p + 1) * n], d[key])


def test_traj_dt(arm):
    sc = rpr.load_scenario(CONFIGS / "scenarios" / "pick-place.toml")
    assert sc.dt == pytest.approx(0.01) and sc.duration == pytest.approx(2.0)
    d = sc.traj(dt=0.1)
    assert len(d["t"]) == 22  # 0, 0.1, ..., 2.0 and t = 1 twice


def test_from_urdf_matches_the_file(tmp_path, ur5, rpr_bin):
    urdf = tmp_path / "ur5.urdf"
    run = __import__("subprocess").run
    p = run([rpr_bin, "--robot", str(CONFIGS / "ur5.toml"), "export", "urdf", "--out", str(urdf)],
            capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    back = rpr.Robot.from_urdf(urdf)
    assert back.dof == 6
    q, qd, qdd = random_states(ur5, 3, seed=5)
    for k in range(3):
        np.testing.assert_allclose(back.rnea(q[k], qd[k], qdd[k]), ur5.rnea(q[k], qd[k], qdd[k]), atol=1e-9)
        np.testing.assert_allclose(back.fk(q[k]), ur5.fk(q[k]), atol=1e-12)


def test_help_gives_equation_and_units():
    doc = rpr.Robot.rnea.__doc__
    assert "tau = M(q) qdd + C(q, qd) qd + G(q) + Ia qdd + b qd + fc sign(qd)" in doc
    assert "N m" in doc and "rad/s^2" in doc and "N m s/rad" in doc
    assert "qdd = (M(q) + diag(Ia))^-1 (tau - C(q, qd) qd - G(q) - b qd - fc sign(qd))" in rpr.Robot.forward_dynamics.__doc__
    assert "M(q) + diag(Ia)" in rpr.Robot.crba.__doc__
    assert "b qd + fc sign(qd)" in rpr.Robot.joint_friction.__doc__
    assert "kg m^2" in rpr.Robot.armature.__doc__ and "N s/m" in rpr.Robot.viscous_friction.__doc__
    assert "GIL" in rpr.Robot.rnea_batch.__doc__
    assert "h(q, qd) = rnea(q, qd, 0) = C(q, qd) qd + G(q) + b qd + fc sign(qd)" in rpr.Robot.nonlinear_effects.__doc__
    assert "V(q, qd) = C(q, qd) qd" in rpr.Robot.velocity_terms.__doc__
    assert "qd^T (M(q) + diag(Ia)) qd / 2" in rpr.Robot.kinetic_energy.__doc__ and "J" in rpr.Robot.kinetic_energy.__doc__
    assert "dU/dq = ``gravity(q)``" in rpr.Robot.potential_energy.__doc__
