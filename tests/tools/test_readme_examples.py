#!/usr/bin/env python3
"""The documentation's examples work as written: README.md's C example ("Using the closure from a solver")
compiles without warnings against the closure as built, runs without a message, and gives positive
coefficients for its two cells with both phases, 0 for the cell without the small phase, and a count of
uncovered cells; closure/README.md's Fortran example compiles and runs likewise (its dense cell not clamped by
the dense model; its per-cell omega 1 in the cell without the small phase); closure/README.md's model-file
example loads (ssdrag-closure model --model).
Run by CTest with --cc, --fc, --closure-cli, --include (repeated), --fortran-modules, --libdir, --fortran-libdir."""
import argparse
import subprocess
import tempfile
from pathlib import Path

from tool_checks import ROOT, check, finish

ap = argparse.ArgumentParser()
for name in ("--cc", "--closure-cli", "--libdir"):
    ap.add_argument(name, required=True)
for name in ("--fc", "--fortran-modules", "--fortran-libdir"):  # without them the Fortran example is not built
    ap.add_argument(name)
ap.add_argument("--include", action="append", required=True)
a = ap.parse_args()
cc, closure_cli, includes, libdir = a.cc, a.closure_cli, a.include, a.libdir


def block(path, heading, language):
    """The first ```language block after `heading` in `path`."""
    text = (ROOT / path).read_text()
    start = text.index(f"```{language}\n", text.index(heading)) + len(f"```{language}\n")
    return text[start:text.index("```", start)]


def build_and_run(what, cmd, exe):
    """Compiles with `cmd`, runs `exe`; its printed words, or None (and a failure) if either step fails or the
    program writes to stderr. The first three words are K for the example's three cells: the two with both
    phases positive, the one without the small phase 0."""
    built = subprocess.run(cmd, capture_output=True, text=True)
    check(built.returncode == 0, f"{what} does not compile: {' '.join(cmd)}\n{built.stderr}")
    if built.returncode != 0:
        return None
    ran = subprocess.run([str(exe)], capture_output=True, text=True)
    check(ran.returncode == 0 and ran.stderr == "", f"{what} exits {ran.returncode}: {ran.stderr}")
    if ran.returncode != 0:
        return None
    values = ran.stdout.split()
    k = [float(v) for v in values[:3]]
    check(k[0] > 0 and k[1] > 0 and k[2] == 0.0, f"{what} gives K = {k}")
    return values


snippet = block("README.md", "## Using the closure from a solver", "c").splitlines()
head = [line for line in snippet if line.startswith("#include")]
body = [line for line in snippet if not line.startswith("#include")]
program = "\n".join(head + ["int main(void) {"] + body + [
    'printf("%.17g %.17g %.17g %zu\\n", K[0], K[1], K[2], n_out);', "return 0;", "}"]) + "\n"
with tempfile.TemporaryDirectory() as tmp:
    source, exe = Path(tmp) / "readme.c", Path(tmp) / "readme"
    source.write_text(program)
    values = build_and_run("README's C example", [
        cc, "-std=c11", "-Wall", "-Wextra", "-Werror", *[f"-I{d}" for d in includes], str(source),
        f"-L{libdir}", "-lssdrag", f"-Wl,-rpath,{libdir}", "-o", str(exe)], exe)
    if values is not None:
        check(len(values) == 4 and 0 <= int(values[3]) <= 3, f"README's C example: n_out {values[3:]}")
    # closure/README.md's Fortran example, as a solver would build it against the module and libraries
    if not a.fc:
        print("the Fortran example is not built: no Fortran compiler in this build")
    else:
        f_source, f_exe = Path(tmp) / "cells.f90", Path(tmp) / "cells"
        f_source.write_text(block("closure/README.md", "## C and Fortran", "fortran"))
        values = build_and_run("closure/README.md's Fortran example", [
            a.fc, "-Wall", "-Werror", f"-I{a.fortran_modules}", "-J", tmp, str(f_source), f"-L{a.fortran_libdir}",
            "-lssdrag_fortran", f"-L{libdir}", "-lssdrag", f"-Wl,-rpath,{a.fortran_libdir}:{libdir}",
            "-o", str(f_exe)], f_exe)
        if values is not None:
            check(values[5] == "0", f"the Fortran example: clamped cells {values[5:6]} (alpha_s 0.4 is in dense's box)")
            # its per-cell fields: omega of the two cells with both phases (not 1), 1 in the one without the
            # small phase, no cell clamped
            w = values[6:]
            check(len(w) == 8 and w[0] == "omega:" and float(w[3]) == 1.0 and
                  all(0.1 < float(x) < 3.0 and float(x) != 1.0 for x in w[1:3]) and w[5:8] == ["F"] * 3,
                  f"the Fortran example's fields: {w}")
    # closure/README.md's model file
    (Path(tmp) / "readme_model.toml").write_text(block("closure/README.md", "## Model files", "toml"))
    loaded = subprocess.run([closure_cli, "model", "--model", str(Path(tmp) / "readme_model.toml")],
                            capture_output=True, text=True)
    check(loaded.returncode == 0 and "form = 'exp_plateau'" in loaded.stdout,
          f"closure/README.md's model-file example does not load: {loaded.stderr}")
finish("README examples")
