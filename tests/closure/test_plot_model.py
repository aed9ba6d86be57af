#!/usr/bin/env python3
"""closure/python/plot_model.py: draws the built-in default and a model file (PNG and SVG written), its --csv
holds every plotted point (3 ratios x 2 panels x 5 curves x 61) with omega equal to ssdrag-closure eval's at
sampled points and both covered and extrapolated points; a ratio outside the box and a missing model file are
refused with a message naming them.
Run by CTest: test_plot_model.py CLOSURE_CLI SOURCE_DIR, with SSDRAG_LIBRARY and PYTHONPATH set."""
import csv
import subprocess
import sys
import tempfile
from pathlib import Path

try:
    import matplotlib  # noqa: F401
    import numpy  # noqa: F401
except ImportError:
    print("SKIPPED: no matplotlib / numpy (Debian's python3-matplotlib)")
    sys.exit(77)

cli, source = sys.argv[1], Path(sys.argv[2])
tool = source / "closure/python/plot_model.py"
failures = []


def check(ok, what):
    if not ok:
        failures.append(what)
        print("FAILED:", what)


def run(*args):
    return subprocess.run([sys.executable, str(tool), *args], capture_output=True, text=True)


with tempfile.TemporaryDirectory() as tmp:
    png, svg, table = Path(tmp) / "default.png", Path(tmp) / "dense.svg", Path(tmp) / "default.csv"
    r = run("--built-in", "default", "-o", str(png), "--csv", str(table))
    check(r.returncode == 0 and png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n", f"default PNG: {r.stderr}")
    r = run(str(source / "data/models/dense.toml"), "-o", str(svg), "--ratio", "7.5")
    check(r.returncode == 0 and "<svg" in svg.read_text()[:500], f"dense SVG: {r.stderr}")
    rows = list(csv.DictReader(table.open()))
    check(len(rows) == 3 * 2 * 5 * 61, f"{len(rows)} plotted points")
    check({row["ratio"] for row in rows} == {"5.0", "10.0", "15.0"}, "the box's ends and middle in r")
    check({row["covered"] for row in rows} == {"0", "1"}, "covered and extrapolated points")
    for row in rows[::97]:  # every 97th point against the C++ side
        ratio, D, a = float(row["ratio"]), float(row["delta_star"]), float(row["alpha_s"])
        d_s = 1e-3
        out = subprocess.run([cli, "eval", "--alpha-s", repr(a), "--alpha-b", "0.05", "--slip", "0.5",
                              "--delta", repr(D * (d_s + ratio * d_s)), "--d-s", repr(d_s), "--d-b",
                              repr(ratio * d_s), "--built-in", "default"], capture_output=True, text=True)
        w = float(next(line.split("=")[1] for line in out.stdout.splitlines() if line.startswith("omega")))
        if abs(w - float(row["omega"])) > 1e-13 * w:
            check(False, f"omega at {row}: eval says {w}")
            break
    r = run("--built-in", "default", "-o", str(png), "--ratio", "20")
    check(r.returncode != 0 and "--ratio 20 is outside the model's validity box: r in [5, 15]" in r.stderr,
          f"ratio outside the box: {r.returncode} {r.stderr}")
    r = run(str(Path(tmp) / "none.toml"), "-o", str(png))
    check(r.returncode != 0 and "none.toml" in r.stderr and "No such file" in r.stderr, f"missing file: {r.stderr}")

if failures:
    sys.exit(1)
print("test_plot_model: figures written, plotted omega is the library's")
