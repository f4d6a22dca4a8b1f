#!/usr/bin/env python3
"""Every serial arm of example-robot-data, imported by rpr, against Pinocchio's reduced model.

For each arm of ARMS (a URDF that the PyPI package example-robot-data ships, and a tip
link), this

  1. imports the URDF with `rpr import urdf FILE --tip TIP --out DIR/NAME.toml`;
  2. runs `robot_dump --robot DIR/NAME.toml --out DIR/NAME.json --states N --seed S`
     (tests/examples/robot_dump: random states and rpr's tool pose, geometric Jacobian,
     RNEA torques, CRBA mass matrix and gravity at them);
  3. builds Pinocchio's model of the original URDF (fixed base), locks every joint that
     is not on the path from the root link to TIP at its neutral position (angle or
     offset 0) with pinocchio.buildReducedModel, and compares at the same states:
       FK   the pose of TIP's frame (oMf, 4x4),
       J    getFrameJacobian(TIP, LOCAL_WORLD_ALIGNED): 6 x n, linear rows first, then
            angular, at the frame's origin, world axes (rpr's geometric Jacobian),
       tau  rnea(q, qd, qdd) + damping qd + friction sign(qd) (the URDF's <dynamics>,
            which rpr's tau includes and Pinocchio's rnea does not), M crba(q) (symmetrised), G computeGeneralizedGravity(q),
       Y    computeJointTorqueRegressor(q, qd, qdd) (n x 10 n), its parameters moved from
            Pinocchio's joint frames into rpr's link frames (the same frames for a robot
            file written from the reduced model; for a DH table found by the importer,
            the constant X = oMi^-1 T_i from both frames' world poses),
     with Pinocchio's default gravity (0, 0, -9.81), which a URDF does not override.

Each error is the largest |rpr - Pinocchio| over the states divided by the largest
|Pinocchio value| of that quantity over the states (G: the larger of G's and tau's,
since G vanishes identically for arms that move in a horizontal plane). An arm passes
when every error is <= --tol.

Conventions: rpr's joint variable of a continuous joint is its angle; Pinocchio's
configuration of a continuous joint is (cos q, sin q), mapped so. Joints are matched by
name (rpr's import keeps the URDF's joint names).

    python erd.py --rpr PATH/rpr --dump PATH/robot_dump --out DIR [--states 20] [--seed 452]
                  [--tol 1e-9] [--only NAME,...] [--json FILE] [--markdown FILE] [--list]

Exit status: 0 when every arm was imported and agrees; 1 when an arm disagrees beyond
--tol (or Pinocchio cannot evaluate it); 3 when every compared arm agrees but some could
not be imported (listed with the importer's message).

When the rpr binary predates `--tip` (its `rpr import urdf --help` does not mention it),
the import runs without it, which is only meaningful for a URDF that is one unbranched
chain ending at TIP; the others are reported as needing `--tip`.
"""

import argparse
import json
import os
import subprocess
import sys
import xml.etree.ElementTree as ET

import numpy as np

