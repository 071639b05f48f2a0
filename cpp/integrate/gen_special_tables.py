#!/usr/bin/env python3
"""Generates special_tables.h: piecewise polynomial tables for erfcx and
Dawson's integral, and the tiered series of the colour weights of a linear
piece (seriesWeights, the exact integrator's path for max(a, b) <= SERIES_TIERS[-1]).

Run: python3 cpp/integrate/gen_special_tables.py > cpp/integrate/special_tables.h
(about 80 s). special_tables.cpp holds the one definition of its coefficient arrays. Needs mpmath (only to generate; the C++ has no dependency).
The script checks every table against mpmath in double-precision evaluation and
fails if the relative error exceeds the bound stated in the header.

The series tiers. In s = a + b and t = b - a (a = tau_f D, b = tau_b D),
  zh = (wf + wb) / 2 = (1 - zeta) / 2 = -expm1(-s / 2) / 2        (degree nz in s)
  dh = (wf - wb) / 2 = sum d_ik s^i t^k                            (total degree nd)
so wf = zh + dh, wb = zh - dh, zeta = 1 - 2 zh. |dh| <= zh / 3, so wf and wb
inherit zh's relative accuracy with no cancellation, and only the bivariate dh
needs the two lanes: dh = E(s, t^2) + t O(s, t^2) with (E, O) one 2-lane vector.
Each tier's polynomials are near-minimax fits (Lawson-weighted least squares in
mpmath) of the exact series over the whole square max(a, b) <= r, relative to
zh; the terms of degree <= 1 keep their Taylor values, so the relative error
vanishes as max(a, b) -> 0. The check evaluates the emitted code's exact
operation sequence in Python floats (IEEE double, as the C++ without FMA) against
mpmath at ~3000 points per tier, including a = 0, b = 0, a = b and nearly equal.
"""
import random
import sys
from fractions import Fraction
from math import comb, cos, factorial, pi

import mpmath as mp

mp.mp.dps = 40
N = 100          # intervals in y = 4 / (4 + x), y in (0, 1]
K0 = 7           # first interval used: y >= 0.07, i.e. x <= 53 (x >= 50 is asymptotic)
DAW_DIVX_FROM = 80  # for y >= 0.8 (x <= 1) the Dawson table holds F(x) / x
DEG = {"erfcx": 6, "dawson": 8}
BOUND = 4e-16    # max relative error accepted for each table
# Series tiers (r, nd, nz): used for max(a, b) <= r (and above the previous r).
SERIES_TIERS = [(2.0 ** -5.5, 6, 7), (2.0 ** -3, 8, 8), (1.0, 12, 12)]
THIN_TIER_MAX = 0.125  # tiers up to here: degree-1 terms from a and b, zeta = 1 - (wf + wb) (see Tier)
SERIES_M = 34          # order of the exact series the tiers are fitted to (terms < 1e-33 at max(a, b) = 1)
SERIES_METHOD_BOUND = [6e-17, 6e-17, 8e-17]   # max relative error of the fitted polynomials, per tier
SERIES_BOUND = [4e-16, 4e-16, 5e-16]   # max relative error of wf, wb and zeta in double, per tier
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


# ---------------------------------------------------------------------------
# Tiered series of the colour weights in s = a + b, t = b - a.

def st_series(order):
    """Exact series of zh (dict i -> coeff of s^i) and dh (dict (i, k) -> coeff of s^i t^k)."""
    wf, wb = thin_series(order)
    dh = {}
    for key in set(wf) | set(wb):
        i, j = key
        c = (wf.get(key, 0) - wb.get(key, 0)) / 2
        # a^i b^j = ((s - t) / 2)^i ((s + t) / 2)^j
        for p in range(i + 1):
            for q in range(j + 1):
                k = (i - p + j - q, p + q)
                dh[k] = dh.get(k, 0) + c * comb(i, p) * (-1) ** p * comb(j, q) / Fraction(2) ** (i + j)
    dh = {k: v for k, v in dh.items() if v != 0}
    zh = {n: Fraction((-1) ** (n + 1), factorial(n) * 2 ** (n + 1)) for n in range(1, order + 1)}
    return zh, dh


