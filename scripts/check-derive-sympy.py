#!/usr/bin/env python3
"""Reads every entry of `rpr derive --format json` with SymPy's sympify (unchanged) and
checks the report arm's M and G against PHYSICS.md's closed forms symbolically, and M, G,
tau numerically against `rpr dynamics`; then the same arm with armature and viscous and
Coulomb friction (SymPy's `sign`, 0 at 0, read from the JSON's `sign( )`), its tau and M
against `rpr dynamics` at rates with exact zeros. Optional (needs sympy); not part of CI.

usage: scripts/check-derive-sympy.py [path/to/rpr]
"""
import json
import os
import subprocess
import sys
import tempfile

import sympy as sp

rpr = sys.argv[1] if len(sys.argv) > 1 else "target/release/rpr"
out = subprocess.run([rpr, "derive", "--format", "json", "--what", "fk,J,M,C,V,G,tau"],
                     check=True, capture_output=True, text=True).stdout
d = json.loads(out)
E = {k: [[sp.sympify(e) for e in row] for row in d[k]] for k in ["T", "J", "M", "C"]}
V = {k: [sp.sympify(e) for e in d[k]] for k in ["V", "G", "tau"]}
m1, m2, m3, l1, l3, g, q1, q2, q3 = sp.symbols("m1 m2 m3 l1 l3 g q1 q2 q3")
c1, s1, c3, s3, c13 = sp.cos(q1), sp.sin(q1), sp.cos(q3), sp.sin(q3), sp.cos(q1 + q3)
d2 = q2
physics = {
    (0, 0): m1*l1**2/3 + (m2+m3)*(l1**2 + d2**2) + m3*(l3**2/3 + l1*l3*c3 - l3*d2*s3),
    (0, 1): -(m2+m3)*l1 - m3*l3*c3/2,
    (0, 2): m3*l3**2/3 + m3*l3*(l1*c3 - d2*s3)/2,
    (1, 1): m2 + m3,
    (1, 2): -m3*l3*c3/2,
    (2, 2): m3*l3**2/3,
}
for (i, j), want in physics.items():
    assert sp.simplify(E["M"][i][j] - want) == 0, (i, j, E["M"][i][j])
G = [g*(m1*l1*c1/2 + (m2+m3)*(l1*c1 + d2*s1) + m3*l3*c13/2), -(m2+m3)*g*c1, m3*g*l3*c13/2]
for i in range(3):
    assert sp.simplify(V["G"][i] - G[i]) == 0, (i, V["G"][i])
# numerically against rpr dynamics
q, qd, qdd = [0.3, 1.7, -0.4], [0.5, -0.2, 1.1], [0.1, 0.3, -0.7]


def dynamics(robot_args, q, qd, qdd):
    """`rpr [--robot FILE] dynamics` at (q, qd, qdd), as JSON."""
    args = [rpr, *robot_args, "dynamics", "--q", ",".join(map(str, q)), "--qd", ",".join(map(str, qd)),
            "--qdd", ",".join(map(str, qdd)), "--format", "json"]
    return json.loads(subprocess.run(args, check=True, capture_output=True, text=True).stdout)


def substitutions(d, q, qd, qdd):
    """The JSON's parameters at their values and the joint variables at (q, qd, qdd)."""
    subs = {sp.Symbol(k): v["value"] for k, v in d["parameters"].items()}
    for i in range(len(q)):
        subs[sp.Symbol(f"q{i+1}")] = q[i]
        subs[sp.Symbol(f"qd{i+1}")] = qd[i]
        subs[sp.Symbol(f"qdd{i+1}")] = qdd[i]
    return subs


dyn = dynamics([], q, qd, qdd)
subs = substitutions(d, q, qd, qdd)
for i in range(3):
    assert abs(float(V["tau"][i].subs(subs)) - dyn["tau"][i]) < 1e-9, i
    assert abs(float(V["G"][i].subs(subs)) - dyn["G"][i]) < 1e-9, i
    for j in range(3):
        assert abs(float(E["M"][i][j].subs(subs)) - dyn["M"][i][j]) < 1e-9, (i, j)

# the arm with drive terms: joint 1 armature, viscous and Coulomb friction, joint 2 Coulomb only
with open("configs/rpr.toml") as f:
    text = f.read()
lim1 = 'limits = { lower = "-pi", upper = "pi", velocity = 3.0, effort = 150.0 }'
lim2 = "limits = { lower = 0.0, upper = 6.0, velocity = 4.0, effort = 100.0 }"
assert lim1 in text and lim2 in text, "configs/rpr.toml's limits moved: update this script"
text = text.replace(lim1, lim1 + "\narmature = 0.2\nfriction = { viscous = 0.5, coulomb = 1.5 }", 1)
text = text.replace(lim2, lim2 + "\nfriction = { coulomb = 2.0 }", 1)
with tempfile.TemporaryDirectory() as tmp:
    path = os.path.join(tmp, "friction.toml")
    with open(path, "w") as f:
        f.write(text)
    for form in ["expanded", "newton-euler"]:
        d = json.loads(subprocess.run([rpr, "--robot", path, "derive", "--form", form, "--format", "json",
                                       "--what", "M,tau"], check=True, capture_output=True, text=True).stdout)
        assert "sign( )" in d["grammar"] and "drive_terms" in d, d.get("grammar")
        seq = [(sp.Symbol(x["name"]), sp.sympify(x["expr"])) for x in d.get("intermediates", [])]
        tau = [sp.sympify(e) for e in d["tau"]]
        assert tau[0].has(sp.sign) and tau[1].has(sp.sign) and not tau[2].has(sp.sign), tau
        for qd in ([0.5, -0.2, 1.1], [0.0, 0.0, 0.4], [-0.3, 0.0, 0.0]):
            dyn = dynamics(["--robot", path], q, qd, qdd)
            subs = substitutions(d, q, qd, qdd)
            for name, expr in seq:
                subs[name] = float(expr.subs(subs))
            for i in range(3):
                got = float(tau[i].subs(subs))
                assert abs(got - dyn["tau"][i]) < 1e-9 * max(1.0, abs(dyn["tau"][i])), (form, qd, i, got)
            if form == "expanded":
                for i in range(3):
                    for j in range(3):
                        got = float(sp.sympify(d["M"][i][j]).subs(subs))
                        assert abs(got - dyn["M"][i][j]) < 1e-9, (i, j, got)
print("ok: every entry sympifies; M and G equal PHYSICS.md; M, G, tau equal rpr dynamics,")
print("    also with armature and friction (both forms, rates with exact zeros)")
