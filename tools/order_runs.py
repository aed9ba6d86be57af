#!/usr/bin/env python3
"""Prints case files longest expected DEM run first, one per line: the main job starts its parallel runs in
this order, so that the longest does not start last and run alone at the end (longest-processing-time-first
scheduling; the reference campaign's 15 runs on 2 cores, from their measured run times: 209 s in file-name
order, 173 s in this order, 173 s the lower bound; the whole main job measured 3 min 53 s -> 3 min 00 s).

  tools/order_runs.py CASE.toml...

Expected cost: the stream's particle count times the big-to-small diameter ratio (in the reference campaign
the run time grows with both: 1.5 s for d_b = 5 d_s at stream fraction 0.03, 146 s for 15 d_s at 0.25).
Only the order depends on it. A case without a [stream], or one that does not parse, counts as 0 and keeps
its place among those (the main job checks every case before this, naming bad keys). Ties keep the given
order. Standard library only (tomllib: Python >= 3.11).
"""
import math
import sys
import tomllib


def expected_cost(path):
    try:
        with open(path, "rb") as f:
            case = tomllib.load(f)
        stream, big = case["stream"], case["big"]
        d_s = float(stream["diameter"])
        particles = float(stream["solid_fraction"]) * float(stream["width"]) ** 2 * float(stream["height"]) / (
            math.pi / 6.0 * d_s ** 3)
        return particles * float(big["diameter"]) / d_s
    except (OSError, tomllib.TOMLDecodeError, KeyError, TypeError, ValueError, ZeroDivisionError):
        return 0.0


def main(paths):
    for p in sorted(paths, key=expected_cost, reverse=True):  # sorted is stable: ties keep their order
        print(p)


if __name__ == "__main__":
    main(sys.argv[1:])