# (name, path under example-robot-data's robots/, tip link, note)
ARMS = [
    ("ur3", "ur_description/urdf/ur3_robot.urdf", "tool0", ""),
    ("ur3_joint_limited", "ur_description/urdf/ur3_joint_limited_robot.urdf", "tool0", ""),
    ("ur3_gripper", "ur_description/urdf/ur3_gripper.urdf", "tool0", ""),
    ("ur5", "ur_description/urdf/ur5_robot.urdf", "tool0", ""),
    ("ur5_joint_limited", "ur_description/urdf/ur5_joint_limited_robot.urdf", "tool0", ""),
    ("ur5_gripper", "ur_description/urdf/ur5_gripper.urdf", "tool0", ""),
    ("ur10", "ur_description/urdf/ur10_robot.urdf", "tool0", ""),
    ("ur10_joint_limited", "ur_description/urdf/ur10_joint_limited_robot.urdf", "tool0", ""),
    ("panda", "panda_description/urdf/panda.urdf", "panda_hand_tcp", "fingers locked"),
    ("panda_collision", "panda_description/urdf/panda_collision.urdf", "panda_hand_tcp", "fingers locked"),
    ("kinova", "kinova_description/robots/kinova.urdf", "j2s6s200_end_effector", "3 continuous joints"),
    ("so100", "so_arm_description/urdf/so100.urdf", "gripper", "jaw locked"),
    ("so101", "so_arm_description/urdf/so101.urdf", "gripper_frame_link", "jaw locked"),
    ("talos_left_arm", "talos_data/robots/talos_left_arm.urdf", "gripper_left_base_link", "gripper locked"),
    ("double_pendulum", "double_pendulum_description/urdf/double_pendulum.urdf", "link2", ""),
    ("double_pendulum_continuous", "double_pendulum_description/urdf/double_pendulum_continuous.urdf", "link2", "continuous joints"),
    ("double_pendulum_simple", "double_pendulum_description/urdf/double_pendulum_simple.urdf", "link3", ""),
    ("finger_edu", "finger_edu_description/robots/finger_edu.urdf", "finger_tip_link", ""),
    ("TwoDofs", "asr_twodof_description/urdf/TwoDofs.urdf", "Tip", ""),
    ("xarm7", "xarm_description/urdf/xarm7.urdf", "link_eef", ""),
    ("z1", "z1_description/urdf/z1.urdf", "gripperStator", "gripper locked"),
    ("baxter_left_arm", "baxter_description/urdf/baxter.urdf", "left_gripper", "head, right arm, fingers locked"),
    ("baxter_right_arm", "baxter_description/urdf/baxter.urdf", "right_gripper", "head, left arm, fingers locked"),
    ("pr2_left_arm", "pr2_description/urdf/pr2.urdf", "l_gripper_tool_frame", "torso lift + arm; the rest locked"),
    ("pr2_right_arm", "pr2_description/urdf/pr2.urdf", "r_gripper_tool_frame", "torso lift + arm; the rest locked"),
    ("tiago_arm", "tiago_description/robots/tiago_no_hand.urdf", "wrist_ft_tool_link", "torso lift + arm; wheels, head locked"),
    ("anymal_kinova_arm", "anymal_b_simple_description/robots/anymal-kinova.urdf", "j2s6s200_end_effector", "legs locked"),
    ("b1_z1_arm", "b1_description/urdf/b1-z1.urdf", "gripperStator", "legs, gripper locked"),
    ("hextilt_flying_arm_5", "hextilt_description/urdf/hextilt_flying_arm_5.urdf", "flying_arm_5__gripper", ""),
    ("borinot_flying_arm_2", "borinot_description/urdf/borinot_flying_arm_2.urdf", "flying_arm_2__ee", ""),
]