def mpf(q):
    return mp.mpf(q.numerator) / q.denominator


class Exact:
    """zh and dh in mpmath: zh in closed form, dh from the series of order SERIES_M
    (its first omitted term is below 1e-30 relative for max(a, b) <= 1/8)."""

    def __init__(self, order):
        zh, dh = st_series(order)
        self.zh_series = {i: mpf(c) for i, c in zh.items()}
        self.dh_series = {k: mpf(c) for k, c in dh.items()}
        rows = {}
        for (i, k), c in self.dh_series.items():
            rows.setdefault(i, {})[k] = c
        self.rows = [[rows.get(i, {}).get(k, mp.mpf(0)) for k in range(order + 1 - i)] for i in range(order + 1)]

    @staticmethod
    def zh(s):
        return -mp.expm1(-mp.mpf(s) / 2) / 2

    def dh(self, s, t):
        s, t = mp.mpf(s), mp.mpf(t)
        acc = mp.mpf(0)
        for row in reversed(self.rows):
            p = mp.mpf(0)
            for c in reversed(row):
                p = p * t + c
            acc = acc * s + p
        return acc


def cheb01(n):
    """Chebyshev-Lobatto points of [0, 1]."""
    return [(1 - cos(pi * i / n)) / 2 for i in range(n + 1)]


def lsq(rows, ys):
    """Least squares by the normal equations in mpmath (40 digits: ample for these sizes)."""
    n = len(rows[0])
    a = [[mp.mpf(0)] * n for _ in range(n)]
    r = [mp.mpf(0)] * n
    for row, y in zip(rows, ys):
        for i in range(n):
            ri = row[i]
            r[i] += ri * y
            ai = a[i]
            for j in range(i, n):
                ai[j] += ri * row[j]
    for i in range(n):
        for j in range(i):
            a[i][j] = a[j][i]
    x = mp.lu_solve(mp.matrix(a), mp.matrix(r))
    return [x[i] for i in range(n)]


def lawson(rows, ys, iters=8):
    """Near-minimax fit on the points: least squares reweighted by the residuals (Lawson)."""
    w = [mp.mpf(1)] * len(rows)
    best = None
    for _ in range(iters):
        x = lsq([[v * wi for v in row] for row, wi in zip(rows, w)], [y * wi for y, wi in zip(ys, w)])
        res = [abs(sum(c * v for c, v in zip(x, row)) - y) for row, y in zip(rows, ys)]
        worst = max(res)
        if best is None or worst < best[0]:
            best = (worst, x)
        w = [wi * mp.sqrt(ri / worst) + mp.mpf(1e-6) for wi, ri in zip(w, res)]
        total = sum(w)
        w = [wi * len(w) / total for wi in w]
    return best[1]


def fit_zh(ex, r, n):
    """zh on s in [0, 2r], relative error; the s term keeps its Taylor value 1/4."""
    sc = 2 * r
    mons = list(range(2, n + 1))
    rows, ys = [], []
    for x in cheb01(120)[1:]:
        s = mp.mpf(sc * x)
        z = ex.zh(s)
        rows.append([(s / sc) ** i / z for i in mons])
        ys.append((z - ex.zh_series[1] * s) / z)
    coef = {1: ex.zh_series[1]}
    for i, c in zip(mons, lawson(rows, ys)):
        coef[i] = c / sc ** i
    return coef


def fit_dh(ex, r, n):
    """dh on max(a, b) <= r, error relative to zh; the terms of degree <= 1 keep their Taylor values."""
    sc = 2 * r
    fixed = {k: c for k, c in ex.dh_series.items() if sum(k) <= 1}
    mons = [(i, k) for i in range(n + 1) for k in range(n + 1 - i) if i + k > 1]
    rows, ys = [], []
    xs = cheb01(max(16, n + 8))
    for x in xs:
        for y in xs:
            a, b = r * x, r * y
            if a + b == 0:
                continue
            s, t = mp.mpf(a) + b, mp.mpf(b) - a
            z = ex.zh(s)
            rows.append([(s / sc) ** i * (t / sc) ** k / z for (i, k) in mons])
            ys.append((ex.dh(s, t) - sum(c * s ** i * t ** k for (i, k), c in fixed.items())) / z)
    coef = dict(fixed)
    for (i, k), c in zip(mons, lawson(rows, ys)):
        coef[(i, k)] = c / sc ** (i + k)
    return coef


