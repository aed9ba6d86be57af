#!/usr/bin/env python3
"""tools/combined_fit.sh on two copies of the quick campaign outside the repository, run from a scratch
directory as a user would: both main jobs write beside the caller (out/qa, out/qb), the combined fit takes the
runs each main job fitted (its runs.txt; a stale run file in its OUT_DIR is not one of them), writes
out/qa+qb/ with the campaign "qa+qb" in its provenance, and says no shipped model is of that combination; a
missing campaign is refused, a failing main job stops it. Run by CTest: test_combined_fit.py BUILD_DIR (~20 s: six short DEM runs)."""
import shutil
import subprocess
import sys
import tempfile
import tomllib
from pathlib import Path

from tool_checks import ROOT, check, finish

build = Path(sys.argv[1]).resolve()
with tempfile.TemporaryDirectory() as tmp:
    tmp = Path(tmp)
    for name in ("qa", "qb"):
        shutil.copytree(ROOT / "data/campaigns/quick", tmp / name)
    (tmp / "out/qa").mkdir(parents=True)
    shutil.copyfile(ROOT / "data/campaigns/quick/quick_db5.toml", tmp / "out/qa/stale.h5")  # not a run of qa's
    # stdout and stderr into one log file, as a user's `> log 2>&1` (a `tee /dev/stderr` truncated it)
    with open(tmp / "log.txt", "w") as log:
        code = subprocess.run(["bash", str(ROOT / "tools/combined_fit.sh"), str(build), "qa", "qb"], cwd=tmp,
                              stdout=log, stderr=subprocess.STDOUT).returncode
    r = subprocess.CompletedProcess([], code, (tmp / "log.txt").read_text(), "")
    check(r.returncode == 0, f"exit {r.returncode}: {r.stdout[-2000:]}")
    for name in ("qa", "qb"):
        check(f"== main job: {tmp / name}" in r.stdout, f"no main job of {name} in the output")
        check((tmp / "out" / name / "model.toml").is_file(), f"the main job of {name} wrote no model beside the caller")
        runs = (tmp / "out" / name / "runs.txt").read_text().split()
        check(len(runs) == 3 and all(Path(x).is_file() for x in runs), f"{name}/runs.txt: {runs}")
    check(not (ROOT / "out/qa").exists() and not (ROOT / "out/qa+qb").exists(), "wrote into the repository's out/")
    model_file = tmp / "out/qa+qb/model.toml"
    check(model_file.is_file(), "no out/qa+qb/model.toml")
    if model_file.is_file():
        prov = tomllib.loads(model_file.read_text())["provenance"]
        check(prov["campaign"] == "qa+qb", f"campaign {prov['campaign']!r}")
        check(len(prov["runs"]) == 6 and not any("stale" in x for x in prov["runs"]), f"runs {prov['runs']}")
    check("== no model in data/models/ is of qa+qb" in r.stdout, "the shipped-model line is missing")
    missing = subprocess.run(["bash", str(ROOT / "tools/combined_fit.sh"), str(build), "qa", "nope"], cwd=tmp,
                             capture_output=True, text=True)
    check(missing.returncode == 2 and "nope: no such campaign directory" in missing.stderr,
          f"a missing campaign: exit {missing.returncode}: {missing.stderr}")
    (tmp / "empty").mkdir()  # a campaign whose main job fails (no case files): said, nothing fitted together
    failed = subprocess.run(["bash", str(ROOT / "tools/combined_fit.sh"), str(build), "qa", "empty"], cwd=tmp,
                            capture_output=True, text=True)
    check(failed.returncode == 1 and "combined fit: the main job of" in failed.stderr
          and "nothing was fitted together" in failed.stderr and not (tmp / "out/qa+empty").exists(),
          f"a failing main job: exit {failed.returncode}: {failed.stderr}")
finish("combined_fit")
