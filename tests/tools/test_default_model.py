#!/usr/bin/env python3
"""tools/default_model.py compare: a campaign's fit matches the built-in default when its parameters agree
within 1e-6 and its validity box and coverage within a relative 1e-9 (the data's alpha_s extremes move in
their last digits with the averaging's floating-point details), and is reported different beyond that.
Run by CTest."""
import pathlib
import re
import subprocess
import sys
import tempfile

from tool_checks import ROOT, check, finish

TOOL = ROOT / "tools/default_model.py"
DEFAULT = (ROOT / "data/models/default.toml").read_text()


def scale_first_coverage_min(text, factor):
    """The model text with the first alpha_s_min of [coverage] multiplied by factor."""
    head, tail = text.split("[coverage]", 1)
    m = re.search(r"alpha_s_min = \[ ([0-9.e+-]+)", tail)
    value = float(m.group(1)) * factor
    return head + "[coverage]" + tail[: m.start(1)] + repr(value) + tail[m.end(1):]


def compare(model_text, *model):
    with tempfile.TemporaryDirectory() as tmp:
        (pathlib.Path(tmp) / "model.toml").write_text(model_text)
        return subprocess.run([sys.executable, str(TOOL), "compare", tmp, *model], capture_output=True, text=True)


r = compare(DEFAULT)
check(r.returncode == 0 and "coverage the same" in r.stdout and "difference 0.00e+00" in r.stdout,
      f"the default against itself: exit {r.returncode}: {r.stdout} {r.stderr}")
r = compare(scale_first_coverage_min(DEFAULT, 1.0 + 1e-12))
check(r.returncode == 0 and "coverage the same" in r.stdout, f"coverage 1e-12 off: exit {r.returncode}: {r.stdout}")
r = compare(scale_first_coverage_min(DEFAULT, 1.0 + 1e-6))
check(r.returncode == 1 and "coverage DIFFERENT" in r.stdout, f"coverage 1e-6 off: exit {r.returncode}: {r.stdout}")
box_off = DEFAULT.replace("ratio = [ 5.0, 15.0 ]", "ratio = [ 5.0, 14.0 ]", 1)
check(box_off != DEFAULT, "the default has no validity ratio [5, 15] to change")
r = compare(box_off)
check(r.returncode == 1 and "validity box DIFFERENT" in r.stdout, f"box changed: exit {r.returncode}: {r.stdout}")
r = compare(DEFAULT.replace("[coverage]", "[coverage_gone]", 1))
check(r.returncode == 1 and "coverage DIFFERENT" in r.stdout, f"no coverage: exit {r.returncode}: {r.stdout}")
# The runs of a main job with an OUT_DIR of its own (another directory, even with a space): the same runs;
# another file name or case hash: different.
moved = DEFAULT.replace("'out/reference/", "'/tmp/my out/reference/")
check(moved != DEFAULT, "the default's provenance names no out/reference/ runs")
r = compare(moved)
check(r.returncode == 0 and "case hashes the same" in r.stdout, f"runs elsewhere: exit {r.returncode}: {r.stdout}")
renamed = DEFAULT.replace("out/reference/db10_f03.h5", "out/reference/db10_f03b.h5", 1)
r = compare(renamed)
check(r.returncode == 1 and "case hashes DIFFERENT" in r.stdout, f"a run renamed: exit {r.returncode}: {r.stdout}")
rehashed = re.sub(r"(db10_f03\.h5 sha256:)([0-9a-f])", lambda m: m.group(1) + ("0" if m.group(2) != "0" else "1"),
                  DEFAULT, count=1)
check(rehashed != DEFAULT, "no hash to change")
r = compare(rehashed)
check(r.returncode == 1 and "case hashes DIFFERENT" in r.stdout, f"a hash changed: exit {r.returncode}: {r.stdout}")

# A shipped model beside the default: compared with its own file, named so; the default is not it.
DENSE = (ROOT / "data/models/dense.toml").read_text()
r = compare(DENSE, "--model", "dense")
check(r.returncode == 0 and "vs data/models/dense.toml" in r.stdout and "difference 0.00e+00" in r.stdout,
      f"dense against itself: exit {r.returncode}: {r.stdout} {r.stderr}")
r = compare(DENSE)
check(r.returncode == 1 and "case hashes DIFFERENT" in r.stdout, f"dense against the default: exit {r.returncode}: {r.stdout}")
r = compare(DENSE, "--model", "../default")
check(r.returncode == 2 and "a model name is letters, digits and '_'" in r.stderr, f"a path as name: {r.stderr}")

finish("default_model compare")
