#!/usr/bin/env python3
"""Writes a modified-DH robot file (configs/rpr.toml, the report's arm) in the model text of
pinocchio_urdf_bench.cpp, so that the URDF peer bench times Pinocchio on it too:

    python3 robot_model.py ROBOT.toml OUT.model

Joint i becomes Pinocchio's JointModelRZ (revolute) or JointModelPZ (prismatic) with the
placement RotX(alpha) TransX(a) RotZ(theta) TransZ(d) (Craig's row; the joint variable is
then added to theta or d, as in rpr), its link's mass, COM and inertia about the COM (frame
i, as in the robot file), its limits and friction (Pinocchio's damping and friction); the
tool row is the tip frame. Only what the report's arm needs: `convention = "modified"`, DH
joints, a DH tool, no base offset, no armature; angles may be numbers or strings such as
"pi/2", "-pi", "90deg".
"""
import math
import sys
import tomllib

import numpy as np


def angle(x):
    if isinstance(x, (int, float)):
        return float(x)
    s = x.strip().replace(" ", "")
    if s.endswith("deg"):
        return float(s[:-3]) * math.pi / 180.0
    return float(eval(s, {"__builtins__": {}}, {"pi": math.pi}))


def row(alpha, a, theta, d):
    ca, sa, ct, st = math.cos(alpha), math.sin(alpha), math.cos(theta), math.sin(theta)
    rx = np.array([[1, 0, 0], [0, ca, -sa], [0, sa, ca]])
    rz = np.array([[ct, -st, 0], [st, ct, 0], [0, 0, 1]])
    return rx @ rz, rx @ np.array([a, 0.0, 0.0]) + rx @ rz @ np.array([0.0, 0.0, d])


def nums(v):
    return " ".join(repr(float(x)) for x in v)


def main():
    robot, out = sys.argv[1], sys.argv[2]
    doc = tomllib.load(open(robot, "rb"))
    if doc.get("convention", "modified") != "modified" or "base" in doc:
        sys.exit(f"robot_model.py: {robot}: only modified-DH robot files without a base offset")
    lines = []
    for i, j in enumerate(doc["joint"], start=1):
        if "origin" in j:
            sys.exit(f"robot_model.py: {robot}: joint {i} has an origin, not a DH row")
        if j.get("armature", 0.0):
            sys.exit(f"robot_model.py: {robot}: joint {i} has an armature, which the model text does not carry")
        r, p = row(angle(j.get("alpha", 0.0)), j.get("a", 0.0), angle(j.get("theta", 0.0)), j.get("d", 0.0))
        kind = {"revolute": "JointModelRZ", "prismatic": "JointModelPZ"}[j["kind"]]
        link = j.get("link", {})
        ine = link.get("inertia", {})
        I = np.array([[ine.get("ixx", 0.0), ine.get("ixy", 0.0), ine.get("ixz", 0.0)],
                      [ine.get("ixy", 0.0), ine.get("iyy", 0.0), ine.get("iyz", 0.0)],
                      [ine.get("ixz", 0.0), ine.get("iyz", 0.0), ine.get("izz", 0.0)]])
        lim = j.get("limits", {})
        fr = j.get("friction", {})
        lo, hi = angle(lim.get("lower", -math.pi)), angle(lim.get("upper", math.pi))
        lines.append(f"joint {j.get('name', f'q{i}')} {i - 1} {kind} 0 0 0 {nums(r.reshape(-1))} {nums(p)} "
                     f"{float(link.get('mass', 0.0))!r} {nums(link.get('com', [0.0, 0.0, 0.0]))} {nums(I.reshape(-1))} "
                     f"{lo!r} {hi!r} {float(lim.get('velocity', 2.0))!r} {float(lim.get('effort', 50.0))!r} "
                     f"{float(fr.get('viscous', 0.0))!r} {float(fr.get('coulomb', 0.0))!r}")
    t = doc.get("tool", {})
    r, p = row(angle(t.get("alpha", 0.0)), t.get("a", 0.0), angle(t.get("theta", 0.0)), t.get("d", 0.0))
    lines.append(f"tip tool {len(doc['joint'])} {nums(r.reshape(-1))} {nums(p)}")
    lines.append("locked")
    with open(out, "w") as f:
        f.write("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
