#!/usr/bin/python3
"""Figures of an ssdrag-calibrate report.

Usage: /usr/bin/python3 plot_report.py REPORT_DIR

Reads points.csv, curves.csv, forms.csv and coverage.csv written by `ssdrag-calibrate fit --report DIR` (or
`ssdrag-calibrate report`) and writes, as PNG and SVG:
  omega_vs_delta  omega against Delta* per size ratio, data with sem error bars, every form's curve, the best
                  form's band (the paper's Fig. 6 with the model on it)
  omega_vs_alpha  omega against <alpha_s> (Fig. 10), data and the best form at the data points
  residuals       normalised residuals (omega - omega_fit)/sem of the best form against Delta*, r, <alpha_s>
  parity          omega_fit against omega, with sem error bars
  coverage        where the points are in (Delta*, <alpha_s>), coloured by omega, marked by r: the validity box
                  (their bounding box) and the coverage a fit of them writes (per Delta* the range of their
                  <alpha_s>, linear in Delta* between) -- outside it the model extrapolates
Needs matplotlib (Debian: python3-matplotlib); only the standard library otherwise.
"""
import csv
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def num(row, key):
    try:
        return float(row[key])
    except (KeyError, ValueError):
        return math.nan


def save(fig, out_dir, name):
    fig.tight_layout()
    for ext in ("png", "svg"):
        fig.savefig(os.path.join(out_dir, f"{name}.{ext}"), dpi=150)
    plt.close(fig)


