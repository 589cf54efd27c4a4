#!/usr/bin/env python3
"""motion_poly.py - the constants of src/model/motion.c's sine and cosine
(motion_sincos_rad, motion_sincos_deg), and the error of those functions.

    bench/motion_poly.py            # needs python3-mpmath; about a minute

The argument is reduced to x = k pi/64 + r, |r| <= pi/128 (in degrees
k 2.8125 + r, exactly), then
    sin(k pi/64 + r) = T[k] cos r + T'[k] sin r   (T: a table of 33 sines,
    cos(k pi/64 + r) = T'[k] cos r - T[k] sin r    the quadrant by symmetry)
    sin r = r + r z S(z),  cos r = 1 - z/2 + z^2 C(z),  z = r^2,
with S (3 terms) and C (2 terms) near-minimax for the relative error
(Chebyshev least squares, mpmath.chebyfit). Beyond |x| = 3.2e6 rad (the
reduction by pi/64 then needs more than 26 bits of k) the reduction is by
pi/2 with 6 + 6 terms on |r| <= 0.786 ("full").

Prints the C initializers (hex floats, exact), the truncation errors, and
then runs the two functions exactly as motion.c computes them (Python floats
are IEEE doubles, no fused operations) against mpmath at random points and
prints the largest error in units in the last place of the result.
"""
import random

import mpmath as mp

mp.mp.dps = 60
ROUND_MAGIC = 6755399441055744.0            # 0x1.8p52
PIO2 = [float.fromhex(h) for h in ("0x1.921fb54000000p+0", "0x1.10b4610000000p-30",
                                   "0x1.a626330000000p-58", "0x1.45c06e0e68948p-86")]
INV_PIO2 = float.fromhex("0x1.45f306dc9c883p-1")
INV_PIO64 = float.fromhex("0x1.45f306dc9c883p+4")
PIO4 = float.fromhex("0x1.921fb54442d18p-1")
DEG2RAD = 3.14159265358979323846 / 180.0


def fit(R, ns, nc):
    fs = lambda z: (mp.sin(mp.sqrt(z)) - mp.sqrt(z)) / (z * mp.sqrt(z)) if z > 0 else mp.mpf(-1) / 6
    fc = lambda z: (mp.cos(mp.sqrt(z)) - 1 + z / 2) / (z * z) if z > 0 else mp.mpf(1) / 24
    cs, es = mp.chebyfit(fs, [mp.mpf(0), R * R], ns, error=True)
    cc, ec = mp.chebyfit(fc, [mp.mpf(0), R * R], nc, error=True)
    # chebyfit gives the highest degree first; motion.c wants the lowest first
    return [float(c) for c in reversed(cs)], [float(c) for c in reversed(cc)], es * R * R, ec * R ** 4 / mp.cos(R)


def horner(c, z):
    acc = c[-1]
    for k in range(len(c) - 2, -1, -1):
        acc = c[k] + z * acc
    return acc


def poly(x, S, C):
    z = x * x
    return x + (x * z) * horner(S, z), (1.0 - 0.5 * z) + (z * z) * horner(C, z)


def quadrant(q, s, c):
    q &= 3
    return [(s, c), (c, -s), (-s, -c), (-c, s)][q]


def table_sincos(k, r, T, S, C):
    sr, cr = poly(r, S, C)
    j = k & 31
    st, ct = T[j], T[32 - j]
    return quadrant(k >> 5, st * cr + ct * sr, ct * cr - st * sr)


def sincos_rad(x, T, St, Ct, Sf, Cf):
    ax = abs(x)
    if ax < 3.2e6:
        fk = x * INV_PIO64 + ROUND_MAGIC
        fk -= ROUND_MAGIC
        p = [v / 32.0 for v in PIO2]
        r = (((x - fk * p[0]) - fk * p[1]) - fk * p[2]) - fk * p[3]
        return table_sincos(int(fk) & 0xffffffff, r, T, St, Ct)
    fq = x * INV_PIO2 + ROUND_MAGIC
    fq -= ROUND_MAGIC
    r = (((x - fq * PIO2[0]) - fq * PIO2[1]) - fq * PIO2[2]) - fq * PIO2[3]
    s, c = poly(r, Sf, Cf)
    return quadrant(int(fq) & 0xffffffff, s, c)


def sincos_deg(x, T, St, Ct):
    fk = x * (16.0 / 45.0) + ROUND_MAGIC
    fk -= ROUND_MAGIC
    return table_sincos(int(fk) & 0xffffffff, (x - fk * 2.8125) * DEG2RAD, T, St, Ct)


def ulps(got, ref):
    ref = mp.mpf(ref)
    if ref == 0:
        return 0.0 if got == 0 else float("inf")
    e = mp.floor(mp.log(abs(ref), 2))
    return float(abs(mp.mpf(got) - ref) / mp.mpf(2) ** (e - 52))


def main():
    random.seed(1)
    T = [float(mp.sin(j * mp.pi / 64)) for j in range(33)]
    St, Ct, es, ec = fit(mp.pi / 128 * mp.mpf("1.0001"), 3, 2)
    Sf, Cf, esf, ecf = fit(mp.mpf("0.786"), 6, 6)
    print("/* sin(j pi/64), j = 0..32 */")
    print("T = {" + ", ".join(v.hex() for v in T) + "}")
    print(f"/* |r| <= pi/128: truncation error sin {mp.nstr(es, 3)}, cos {mp.nstr(ec, 3)} */")
    print("S = {" + ", ".join(x.hex() for x in St) + "}")
    print("C = {" + ", ".join(x.hex() for x in Ct) + "}")
    print(f"/* full, |r| <= 0.786: truncation error sin {mp.nstr(esf, 3)}, cos {mp.nstr(ecf, 3)} */")
    print("S = {" + ", ".join(x.hex() for x in Sf) + "}")
    print("C = {" + ", ".join(x.hex() for x in Cf) + "}")
    cases = [
        ("rad, |x| < 7 (phases, latitudes)", lambda: random.uniform(-7, 7), "rad"),
        ("rad, 0.4 rad/s x up to 24 h", lambda: random.uniform(0, 35000), "rad"),
        ("rad, up to 3.2e6 (93 days)", lambda: random.uniform(0, 3.2e6), "rad"),
        ("rad, 3.2e6 to 1e8 (pi/2 reduction)", lambda: random.uniform(3.2e6, 1e8), "rad"),
        ("rad, rotation angles < 0.02", lambda: random.uniform(0, 0.02), "rad"),
        ("deg, heading [0, 360)", lambda: random.uniform(0, 360), "deg"),
        ("deg, roll and pitch [-31, 31]", lambda: random.uniform(-31, 31), "deg"),
    ]
    n = 40000
    for name, gen, unit in cases:
        ws = wc = 0.0
        for _ in range(n):
            x = gen()
            if unit == "rad":
                s, c = sincos_rad(x, T, St, Ct, Sf, Cf)
                xs = mp.mpf(x)
            else:
                s, c = sincos_deg(x, T, St, Ct)
                xs = mp.mpf(x) * mp.pi / 180
            ws = max(ws, ulps(s, mp.sin(xs)))
            wc = max(wc, ulps(c, mp.cos(xs)))
        print(f"{name:40s} largest error over {n} points: sin {ws:.2f} ulp, cos {wc:.2f} ulp")


if __name__ == "__main__":
    main()