# The package's other URDFs, and why they are not arms checked here.
NOT_ARMS = {
    "ur_description/urdf/ur3.urdf": "not a URDF model: <robot> has no name (urdfdom and Pinocchio refuse it); ur3_robot.urdf is the UR3",
    "a1_description/urdf/a1.urdf": "quadruped",
    "alex_description/urdf/alex_nub_hands.urdf": "humanoid upper body",
    "alex_description/urdf/alex_psyonic_hands.urdf": "humanoid upper body",
    "alex_description/urdf/alex_sake_hands.urdf": "humanoid upper body",
    "alexander_description/urdf/alexander_v1.lowerBodyOnly.urdf": "biped legs",
    "allegro_hand_description/urdf/allegro_left_hand.urdf": "hand (four fingers)",
    "allegro_hand_description/urdf/allegro_right_hand.urdf": "hand (four fingers)",
    "anymal_b_simple_description/robots/anymal.urdf": "quadruped",
    "anymal_c_simple_description/urdf/anymal.urdf": "quadruped",
    "b1_description/urdf/b1.urdf": "quadruped",
    "bolt_description/robots/bolt.urdf": "biped",
    "centauro_description/urdf/centauro.urdf": "wheeled-legged humanoid",
    "g1_description/urdf/g1_29dof_rev_1_0.urdf": "humanoid",
    "g1_description/urdf/g1_29dof_with_hand_rev_1_0.urdf": "humanoid",
    "go1_description/urdf/go1.urdf": "quadruped",
    "go2_description/urdf/go2.urdf": "quadruped",
    "hector_description/robots/quadrotor_base.urdf": "quadrotor, no joints",
    "human_description/robots/human.urdf": "human body",
    "hyq_description/robots/hyq_no_sensors.urdf": "quadruped",
    "icub_description/robots/icub.urdf": "humanoid",
    "icub_description/robots/icub_reduced.urdf": "humanoid",
    "iris_description/robots/iris.urdf": "quadrotor (rotor joints only)",
    "iris_description/robots/iris_simple.urdf": "quadrotor, no joints",
    "laikago_description/urdf/laikago.urdf": "quadruped",
    "quadruped_description/urdf/quadruped.urdf": "quadruped",
    "romeo_description/urdf/romeo.urdf": "humanoid",
    "romeo_description/urdf/romeo_laas_small.urdf": "humanoid",
    "romeo_description/urdf/romeo_small.urdf": "humanoid",
    "simple_humanoid_description/urdf/simple_humanoid.urdf": "humanoid",
    "simple_humanoid_description/urdf/simple_humanoid_classical.urdf": "humanoid",
    "solo_description/robots/solo.urdf": "quadruped",
    "solo_description/robots/solo12.urdf": "quadruped",
    "talos_data/robots/talos_full_v2.urdf": "humanoid (its left arm: talos_left_arm.urdf)",
    "talos_data/robots/talos_full_v2_box.urdf": "humanoid (its left arm: talos_left_arm.urdf)",
    "talos_data/robots/talos_reduced.urdf": "humanoid (its left arm: talos_left_arm.urdf)",
    "talos_data/robots/talos_reduced_box.urdf": "humanoid (its left arm: talos_left_arm.urdf)",
    "talos_data/robots/talos_reduced_corrected.urdf": "humanoid (its left arm: talos_left_arm.urdf)",
    "tiago_description/robots/tiago.urdf": "TIAGo with a hand; its arm is checked on tiago_no_hand.urdf",
    "tiago_description/robots/tiago_dual.urdf": "two-armed TIAGo; its arms are those of tiago_no_hand.urdf",
    "tiago_pro_description/robots/tiago_pro.urdf": "two-armed TIAGo Pro with mimic-joint grippers",
}

QUANTITIES = ("FK", "J", "tau", "M", "G", "Y")


def robots_dir():
    """Where the installed example-robot-data package keeps robots/ (it installs data, no module)."""
    from importlib import metadata

    dist = metadata.distribution("example-robot-data")
    for f in dist.files or []:
        parts = f.parts
        if "robots" in parts and f.name.endswith(".urdf"):
            i = parts.index("robots")
            return os.path.join(str(dist.locate_file("")), *parts[: i + 1]), dist.version
    raise RuntimeError("example-robot-data is installed but ships no robots/*.urdf")


def leaves(urdf):
    root = ET.parse(urdf).getroot()
    parents = {j.find("parent").get("link") for j in root.findall("joint")}
    return [l.get("name") for l in root.findall("link") if l.get("name") not in parents]


def supports_tip(rpr):
    out = subprocess.run([rpr, "import", "urdf", "--help"], capture_output=True, text=True)
    return "--tip" in out.stdout + out.stderr


