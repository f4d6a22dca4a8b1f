"""Against Pinocchio (`pin`): the URDF rpr exports, loaded by Pinocchio, gives rpr's RNEA,
M, G and FK. Run by scripts/check-peers.sh, which installs `pin`."""

import subprocess

import numpy as np
import pytest

import rpr
from conftest import CONFIGS, random_states

pin = pytest.importorskip("pinocchio", reason="Pinocchio (pip package `pin`) is not installed; scripts/check-peers.sh installs it and runs this test")


@pytest.mark.parametrize("file", ["rpr.toml", "ur5.toml", "panda.toml"])
def test_against_pinocchio(file, rpr_bin, tmp_path):
    robot = rpr.Robot.from_toml(CONFIGS / file)
    urdf = tmp_path / "robot.urdf"
    p = subprocess.run([rpr_bin, "--robot", str(CONFIGS / file), "export", "urdf", "--out", str(urdf)],
                       capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    model = pin.buildModelFromUrdf(str(urdf))
    model.gravity.linear = robot.gravity_vector
    data = model.createData()
    assert model.nq == robot.dof
    q, qd, qdd = random_states(robot, 50, seed=7)
    # rpr's torque includes the joints' friction, which the exported URDF carries as
    # <dynamics damping friction> and Pinocchio's rnea leaves out (model.damping, model.friction).
    friction = lambda v: np.asarray(model.damping) * v + np.asarray(model.friction) * np.sign(v)
    for k in range(len(q)):
        tau = pin.rnea(model, data, q[k], qd[k], qdd[k]) + friction(qd[k])
        np.testing.assert_allclose(robot.rnea(q[k], qd[k], qdd[k]), tau, rtol=1e-9, atol=1e-9)
        m = pin.crba(model, data, q[k])
        m = np.triu(m) + np.triu(m, 1).T
        np.testing.assert_allclose(robot.crba(q[k]), m, rtol=1e-9, atol=1e-9)
        np.testing.assert_allclose(robot.gravity(q[k]), pin.computeGeneralizedGravity(model, data, q[k]),
                                   rtol=1e-9, atol=1e-9)
        np.testing.assert_allclose(robot.nonlinear_effects(q[k], qd[k]),
                                   pin.nonLinearEffects(model, data, q[k], qd[k]) + friction(qd[k]),
                                   rtol=1e-9, atol=1e-9)
        # These files have no armature (robot.armature is 0; the term is written out for a
        # file that has one); Pinocchio's potential energy has rpr's sign and origin.
        assert robot.kinetic_energy(q[k], qd[k]) == pytest.approx(
            pin.computeKineticEnergy(model, data, q[k], qd[k]) + 0.5 * robot.armature @ qd[k] ** 2,
            rel=1e-9, abs=1e-9)
        assert robot.potential_energy(q[k]) == pytest.approx(pin.computePotentialEnergy(model, data, q[k]),
                                                             rel=1e-9, abs=1e-9)
    tau = np.array([pin.rnea(model, data, q[k], qd[k], qdd[k]) + friction(qd[k]) for k in range(len(q))])
    np.testing.assert_allclose(robot.rnea_batch(q, qd, qdd), tau, rtol=1e-9, atol=1e-9)
