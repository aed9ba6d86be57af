#!/usr/bin/env python3
"""tools/plot_run.py: a missing or non-HDF5 run file and a bad --dt are refused with a message (exit 2, no
traceback) before the figure directory is made, and so is an -o that cannot be a directory. Run by CTest;
skipped (77) without h5py and matplotlib."""
import pathlib
import subprocess
import sys
import tempfile

from tool_checks import ROOT, check, finish

TOOL = ROOT / "tools/plot_run.py"

try:
    import h5py  # noqa: F401  (what plot_run.py needs)
    import matplotlib  # noqa: F401
except ImportError as e:
    print(f"skipped: plot_run.py needs h5py and matplotlib ({e})")
    sys.exit(77)


def run(*args):
    return subprocess.run([sys.executable, str(TOOL), *map(str, args)], capture_output=True, text=True)


with tempfile.TemporaryDirectory() as tmp:
    figures = pathlib.Path(tmp) / "figures"
    not_hdf5 = pathlib.Path(tmp) / "notes.txt"
    not_hdf5.write_text("not a run file\n")
    for args, needle in [([pathlib.Path(tmp) / "nope.h5"], "no such run file"),
                         ([not_hdf5], "not an HDF5 file"),
                         ([not_hdf5, "--dt", "1ms"], "not an HDF5 file")]:
        r = run(*args, "-o", figures)
        check(r.returncode == 2, f"{args}: exit {r.returncode} (expected 2): {r.stderr}")
        check(needle in r.stderr and "Traceback" not in r.stderr, f"{args}: message: {r.stderr}")
        check(not figures.exists(), f"{args}: made the figure directory")
    # an -o that cannot be a directory (under a regular file): a message, exit 2, no traceback
    some_hdf5 = pathlib.Path(tmp) / "empty.h5"
    h5py.File(some_hdf5, "w").close()
    r = run(some_hdf5, "-o", not_hdf5 / "figures")
    check(r.returncode == 2 and "cannot write figures there" in r.stderr and "Traceback" not in r.stderr,
          f"-o under a file: exit {r.returncode}: {r.stderr}")

finish("plot_run")
