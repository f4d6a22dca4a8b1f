#!/usr/bin/env python3
"""Checks that rpr and the Pinocchio model the URDF peer bench times compute the same robot.

    urdf_check.py RPR ROBOT.toml PINOCCHIO_CHECK.json [--tol 1e-9]

PINOCCHIO_CHECK.json is `pinocchio_urdf_bench MODEL --check-out FILE K`: K random states
(within the limits) with Pinocchio's tau (rnea plus the URDF's joint friction, model.damping qd
+ model.friction sign(qd), which rpr's torque includes), crba M (both triangles), aba ddq (for
random torques, less that friction) and the tip frame's pose. For each state this runs `rpr --robot ROBOT.toml --format
json` dynamics, forward and fk and compares, per quantity, max |rpr - pinocchio| /
max(1, max |pinocchio|) with the tolerance. Exits 1 on any mismatch (the timing comparison is
meaningless then), 0 otherwise. Standard library only.
"""
import argparse
import json
import subprocess
import sys
import tomllib


def rpr_json(rpr, robot, *args):
    out = subprocess.run([rpr, "--robot", robot, "--format", "json", *args], capture_output=True, text=True)
    if out.returncode != 0:
        sys.exit(f"urdf_check: rpr {' '.join(args)} failed ({out.returncode}): {out.stderr.strip()}")
    return json.loads(out.stdout)


def flat(x):
    return [v for row in x for v in row] if x and isinstance(x[0], list) else list(x)


def rel_err(a, b):
    a, b = flat(a), flat(b)
    if len(a) != len(b):
        return float("inf")
    scale = max(1.0, max(abs(v) for v in b))
    return max(abs(x - y) for x, y in zip(a, b)) / scale


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("rpr")
    ap.add_argument("robot")
    ap.add_argument("check")
    ap.add_argument("--tol", type=float, default=1e-9)
    args = ap.parse_args()
    peer = json.load(open(args.check))
    with open(args.robot, "rb") as f:
        names = [j["name"] for j in tomllib.load(f)["joint"]]
    if names != peer["joints"]:
        sys.exit(f"urdf_check: joint order differs: rpr {names}, pinocchio {peer['joints']}")
    worst = {}
    for s in peer["states"]:
        arg = lambda k, v: f"--{k}=" + ",".join(repr(x) for x in v)
        dyn = rpr_json(args.rpr, args.robot, "dynamics", arg("q", s["q"]), arg("qd", s["qd"]), arg("qdd", s["qdd"]))
        fwd = rpr_json(args.rpr, args.robot, "forward", arg("q", s["q"]), arg("qd", s["qd"]), arg("tau", s["tau_in"]))
        fk = rpr_json(args.rpr, args.robot, "fk", arg("q", s["q"]))
        for key, a, b in (("tau (rnea)", dyn["tau"], s["tau"]), ("M (crba)", dyn["M"], s["M"]),
                          ("qdd (forward vs aba)", fwd["qdd"], s["ddq"]), ("tip pose (fk)", fk["T"], s["T"])):
            worst[key] = max(worst.get(key, 0.0), rel_err(a, b))
    ok = all(v <= args.tol for v in worst.values())
    print(f"check {peer['robot']} (tip {peer['tip']}), {len(peer['states'])} random states, rpr vs Pinocchio, "
          "max |diff| / max(1, |pinocchio|): " + ", ".join(f"{k} {v:.1e}" for k, v in worst.items())
          + f" -> {'OK' if ok else 'MISMATCH'} (tolerance {args.tol:g})")
    sys.exit(0 if ok else 1)


if __name__ == "__main__":
    main()
