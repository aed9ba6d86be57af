"""High-precision reference volumes for tests/dem/averaging/test_overlap.cpp (the tables of
Overlap.HardCutsAgreeWithAHighPrecisionReference and Overlap.RandomCornerCutsAgreeWithAHighPrecisionReference):
the volume of a sphere (centre at the origin, radius R) inside the box [lo, hi], by mpmath at 34 digits --
tanh-sinh quadrature along z of the disc-rectangle slice area, the slice area from its own piecewise chord
integral (no code shared with overlap.cpp), checked by slicing along x as well.

    /usr/bin/python3 tests/dem/averaging/overlap_reference.py CASES.txt   # Debian: python3-mpmath

CASES.txt: one case per line, "R lo_x lo_y lo_z hi_x hi_y hi_z" as C hex floats (%a). Prints one C++
initializer per line: {R, {lo}, {hi}, volume} (hex floats), and the x-vs-z self-check to stderr.

    /usr/bin/python3 tests/dem/averaging/overlap_reference.py --corner-cases 2026 > CASES.txt

writes the random corner cuts of Overlap.RandomCornerCutsAgreeWithAHighPrecisionReference (seed 2026): every
axis cut, by one plane (the box's lower or upper face) or by both; offsets uniform, 1e-15..1e-6 R from the
centre, exactly zero, 1e-12..1e-3 R from the surface; the corner point 1e-12..1e-2 R inside or outside the
sphere; an edge line of the corner 1e-12..1e-2 R inside or outside it (the corner itself outside).
"""
import math
import random
import sys

import mpmath as mp

mp.mp.dps = 34


def chord_integral(x, rho):
    x = max(min(x, rho), -rho)
    return (x * mp.sqrt(max(rho * rho - x * x, 0)) + rho * rho * mp.asin(x / rho)) / 2


def disc_rectangle(rho, x0, x1, y0, y1):
    """Area of the disc of radius rho inside [x0, x1] x [y0, y1]: the integral over x of the vertical chord
    [-h, h] clipped to [y0, y1], split where h reaches |y0| or |y1|."""
    if rho <= 0:
        return mp.mpf(0)
    a, b = max(x0, -rho), min(x1, rho)
    if b <= a:
        return mp.mpf(0)
    points = [a, b]
    for y in (y0, y1):
        if abs(y) < rho:
            xs = mp.sqrt(rho * rho - y * y)
            points += [q for q in (xs, -xs) if a < q < b]
    points.sort()
    total = mp.mpf(0)
    for p, q in zip(points, points[1:]):
        m = (p + q) / 2
        h = mp.sqrt(rho * rho - m * m)
        upper_is_h, lower_is_h = h < y1, -h > y0
        upper, lower = (h if upper_is_h else y1), (-h if lower_is_h else y0)
        if upper <= lower:
            continue
        chord = chord_integral(q, rho) - chord_integral(p, rho)  # integral of h over [p, q]
        total += (chord if upper_is_h else y1 * (q - p)) - (-chord if lower_is_h else y0 * (q - p))
    return total


def volume(R, lo, hi, axis):
    others = [k for k in range(3) if k != axis]
    z0, z1 = max(lo[axis], -R), min(hi[axis], R)
    x0, x1, y0, y1 = lo[others[0]], hi[others[0]], lo[others[1]], hi[others[1]]
    points = {z0, z1}
    for s in [x0 * x0, x1 * x1, y0 * y0, y1 * y1] + [a * a + b * b for a in (x0, x1) for b in (y0, y1)]:
        if s < R * R:
            z = mp.sqrt(R * R - s)
            points.update(q for q in (z, -z) if z0 < q < z1)
    return mp.quad(lambda z: disc_rectangle(mp.sqrt(max(R * R - z * z, 0)), x0, x1, y0, y1), sorted(points))


def main(path):
    for line in open(path):
        values = [float.fromhex(t) for t in line.split()]
        if len(values) != 7:
            continue
        R = mp.mpf(values[0])
        lo = [mp.mpf(v) for v in values[1:4]]
        hi = [mp.mpf(v) for v in values[4:7]]
        vz, vx = volume(R, lo, hi, 2), volume(R, lo, hi, 0)
        full = 4 * mp.pi * R ** 3 / 3
        print(f"x-vs-z self-check {float(abs(vz - vx) / full):.1e}", file=sys.stderr)
        h = lambda v: float(v).hex()
        print(f"    {{{h(values[0])}, {{{', '.join(h(v) for v in values[1:4])}}}, "
              f"{{{', '.join(h(v) for v in values[4:7])}}}, {h(vz)}}},")


def corner_cases(seed):
    """Random boxes cutting a sphere (centre at the origin) with the planes of all three axes, one line each."""
    rng = random.Random(seed)

    def offset(R, kind):
        sign = rng.choice([-1, 1])
        if kind == "uniform":
            return rng.uniform(-0.98, 0.98) * R
        if kind == "centre":
            return sign * R * 10.0 ** rng.uniform(-15, -6)
        if kind == "zero":
            return 0.0
        return sign * R * (1 - 10.0 ** rng.uniform(-12, -3))  # near the surface

    def slab(R, t, upper, both):
        """The axis' [lo, hi] with a plane at t: the box's lower face ({u >= t}) or upper face ({u <= t}, the
        other face beyond the sphere), or both faces cutting (t and a second plane above it)."""
        if both:
            return t, t + rng.uniform(0.05, 0.95) * (R - t)
        return (-4 * R, t) if upper else (t, 4 * R)

    def near_sphere(R, scale, n):
        """n positive offsets whose squares add up to (R (1 +- delta))^2, delta 1e-12..1e-2."""
        d = [abs(rng.gauss(0, 1)) + 0.05 for _ in range(n)]
        norm = math.sqrt(sum(x * x for x in d))
        delta = 10.0 ** rng.uniform(-12, -2) * rng.choice([-1, 1])
        return [scale * R * (1 + delta) * x / norm for x in d]

    kinds = ["uniform", "centre", "zero", "surface"]
    lines = []
    for n in range(80):
        R = rng.uniform(0.1, 0.5)
        if n < 16:  # the corner point near the sphere, on either side; each offset of either sign
            ts = [t * rng.choice([-1, 1]) for t in near_sphere(R, 1.0, 3)]
            axes = [slab(R, t, rng.random() < 0.5, False) for t in ts]
        elif n < 24:  # an edge line near the sphere, the corner outside (the third offset past the edge's end)
            ts = near_sphere(R, 1.0, 2)
            ts.append(rng.uniform(0.3, 0.9) * R)
            rng.shuffle(ts)
            axes = [slab(R, t, rng.random() < 0.5, False) for t in ts]
        else:
            axes = []
            for k in range(3):
                kind = kinds[(n + k * (n // 4)) % 4] if n < 64 else rng.choice(kinds)
                axes.append(slab(R, offset(R, kind), rng.random() < 0.5, rng.random() < 0.2))
        values = [R] + [a[0] for a in axes] + [a[1] for a in axes]
        lines.append(" ".join(float(v).hex() for v in values))
    return lines


if __name__ == "__main__":
    if len(sys.argv) == 3 and sys.argv[1] == "--corner-cases":
        print("\n".join(corner_cases(int(sys.argv[2]))))
        sys.exit(0)
    if len(sys.argv) != 2:
        print(__doc__, file=sys.stderr)
        sys.exit(2)
    main(sys.argv[1])