class Reduced:
    """Pinocchio's model of the URDF reduced to the chain from the root to `tip`."""

    def __init__(self, urdf, tip):
        import pinocchio as pin

        self.pin = pin
        full = pin.buildModelFromUrdf(urdf)
        body = pin.FrameType.BODY  # the link's frame (a joint may have the same name)
        if not full.existBodyName(tip):
            raise RuntimeError(f"Pinocchio has no link {tip!r}")
        j = full.frames[full.getFrameId(tip, body)].parentJoint
        chain = set()
        while j > 0:
            chain.add(j)
            j = full.parents[j]
        lock = [i for i in range(1, full.njoints) if i not in chain]
        self.locked = [full.names[i] for i in lock]
        # buildReducedModel (Pinocchio 4.1.0) looks a locked joint's frame up by name alone
        # and fails when a link has the same name (so100: joint and link "gripper"):
        # rename such joints and their frames first (they are locked, so nothing else changes).
        self.renamed = []
        for i in lock:
            n = full.names[i]
            if sum(f.name == n for f in full.frames) > 1:
                for k, f in enumerate(full.frames):
                    if f.name == n and f.type == pin.FrameType.JOINT:
                        f.name = n + "__locked_joint"
                        full.frames[k] = f
                full.names[i] = n + "__locked_joint"
                self.renamed.append(n)
        self.model = pin.buildReducedModel(full, lock, pin.neutral(full)) if lock else full
        self.data = self.model.createData()
        self.tip = self.model.getFrameId(tip, body)
        self.names = [self.model.names[i] for i in range(1, self.model.njoints)]

    def bind(self, joints):
        m = self.model
        if sorted(joints) != sorted(self.names):
            raise RuntimeError(f"rpr's joints {joints} are not Pinocchio's chain {self.names}")
        self.ids = [m.getJointId(n) for n in joints]
        self.idx_v = [m.joints[i].idx_v for i in self.ids]

    def config(self, q):
        qp = np.zeros(self.model.nq)
        for i, qi in zip(self.ids, q):
            jm = self.model.joints[i]
            if jm.nq == 2:  # continuous: (cos, sin)
                qp[jm.idx_q], qp[jm.idx_q + 1] = np.cos(qi), np.sin(qi)
            elif jm.nq == 1:
                qp[jm.idx_q] = qi
            else:
                raise RuntimeError(f"joint {self.model.names[i]} has nq = {jm.nq}")
        return qp

    def vel(self, v):
        out = np.zeros(self.model.nv)
        out[self.idx_v] = v
        return out

    def eval(self, s):
        pin, m, d = self.pin, self.model, self.data
        q = self.config(s["q"])
        iv = self.idx_v
        pin.framesForwardKinematics(m, d, q)
        fk = d.oMf[self.tip].homogeneous.copy()
        J = pin.computeFrameJacobian(m, d, q, self.tip, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED).copy()
        M = pin.crba(m, d, q).copy()
        M = np.triu(M) + np.triu(M, 1).T
        G = pin.computeGeneralizedGravity(m, d, q).copy()
        # rpr's tau includes the joints' friction read from the URDF's <dynamics damping
        # friction> (viscous b qd and Coulomb fc sign(qd), sign(0) = 0); Pinocchio's parser
        # stores them in model.damping and model.friction, which its rnea leaves out.
        v = self.vel(s["qd"])
        tau = pin.rnea(m, d, q, v, self.vel(s["qdd"])).copy()
        tau += np.asarray(m.damping) * v + np.asarray(m.friction) * np.sign(v)
        Y = pin.computeJointTorqueRegressor(m, d, q, self.vel(s["qd"]), self.vel(s["qdd"])).copy()
        # Pinocchio's parameters are in its joint frames, rpr's in its link frames (the
        # same for a robot file written from the reduced model; a DH table's frames when
        # rpr's importer found one): Y_rpr = Y_pin A, A the change of frame of each link's
        # ten parameters, from the constant X = oMi^-1 T_rpr_i.
        pin.forwardKinematics(m, d, q)
        blocks = []
        for k, i in enumerate(self.ids):
            X = np.linalg.inv(d.oMi[i].homogeneous) @ np.asarray(s["frames"][k], dtype=float)
            blocks.append(Y[np.ix_(iv, range(10 * (i - 1), 10 * i))] @ params_change(X))
        return {"FK": fk, "J": J[:, iv], "tau": tau[iv], "M": M[np.ix_(iv, iv)], "G": G[iv],
                "Y": np.hstack(blocks)}


