#!/usr/bin/env python3
"""Reference values of the Puma 560 from the Robotics Toolbox for Python, for
tests/tests/puma560.rs (which compares rpr on configs/puma560.toml with them).

Installs nothing. Run it in a virtual environment that has roboticstoolbox-python:

    python3 -m venv ~/.cache/rpr-rtb-py
    ~/.cache/rpr-rtb-py/bin/pip install roboticstoolbox-python      # 1.5.0 was used
    ~/.cache/rpr-rtb-py/bin/python scripts/puma560-fixture.py [--out tests/fixtures/puma560_rtb.json]

What it computes, on `rtb.models.DH.Puma560()` with everything rpr does not model
removed -- `nofriction(coulomb=True, viscous=True)` (B = 0, Tc = 0) and Jm = 0 on every
link (no motor/armature inertia; the gear ratios G then no longer enter) -- and gravity
(0, 0, -9.81) m/s^2 in the base frame:

  * tau = rne(q, qd, qdd)      (the toolbox's C implementation, checked against rne_python)
  * M   = inertia(q)
  * G   = gravload(q)
  * T   = fkine(q) (the pose of frame 6; the model has no tool) and J = jacob0(q) (6 x 6,
          linear rows first, then angular, base frame)

at 8 fixed states: qz, qr, qs and qn with chosen velocities and accelerations (qz also
at rest) and 3 random ones (numpy default_rng(560), q inside qlim, qd and qdd uniform
in [-2, 2]). The file records the toolbox's, spatialmath's, numpy's and Python's
versions and the model's parameters as the toolbox holds them (the test checks that
configs/puma560.toml has the same numbers).

The script checks that the motor inertia is really gone: diag(M_toolbox_default - M) must
equal G^2 Jm of each joint and the off-diagonal terms must be unchanged, and it fails
otherwise.
"""

import argparse
import json
import os
import platform
import sys

