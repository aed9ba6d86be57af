#!/usr/bin/env python3
"""tools/make_campaign.py: the reference campaign is what it writes from the paper's d_b = 5 d_s case (same
parsed TOML, case by case), and bad input is refused with a message and nothing written. Run by CTest."""
import pathlib
import subprocess
import sys
import tempfile
import tomllib

from tool_checks import ROOT, check, finish

TOOL = ROOT / "tools/make_campaign.py"


def run(*args):
    return subprocess.run([sys.executable, str(TOOL), *map(str, args)], capture_output=True, text=True)


with tempfile.TemporaryDirectory() as tmp:
    out = pathlib.Path(tmp) / "grid"
    r = run(ROOT / "data/cases/paper_db5.toml", "--ratios", 5, 10, 15, "--fractions", 0.03, 0.06, 0.10, 0.16, 0.25, "-o", out)
    check(r.returncode == 0, f"grid: exit {r.returncode}: {r.stderr}")
    reference = ROOT / "data/campaigns/reference"
    names = sorted(p.name for p in reference.glob("*.toml"))
    check(sorted(p.name for p in out.glob("*.toml")) == names, f"grid: files {sorted(out.glob('*.toml'))}")
    for name in names:
        if name == "fit.toml" or not (out / name).exists():
            continue
        mine, theirs = (tomllib.loads((d / name).read_text()) for d in (out, reference))
        check(mine == theirs, f"{name}: differs from data/campaigns/reference/{name}")
    check((out / "fit.toml").read_text() == (reference / "fit.toml").read_text(), "fit.toml is not the reference's")
    head = (out / "db10_f25.toml").read_text().splitlines()[:4]
    check(head[0].startswith("# Campaign case written by") and "d_b = 10 d_s" in head[0] and "0.25" in head[1]
          and "base case's own header" in head[2], f"header of a generated case: {head}")

    dense_base = pathlib.Path(tmp) / "dense_base.toml"
    dense_base.write_text((ROOT / "data/cases/paper_db5.toml").read_text().replace(
        "solid_fraction = 0.16", "solid_fraction = 0.16\nplacement = \"relaxed\""))
    dense = run(dense_base, "--ratios", 5, 10, 15, "--fractions", 0.35, 0.45, "-o", pathlib.Path(tmp) / "dense")
    check(dense.returncode == 0, f"relaxed base, 0.45: {dense.returncode} {dense.stderr}")
    # data/campaigns/dense is what it writes from that base, key for key.
    shipped = ROOT / "data/campaigns/dense"
    dense_names = sorted(p.name for p in shipped.glob("db*.toml"))
    check(dense_names == sorted(p.name for p in (pathlib.Path(tmp) / "dense").glob("db*.toml")), f"dense: {dense_names}")
    for name in dense_names:
        mine, theirs = (tomllib.loads((d / name).read_text()) for d in (pathlib.Path(tmp) / "dense", shipped))
        check(mine == theirs, f"{name}: differs from data/campaigns/dense/{name}")
    sequential = run(ROOT / "data/cases/paper_db5.toml", "--ratios", 5, "--fractions", 0.45, "-o", pathlib.Path(tmp) / "seq")
    check(sequential.returncode == 2 and "relaxed" in sequential.stderr, f"sequential, 0.45: {sequential.stderr}")

    nested = pathlib.Path(tmp) / "not" / "yet" / "there"
    r = run(ROOT / "data/cases/paper_db5.toml", "--ratios", 5, "--fractions", 0.1, "-o", nested)
    check(r.returncode == 0 and (nested / "db5_f10.toml").exists(), f"missing parents: {r.returncode} {r.stderr}")

    again = run(ROOT / "data/cases/paper_db5.toml", "--ratios", 5, "--fractions", 0.1, "-o", out)
    check(again.returncode == 2 and "exists" in again.stderr, f"existing output: {again.returncode} {again.stderr}")
    for args, needle in [(["--ratios", 0.5, "--fractions", 0.1], "--ratios"),
                         (["--ratios", 5, "--fractions", 0.5], "--fractions")]:
        bad = run(ROOT / "data/cases/paper_db5.toml", *args, "-o", pathlib.Path(tmp) / "bad")
        check(bad.returncode == 2 and needle in bad.stderr, f"{args}: {bad.returncode} {bad.stderr}")
        check(not (pathlib.Path(tmp) / "bad").exists(), f"{args}: wrote output")
    base = pathlib.Path(tmp) / "no_fraction.toml"
    base.write_text((ROOT / "data/cases/paper_db5.toml").read_text().replace("solid_fraction = 0.16", ""))
    bad = run(base, "--ratios", 5, "--fractions", 0.1, "-o", pathlib.Path(tmp) / "bad2")
    check(bad.returncode == 2 and "stream.solid_fraction" in bad.stderr, f"missing key: {bad.returncode} {bad.stderr}")
    check(not (pathlib.Path(tmp) / "bad2").exists(), "missing key: wrote output")
    check(not any(p.name.startswith("bad2.") for p in pathlib.Path(tmp).iterdir()), "missing key: left a temporary")

finish("make_campaign")
