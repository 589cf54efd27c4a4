#!/usr/bin/env python3
"""motion_poly.py - the polynomial coefficients of src/motion.c's sine and
cosine (motion_sincos_rad/_deg), and their error.

    bench/motion_poly.py            # needs python3-mpmath

For |x| <= R:  sin x = x + x z S(z),  cos x = 1 - z/2 + z^2 C(z),  z = x^2,
with S and C near-minimax (Chebyshev least squares, mpmath.chebyfit) for the
relative error of sin and cos. Two tiers: R = 0.1 rad (pitch, yaw and the
per-frame rotation constants; fewer terms) and R = pi/4 + a margin (after
the reduction by pi/2 or 90 deg). Prints the C initializers (hex floats,
exact) and, for the coefficients rounded to double, the truncation error;
then evaluates the double polynomials as motion.c does (Python floats are
IEEE doubles, no fused operations) against mpmath at 200 000 points and
prints the largest error in units in the last place.
"""
import random
import struct

import mpmath as mp

mp.mp.dps = 60
TIERS = [("small", mp.mpf("0.1"), 4, 3), ("full", mp.mpf("0.786"), 6, 6)]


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
        acc = acc * z + c[k]
    return acc


def sin_cos(x, S, C):
    # the order of motion.c's poly_sincos()
    z = x * x
    xz = x * z
    s = x + xz * horner(S, z)
    c = (1.0 - 0.5 * z) + (z * z) * horner(C, z)
    return s, c


def ulps(got, ref):
    ref = mp.mpf(ref)
    if ref == 0:
        return 0.0
    e = mp.floor(mp.log(abs(ref), 2))
    return float(abs(mp.mpf(got) - ref) / mp.mpf(2) ** (e - 52))


def main():
    random.seed(1)
    for name, R, ns, nc in TIERS:
        S, C, es, ec = fit(R, ns, nc)
        print(f"/* tier {name}: |x| <= {mp.nstr(R, 6)}; truncation error sin {mp.nstr(es, 3)}, "
              f"cos {mp.nstr(ec, 3)} (relative) */")
        print("S = {" + ", ".join(x.hex() for x in S) + "}")
        print("C = {" + ", ".join(x.hex() for x in C) + "}")
        worst_s = worst_c = 0.0
        for i in range(200000):
            x = random.uniform(-float(R), float(R))
            s, c = sin_cos(x, S, C)
            worst_s = max(worst_s, ulps(s, mp.sin(x)))
            worst_c = max(worst_c, ulps(c, mp.cos(x)))
        print(f"   largest error at 200000 random points: sin {worst_s:.3f} ulp, cos {worst_c:.3f} ulp")


if __name__ == "__main__":
    main()