class Tier:
    """One tier's polynomials as the emitted code evaluates them.
    v[j]: coefficient pairs (d[i, 2j], d[i, 2j+1]), i = 0..nd-2j, of the vector V_j(s),
    evaluated as A(s^2) + s B(s^2) (even and odd i; Horner in s when of degree < 2);
    (E, O) = sum_j (t^2)^j V_j(s). zv: pairs (z[2j], z[2j+1]) in u = s^2, cz = zh - s / 4.
    Thin tiers (r <= THIN_TIER_MAX): the terms of degree 1 (s / 4 - t / 12 = a / 3 + b / 6
    in wf) are computed from a and b, so that the rounding of s and t only touches the
    small rest; zeta = 1 - (wf + wb) (~1). Thicker: wf = s / 4 + (cz + dh) (s / 4 exact,
    one rounding after the rest: the degree-1 terms no longer dominate), zeta = 1 - 2 zh."""

    def __init__(self, ex, r, nd, nz):
        self.r, self.nd, self.nz = r, nd, nz
        self.dcoef = {k: float(c) for k, c in fit_dh(ex, r, nd).items()}
        self.zcoef = {i: float(c) for i, c in fit_zh(ex, r, nz).items()}
        # s / 4 in zh always, and -t / 12 in dh in thin tiers, are added apart (see above).
        assert self.zcoef[1] == 0.25 and self.dcoef[(0, 1)] == -1 / 12 and (1, 0) not in self.dcoef
        self.thin = r <= THIN_TIER_MAX
        d = lambda i, k: 0.0 if i + k <= 1 and self.thin else self.dcoef.get((i, k), 0.0)
        z = lambda i: 0.0 if i <= 1 else self.zcoef.get(i, 0.0)
        self.v = [[(d(i, 2 * j), d(i, 2 * j + 1)) for i in range(nd - 2 * j + 1)] for j in range(nd // 2 + 1)]
        self.zv = [(z(2 * j), z(2 * j + 1)) for j in range(nz // 2 + 1)]

    def eval(self, a, b):
        """The emitted code's operations in Python floats (IEEE double, no FMA)."""
        s = a + b
        t = b - a
        u = s * s
        w = t * t

        def horner(cs, x):
            p0, p1 = cs[-1]
            for c0, c1 in reversed(cs[:-1]):
                if (c0, c1) == (0.0, 0.0):
                    p0, p1 = x * p0, x * p1
                else:
                    p0, p1 = c0 + x * p0, c1 + x * p1
            return p0, p1

        def split(cs):  # V_j(s) = A(u) + s B(u): half the dependency chain of Horner in s
            if len(cs) < 3:
                return horner(cs, s)
            a0, a1 = horner(cs[0::2], u)
            b0, b1 = horner(cs[1::2], u)
            return a0 + s * b0, a1 + s * b1

        vs = [split(cs) for cs in self.v]
        e0, e1 = vs[-1]
        for v0, v1 in reversed(vs[:-1]):
            e0, e1 = v0 + w * e0, v1 + w * e1
        dh = e0 + t * e1
        z0, z1 = horner(self.zv, u)
        cz = z0 + s * z1
        if self.thin:
            third, sixth = 1 / 3, 1 / 6
            wf = (a * third + b * sixth) + (cz + dh)
            wb = (a * sixth + b * third) + (cz - dh)
            return wf, wb, 1.0 - (wf + wb)
        q = 0.25 * s
        return q + (cz + dh), q + (cz - dh), (1.0 - 0.5 * s) - 2.0 * cz

    def code(self, name, table):
        """The tier's function; its coefficient pairs go into `table` (a list of
        pairs) and are read from the array `name`Coef, see main()."""
        def pair(c):
            table.append(c)
            return f"c[{len(table) - 1}]"

        def horner(cs, x):
            e = pair(cs[-1])
            for c in reversed(cs[:-1]):
                e = f"{x} * ({e})" if c == (0.0, 0.0) else f"{pair(c)} + {x} * ({e})"
            return e

        ab = "double a, double b" if self.thin else "double, double"
        out = [f"inline void {name}({ab}, double s, double t, double* wf, double* wb, double* zeta) {{",
               "  typedef V2 V;",
               f"  const V* c = {name}Coef;",
               "  const V vs = {s, s}, vu = vs * vs, vw = {t * t, t * t};"]
        for j, cs in enumerate(self.v):
            if len(cs) < 3:
                out.append(f"  const V v{j} = {horner(cs, 'vs')};")
            else:  # A(u) + s B(u), u = s^2
                out.append(f"  const V v{j} = ({horner(cs[0::2], 'vu')}) + vs * ({horner(cs[1::2], 'vu')});")
        e = f"v{len(self.v) - 1}"
        for j in reversed(range(len(self.v) - 1)):
            e = f"v{j} + vw * ({e})"
        out.append(f"  const V eo = {e};  // (E, O): dh = E + t O")
        out.append(f"  const V z = {horner(self.zv, 'vu')};  // zh - s / 4 = z0 + s z1")
        out.append("  const double cz = z[0] + s * z[1], dh = eo[0] + t * eo[1];")
        if self.thin:
            third = pair((1 / 3, 1 / 6))
            sixth = pair((1 / 6, 1 / 3))
            out += ["  // The terms of degree 1 from a and b (no rounding of s and t in them), the rest added once.",
                    f"  const V w = (V{{a, a}} * {third} + V{{b, b}} * {sixth}) + "
                    "(V{cz, cz} + V{dh, -dh});",
                    "  *wf = w[0];",
                    "  *wb = w[1];",
                    "  *zeta = 1.0 - (w[0] + w[1]);"]
        else:
            out += ["  // zh = s / 4 + cz (s / 4 exact); each weight rounds once after its smaller part.",
                    "  const double q = 0.25 * s;",
                    "  const V w = V{q, q} + (V{cz, cz} + V{dh, -dh});",
                    "  *wf = w[0];",
                    "  *wb = w[1];",
                    "  *zeta = (1.0 - 0.5 * s) - 2.0 * cz;  // 1 - 2 zh (1 - s / 2 is exact for s >= 1)"]
        out.append("}")
        return "\n".join(out)


    def pair_code(self, name):
        """`name`Pair: the weights of two pieces of this (thin) tier at once, a
        piece a lane, with the coefficients of code() a lane at a time from the
        array `name`Lanes ([2 i + l]: lane l of coefficient i in both lanes).
        Each vector operation is, in every lane, the operation code() performs
        in that coefficient lane, so the weights are the same bit for bit."""
        n = [0]

        def lane(l):
            # Replays code()'s sequence of coefficients: call k names coefficient k.
            def pair(c):
                n[0] += 1
                return f"c[{2 * (n[0] - 1) + l}]"
            return pair

        def horner(cs, x, pair):
            e = pair(cs[-1])
            for c in reversed(cs[:-1]):
                e = f"{x} * ({e})" if c == (0.0, 0.0) else f"{pair(c)} + {x} * ({e})"
            return e

        def poly(cs, pair):
            if len(cs) < 3:
                return horner(cs, "s", pair)
            return f"({horner(cs[0::2], 'u', pair)}) + s * ({horner(cs[1::2], 'u', pair)})"

        def both(f):
            # The same traversal once per lane (the counter restarts).
            n[0] = 0
            e0 = f(lane(0))
            n[0] = 0
            e1 = f(lane(1))
            return e0, e1

        assert self.thin
        out = [f"inline bool {name}Pair(const double a[2], const double b[2], double wf[2], double wb[2], double zeta[2]) {{",
               "  typedef V2 V;",
               "  typedef long long I2 __attribute__((vector_size(16)));",
               "  V va, vb;",
               "  __builtin_memcpy(&va, a, sizeof va);",
               "  __builtin_memcpy(&vb, b, sizeof vb);",
               "  const V s = va + vb, t = vb - va;",
               "  const V h2 = s + V(I2(t) & I2{0x7fffffffffffffffLL, 0x7fffffffffffffffLL});  // s + |t|",
               f"  const I2 in = h2 <= V{{{2 * self.r!r}, {2 * self.r!r}}};  // false for NaN",
               "  if (!(in[0] & in[1])) return false;",
               f"  const V* c = {name}Lanes;",
               "  const V u = s * s, w = t * t;"]
        def walk(pair):  # code()'s order of coefficients
            vs = [poly(cs, pair) for cs in self.v]
            z = horner(self.zv, "u", pair)
            third, sixth = pair(None), pair(None)
            return vs, z, third, sixth

        (v0s, z0, th0, si0), (v1s, z1, th1, si1) = both(walk)
        for j in range(len(self.v)):
            out.append(f"  const V e{j} = {v0s[j]};")
            out.append(f"  const V o{j} = {v1s[j]};")
        for lane_name in "eo":
            e = f"{lane_name}{len(self.v) - 1}"
            for j in reversed(range(len(self.v) - 1)):
                e = f"{lane_name}{j} + w * ({e})"
            out.append(f"  const V {lane_name} = {e};")
        out += [f"  const V z0 = {z0};",
                f"  const V z1 = {z1};",
                "  const V cz = z0 + s * z1, dh = e + t * o;",
                f"  const V vf = (va * {th0} + vb * {si0}) + (cz + dh);",
                f"  const V vw = (va * {th1} + vb * {si1}) + (cz - dh);  // cz + (-dh) in {name}: the same",
                "  const V vz = V{1.0, 1.0} - (vf + vw);",
                "  __builtin_memcpy(wf, &vf, sizeof vf);",
                "  __builtin_memcpy(wb, &vw, sizeof vw);",
                "  __builtin_memcpy(zeta, &vz, sizeof vz);",
                "  return true;",
                "}"]
        return "\n".join(out)


def check_tier(ex, tier, lo, seed):
    """Worst relative errors over max(a, b) <= tier.r (dense where the tier is used,
    lo < max(a, b)): (method, wf, wb, zeta). method: the polynomials with their double
    coefficients evaluated exactly at the code's s and t (no rounding in the evaluation)."""
    rnd = random.Random(seed)
    r = tier.r
    pts = [(r * x, r * y) for x in cheb01(24) for y in cheb01(24)]
    for _ in range(2400):
        hi = lo + (r - lo) * rnd.random() if rnd.random() < 0.8 else r * rnd.random()
        kind = rnd.randrange(6)
        f = [0.0, 1.0, rnd.random(), 1 - 2.0 ** -rnd.uniform(1, 45), 2.0 ** -rnd.uniform(1, 60),
             rnd.uniform(0.5, 1)][kind]
        pts.append((hi, hi * f) if rnd.random() < 0.5 else (hi * f, hi))
    worst = [0.0] * 4
    for a, b in pts:
        if a + b == 0:
            continue
        s, t = a + b, b - a  # as the code rounds them
        zs, ds = ex.zh(s), ex.dh(s, t)
        zp = sum(c * mp.mpf(s) ** i for i, c in tier.zcoef.items())
        dp = sum(c * mp.mpf(s) ** i * mp.mpf(t) ** k for (i, k), c in tier.dcoef.items())
        method = max(abs((zp + dp) / (zs + ds) - 1), abs((zp - dp) / (zs - ds) - 1))
        sa, ta = mp.mpf(a) + b, mp.mpf(b) - a  # exact
        z, d = ex.zh(sa), ex.dh(sa, ta)
        wf, wb, zeta = tier.eval(a, b)
        errs = (method, abs(wf / (z + d) - 1), abs(wb / (z - d) - 1), abs(zeta / (1 - 2 * z) - 1))
        if max(errs[1:3]) > max(worst[1:3]):
            where = (a, b)
        worst = [max(w, float(e)) for w, e in zip(worst, errs)]
    print(f"  worst wf, wb at a = {where[0]!r}, b = {where[1]!r}", file=sys.stderr)
    return worst


def check_exact(ex):
    """The series reference against quadrature of the weights' definitions."""
    worst = 0
    for a, b in [(1.0, 0.0), (0.0, 1.0), (1.0, 1.0), (1.0, 0.3), (0.02, 0.7), (1e-3, 2e-3)]:
        a, b = mp.mpf(a), mp.mpf(b)
        tau = lambda x: a + (b - a) * x
        phi = lambda x: a * x + (b - a) * x * x / 2
        wf = mp.quad(lambda x: (1 - x) * tau(x) * mp.exp(-phi(x)), [0, 1])
        wb = mp.quad(lambda x: x * tau(x) * mp.exp(-phi(x)), [0, 1])
        zh, dh = ex.zh(a + b), ex.dh(a + b, b - a)
        worst = max(worst, abs((zh + dh) / wf - 1), abs((zh - dh) / wb - 1))
    if worst > 1e-30:
        sys.exit(f"series reference off by {worst}")


def series_tiers():
    ex = Exact(SERIES_M)
    check_exact(ex)
    tiers, lo = [], 0.0
    for k, (r, nd, nz) in enumerate(SERIES_TIERS):
        tier = Tier(ex, r, nd, nz)
        tier.errors = check_tier(ex, tier, lo, seed=k)
        print(f"series tier {k}: max(a, b) <= {r:.6g}, degrees {nd}/{nz}: fit {tier.errors[0]:.2g}, "
              f"double {max(tier.errors[1:]):.2g}", file=sys.stderr)
        if tier.errors[0] > SERIES_METHOD_BOUND[k] or max(tier.errors[1:]) > SERIES_BOUND[k]:
            sys.exit(f"series tier {k} (r = {r}): errors {tier.errors} exceed the bounds")
        tiers.append(tier)
        lo = r
    return tiers


def dispatch_code(tiers):
    out = ["// The colour weights of a linear piece (a, b >= 0) from the series tier for its",
           "// max(a, b); false (nothing written) if max(a, b) > kSeriesMax or a or b is NaN.",
           "__attribute__((always_inline)) inline bool seriesWeights(double a, double b, double* wf, double* wb, double* zeta) {",
           "  const double s = a + b, t = b - a;",
           "  const double h2 = s + __builtin_fabs(t);  // 2 max(a, b) to rounding; NaN if a or b is NaN",
           ]
    for k, tier in enumerate(tiers):
        out.append(f"  if (h2 <= {2 * tier.r!r}) {{")
        out.append(f"    seriesTier{k}(a, b, s, t, wf, wb, zeta);")
        out.append("    return true;")
        out.append("  }")
    out += ["  return false;", "}"]
    return "\n".join(out)


def main():
    w = sys.stdout.write
    ex_rows, ex_w = table("erfcx", erfcx)
    dw_rows, dw_w = table("dawson", dawson)
    as_w = check_asymptotic()
    tiers = series_tiers()
    lo_f, lo_b = thin_series(LOW_ORDER)
    lo_w = check_thin(lo_f, lo_b, LOW_ORDER, LOW_R)
    if lo_w > 1e-9:
        sys.exit(f"low-order thin series error {lo_w:g}")
    w("// Generated by gen_special_tables.py: do not edit.\n")
    w(f"// Max relative error in double Horner vs mpmath: erfcx {ex_w:.2g}, Dawson {dw_w:.2g},\n")
    w(f"// asymptotic x >= 50 {as_w:.2g}.\n")
    w("// Series tiers of the colour weights (the fit alone / wf, wb, zeta in double):\n")
    lo = 0.0
    for k, t in enumerate(tiers):
        e = t.errors
        w(f"//   {k}: {lo:.6g} < max(a, b) <= {t.r:.6g}, dh degree {t.nd}, zh degree {t.nz}: "
          f"{e[0]:.2g} / {e[1]:.2g}, {e[2]:.2g}, {e[3]:.2g}\n")
        lo = t.r
    w("#pragma once\n\nnamespace zsweep {\nnamespace special {\n\n")
    w(f"constexpr int kTableN = {N};\nconstexpr int kTableK0 = {K0};\nconstexpr int kDawsonDivXFrom = {DAW_DIVX_FROM};\n\n")
    for name, rows in (("kErfcx", ex_rows), ("kDawson", dw_rows)):
        deg = len(rows[0]) - 1
        w(f"// Row k - kTableK0: coefficients c0..c{deg} in t = {N} y - k - 0.5, y = 4 / (4 + x).\n")
        w(f"alignas(64) constexpr double {name}[{len(rows)}][{deg + 1}] = {{\n")
        for r in rows:
            w("    {" + ", ".join(repr(v) for v in r) + "},\n")
        w("};\n\n")
    w("// Series tiers: s = a + b, t = b - a; zh = (wf + wb) / 2, dh = (wf - wb) / 2 (see the generator).\n")
    w(f"constexpr int kSeriesTiers = {len(tiers)};\n")
    w("constexpr double kSeriesTierMax[kSeriesTiers] = {" + ", ".join(repr(t.r) for t in tiers) + "};\n")
    w(f"constexpr double kSeriesMax = {tiers[-1].r!r};\n")
    w("// Accepted (the tests' tolerance) and measured worst relative error of wf, wb and zeta\n")
    w("// of each tier, in double against mpmath.\n")
    w("constexpr double kSeriesTierBound[kSeriesTiers] = {" + ", ".join(f"{b!r}" for b in SERIES_BOUND) + "};\n")
    w("constexpr double kSeriesTierError[kSeriesTiers] = {" +
      ", ".join(f"{max(t.errors[1:]):.2g}" for t in tiers) + "};\n\n")
    # The tiers' coefficients are arrays defined in one translation unit
    # (special_tables.cpp defines ZSWEEP_SPECIAL_TABLES_DEFINE), so the compiler
    # of the callers cannot see the values and reads them from memory: as
    # literals, V8 materializes every constant with two or three instructions
    # and keeps the lot in stack slots (measured: a fifth of a WASM frame).
    w("typedef double V2 __attribute__((vector_size(16)));\n\n")
    for k, t in enumerate(tiers):
        coef = []
        fn = t.code(f"seriesTier{k}", coef)
        w(f"// Tier {k}: max(a, b) <= {t.r!r}.\n")
        w(f"extern const V2 seriesTier{k}Coef[{len(coef)}];\n")
        if k == 0:  # and for the pair form, a lane of each pair in both lanes
            w(f"extern const V2 seriesTier{k}Lanes[{2 * len(coef)}];\n")
        w("#ifdef ZSWEEP_SPECIAL_TABLES_DEFINE\n")
        w(f"alignas(16) const V2 seriesTier{k}Coef[{len(coef)}] = {{\n")
        for c in coef:
            w(f"    {{{c[0]!r}, {c[1]!r}}},\n")
        w("};\n")
        if k == 0:
            # Derivable from the Coef table, but splatting its lanes in the pair
            # form (a shuffle per coefficient) made native 1M-tet tiles 3-5% slower
            # (g++, 6 alternating runs) with WASM unchanged: one aligned load a
            # coefficient needs the table.
            w(f"alignas(16) const V2 seriesTier{k}Lanes[{2 * len(coef)}] = {{\n")
            for c in coef:
                for l in range(2):
                    w(f"    {{{c[l]!r}, {c[l]!r}}},\n")
            w("};\n")
        w("#endif\n")
        w(fn + "\n\n")
        if k == 0:
            w(f"// seriesWeights for two pieces at once, one a lane, when both are in tier {k}\n")
            w("// (else false, nothing written): the same weights bit for bit, without the\n")
            w(f"// splats and lane extractions of seriesTier{k} and its scalar tail two at a time.\n")
            w(t.pair_code(f"seriesTier{k}") + "\n\n")
    w(dispatch_code(tiers) + "\n\n")
    w(f"// Order {LOW_ORDER} of the Taylor series of the weights in a, b, for the table integrator:\n")
    w(f"// relative error {lo_w:.2g} for max(a, b) <= kThinLowMax.\n")
    w(f"constexpr double kThinLowMax = {LOW_R!r};\n")
    w("inline void thinWeightsLow(double a, double b, double* wf, double* wb) {\n")
    w("  typedef double V __attribute__((vector_size(16)));\n")
    w("  const V va = {a, a}, vb = {b, b};\n")
    w(series_code(lo_f, lo_b, LOW_ORDER) + "\n")
    w("}\n\n}  // namespace special\n}  // namespace zsweep\n")


main()
