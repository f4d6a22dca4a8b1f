#!/usr/bin/env python3
"""Compare rpr's FK, M, G and RNEA torques with Pinocchio (on rpr's URDF export) and
MuJoCo (on rpr's MJCF export).

Input: a directory written by `cargo run -p rpr-tests --example peers_dump -- --out DIR`,
with <name>.urdf, <name>.xml and <name>.json (random states and rpr's values) per robot.

    python compare.py DIR [--tol 1e-9] [--json results.json]

Prints the largest absolute difference per robot, peer and quantity, and exits 1 when
any exceeds --tol.

Conventions handled here:
  * URDF has no gravity, so Pinocchio's model.gravity is set from the robot file's
    (the JSON's) gravity; the MJCF carries it in <option gravity>, which is checked.
  * Pinocchio parametrises a `continuous` joint by (cos q, sin q); q is mapped so.
  * MuJoCo: joint damping, armature and stiffness are zeroed and constraints (limits,
    contacts) disabled; M from mj_fullM after mj_forward (either signature); G = qfrc_bias at zero velocity;
    RNEA = mj_rne(flg_acc=1) with qacc set after mj_forward.
  * FK: Pinocchio's joint placements oMi and MuJoCo's body poses are the URDF link frames
    (rpr's moved axis frames); the tool is Pinocchio's frame "tool" and MuJoCo's site "tool".
  * Robots named imported_*: the URDF is a general one rpr did not write, and rpr's values
    are those of its import (rpr_dh::from_urdf_str); Pinocchio reads the original URDF.
    Their link frames differ by design, so FK compares the tool pose only.
"""

import argparse
import glob
import json
import os
import sys

import numpy as np

QUANTITIES = ("FK", "M", "G", "tau")


def pose(R, p):
    T = np.eye(4)
    T[:3, :3] = R
    T[:3, 3] = p
    return T


class PinocchioPeer:
    name = "pinocchio"

    def __init__(self, urdf, doc):
        import pinocchio as pin

        self.pin = pin
        self.model = pin.buildModelFromUrdf(urdf)
        self.model.gravity.linear = np.array(doc["gravity"], dtype=float)
        self.data = self.model.createData()
        self.ids = [self.model.getJointId(n) for n in doc["joints"]]
        for n, i in zip(doc["joints"], self.ids):
            if i >= self.model.njoints:
                raise RuntimeError(f"Pinocchio has no joint {n!r}")
        self.tool = self.model.getFrameId("tool")
        self.idx_v = [self.model.joints[i].idx_v for i in self.ids]

    def config(self, q):
        qp = np.zeros(self.model.nq)
        for i, qi in zip(self.ids, q):
            j = self.model.joints[i]
            if j.nq == 2:  # continuous: (cos, sin)
                qp[j.idx_q], qp[j.idx_q + 1] = np.cos(qi), np.sin(qi)
            else:
                qp[j.idx_q] = qi
        return qp

    def vel(self, v):
        out = np.zeros(self.model.nv)
        out[self.idx_v] = v
        return out

    def eval(self, s):
        pin, m, d = self.pin, self.model, self.data
        q = self.config(s["q"])
        pin.forwardKinematics(m, d, q)
        pin.updateFramePlacements(m, d)
        links = [d.oMi[i].homogeneous for i in self.ids]
        tool = d.oMf[self.tool].homogeneous
        M = pin.crba(m, d, q).copy()
        M = np.triu(M) + np.triu(M, 1).T
        G = pin.computeGeneralizedGravity(m, d, q).copy()
        tau = pin.rnea(m, d, q, self.vel(s["qd"]), self.vel(s["qdd"])).copy()
        iv = self.idx_v
        return links, tool, M[np.ix_(iv, iv)], G[iv], tau[iv]


