#!/usr/bin/env python3
"""The coefficients of rbfnn's exp polynomial (src/exp.rs, COEFFICIENTS), and their error.

p(r) = 1 + r + r^2 q(r), with q a degree-9 Chebyshev fit (mpmath.chebyfit) of
(e^r - 1 - r) / r^2 on |r| <= ln(2)/2 + 2^-40, the range the Cody-Waite reduction leaves.
Prints c_2 .. c_11 as f64 bit patterns and the largest |p/e^r - 1| over 8001 points with the
coefficients rounded to f64, in 60-digit arithmetic.

Needs mpmath (`pip install mpmath`); it is not part of the build.
"""
import struct

import mpmath as mp

mp.mp.dps = 60
R = mp.log(2) / 2 + mp.mpf(2) ** -40


def tail(r):
    """(e^r - 1 - r) / r^2, with its series near 0."""
    if abs(r) < mp.mpf("1e-20"):
        return mp.mpf(1) / 2 + r / 6
    return (mp.exp(r) - 1 - r) / r**2


fit = mp.chebyfit(tail, [-R, R], 10)  # highest degree first
coefficients = [float(c) for c in reversed(fit)]
for n, c in enumerate(coefficients, start=2):
    bits = struct.unpack("<Q", struct.pack("<d", c))[0]
    print(f"c{n:<2} = f64::from_bits(0x{bits:016x})  # {c!r}")

worst = mp.mpf(0)
for i in range(-4000, 4001):
    r = R * i / 4000
    q = mp.mpf(0)
    for c in reversed(coefficients):
        q = q * r + mp.mpf(c)
    worst = max(worst, abs((1 + r + r * r * q) / mp.exp(r) - 1))
print(f"max |p/e^r - 1| = {mp.nstr(worst, 3)} = {mp.nstr(worst / mp.mpf(2) ** -52, 3)} ulp of 1")