def params_change(X):
    """A (10 x 10): a link's ten parameters (Pinocchio's order: m, m c, I about the origin
    xx xy yy xz yz zz) in frame r, to those in frame p, where X = (R, t) is r's pose in p:
    h_p = R h_r + m t, I_p = R I_r R^T + 2 (t . R h_r) E - (R h_r) t^T - t (R h_r)^T
    + m (|t|^2 E - t t^T)."""
    R, t = X[:3, :3], X[:3, 3]
    sym = [(0, 0), (0, 1), (1, 1), (0, 2), (1, 2), (2, 2)]
    A = np.zeros((10, 10))
    for c in range(10):
        e = np.zeros(10)
        e[c] = 1.0
        m, h = e[0], e[1:4]
        I = np.zeros((3, 3))
        for v, (a, b) in zip(e[4:], sym):
            I[a, b] = I[b, a] = v
        Rh = R @ h
        Ip = R @ I @ R.T + 2.0 * (t @ Rh) * np.eye(3) - np.outer(Rh, t) - np.outer(t, Rh) \
            + m * ((t @ t) * np.eye(3) - np.outer(t, t))
        A[:, c] = np.concatenate([[m], Rh + m * t, [Ip[a, b] for a, b in sym]])
    return A


def toml_number(x):
    return repr(float(x))


def toml_vec(v):
    return "[" + ", ".join(toml_number(x) for x in v) + "]"


def toml_from_reduced(peer, title):
    """A robot file written from Pinocchio's reduced model, not by rpr's importer: one
    joint per chain joint with `origin` = Pinocchio's jointPlacement (xyz, rpy), its axis,
    the (already folded) inertia, its friction (model.damping, model.friction), and the tip
    frame's placement as the tool. Comparing it
    checks rpr's joint model (FK, J, RNEA, CRBA, G with general placements) on the arm
    whatever the importer does."""
    pin, m = peer.pin, peer.model
    lines = [f"# Written by scripts/peers/erd.py from Pinocchio's reduced model of {title}.",
             f'name = "{title} (from Pinocchio)"', "gravity = " + toml_vec(m.gravity.linear), ""]
    for i in range(1, m.njoints):
        jm = m.joints[i]
        short = jm.shortname().replace("JointModel", "")
        e = jm.extract()
        if short in ("RX", "RY", "RZ", "RUBX", "RUBY", "RUBZ", "PX", "PY", "PZ"):
            axis = {"X": [1.0, 0.0, 0.0], "Y": [0.0, 1.0, 0.0], "Z": [0.0, 0.0, 1.0]}[short[-1]]
        elif short in ("RevoluteUnaligned", "RevoluteUnboundedUnaligned", "PrismaticUnaligned"):
            axis = list(e.axis)
        else:
            raise RuntimeError(f"joint {m.names[i]}: Pinocchio joint type {short} has no rpr counterpart")
        kind = "prismatic" if short.startswith("P") else "revolute"
        unbounded = short.startswith("RUB") or short == "RevoluteUnboundedUnaligned"
        pl = m.jointPlacements[i]
        lines += ["[[joint]]", f'name = "{m.names[i]}"', f'kind = "{kind}"',
                  f"origin = {{ xyz = {toml_vec(pl.translation)}, rpy = {toml_vec(pin.rpy.matrixToRpy(pl.rotation))} }}",
                  f"axis = {toml_vec(axis)}"]
        if not unbounded:
            lo, hi = m.lowerPositionLimit[jm.idx_q], m.upperPositionLimit[jm.idx_q]
            lines.append(f"limits = {{ lower = {toml_number(lo)}, upper = {toml_number(hi)} }}")
        # The URDF's <dynamics> as Pinocchio's parser stored them (compared with Pinocchio's
        # rnea plus that friction, as for the imported file).
        b, fc = m.damping[jm.idx_v], m.friction[jm.idx_v]
        if b or fc:
            lines.append(f"friction = {{ viscous = {toml_number(b)}, coulomb = {toml_number(fc)} }}")
        inertia = m.inertias[i]
        I = inertia.inertia
        lines += ["[joint.link]", f"mass = {toml_number(inertia.mass)}", f"com = {toml_vec(inertia.lever)}",
                  f"inertia = {{ ixx = {toml_number(I[0, 0])}, iyy = {toml_number(I[1, 1])}, izz = {toml_number(I[2, 2])}, "
                  f"ixy = {toml_number(I[0, 1])}, ixz = {toml_number(I[0, 2])}, iyz = {toml_number(I[1, 2])} }}", ""]
    if any(m.parents[i] != i - 1 for i in range(1, m.njoints)):
        raise RuntimeError("the reduced model is not one chain in joint order")
    f = m.frames[peer.tip]
    if f.parentJoint != m.njoints - 1:
        raise RuntimeError("the tip frame is not on the last joint of the chain")
    lines += ["[tool]", f"xyz = {toml_vec(f.placement.translation)}",
              f"rpy = {toml_vec(pin.rpy.matrixToRpy(f.placement.rotation))}", ""]
    return "\n".join(lines)


