#!/usr/bin/python3
"""Figures of one ssdrag run file in the manner of Shah & Jalali (2020), Powder Technol. 363, section 3.

    /usr/bin/python3 tools/plot_run.py RUN.h5 [MORE.h5 ...] -o DIR [--dt 1e-3,5e-3,1e-2] [--formats png,svg]

Writes into DIR:
  fig3_force          instantaneous force on the big particle along the stream, and its mean over
                      consecutive windows of several lengths D_t (paper Fig. 3a, 3b)
  fig4_transfer       <F_DEM> and <F_Sy> per window against time, one panel per CV (Fig. 4)
  fig5_omega          omega per window against time, one line per CV size, steady windows shaded (Fig. 5)
  fig6_steady_omega   steady-period mean omega +- its standard error against the CV size, one line per run
                      file given (the paper's Fig. 6 overlays the size ratios)
  fig9_alpha_s        <alpha_s> in the CV per window against time, one line per CV size (Fig. 9)

Needs h5py and matplotlib (Debian: python3-h5py, python3-matplotlib). The layout read here is described in
docs/averaging.md. Forces are shown along the mean slip direction of the small phase relative to the big one
(u_s - u_b; for the paper's stream, -z), so that the transfer rates are positive.
"""
import argparse
import os
import sys

import numpy as np

try:
    import h5py
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError as e:  # pragma: no cover - reported to the user
    sys.stderr.write(f"plot_run.py: needs h5py and matplotlib ({e}); run it with Debian's /usr/bin/python3\n")
    sys.exit(3)


def read(f, name, default=None):
    return f[name][()] if name in f else default


def slip_unit(u_s, u_b):
    """Unit vectors along u_s - u_b, [w, m, 3]; NaN where the slip is zero or unknown."""
    d = u_s - u_b
    n = np.linalg.norm(d, axis=-1, keepdims=True)
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(n > 0, d / n, np.nan)


def stream_direction(f, av):
    """Unit vector of the mean slip over the steady windows of the smallest CV (default -z)."""
    if av is not None and "u_s" in av:
        u = slip_unit(av["u_s"][()], av["u_b"][()])[:, 0, :]
        steady = av["steady"][()].astype(bool) if "steady" in av else np.ones(len(u), bool)
        sel = u[steady] if steady.any() else u
        sel = sel[np.all(np.isfinite(sel), axis=1)]
        if len(sel):
            m = sel.mean(axis=0)
            if np.linalg.norm(m) > 0:
                return m / np.linalg.norm(m)
    return np.array([0.0, 0.0, -1.0])


def save(fig, outdir, name, formats):
    fig.tight_layout()
    for ext in formats:
        fig.savefig(os.path.join(outdir, f"{name}.{ext}"), dpi=150)
    plt.close(fig)


def block_means(t, x, dt_window):
    """Means of x over consecutive windows of length dt_window: (window centres, means)."""
    if len(t) == 0:
        return np.array([]), np.array([])
    idx = np.floor((t - t[0] + (t[1] - t[0] if len(t) > 1 else 0.0) * 0.5) / dt_window).astype(int)
    n = idx.max() + 1
    sums = np.bincount(idx, weights=x, minlength=n)
    counts = np.bincount(idx, minlength=n)
    full = counts >= 0.99 * counts.max()
    centres = t[0] + (np.arange(n) + 0.5) * dt_window
    return centres[full], sums[full] / counts[full]


def fig3(f, av, outdir, formats, dts):
    if "force/big" not in f:
        return False
    t = f["force/time"][()]
    F = f["force/big"][()] @ stream_direction(f, av)
    duration = t[-1] - t[0] if len(t) > 1 else 0.0
    dts = [d for d in dts if d <= duration / 2]
    if not dts and av is not None:
        w = float(av.attrs.get("window", duration / 10))
        dts = [w / 2, w, 2 * w]
    fig, (a, b) = plt.subplots(2, 1, figsize=(7, 6), sharex=True)
    a.plot(t * 1e3, F, lw=0.4, color="k")
    a.set_ylabel("force on big particle [N]")
    a.set_title("(a) instantaneous")
    for d in dts:
        c, m = block_means(t, F, d)
        b.step(c * 1e3, m, where="mid", label=f"$D_t$ = {d * 1e3:g} ms")
    b.set_xlabel("time [ms]")
    b.set_ylabel("mean force [N]")
    b.set_title("(b) mean over windows of length $D_t$")
    b.legend()
    save(fig, outdir, "fig3_force", formats)
    return True


def labels(av):
    rel = read(av, "edge_rel")
    if rel is None:
        rel = np.arange(av["edge"].shape[0])
    return [f"L = {r:g} $(d_s+d_b)$" for r in rel]


def window_centres(av):
    return 0.5 * (av["t_start"][()] + av["t_end"][()])


def shade_steady(ax, av):
    steady = av["steady"][()].astype(bool)
    for ts, te, s in zip(av["t_start"][()], av["t_end"][()], steady):
        if s:
            ax.axvspan(ts * 1e3, te * 1e3, color="0.9", lw=0)


