#!/usr/bin/env python3
"""Write a campaign: one DEM case per (size ratio, stream fraction) from a base case file.

  tools/make_campaign.py BASE.toml --ratios 5 10 15 --fractions 0.03 0.06 0.10 0.16 0.25 -o DIR

Each case is BASE with [big].diameter = r x [stream].diameter and [stream].solid_fraction = f (every other
key, your materials and contact included, as in BASE), named db<r>_f<100 f>.toml; DIR/fit.toml gets the
reference campaign's fit options. Then `bash tools/main_job.sh build DIR` runs, fits and reports it. DIR must
not exist (nothing is overwritten); it appears complete or not at all. Standard library only (Python >= 3.11).
"""
import argparse
import re
import shlex
import shutil
import sys
import tempfile
import tomllib
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
FIT_SPEC = ROOT / "data/campaigns/reference/fit.toml"


def fail(message):
    print(f"make_campaign.py: {message}", file=sys.stderr)
    sys.exit(2)


def set_key(text, section, key, value, origin):
    """Replaces `key = ...` inside [section] (keeping a trailing comment); fails if it is not there."""
    out, current, done = [], None, False
    for line in text.splitlines(keepends=True):
        m = re.match(r"\s*\[([^\]]+)\]", line)
        if m:
            current = m.group(1).strip()
        elif current == section and not done:
            k = re.match(rf"(\s*{re.escape(key)}\s*=\s*)([^#\n]*?)(\s*(#.*)?)(\n?)$", line)
            if k:
                line = f"{k.group(1)}{value}{k.group(3)}{k.group(5)}"
                done = True
        out.append(line)
    if not done:
        fail(f"{origin}: no key {section}.{key} to vary")
    return "".join(out)


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("base", type=Path, help="base case file (TOML, dem/README.md)")
    ap.add_argument("--ratios", type=float, nargs="+", required=True, help="size ratios d_b/d_s (> 1)")
    ap.add_argument("--fractions", type=float, nargs="+", required=True, help="stream solid fractions (0, 0.33]; (0, 0.5] if the base case has [stream].placement = \"relaxed\"")
    ap.add_argument("-o", "--output", type=Path, required=True, help="campaign directory to create")
    a = ap.parse_args(argv[1:])
    try:
        text = a.base.read_text()
        base = tomllib.loads(text)
    except OSError as e:
        fail(f"{a.base}: {e.strerror}")
    except tomllib.TOMLDecodeError as e:
        fail(f"{a.base}: not valid TOML: {e}")
    d_s = base.get("stream", {}).get("diameter")
    if not isinstance(d_s, (int, float)) or not d_s > 0:
        fail(f"{a.base}: stream.diameter must be a positive number (the small particles' diameter, m)")
    for r in a.ratios:
        if not r > 1:
            fail(f"--ratios: {r:g} is not above 1 (d_b must be bigger than d_s)")
    relaxed = base.get("stream", {}).get("placement") == "relaxed"
    top = 0.5 if relaxed else 0.33
    for f in a.fractions:
        if not 0 < f <= top:
            if relaxed:
                fail(f"--fractions: {f:g} is outside (0, 0.5] (what [stream].placement = \"relaxed\" accepts)")
            fail(f"--fractions: {f:g} is outside (0, 0.33] (what the random placement reaches with the default "
                 "[stream].max_attempts: 0.35 stops at 0.34; denser streams: [stream].placement = \"relaxed\" "
                 "in the base case, up to 0.5)")
    if a.output.exists():
        fail(f"{a.output} exists: choose a new directory (nothing is overwritten)")
    parent = a.output.resolve().parent
    try:  # missing directories above DIR are made (as ssdrag-dem run makes those of its run file)
        parent.mkdir(parents=True, exist_ok=True)
        tmp = Path(tempfile.mkdtemp(prefix=a.output.name + ".", dir=parent))
    except OSError as e:
        fail(f"{a.output}: cannot create it in {parent}: {e.strerror}")
    # The base case's own leading comment describes the base case (its d_b, its fraction): kept, but introduced
    # as such, so that a reader of a generated case is not told the base's values.
    if text.startswith("#"):
        text = "# The base case's own header follows; its d_b and solid fraction are the base's, not this case's:\n" + text
    try:
        names = []
        for r in a.ratios:
            for f in a.fractions:
                case = set_key(text, "big", "diameter", repr(r * d_s), a.base)
                case = set_key(case, "stream", "solid_fraction", f"{f:.2f}" if round(f, 2) == f else repr(f), a.base)
                header = (f"# Campaign case written by tools/make_campaign.py from {a.base}: d_b = {r:g} d_s, stream\n"
                          f"# solid fraction {f:g}; everything else as in the base case.\n")
                name = f"db{r:g}_f{round(100 * f):02d}.toml"
                if name in names:
                    fail(f"two cases would both be {name}: give distinct ratios and fractions")
                names.append(name)
                tomllib.loads(case)  # still valid TOML
                (tmp / name).write_text(header + case)
        shutil.copyfile(FIT_SPEC, tmp / "fit.toml")
        tmp.rename(a.output)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    # Paths that work from any directory (the main job's output then goes to ./out/<campaign>/ from here).
    print(f"wrote {a.output}: {len(names)} case{'' if len(names) == 1 else 's'} and fit.toml; run: "
          f"bash {shlex.quote(str(ROOT / 'tools/main_job.sh'))} {shlex.quote(str(ROOT / 'build'))} "
          f"{shlex.quote(str(Path(a.output).resolve()))}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
