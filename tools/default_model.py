#!/usr/bin/env python3
"""The built-in default model and the campaign it comes from.

  tools/default_model.py compare out/reference   # the campaign's fit against data/models/default.toml
  tools/default_model.py install out/reference   # make that fit the default (then rebuild)

`install` writes data/models/default.toml (a header saying where it came from, then the fitted model file
as ssdrag-calibrate wrote it) and data/models/default_points.csv (the points it was fitted to, from the
report's points.csv, full precision): the closure's tests check the default against those points.
Standard library only (tomllib: Python >= 3.11).
"""
import csv
import os
import sys
import tomllib
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
MODEL = ROOT / "data/models/default.toml"
POINTS = ROOT / "data/models/default_points.csv"
COLUMNS = ["run", "edge", "ratio", "delta_star", "alpha_s", "omega", "sem", "windows"]

HEADER = """\
# ssdrag default correction model, built into the closure library (ssdrag::default_model(), ssdrag_model_default).
#
# Fitted to the campaign data/campaigns/{campaign} by `bash tools/main_job.sh build data/campaigns/{campaign}`
# (every registered form fitted and ranked, report in out/{campaign}/report/summary.md) and installed with
# `tools/default_model.py install out/{campaign}`. The points it was fitted to: data/models/default_points.csv.
# What the campaign is and how good the fit is: data/models/README.md.
"""


def fail(message):
    print(f"default_model.py: {message}", file=sys.stderr)
    sys.exit(2)


def load(path):
    try:
        with open(path, "rb") as f:
            return tomllib.load(f)
    except FileNotFoundError:
        fail(f"{path}: no such model file (run the main job on the campaign first)")
    except tomllib.TOMLDecodeError as e:
        fail(f"{path}: not a valid model file: {e}")


def same_numbers(a, b, rel=1e-9):
    """Two TOML values equal, floats within a relative `rel` (tables and arrays element by element)."""
    if isinstance(a, dict) and isinstance(b, dict):
        return a.keys() == b.keys() and all(same_numbers(a[k], b[k], rel) for k in a)
    if isinstance(a, list) and isinstance(b, list):
        return len(a) == len(b) and all(same_numbers(x, y, rel) for x, y in zip(a, b))
    if isinstance(a, float) or isinstance(b, float):
        return isinstance(a, (int, float)) and isinstance(b, (int, float)) and abs(a - b) <= rel * max(abs(a), abs(b))
    return a == b


def compare(out_dir):
    fitted, default = load(out_dir / "model.toml"), load(MODEL)
    fm, dm = fitted["model"], default["model"]
    if fm["form"] != dm["form"]:
        print(f"fitted form {fm['form']} differs from the built-in default's {dm['form']}")
        return 1
    worst = max(abs(a - b) / max(abs(b), 1e-300) for a, b in zip(fm["parameters"], dm["parameters"]))
    # File names and case hashes, not directories: the main job may have written the runs to an OUT_DIR of
    # its own (tools/main_job.sh BUILD CAMPAIGN OUT_DIR).
    def runs(m):
        return [(os.path.basename(path), digest) for path, _, digest in
                (entry.rpartition(" ") for entry in m["provenance"]["runs"])]
    same_runs = runs(fitted) == runs(default)
    # Where the model applies: the validity box and the coverage (absent from models older than it). Their
    # numbers are the data's alpha_s extremes, which move in the last digits with the floating-point details
    # of the averaging (libm, compiler, the overlap formulas): the same within a relative 1e-9.
    same_box = same_numbers(fitted["validity"], default["validity"])
    same_coverage = same_numbers(fitted.get("coverage"), default.get("coverage"))
    print(f"fitted {fm['form']} vs the built-in default: largest relative parameter difference {worst:.2e}; "
          f"run file names and case hashes {'the same' if same_runs else 'DIFFERENT'}; validity box "
          f"{'the same' if same_box else 'DIFFERENT'}; coverage "
          f"{'the same' if same_coverage else ('DIFFERENT' if 'coverage' in default else 'MISSING in the built-in default')}")
    return 0 if worst < 1e-6 and same_runs and same_box and same_coverage else 1


def install(out_dir):
    campaign = load(out_dir / "model.toml")["provenance"]["campaign"]
    model_text = (out_dir / "model.toml").read_text()
    if not (ROOT / "data/campaigns" / campaign).is_dir():
        fail(f"campaign '{campaign}' of {out_dir}/model.toml is not a directory under data/campaigns/: the built-in "
             "default must come from a campaign kept with the project (its tests check the case files' hashes); "
             "build another model in with -DSSDRAG_DEFAULT_MODEL_FILE instead")
    body = model_text.split("\n", 1)[1] if model_text.startswith("# ssdrag correction model") else model_text
    try:
        rows = list(csv.DictReader(open(out_dir / "report/points.csv", newline="")))
    except FileNotFoundError:
        fail(f"{out_dir}/report/points.csv: no such file (the main job writes it with the fit's report)")
    if not rows:
        fail(f"{out_dir}/report/points.csv has no points")
    tmp_model, tmp_points = MODEL.with_suffix(".toml.tmp"), POINTS.with_suffix(".csv.tmp")
    tmp_model.write_text(HEADER.format(campaign=campaign) + body)
    with open(tmp_points, "w", newline="") as f:
        f.write(f"# The points behind data/models/default.toml (campaign data/campaigns/{campaign}): one per run and CV\n"
                "# edge, the steady-period mean omega, its standard error as fitted (after the sem floor) and the\n"
                "# steady mean <alpha_s> in the CV; windows = steady windows. Written by tools/default_model.py.\n")
        w = csv.writer(f, lineterminator="\n")
        w.writerow(COLUMNS)
        for r in rows:
            w.writerow([r[c] for c in COLUMNS])
    tmp_model.replace(MODEL)
    tmp_points.replace(POINTS)
    print(f"installed {out_dir}/model.toml as {MODEL.relative_to(ROOT)} ({len(rows)} points); rebuild to build it in")
    return 0


def main(argv):
    if len(argv) != 3 or argv[1] not in ("compare", "install"):
        fail("usage: default_model.py compare|install OUT_DIR (e.g. out/reference)")
    out_dir = Path(argv[2])
    return compare(out_dir) if argv[1] == "compare" else install(out_dir)


if __name__ == "__main__":
    sys.exit(main(sys.argv))
