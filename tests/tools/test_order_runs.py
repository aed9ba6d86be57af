#!/usr/bin/env python3
"""tools/order_runs.py: the main job's runs longest expected first -- the reference campaign's densest
d_b = 15 d_s case first and its sparsest d_b = 5 d_s case last, the order non-increasing in stream fraction
times diameter ratio, and cases without a stream (or unreadable) last in their given order. Run by CTest."""
import pathlib
import subprocess
import sys
import tempfile

from tool_checks import ROOT, check, finish

TOOL = ROOT / "tools/order_runs.py"


def order(paths):
    r = subprocess.run([sys.executable, str(TOOL), *map(str, paths)], capture_output=True, text=True)
    check(r.returncode == 0, f"exit {r.returncode}: {r.stderr}")
    return r.stdout.split("\n")[:-1]


reference = sorted(p for p in (ROOT / "data/campaigns/reference").glob("db*.toml"))
got = [pathlib.Path(p).stem for p in order(reference)]
check(len(got) == 15, f"{len(got)} cases printed, not 15")
check(got[0] == "db15_f25" and got[-1] == "db5_f03", f"order {got}")
key = [int(n[2:n.index("_")]) * int(n[n.index("_f") + 2:]) for n in got]  # ratio x fraction in %
check(all(a >= b for a, b in zip(key, key[1:])), f"not longest first: {list(zip(got, key))}")

with tempfile.TemporaryDirectory() as tmp:
    broken = pathlib.Path(tmp) / "broken.toml"
    broken.write_text("[stream\n")
    explicit = pathlib.Path(tmp) / "explicit.toml"
    explicit.write_text("[[particles]]\nposition = [0.0, 0.0, 0.0]\n")
    dense = ROOT / "data/campaigns/reference/db10_f25.toml"
    got = order([broken, explicit, dense, ROOT / "data/campaigns/reference/db5_f03.toml"])
    check([pathlib.Path(p).name for p in got] == ["db10_f25.toml", "db5_f03.toml", "broken.toml", "explicit.toml"],
          f"mixed: {got}")

finish("order_runs")
