#!/usr/bin/env python3
"""Generates special_tables.h: piecewise polynomial tables for erfcx and
Dawson's integral, and the thin-segment series of the colour weights.

Run: python3 cpp/integrate/gen_special_tables.py > cpp/integrate/special_tables.h
Needs mpmath (only to generate; the C++ has no dependency). The script checks
every table against mpmath in double-precision Horner evaluation and fails
if the relative error exceeds the bound stated in the header.
"""
import sys
from fractions import Fraction
from math import comb, factorial

import mpmath as mp

mp.mp.dps = 40
N = 100          # intervals in y = 4 / (4 + x), y in (0, 1]
K0 = 7           # first interval used: y >= 0.07, i.e. x <= 53 (x >= 50 is asymptotic)
DAW_DIVX_FROM = 80  # for y >= 0.8 (x <= 1) the Dawson table holds F(x) / x
DEG = {"erfcx": 6, "dawson": 8}
BOUND = 4e-16    # max relative error accepted for each table
THIN_ORDER = 9   # total degree of the thin-segment series in (a, b)
LOW_ORDER = 4    # the table integrator's short series, for max(a, b) <= LOW_R
LOW_R = 2.0 ** -6


def erfcx(x):
    return mp.erfc(x) * mp.exp(x * x)


def dawson(x):
    return mp.sqrt(mp.pi) / 2 * mp.exp(-x * x) * mp.erfi(x)


def horner(c, t):
    r = 0.0
    for ci in reversed(c):
        r = r * t + ci
    return r


def fit(f, k, n, divx):
    def g(t):
        y = (k + mp.mpf("0.5") + t) / N
        x = 4 / y - 4
        v = f(x)
        if divx:
            return mp.mpf(1) if x == 0 else v / x
        return v
    # Interpolate at Chebyshev nodes of t in [-1/2, 1/2]; monomials in t are
    # well conditioned on so short an interval.
    nodes = [mp.cos(mp.pi * (j + mp.mpf(1) / 2) / (n + 1)) / 2 for j in range(n + 1)]
    A = mp.matrix([[t ** i for i in range(n + 1)] for t in nodes])
    c = mp.lu_solve(A, mp.matrix([g(t) for t in nodes]))
    c = [float(c[i]) for i in range(n + 1)]
    worst = 0.0
    for j in range(81):
        t = -0.5 + j / 80.0
        ex = g(mp.mpf(t))
        worst = max(worst, float(abs((horner(c, t) - ex) / ex)))
    return c, worst


def table(name, f):
    rows, worst = [], 0.0
    for k in range(K0, N):
        divx = name == "dawson" and k >= DAW_DIVX_FROM
        c, w = fit(f, k, DEG[name], divx)
        worst = max(worst, w)
        rows.append(c)
    if worst > BOUND:
        sys.exit(f"{name}: table error {worst:g} exceeds {BOUND:g}")
    return rows, worst


def check_asymptotic():
    # x >= 50: erfcx = 1/(sqrt(pi) x) sum (-1)^n (2n-1)!!/(2x^2)^n, F = 1/(2x) sum (2n-1)!!/(2x^2)^n
    worst = 0.0
    for x in [50, 50.5, 60, 100, 1e3, 1e8]:
        z = 1.0 / (x * x)
        se = 1 + z * (-0.5 + z * (0.75 + z * (-1.875 + z * (6.5625 + z * -29.53125))))
        sd = 1 + z * (0.5 + z * (0.75 + z * (1.875 + z * (6.5625 + z * 29.53125))))
        e1 = abs(se / (1.7724538509055160273 * x) / erfcx(mp.mpf(x)) - 1)
        e2 = abs(sd / (2 * x) / dawson(mp.mpf(x)) - 1)
        worst = max(worst, float(e1), float(e2))
    if worst > BOUND:
        sys.exit(f"asymptotic error {worst:g}")
    return worst


def thin_series(order):
    # phi = a (x - x^2/2) + b x^2/2; polynomials as {(i, j, p): coeff} for a^i b^j x^p.
    phi = {(1, 0, 1): Fraction(1), (1, 0, 2): Fraction(-1, 2), (0, 1, 2): Fraction(1, 2)}
    powk = {(0, 0, 0): Fraction(1)}
    wf, wb = {}, {}
    for k in range(1, order + 1):
        nxt = {}
        for (i, j, p), c in powk.items():
            for (i2, j2, p2), c2 in phi.items():
                key = (i + i2, j + j2, p + p2)
                nxt[key] = nxt.get(key, 0) + c * c2
        powk = nxt
        integ = {}
        for (i, j, p), c in powk.items():
            integ[(i, j)] = integ.get((i, j), 0) + c / (p + 1)
        sgn = Fraction((-1) ** (k + 1), factorial(k))
        for key, c in integ.items():
            wf[key] = wf.get(key, 0) + sgn * c          # 1 - Psi = -sum (-1)^k/k! int phi^k
            wb[key] = wb.get(key, 0) - sgn * c          # Psi - zeta, Psi part
        for i in range(k + 1):                          # minus zeta = sum (-m)^k / k!
            key = (i, k - i)
            wb[key] = wb.get(key, 0) + sgn * Fraction(comb(k, i), 2 ** k)
    return wf, wb


