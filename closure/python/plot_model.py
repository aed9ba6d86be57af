#!/usr/bin/python3
"""A correction model at a glance: omega vs Delta* (left, one colour per alpha_s) and vs alpha_s (right, one
colour per Delta*) for the size ratios asked (default: the ends and the middle of the model's box), solid where
the model's fit had data (covered) and dashed where omega is an extrapolation inside its validity box.

    plot_model.py --built-in default -o default.png
    plot_model.py out/my_campaign/model.toml -o my_model.svg --ratio 5 8 --csv my_model.csv

Needs matplotlib and numpy (Debian's python3-matplotlib) and the ssdrag module (closure/python/ssdrag.py: on
PYTHONPATH, and $SSDRAG_LIBRARY in a build tree). --csv writes the plotted values (every curve's points).
"""
import argparse
import csv
import sys
from pathlib import Path

# Set when installed (cmake/SsdragInstallPython.cmake): the ssdrag module's directory, relative to this file.
_INSTALLED_MODULE_DIR = "@SSDRAG_PLOT_TO_MODULE@"
if not _INSTALLED_MODULE_DIR.startswith("@"):
    sys.path.insert(0, str((Path(__file__).resolve().parent / _INSTALLED_MODULE_DIR).resolve()))
import ssdrag  # noqa: E402 (after the path it may need)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    src = ap.add_mutually_exclusive_group(required=True)
    src.add_argument("model", nargs="?", help="a model file (TOML, ssdrag-calibrate's output)")
    src.add_argument("--built-in", metavar="NAME", help="a model built into the library: default, dense")
    ap.add_argument("-o", "--output", required=True, help="the figure (.png, .svg or .pdf)")
    ap.add_argument("--ratio", type=float, nargs="+", metavar="R", help="size ratios d_b / d_s to draw")
    ap.add_argument("--csv", metavar="FILE", help="also write the plotted values")
    a = ap.parse_args()
    try:
        model = ssdrag.built_in_model(a.built_in) if a.built_in else ssdrag.load_model(a.model)
    except ssdrag.Error as e:
        sys.exit(f"plot_model.py: {e}")
    box = model.validity
    (d_lo, d_hi), (r_lo, r_hi), (s_lo, s_hi) = box["delta_star"], box["ratio"], box["alpha_s"]
    ratios = a.ratio or sorted({r_lo, 0.5 * (r_lo + r_hi), r_hi})
    for r in ratios:
        if not r_lo <= r <= r_hi:
            sys.exit(f"plot_model.py: --ratio {r:g} is outside the model's validity box: r in [{r_lo:g}, {r_hi:g}]")

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    deltas = np.linspace(d_lo, d_hi, 61)
    alphas = np.linspace(s_lo, s_hi, 61)
    alpha_levels = np.linspace(s_lo, s_hi, 5)
    delta_levels = np.linspace(d_lo, d_hi, 5)
    rows = []
    fig, axes = plt.subplots(len(ratios), 2, figsize=(10, 3.2 * len(ratios)), squeeze=False, sharey="row")
    for row, r in enumerate(ratios):
        for col, (xs, levels, x_name, level_name) in enumerate(
                ((deltas, alpha_levels, "delta_star", "alpha_s"), (alphas, delta_levels, "alpha_s", "delta_star"))):
            ax = axes[row][col]
            colours = plt.cm.viridis(np.linspace(0.0, 0.9, len(levels)))
            for level, colour in zip(levels, colours):
                pts = [(x, level) if x_name == "delta_star" else (level, x) for x in xs]
                w = np.array([model.omega(d, r, s)[0] for d, s in pts])
                cov = np.array([model.covers(d, r, s) for d, s in pts])
                rows += [(r, d, s, wi, int(ci)) for (d, s), wi, ci in zip(pts, w, cov)]
                label = f"{'⟨α_s⟩' if level_name == 'alpha_s' else 'Δ*'} = {level:.3g}"
                ax.plot(xs, np.where(cov, w, np.nan), color=colour, lw=1.8, label=label)
                ax.plot(xs, np.where(cov, np.nan, w), color=colour, lw=1.2, ls="--")
            ax.axhline(1.0, color="0.6", lw=0.8)
            ax.set_xlabel("Δ* = Δ / (d_s + d_b)" if x_name == "delta_star" else "⟨α_s⟩")
            if col == 0:
                ax.set_ylabel(f"ω   (r = {r:g})")
            ax.legend(fontsize=7, loc="best")
            ax.grid(alpha=0.3)
    name = f"built-in '{a.built_in}'" if a.built_in else a.model
    fig.suptitle(f"{name}: {model.form}; solid: covered by the fit's data, dashed: extrapolated", fontsize=10)
    fig.tight_layout()
    fig.savefig(a.output, dpi=120)
    if a.csv:
        with open(a.csv, "w", newline="") as f:
            out = csv.writer(f)
            out.writerow(["ratio", "delta_star", "alpha_s", "omega", "covered"])
            out.writerows((repr(r), repr(float(d)), repr(float(s)), repr(float(w)), c) for r, d, s, w, c in rows)
    print(f"plot_model.py: {a.output}" + (f", {a.csv}" if a.csv else ""))


if __name__ == "__main__":
    main()