def fig4(av, outdir, formats):
    tc = window_centres(av) * 1e3
    s = slip_unit(av["u_s"][()], av["u_b"][()])
    fd = np.sum(av["F_dem"][()] * s, axis=-1)
    fs = np.sum(av["F_sy"][()] * s, axis=-1)
    m = fd.shape[1]
    fig, axes = plt.subplots(m, 1, figsize=(7, 2.4 * m + 0.6), sharex=True, squeeze=False)
    for j, lab in enumerate(labels(av)):
        ax = axes[j, 0]
        shade_steady(ax, av)
        ax.plot(tc, fd[:, j], "o-", ms=3, label="DEM")
        ax.plot(tc, fs[:, j], "s--", ms=3, label="Syamlal")
        ax.set_ylabel("[N m$^{-3}$]")
        ax.set_title(lab)
        ax.legend(fontsize=8)
    axes[-1, 0].set_xlabel("time [ms]")
    save(fig, outdir, "fig4_transfer", formats)


def fig5(av, outdir, formats):
    tc = window_centres(av) * 1e3
    om = av["omega"][()]
    fig, ax = plt.subplots(figsize=(7, 4))
    shade_steady(ax, av)
    for j, lab in enumerate(labels(av)):
        ax.plot(tc, om[:, j], "o-", ms=3, label=lab)
    ax.set_xlabel("time [ms]")
    ax.set_ylabel(r"$\omega$")
    ax.set_title("correction factor per window (steady windows shaded)")
    ax.legend(fontsize=8)
    save(fig, outdir, "fig5_omega", formats)


def fig6(paths, outdir, formats):
    many = len(paths) > 4  # a campaign's runs: the legend beside the axes, where it covers no point
    fig, ax = plt.subplots(figsize=(8.5 if many else 5.5, 4))
    drawn = 0
    # More runs than the default colour cycle has colours: one colour each from a map, in the runs' order.
    colours = plt.cm.viridis(np.linspace(0.0, 0.92, len(paths))) if len(paths) > 10 else [None] * len(paths)
    for path, colour in zip(paths, colours):
        with h5py.File(path, "r") as f:
            if "summary/omega_mean" not in f:
                continue
            y = f["summary/omega_mean"][()]
            x = read(f, "summary/delta_star")
            if x is None:
                x = np.arange(len(y))
            e = read(f, "summary/omega_sem", np.zeros_like(y))
            r = f["summary"].attrs.get("ratio", f.attrs.get("ratio", np.nan))
            label = f"$d_b/d_s$ = {float(r):g}" + (f" ({os.path.basename(path)})" if len(paths) > 1 else "")
            ax.errorbar(x, y, yerr=e, fmt="o-", capsize=3, label=label, color=colour)
            drawn += 1
    if drawn == 0:
        plt.close(fig)
        return False
    ax.set_xlabel(r"CV edge / $(d_s + d_b)$")
    ax.set_ylabel(r"steady $\omega$")
    if many:
        ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.02, 1.0), borderaxespad=0.0)
    else:
        ax.legend()
    save(fig, outdir, "fig6_steady_omega", formats)
    return True


def fig9(av, outdir, formats):
    tc = window_centres(av) * 1e3
    a = av["alpha_s"][()]
    fig, ax = plt.subplots(figsize=(7, 4))
    shade_steady(ax, av)
    for j, lab in enumerate(labels(av)):
        ax.plot(tc, a[:, j], "o-", ms=3, label=lab)
    ax.set_xlabel("time [ms]")
    ax.set_ylabel(r"$\langle \alpha_s \rangle$ in the CV")
    ax.legend(fontsize=8)
    save(fig, outdir, "fig9_alpha_s", formats)


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("run", help="run file (HDF5)")
    p.add_argument("more", nargs="*", help="further run files, added to Fig. 6 only")
    p.add_argument("-o", "--output", default=".", help="directory for the figures (created)")
    p.add_argument("--dt", default="1e-3,5e-3,1e-2", help="window lengths D_t [s] of Fig. 3b, comma separated")
    p.add_argument("--formats", default="png,svg", help="file formats, comma separated")
    a = p.parse_args(argv)
    for path in [a.run] + a.more:  # a message, not a traceback, and before any figure directory is made
        if not os.path.isfile(path):
            p.error(f"{path}: no such run file")
        if not h5py.is_hdf5(path):
            p.error(f"{path}: not an HDF5 file (a run file of ssdrag-dem run)")
    formats = [x for x in a.formats.split(",") if x]
    try:
        dts = [float(x) for x in a.dt.split(",") if x]
    except ValueError:
        p.error(f"--dt = {a.dt!r}: comma-separated window lengths in seconds, e.g. 1e-3,5e-3")
    try:
        os.makedirs(a.output, exist_ok=True)
        if not os.access(a.output, os.W_OK | os.X_OK):
            raise PermissionError(13, "Permission denied")
    except OSError as e:  # a message, not a traceback
        p.error(f"-o {a.output}: cannot write figures there: {e.strerror}")
    made = []
    with h5py.File(a.run, "r") as f:
        av = f["averaging"] if "averaging" in f else None
        if fig3(f, av, a.output, formats, dts):
            made.append("fig3_force")
        if av is not None:
            fig4(av, a.output, formats)
            fig5(av, a.output, formats)
            fig9(av, a.output, formats)
            made += ["fig4_transfer", "fig5_omega", "fig9_alpha_s"]
        else:
            sys.stderr.write("plot_run.py: no /averaging in the run file: only Fig. 3 (run `ssdrag-dem average`)\n")
    if fig6([a.run] + a.more, a.output, formats):
        made.append("fig6_steady_omega")
    for m in made:
        print(os.path.join(a.output, m + "." + formats[0]))
    return 0 if made else 1


if __name__ == "__main__":
    sys.exit(main())