def series_code(wf, wb, order):
    # Both weights at once as 2-lane vectors (wf, wb): Horner in a of polynomials in b,
    # sum_i a^i Q_i(b). Halves the instruction count where the vector lanes exist.
    def pair(i, j):
        return f"V{{{float(wf.get((i, j), 0))!r}, {float(wb.get((i, j), 0))!r}}}"
    lines = []
    for i in range(order + 1):
        expr = ""
        for j in reversed(range(order + 1 - i)):
            expr = pair(i, j) if expr == "" else f"{pair(i, j)} + vb * ({expr})"
        lines.append(f"  const V q{i} = {expr};")
    expr = f"q{order}"
    for i in reversed(range(order)):
        expr = f"q{i} + va * ({expr})"
    lines.append(f"  const V w = {expr};")
    lines.append("  *wf = w[0];")
    lines.append("  *wb = w[1];")
    return "\n".join(lines)


def check_thin(wf, wb, order, r):
    worst = 0.0
    for a, b in [(0, r), (r, 0), (r, r), (r, r / 3), (r / 3, r), (1e-3 * r, r), (r, 1e-3 * r)]:
        a, b = mp.mpf(a), mp.mpf(b)
        phi = lambda x: a * x + (b - a) * x * x / 2
        psi = mp.quad(lambda x: mp.exp(-phi(x)), [0, 1])
        ex_f, ex_b = 1 - psi, psi - mp.exp(-(a + b) / 2)
        sf = sum(float(c) * float(a) ** i * float(b) ** j for (i, j), c in wf.items())
        sb = sum(float(c) * float(b) ** j * float(a) ** i for (i, j), c in wb.items())
        worst = max(worst, float(abs(sf / ex_f - 1)), float(abs(sb / ex_b - 1)))
    return worst


def main():
    out = []
    w = sys.stdout.write
    ex_rows, ex_w = table("erfcx", erfcx)
    dw_rows, dw_w = table("dawson", dawson)
    as_w = check_asymptotic()
    wf, wb = thin_series(THIN_ORDER)
    thin_r = 0.125
    th_w = check_thin(wf, wb, THIN_ORDER, thin_r)
    if th_w > 1e-13:
        sys.exit(f"thin series error {th_w:g}")
    w("// Generated by gen_special_tables.py: do not edit.\n")
    w(f"// Max relative error in double Horner vs mpmath: erfcx {ex_w:.2g}, Dawson {dw_w:.2g},\n")
    w(f"// asymptotic x >= 50 {as_w:.2g}; thin series (order {THIN_ORDER}) for max(a, b) <= {thin_r}: {th_w:.2g}.\n")
    w("#pragma once\n\nnamespace zsweep {\nnamespace special {\n\n")
    w(f"constexpr int kTableN = {N};\nconstexpr int kTableK0 = {K0};\nconstexpr int kDawsonDivXFrom = {DAW_DIVX_FROM};\n")
    w(f"constexpr double kThinMax = {thin_r};\n\n")
    for name, rows in (("kErfcx", ex_rows), ("kDawson", dw_rows)):
        deg = len(rows[0]) - 1
        w(f"// Row k - kTableK0: coefficients c0..c{deg} in t = {N} y - k - 0.5, y = 4 / (4 + x).\n")
        w(f"alignas(64) constexpr double {name}[{len(rows)}][{deg + 1}] = {{\n")
        for r in rows:
            w("    {" + ", ".join(repr(v) for v in r) + "},\n")
        w("};\n\n")
    w("// Colour weights of a thin linear piece as a series in the optical depths a, b.\n")
    w("inline void thinWeights(double a, double b, double* wf, double* wb) {\n")
    w("  typedef double V __attribute__((vector_size(16)));\n")
    w("  const V va = {a, a}, vb = {b, b};\n")
    w(series_code(wf, wb, THIN_ORDER) + "\n")
    w("}\n\n")
    lo_f, lo_b = thin_series(LOW_ORDER)
    lo_w = check_thin(lo_f, lo_b, LOW_ORDER, LOW_R)
    if lo_w > 1e-9:
        sys.exit(f"low-order thin series error {lo_w:g}")
    w(f"// Order {LOW_ORDER} of the same series for the table integrator: relative error {lo_w:.2g}\n")
    w(f"// for max(a, b) <= kThinLowMax.\n")
    w(f"constexpr double kThinLowMax = {LOW_R!r};\n")
    w("inline void thinWeightsLow(double a, double b, double* wf, double* wb) {\n")
    w("  typedef double V __attribute__((vector_size(16)));\n")
    w("  const V va = {a, a}, vb = {b, b};\n")
    w(series_code(lo_f, lo_b, LOW_ORDER) + "\n")
    w("}\n\n}  // namespace special\n}  // namespace zsweep\n")


main()
