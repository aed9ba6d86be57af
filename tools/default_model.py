#!/usr/bin/env python3
"""The models shipped with ssdrag and the campaigns they come from.

  tools/default_model.py compare out/reference                       # a fit against data/models/default.toml
  tools/default_model.py install out/reference                       # make that fit the default (then rebuild)
  tools/default_model.py compare out/reference+dense --model dense   # against data/models/dense.toml
  tools/default_model.py install out/reference+dense --model dense   # ship that fit as dense.toml

`install` writes data/models/NAME.toml (a header saying where it came from, then the fitted model file
as ssdrag-calibrate wrote it) and data/models/NAME_points.csv (the points it was fitted to, from the
report's points.csv, full precision): the closure's tests check the model against those points. NAME
`default` is the model built into the closure library; the others are installed beside it
(share/ssdrag/models/) for ssdrag::load_model / ssdrag_model_load.
Standard library only (tomllib: Python >= 3.11).
"""
import csv
import re
import os
import sys
import tomllib
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
COLUMNS = ["run", "edge", "ratio", "delta_star", "alpha_s", "omega", "sem", "windows"]

HEADER = """\
# ssdrag default correction model, built into the closure library (ssdrag::default_model(), ssdrag_model_default).
#
# Fitted to the campaign data/campaigns/{campaign} by `bash tools/main_job.sh build data/campaigns/{campaign}`
# (every registered form fitted and ranked, report in out/{campaign}/report/summary.md) and installed with
# `tools/default_model.py install out/{campaign}`. The points it was fitted to: data/models/default_points.csv.
# What the campaign is and how good the fit is: data/models/README.md.
"""

# A model shipped beside the default: fitted to the runs of several campaigns together.
HEADER_SHIPPED = """\
# ssdrag correction model '{name}', shipped beside the default (installed as share/ssdrag/models/{name}.toml;
# how to use it in data/models/README.md).
#
# Fitted to the runs of the campaigns {campaigns} together by
# `bash tools/combined_fit.sh build {campaign_dirs}` (every registered form fitted and ranked, report in
# out/{campaign}/report/summary.md) and installed with `tools/default_model.py install out/{campaign} --model {name}`.
# The points it was fitted to: data/models/{name}_points.csv. What it is for: data/models/README.md.
"""


def model_paths(name):
    if not re.fullmatch(r"[A-Za-z0-9_]+", name):
        fail(f"--model {name!r}: a model name is letters, digits and '_' (data/models/NAME.toml)")
    return ROOT / f"data/models/{name}.toml", ROOT / f"data/models/{name}_points.csv"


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


def compare(out_dir, name):
    model, _ = model_paths(name)
    fitted, default = load(out_dir / "model.toml"), load(model)
    fm, dm = fitted["model"], default["model"]
    if fm["form"] != dm["form"]:
        which = "the built-in default's" if name == "default" else f"data/models/{name}.toml's"
        print(f"fitted form {fm['form']} differs from {which} {dm['form']}")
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
    which = "the built-in default" if name == "default" else f"data/models/{name}.toml"
    print(f"fitted {fm['form']} vs {which}: largest relative parameter difference {worst:.2e}; "
          f"run file names and case hashes {'the same' if same_runs else 'DIFFERENT'}; validity box "
          f"{'the same' if same_box else 'DIFFERENT'}; coverage "
          f"{'the same' if same_coverage else ('DIFFERENT' if 'coverage' in default else 'MISSING in the built-in default')}")
    return 0 if worst < 1e-6 and same_runs and same_box and same_coverage else 1


def install(out_dir, name):
    model, points = model_paths(name)
    campaign = load(out_dir / "model.toml")["provenance"]["campaign"]
    model_text = (out_dir / "model.toml").read_text()
    parts = campaign.split("+")  # a combined fit (tools/combined_fit.sh) names its campaigns joined by '+'
    for part in parts:
        if not (ROOT / "data/campaigns" / part).is_dir():
            fail(f"campaign '{part}' of {out_dir}/model.toml is not a directory under data/campaigns/: a shipped "
                 "model must come from campaigns kept with the project (its tests check the case files' hashes); "
                 "build another model in with -DSSDRAG_DEFAULT_MODEL_FILE instead")
    if name == "default" and len(parts) > 1:
        fail(f"{out_dir}/model.toml is a fit of several campaigns ({campaign}): the built-in default is one "
             "campaign's main job (tools/main_job.sh compares it); ship it under another --model name")
    body = model_text.split("\n", 1)[1] if model_text.startswith("# ssdrag correction model") else model_text
    try:
        rows = list(csv.DictReader(open(out_dir / "report/points.csv", newline="")))
    except FileNotFoundError:
        fail(f"{out_dir}/report/points.csv: no such file (the main job writes it with the fit's report)")
    if not rows:
        fail(f"{out_dir}/report/points.csv has no points")
    tmp_model, tmp_points = model.with_suffix(".toml.tmp"), points.with_suffix(".csv.tmp")
    header = (HEADER.format(campaign=campaign) if name == "default" else HEADER_SHIPPED.format(
        name=name, campaign=campaign, campaigns=" and ".join(parts),
        campaign_dirs=" ".join(f"data/campaigns/{p}" for p in parts)))
    tmp_model.write_text(header + body)
    where = ", ".join(f"data/campaigns/{p}" for p in parts)
    with open(tmp_points, "w", newline="") as f:
        f.write(f"# The points behind data/models/{name}.toml (campaign {where}): one per run and CV\n"
                "# edge, the steady-period mean omega, its standard error as fitted (after the sem floor) and the\n"
                "# steady mean <alpha_s> in the CV; windows = steady windows. Written by tools/default_model.py.\n")
        w = csv.writer(f, lineterminator="\n")
        w.writerow(COLUMNS)
        for r in rows:
            w.writerow([r[c] for c in COLUMNS])
    tmp_model.replace(model)
    tmp_points.replace(points)
    then = ("rebuild to build it in" if name == "default" else
            "a model the closure builds in by name (closure/CMakeLists.txt) takes it at the next build" if name == "dense"
            else "new: install it and test it as dense.toml is (cmake/SsdragInstall.cmake, tests/closure)")
    print(f"installed {out_dir}/model.toml as {model.relative_to(ROOT)} ({len(rows)} points); {then}")
    return 0


def main(argv):
    args = argv[1:]
    name = "default"
    if len(args) == 4 and args[2] == "--model":
        name = args[3]
        args = args[:2]
    if len(args) != 2 or args[0] not in ("compare", "install"):
        fail("usage: default_model.py compare|install OUT_DIR [--model NAME] (e.g. out/reference; "
             "out/reference+dense --model dense)")
    out_dir = Path(args[1])
    return compare(out_dir, name) if args[0] == "compare" else install(out_dir, name)


if __name__ == "__main__":
    sys.exit(main(sys.argv))