def compare_arm(urdf, tip, doc):
    peer = Reduced(urdf, tip)
    peer.bind(doc["joints"])
    diff = dict.fromkeys(QUANTITIES, 0.0)
    scale = dict.fromkeys(QUANTITIES, 0.0)
    for s in doc["states"]:
        ref = peer.eval(s)
        got = {"FK": s["tool"], "J": s["J"], "tau": s["tau"], "M": s["M"], "G": s["G"], "Y": s["Y"]}
        for k in QUANTITIES:
            a, b = np.asarray(got[k], dtype=float), ref[k]
            if a.shape != b.shape:
                raise RuntimeError(f"{k}: rpr's shape {a.shape}, Pinocchio's {b.shape}")
            diff[k] = max(diff[k], float(np.max(np.abs(a - b))))
            scale[k] = max(scale[k], float(np.max(np.abs(b))))
    scale["G"] = max(scale["G"], scale["tau"])
    rel = {k: (diff[k] / scale[k] if scale[k] > 0 else diff[k]) for k in QUANTITIES}
    g = np.asarray(doc["gravity"], dtype=float)
    gravity_ok = bool(np.array_equal(g, peer.model.gravity.linear))
    return {
        "dof": doc["dof"],
        "states": len(doc["states"]),
        "locked": peer.locked,
        "renamed_for_pinocchio": peer.renamed,
        "max_abs_diff": diff,
        "max_abs_value": scale,
        "rel": rel,
        "gravity": g.tolist(),
        "gravity_ok": gravity_ok,
        "warnings": doc.get("warnings", []),
    }


def run(cmd):
    return subprocess.run(cmd, capture_output=True, text=True)


def first_line(text):
    lines = [l for l in text.strip().splitlines() if l.strip()]
    return lines[0] if lines else ""


