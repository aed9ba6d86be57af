#!/usr/bin/python3
"""Compare the steady omega per control volume of two averaged run files (ours against LIGGGHTS', or two
engines): per CV, omega +- standard error from each file's /summary, the difference, and the difference in
units of the combined standard error sqrt(sem_a^2 + sem_b^2). Also the steady-period mean force on the big
sphere from /averaging/force_mean. Prints a Markdown table.

    /usr/bin/python3 tools/compare_omega.py A.h5 B.h5 [--names A,B]
"""
import argparse
import math
import sys

import h5py
import numpy as np


def load(path):
    try:
        with h5py.File(path, "r") as h:
            s = h["summary"]
            a = h["averaging"]
            steady = a["steady"][()].astype(bool)
            f = a["force_mean"][()]
            return {
                "delta": s["delta_star"][()],
                "omega": s["omega_mean"][()],
                "sem": s["omega_sem"][()],
                "alpha": s["alpha_s_mean"][()],
                "windows": s["steady_windows"][()],
                "fz": float(np.mean(f[steady, 2])) if steady.any() else math.nan,
                "fz_sem": float(np.std(f[steady, 2], ddof=1) / math.sqrt(steady.sum())) if steady.sum() > 1 else math.nan,
            }
    except (OSError, KeyError) as e:
        print(f"compare_omega: {path}: {e} (needs /summary and /averaging: run ssdrag-dem average first)",
              file=sys.stderr)
        sys.exit(1)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("a")
    ap.add_argument("b")
    ap.add_argument("--names", default="A,B", help="column names, comma-separated")
    args = ap.parse_args()
    na, nb = args.names.split(",")
    A, B = load(args.a), load(args.b)
    if len(A["delta"]) != len(B["delta"]) or not np.allclose(A["delta"], B["delta"]):
        print("compare_omega: the two files have different CVs", file=sys.stderr)
        sys.exit(1)
    print(f"| L/(d_s+d_b) | omega {na} | omega {nb} | difference | difference / combined s.e. | <alpha_s> {na} / {nb} | steady windows |")
    print("|---|---|---|---|---|---|---|")
    for k, d in enumerate(A["delta"]):
        diff = A["omega"][k] - B["omega"][k]
        se = math.hypot(A["sem"][k], B["sem"][k])
        print(f"| {d:g} | {A['omega'][k]:.3f} ± {A['sem'][k]:.3f} | {B['omega'][k]:.3f} ± {B['sem'][k]:.3f} | "
              f"{diff:+.3f} | {diff / se:+.2f} | {A['alpha'][k]:.4f} / {B['alpha'][k]:.4f} | "
              f"{A['windows'][k]} / {B['windows'][k]} |")
    print()
    print(f"steady mean F_z on the big sphere: {na} {A['fz']:.4e} ± {A['fz_sem']:.1e} N, "
          f"{nb} {B['fz']:.4e} ± {B['fz_sem']:.1e} N (window means; s.e. ignores correlation between windows)")


if __name__ == "__main__":
    main()
