#!/usr/bin/env python3
"""Reproduces the sin/cos polynomial coefficients of crates/rpr-dh/src/trig.rs.

sin r = r + r z S(z), cos r = 1 - z/2 + z^2 C(z), z = r^2 in [0, 0.6169] (>= (pi/4)^2).
S and C are degree-5 Chebyshev fits (near-minimax) in 50-digit arithmetic, rounded to
doubles; the script prints them and the worst error of sin and cos they give on a dense
grid (weighted by z and z^2, i.e. the error of the final sin r and cos r).

Needs mpmath (ships with sympy): python3 scripts/trig-coefficients.py
"""
import mpmath as mp

mp.mp.dps = 50
ZMAX = mp.mpf("0.6169")


def s_exact(z):
    if z == 0:
        return mp.mpf(-1) / 6
    r = mp.sqrt(z)
    return (mp.sin(r) - r) / (r * z)


def c_exact(z):
    if z == 0:
        return mp.mpf(1) / 24
    r = mp.sqrt(z)
    return (mp.cos(r) - 1 + z / 2) / (z * z)


for name, f, weight in [("S", s_exact, lambda z: z), ("C", c_exact, lambda z: z * z)]:
    poly = mp.chebyfit(f, [0, ZMAX], 6)
    coeffs = [float(c) for c in poly]  # highest degree first
    worst = max(
        abs((mp.polyval([mp.mpf(c) for c in coeffs], z) - f(z)) * weight(z))
        for z in (ZMAX * i / 4000 for i in range(4001))
    )
    for k, c in enumerate(reversed(coeffs)):
        print(f"const {name}{k}: f64 = {c!r};")
    print(f"// worst error of {'sin' if name == 'S' else 'cos'}: {mp.nstr(worst, 3)}")