def main(out_dir):
    points = read_csv(os.path.join(out_dir, "points.csv"))
    curves = read_csv(os.path.join(out_dir, "curves.csv"))
    rows = sorted(read_csv(os.path.join(out_dir, "forms.csv")), key=lambda r: int(r["rank"]))
    forms = [r["form"] for r in rows]
    best = forms[0]
    # What the figures call a form's omega: the form for a fit, "FILE: form" for an evaluated model file
    # (the column is absent from reports before it).
    form_label = {r["form"]: r.get("label") or r["form"] for r in rows}
    ratios = sorted({num(p, "ratio") for p in points})
    colours = {r: plt.cm.viridis(i / max(1, len(ratios) - 1)) for i, r in enumerate(ratios)}
    styles = ["-", "--", "-.", ":"]

    # omega vs Delta*
    fig, ax = plt.subplots(figsize=(6.4, 4.8))
    for r in ratios:
        pts = [p for p in points if num(p, "ratio") == r]
        ax.errorbar([num(p, "delta_star") for p in pts], [num(p, "omega") for p in pts],
                    yerr=[num(p, "sem") for p in pts], fmt="o", color=colours[r], ms=4, capsize=2,
                    label=f"data, r = {r:g}")
        for k, form in enumerate(forms):
            cs = [c for c in curves if c["form"] == form and num(c, "ratio") == r]
            if not cs:
                continue
            x = [num(c, "delta_star") for c in cs]
            ax.plot(x, [num(c, "omega") for c in cs], styles[k % len(styles)], color=colours[r],
                    lw=1.6 if form == best else 0.9, alpha=1.0 if form == best else 0.6,
                    label=form_label[form] if r == ratios[0] else None)
            if form == best:
                ax.fill_between(x, [num(c, "lo") for c in cs], [num(c, "hi") for c in cs], color=colours[r],
                                alpha=0.2, lw=0)
    ax.set_xlabel(r"$\Delta^* = L/(d_s+d_b)$")
    ax.set_ylabel(r"$\omega$")
    ax.set_title(f"steady $\\omega$ vs CV size (band: {form_label[best]})")
    ax.legend(fontsize=7, ncol=2)
    save(fig, out_dir, "omega_vs_delta")

    # omega vs alpha_s
    fig, ax = plt.subplots(figsize=(6.4, 4.8))
    for r in ratios:
        pts = [p for p in points if num(p, "ratio") == r]
        ax.errorbar([num(p, "alpha_s") for p in pts], [num(p, "omega") for p in pts],
                    yerr=[num(p, "sem") for p in pts], fmt="o", color=colours[r], ms=4, capsize=2,
                    label=f"data, r = {r:g}")
        ax.plot([num(p, "alpha_s") for p in pts], [num(p, f"pred_{best}") for p in pts], "x", color=colours[r],
                ms=6, label=f"{form_label[best]}, r = {r:g}")
    ax.set_xlabel(r"$\langle\alpha_s\rangle$ in the CV")
    ax.set_ylabel(r"$\omega$")
    ax.legend(fontsize=7, ncol=2)
    save(fig, out_dir, "omega_vs_alpha")

    # residuals
    fig, axes = plt.subplots(1, 3, figsize=(11, 3.6), sharey=True)
    for ax, key, label in zip(axes, ("delta_star", "ratio", "alpha_s"),
                              (r"$\Delta^*$", r"$r$", r"$\langle\alpha_s\rangle$")):
        for r in ratios:
            pts = [p for p in points if num(p, "ratio") == r]
            ax.plot([num(p, key) for p in pts], [num(p, f"z_{best}") for p in pts], "o", color=colours[r], ms=4)
        ax.axhline(0.0, color="k", lw=0.8)
        for y in (-2.0, 2.0):
            ax.axhline(y, color="k", lw=0.5, ls=":")
        ax.set_xlabel(label)
    axes[0].set_ylabel(r"$(\omega - \omega_{fit})/\mathrm{sem}$")
    fig.suptitle(f"normalised residuals, {form_label[best]}")
    save(fig, out_dir, "residuals")

    # parity
    fig, ax = plt.subplots(figsize=(4.8, 4.8))
    lo, hi = math.inf, -math.inf
    for r in ratios:
        pts = [p for p in points if num(p, "ratio") == r]
        w = [num(p, "omega") for p in pts]
        f = [num(p, f"pred_{best}") for p in pts]
        ax.errorbar(w, f, xerr=[num(p, "sem") for p in pts], fmt="o", color=colours[r], ms=4, capsize=2,
                    label=f"r = {r:g}")
        lo, hi = min(lo, *w, *f), max(hi, *w, *f)
    pad = 0.05 * (hi - lo if hi > lo else 1.0)
    ax.plot([lo - pad, hi + pad], [lo - pad, hi + pad], "k-", lw=0.8)
    ax.set_xlabel(r"$\omega$ (data)")
    ax.set_ylabel(rf"$\omega$ ({form_label[best]})")
    ax.set_aspect("equal")
    ax.legend(fontsize=7)
    save(fig, out_dir, "parity")

    # coverage
    fig, ax = plt.subplots(figsize=(6.4, 4.8))
    nodes = read_csv(os.path.join(out_dir, "coverage.csv"))  # the calibration's Coverage::of_points
    ax.fill_between([num(n, "delta_star") for n in nodes], [num(n, "alpha_s_min") for n in nodes],
                    [num(n, "alpha_s_max") for n in nodes], color="tab:green", alpha=0.15, lw=0,
                    label="coverage of these points (what a fit of them writes)")
    d_lo, d_hi = min(num(p, "delta_star") for p in points), max(num(p, "delta_star") for p in points)
    a_lo, a_hi = min(num(p, "alpha_s") for p in points), max(num(p, "alpha_s") for p in points)
    ax.plot([d_lo, d_hi, d_hi, d_lo, d_lo], [a_lo, a_lo, a_hi, a_hi, a_lo], "k--", lw=0.8,
            label="their bounding box (a fit's validity box)")
    markers = ["o", "s", "^", "D", "v", "P", "X"]
    w_all = [num(p, "omega") for p in points]
    sc = None
    for i, r in enumerate(ratios):
        pts = [p for p in points if num(p, "ratio") == r]
        sc = ax.scatter([num(p, "delta_star") for p in pts], [num(p, "alpha_s") for p in pts],
                        c=[num(p, "omega") for p in pts], cmap="viridis", vmin=min(w_all), vmax=max(w_all),
                        marker=markers[i % len(markers)], s=28, edgecolors="k", linewidths=0.4, label=f"r = {r:g}")
    if sc is not None:
        fig.colorbar(sc, ax=ax, label=r"$\omega$ (DEM)")
    ax.set_xlabel(r"$\Delta^* = L/(d_s+d_b)$")
    ax.set_ylabel(r"$\langle\alpha_s\rangle$ in the CV")
    ax.set_title("where the points are")
    leg = ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.14), ncol=3)  # below: the plot is full
    for h in getattr(leg, "legend_handles", None) or leg.legendHandles:  # the markers' shape, not one omega's colour
        if hasattr(h, "set_array"):
            h.set_array(None)
            h.set_facecolor("lightgrey")
    save(fig, out_dir, "coverage")


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
