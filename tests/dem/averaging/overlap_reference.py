"""High-precision reference volumes for tests/dem/averaging/test_overlap.cpp (the table of
Overlap.HardCutsAgreeWithAHighPrecisionReference): the volume of a sphere (centre at the origin, radius R)
inside the box [lo, hi], by mpmath at 34 digits -- tanh-sinh quadrature along z of the disc-rectangle slice
area, the slice area from its own piecewise chord integral (no code shared with overlap.cpp), checked by
slicing along x as well.

    /usr/bin/python3 tests/dem/averaging/overlap_reference.py CASES.txt   # Debian: python3-mpmath

CASES.txt: one case per line, "R lo_x lo_y lo_z hi_x hi_y hi_z" as C hex floats (%a). Prints one C++
initializer per line: {R, {lo}, {hi}, volume} (hex floats), and the x-vs-z self-check to stderr.
"""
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


if __name__ == "__main__":
    if len(sys.argv) != 2:
        print(__doc__, file=sys.stderr)
        sys.exit(2)
    main(sys.argv[1])