class MujocoPeer:
    name = "mujoco"

    def __init__(self, mjcf, doc):
        import mujoco

        self.mj = mujoco
        m = mujoco.MjModel.from_xml_path(mjcf)
        g = np.array(doc["gravity"], dtype=float)
        if np.max(np.abs(m.opt.gravity - g)) > 0:
            raise RuntimeError(f"MJCF gravity {m.opt.gravity} is not the robot file's {g}")
        m.dof_damping[:] = 0.0
        m.dof_armature[:] = 0.0
        m.jnt_stiffness[:] = 0.0
        m.opt.disableflags |= int(mujoco.mjtDisableBit.mjDSBL_CONSTRAINT)
        self.m = m
        self.d = mujoco.MjData(m)
        jids = [mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, n) for n in doc["joints"]]
        if min(jids) < 0:
            raise RuntimeError("MuJoCo model lacks a joint of the robot file")
        self.qadr = [m.jnt_qposadr[j] for j in jids]
        self.vadr = [m.jnt_dofadr[j] for j in jids]
        self.bodies = [m.jnt_bodyid[j] for j in jids]
        self.site = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SITE, "tool")

    def eval(self, s):
        mj, m, d = self.mj, self.m, self.d
        va = self.vadr
        d.qpos[:] = 0.0
        d.qpos[self.qadr] = s["q"]
        # G: bias at zero velocity.
        d.qvel[:] = 0.0
        mj.mj_forward(m, d)
        G = d.qfrc_bias[va].copy()
        M = np.zeros((m.nv, m.nv))
        try:
            mj.mj_fullM(m, d, M)  # MuJoCo >= 3.3: (model, data, dst)
        except TypeError:
            mj.mj_fullM(m, M, d.qM)  # older: (model, dst, qM)
        links = [pose(d.xmat[b].reshape(3, 3), d.xpos[b]) for b in self.bodies]
        tool = pose(d.site_xmat[self.site].reshape(3, 3), d.site_xpos[self.site])
        # RNEA: M qdd + C qd + G.
        d.qvel[:] = 0.0
        d.qvel[va] = s["qd"]
        mj.mj_forward(m, d)
        d.qacc[:] = 0.0
        d.qacc[va] = s["qdd"]
        tau = np.zeros(m.nv)
        mj.mj_rne(m, d, 1, tau)
        return links, tool, M[np.ix_(va, va)], G, tau[va]


def compare(directory, tol):
    results = []
    for path in sorted(glob.glob(os.path.join(directory, "*.json"))):
        if os.path.basename(path) == "results.json":
            continue
        with open(path) as f:
            doc = json.load(f)
        peers = [
            PinocchioPeer(os.path.join(directory, doc["urdf"]), doc),
            MujocoPeer(os.path.join(directory, doc["mjcf"]), doc),
        ]
        for peer in peers:
            worst = dict.fromkeys(QUANTITIES, 0.0)
            scale = dict.fromkeys(QUANTITIES, 0.0)
            for s in doc["states"]:
                links, tool, M, G, tau = peer.eval(s)
                # Imported robots have no link frames to compare (their DH frames are not the
                # URDF's link frames): only the tool.
                fk = max(
                    [float(np.max(np.abs(np.array(a) - b))) for a, b in zip(s["link_frames"], links)]
                    + [float(np.max(np.abs(np.array(s["tool"]) - tool)))]
                )
                got = {
                    "FK": fk,
                    "M": float(np.max(np.abs(np.array(s["M"]) - M))),
                    "G": float(np.max(np.abs(np.array(s["G"]) - G))),
                    "tau": float(np.max(np.abs(np.array(s["tau"]) - tau))),
                }
                size = {
                    "FK": float(np.max(np.abs(np.array(s["tool"])))),
                    "M": float(np.max(np.abs(s["M"]))),
                    "G": float(np.max(np.abs(s["G"]))),
                    "tau": float(np.max(np.abs(s["tau"]))),
                }
                for k in QUANTITIES:
                    worst[k] = max(worst[k], got[k])
                    scale[k] = max(scale[k], size[k])
            results.append(
                {
                    "robot": doc["name"],
                    "dof": doc["dof"],
                    "convention": doc["convention"],
                    "states": len(doc["states"]),
                    "peer": peer.name,
                    "max_abs_diff": worst,
                    "max_abs_value": scale,
                }
            )
    return results


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("dir")
    ap.add_argument("--tol", type=float, default=1e-9)
    ap.add_argument("--json", help="also write the results here")
    args = ap.parse_args()
    import mujoco
    import pinocchio

    results = compare(args.dir, args.tol)
    if not results:
        print(f"no robots in {args.dir}", file=sys.stderr)
        return 2
    print(f"Pinocchio {pinocchio.__version__}, MuJoCo {mujoco.__version__}; tolerance {args.tol:g} (absolute)")
    print(f"{'robot':<24}{'dof':>4} {'DH':<9}{'peer':<10}" + "".join(f"{q:>11}" for q in QUANTITIES))
    failed = False
    for r in results:
        d = r["max_abs_diff"]
        bad = [q for q in QUANTITIES if not d[q] <= args.tol]
        failed |= bool(bad)
        print(
            f"{r['robot']:<24}{r['dof']:>4} {r['convention']:<9}{r['peer']:<10}"
            + "".join(f"{d[q]:>11.2e}" for q in QUANTITIES)
            + ("   FAIL " + ",".join(bad) if bad else "")
        )
    for peer in ("pinocchio", "mujoco"):
        worst = {q: max(r["max_abs_diff"][q] for r in results if r["peer"] == peer) for q in QUANTITIES}
        print(f"{'max over all robots':<38}{peer:<10}" + "".join(f"{worst[q]:>11.2e}" for q in QUANTITIES))
    if args.json:
        with open(args.json, "w") as f:
            json.dump({"tolerance": args.tol, "pinocchio": pinocchio.__version__, "mujoco": mujoco.__version__, "results": results}, f, indent=1)
    print("peers agree" if not failed else "peers DISAGREE beyond the tolerance")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
