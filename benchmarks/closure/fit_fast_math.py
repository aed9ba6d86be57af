#!/usr/bin/env python3
"""Coefficients of closure/src/detail/fast_math.hpp: Chebyshev fits (near-minimax) with mpmath, printed as
the doubles the header holds, with each fit's maximum error relative to the result.

    python3 benchmarks/closure/fit_fast_math.py

exp: exp(r) = 1 + r + r^2 q(r) on |r| <= ln2/2, q of degree 9.
log: ln m = 2s + 2s^3 P(s^2), s = (m - 1)/(m + 1), m in [sqrt(1/2), sqrt(2)), P of degree 6 on [0, s_max^2].
"""
import mpmath as mp

mp.mp.dps = 50
h = mp.log(2) / 2


def q(r):
    return mp.mpf(1) / 2 + r / 6 if abs(r) < mp.mpf("1e-20") else (mp.exp(r) - 1 - r) / r**2


c, err = mp.chebyfit(q, [-h, h], 10, error=True)
print("exp q (c_0 .. c_9):", ", ".join(repr(float(x)) for x in c[::-1]))
print("  fit error relative to exp(r):", mp.nstr(err * h * h / mp.exp(-h), 3))

smax = (mp.sqrt(2) - 1) / (mp.sqrt(2) + 1)
xmax = smax**2


def P(x):
    if x < mp.mpf("1e-30"):
        return mp.mpf(1) / 3
    s = mp.sqrt(x)
    return (mp.atanh(s) / s - 1) / x


c, err = mp.chebyfit(P, [0, xmax], 7, error=True)
print("log P (c_0 .. c_6):", ", ".join(repr(float(x)) for x in c[::-1]))
print("  fit error relative to ln m:", mp.nstr(err * xmax, 3))