import numpy as np


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    ap.add_argument("--out", default=os.path.join(root, "tests", "fixtures", "puma560_rtb.json"))
    args = ap.parse_args()

    import roboticstoolbox as rtb
    import spatialmath

    gravity = np.array([0.0, 0.0, -9.81])
    published = rtb.models.DH.Puma560()
    robot = published.nofriction(coulomb=True, viscous=True)
    for link in robot.links:
        link.Jm = 0.0
    robot.delete_rne()  # re-serialise the link data for the C rne
    for link in robot.links:
        assert link.B == 0.0 and np.all(link.Tc == 0.0) and link.Jm == 0.0, link

    # The armature term is gone: M differs from the published model's by G^2 Jm on the
    # diagonal only, and friction is zero at a nonzero velocity.
    probe = np.array([0.3, 0.8, -0.9, 0.4, 1.1, -0.6])
    m_pub = published.inertia(probe)
    m_rpr = robot.inertia(probe)
    armature = np.array([link.G**2 * link.Jm for link in published.links])
    d = m_pub - m_rpr
    armature_err = float(np.max(np.abs(np.diag(d) - armature)))
    offdiag = float(np.max(np.abs(d - np.diag(np.diag(d)))))
    if not (armature_err < 1e-12 and offdiag < 1e-12 and np.min(armature) > 0.1):
        sys.exit(f"armature not removed: diag error {armature_err:e}, off-diagonal {offdiag:e}")
    friction = robot.friction(np.array([1.0, -1.0, 2.0, -2.0, 0.5, -0.5]))
    if np.any(friction != 0.0):
        sys.exit(f"friction not removed: {friction}")

    named = {k: np.array(getattr(published, k), dtype=float) for k in ("qz", "qr", "qs", "qn")}
    states = [
        ("qz at rest", named["qz"], np.zeros(6), np.zeros(6)),
        ("qz moving", named["qz"], np.array([0.5, -0.4, 0.3, 1.0, -0.8, 1.5]), np.array([1.0, 0.5, -1.5, 2.0, -1.0, 0.7])),
        ("qr", named["qr"], np.array([-1.2, 0.7, 0.9, -0.5, 1.3, -2.0]), np.array([0.3, -1.1, 0.8, 1.7, 0.2, -0.9])),
        ("qs", named["qs"], np.array([0.9, 1.1, -0.6, 0.4, -1.5, 0.8]), np.array([-0.7, 1.4, 0.6, -1.2, 1.9, 0.1])),
        ("qn", named["qn"], np.array([-0.3, -0.9, 1.2, 1.8, 0.6, -1.1]), np.array([1.6, -0.4, -1.3, 0.5, -0.8, 1.2])),
    ]
    rng = np.random.default_rng(560)
    lo = np.array([link.qlim[0] for link in published.links])
    hi = np.array([link.qlim[1] for link in published.links])
    for k in range(3):
        q = rng.uniform(lo, hi)
        states.append((f"random {k}", q, rng.uniform(-2.0, 2.0, 6), rng.uniform(-2.0, 2.0, 6)))

    out_states = []
    worst_c_vs_python = 0.0
    for label, q, qd, qdd in states:
        tau = robot.rne(q, qd, qdd, gravity=gravity)
        tau_py = robot.rne_python(q, qd, qdd, gravity=gravity)
        worst_c_vs_python = max(worst_c_vs_python, float(np.max(np.abs(tau - tau_py))))
        M = robot.inertia(q)
        G = robot.gravload(q, gravity=gravity)
        T = robot.fkine(q).A
        J = robot.jacob0(q)
        out_states.append(
            {
                "label": label,
                "q": q.tolist(),
                "qd": qd.tolist(),
                "qdd": qdd.tolist(),
                "tau": np.asarray(tau, dtype=float).tolist(),
                "M": np.asarray(M, dtype=float).tolist(),
                "G": np.asarray(G, dtype=float).tolist(),
                "T": np.asarray(T, dtype=float).tolist(),
                "J": np.asarray(J, dtype=float).tolist(),
            }
        )
    if worst_c_vs_python > 1e-12:
        sys.exit(f"the toolbox's C rne and rne_python differ by {worst_c_vs_python:e}")

    links = []
    for link in published.links:
        links.append(
            {
                "a": float(link.a),
                "d": float(link.d),
                "alpha": float(link.alpha),
                "offset": float(link.offset),
                "revolute": bool(link.isrevolute),
                "qlim": [float(x) for x in link.qlim],
                "m": float(link.m),
                "r": [float(x) for x in np.asarray(link.r).flatten()],
                "I": np.asarray(link.I, dtype=float).tolist(),
                "Jm": float(link.Jm),
                "G": float(link.G),
                "B": float(link.B),
                "Tc": [float(x) for x in link.Tc],
            }
        )
    doc = {
        "source": "roboticstoolbox.models.DH.Puma560(), nofriction(coulomb=True, viscous=True), Jm = 0 on every link",
        "generator": "scripts/puma560-fixture.py",
        "roboticstoolbox": rtb.__version__,
        "spatialmath": spatialmath.__version__,
        "numpy": np.__version__,
        "python": platform.python_version(),
        "mdh": bool(published.mdh),
        "gravity": gravity.tolist(),
        "armature_removed": {"probe_q": probe.tolist(), "G2_Jm": armature.tolist(), "max_error": armature_err},
        "rne_c_vs_python": worst_c_vs_python,
        "links": links,
        "states": out_states,
    }
    os.makedirs(os.path.dirname(os.path.abspath(args.out)), exist_ok=True)
    with open(args.out, "w") as f:
        json.dump(doc, f, indent=1)
        f.write("\n")
    print(
        f"wrote {args.out}: {len(out_states)} states; roboticstoolbox {rtb.__version__}, numpy {np.__version__}; "
        f"armature removed (G^2 Jm matched to {armature_err:.1e}); C rne vs rne_python {worst_c_vs_python:.1e}"
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