def check_one(args, robots, with_tip, arm, source):
    """One arm from one source ("import": rpr's URDF import; "pinocchio": a robot file
    written from Pinocchio's reduced model): its result row."""
    name, rel, tip, note = arm
    urdf = os.path.join(robots, rel)
    row = {"robot": name, "source": source, "urdf": rel, "tip": tip, "note": note}
    stem = os.path.join(args.out, f"{name}.{source}")
    toml, dump = stem + ".toml", stem + ".json"
    if source == "import":
        tip_args = ["--tip", tip] if with_tip else []
        row["command"] = " ".join(["rpr", "import", "urdf", f"ROBOTS/{rel}"] + tip_args + ["--out", f"{name}.toml"])
        ends = leaves(urdf)
        if not with_tip and ends != [tip]:
            row["status"] = "not imported"
            shape = f"a tree ({len(ends)} leaf links)" if len(ends) > 1 else f"a chain that goes on past the tip (to {ends[0]})"
            row["why"] = f"the URDF is {shape}: needs --tip {tip}, which this rpr lacks"
            return row
        r = run([args.rpr, "import", "urdf", urdf] + tip_args + ["--out", toml])
        row["import_stderr"] = r.stderr.strip()
        if r.returncode != 0:
            row["status"] = "not imported"
            row["why"] = first_line(r.stderr).replace(os.path.join(robots, ""), "ROBOTS/") or f"exit status {r.returncode}"
            return row
    else:
        try:
            peer = Reduced(urdf, tip)
            with open(toml, "w") as f:
                f.write(toml_from_reduced(peer, name))
        except Exception as e:
            row["status"] = "FAIL"
            row["why"] = f"cannot write the robot file from Pinocchio: {e}"
            return row
    r = run([args.dump, "--robot", toml, "--out", dump, "--states", str(args.states), "--seed", str(args.seed)])
    if r.returncode != 0:
        row["status"] = "FAIL"
        row["why"] = "robot_dump: " + first_line(r.stderr)
        return row
    with open(dump) as f:
        doc = json.load(f)
    try:
        row.update(compare_arm(urdf, tip, doc))
    except Exception as e:  # a disagreement in structure is a failure, not a crash
        row["status"] = "FAIL"
        row["why"] = f"Pinocchio: {e}"
        return row
    bad = [k for k in QUANTITIES if not row["rel"][k] <= args.tol]
    if not row["gravity_ok"]:
        bad.append("gravity")
    row["status"] = "pass" if not bad else "FAIL"
    if bad:
        row["why"] = "beyond tolerance: " + ", ".join(bad)
    return row


def markdown(results, sources):
    """The results as one Markdown table per source."""
    titles = {"import": "robot files from `rpr import urdf FILE --tip TIP`",
              "pinocchio": "robot files written from Pinocchio's reduced model (rpr's joint model alone)"}
    out = []
    for source in sources:
        out += [f"{titles[source]}:", "",
                "| robot | URDF (`robots/...`) | tip | dof | FK | J | tau | M | G | Y | result |",
                "|---|---|---|---|---|---|---|---|---|---|---|"]
        for r in results:
            if r["source"] != source:
                continue
            head = f"| {r['robot']} | `{r['urdf']}` | `{r['tip']}` |"
            if "rel" in r:
                cells = " | ".join(f"{r['rel'][q]:.1e}" for q in QUANTITIES)
                res = r["status"] + (f" ({r['why']})" if r.get("why") else "")
                out.append(f"{head} {r['dof']} | {cells} | {res} |")
            else:
                why = r["why"].replace("|", "\\|").replace("<", "&lt;").replace(">", "&gt;")
                out.append(f"{head} – | – | – | – | – | – | – | {r['status']}: {why} |")
        out.append("")
    return "\n".join(out)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--rpr", help="the rpr binary")
    ap.add_argument("--dump", help="the robot_dump example binary")
    ap.add_argument("--out", help="working directory (robot files, dumps, results)")
    ap.add_argument("--states", type=int, default=20)
    ap.add_argument("--seed", type=int, default=452)
    ap.add_argument("--tol", type=float, default=1e-9)
    ap.add_argument("--only", help="comma-separated arm names")
    ap.add_argument("--source", choices=("import", "pinocchio", "both"), default="both",
                    help="robot files from rpr's import (the check), from Pinocchio's reduced model (rpr's joint model alone), or both (default)")
    ap.add_argument("--json", help="write the results here (default OUT/erd-results.json)")
    ap.add_argument("--markdown", help="also write the results table here (Markdown)")
    ap.add_argument("--list", action="store_true", help="list the arms and the package's URDFs, and exit")
    args = ap.parse_args()

    robots, erd_version = robots_dir()
    if args.list:
        print(f"example-robot-data {erd_version}: {robots}")
        print("arms checked:")
        for name, rel, tip, note in ARMS:
            print(f"  {name:<28} {rel:<62} tip {tip}" + (f"  ({note})" if note else ""))
        shipped = sorted(
            os.path.relpath(os.path.join(d, f), robots)
            for d, _, files in os.walk(robots)
            for f in files
            if f.endswith(".urdf")
        )
        checked = {a[1] for a in ARMS}
        print("the package's other URDFs:")
        for rel in shipped:
            if rel not in checked:
                print(f"  {rel:<62} {NOT_ARMS.get(rel, 'NOT CLASSIFIED: new in this version?')}")
        return 0
    if not (args.rpr and args.dump and args.out):
        ap.error("--rpr, --dump and --out are required")
    import pinocchio

    os.makedirs(args.out, exist_ok=True)
    only = set(args.only.split(",")) if args.only else None
    unknown = (only or set()) - {a[0] for a in ARMS}
    if unknown:
        ap.error(f"unknown arms: {sorted(unknown)}")
    sources = ("import", "pinocchio") if args.source == "both" else (args.source,)
    with_tip = supports_tip(args.rpr)
    results = []
    for arm in ARMS:
        if only and arm[0] not in only:
            continue
        for source in sources:
            results.append(check_one(args, robots, with_tip, arm, source))

    print(f"example-robot-data {erd_version} ({robots}), Pinocchio {pinocchio.__version__}; "
          f"{args.states} states (seed {args.seed}); tolerance {args.tol:g} relative; rpr import --tip: {'yes' if with_tip else 'no'}")
    print(f"{'robot':<28}{'source':<11}{'dof':>4}" + "".join(f"{q:>10}" for q in QUANTITIES) + "  result")
    for r in results:
        if "rel" in r:
            cells = "".join(f"{r['rel'][q]:>10.1e}" for q in QUANTITIES)
            print(f"{r['robot']:<28}{r['source']:<11}{r['dof']:>4}" + cells + f"  {r['status']}" + (f" ({r['why']})" if r.get("why") else ""))
        else:
            print(f"{r['robot']:<28}{r['source']:<11}{'-':>4}" + "".join(f"{'-':>10}" for q in QUANTITIES) + f"  {r['status']}: {r['why']}")
    for source in sources:
        compared = [r for r in results if "rel" in r and r["source"] == source]
        if compared:
            print(f"{'max over compared arms':<28}{source:<11}{'':>4}" + "".join(f"{max(r['rel'][q] for r in compared):>10.1e}" for q in QUANTITIES))
    counts = {k: sum(r["status"] == k for r in results) for k in ("pass", "FAIL", "not imported")}
    print(f"{counts['pass']} passed, {counts['FAIL']} failed, {counts['not imported']} not imported")

    out_json = args.json or os.path.join(args.out, "erd-results.json")
    with open(out_json, "w") as f:
        json.dump({"example_robot_data": erd_version, "pinocchio": pinocchio.__version__, "states": args.states,
                   "seed": args.seed, "tolerance": args.tol, "rpr_has_tip": with_tip, "results": results}, f, indent=1)
    if args.markdown:
        with open(args.markdown, "w") as f:
            f.write(markdown(results, sources))
    if counts["FAIL"]:
        return 1
    return 3 if counts["not imported"] else 0


if __name__ == "__main__":
    sys.exit(main())
