#!/usr/bin/env python3
"""The documentation's examples work as written: README.md's C example ("Using the closure from a solver")
compiles without warnings against the closure as built, runs without a message, and gives positive
coefficients for its two cells with both phases, 0 for the cell without the small phase, and a count of
uncovered cells; closure/README.md's model-file example loads (ssdrag-closure model --model).
Run by CTest: test_readme_examples.py CC CLOSURE_CLI INCLUDE_DIR... -- LIBRARY_DIR."""
import subprocess
import sys
import tempfile
from pathlib import Path

from tool_checks import ROOT, check, finish

args = sys.argv[1:]
split = args.index("--")
cc, closure_cli, includes, libdir = args[0], args[1], args[2:split], args[split + 1]
text = (ROOT / "README.md").read_text()
start = text.index("```c\n", text.index("## Using the closure from a solver")) + len("```c\n")
snippet = text[start:text.index("```", start)].splitlines()
head = [line for line in snippet if line.startswith("#include")]
body = [line for line in snippet if not line.startswith("#include")]
program = "\n".join(head + ["int main(void) {"] + body + [
    'printf("%.17g %.17g %.17g %zu\\n", K[0], K[1], K[2], n_out);', "return 0;", "}"]) + "\n"
with tempfile.TemporaryDirectory() as tmp:
    source, exe = Path(tmp) / "readme.c", Path(tmp) / "readme"
    source.write_text(program)
    cmd = [cc, "-std=c11", "-Wall", "-Wextra", "-Werror", *[f"-I{d}" for d in includes], str(source),
           f"-L{libdir}", "-lssdrag", f"-Wl,-rpath,{libdir}", "-o", str(exe)]
    built = subprocess.run(cmd, capture_output=True, text=True)
    check(built.returncode == 0, f"README's C example does not compile: {' '.join(cmd)}\n{built.stderr}\n{program}")
    if built.returncode == 0:
        ran = subprocess.run([str(exe)], capture_output=True, text=True)
        check(ran.returncode == 0 and ran.stderr == "", f"README's C example exits {ran.returncode}: {ran.stderr}")
        if ran.returncode == 0:
            values = ran.stdout.split()
            k = [float(v) for v in values[:3]]
            check(k[0] > 0 and k[1] > 0 and k[2] == 0.0, f"README's C example gives K = {k}")
            check(len(values) == 4 and 0 <= int(values[3]) <= 3, f"README's C example: n_out {values[3:]}")
    # closure/README.md's model file, placeholders ("...") filled in where TOML needs a value
    closure_readme = (ROOT / "closure/README.md").read_text()
    start = closure_readme.index("```toml\n", closure_readme.index("## Model files")) + len("```toml\n")
    model = closure_readme[start:closure_readme.index("```", start)]
    (Path(tmp) / "readme_model.toml").write_text(model)
    loaded = subprocess.run([closure_cli, "model", "--model", str(Path(tmp) / "readme_model.toml")],
                            capture_output=True, text=True)
    check(loaded.returncode == 0 and "form = 'exp_plateau'" in loaded.stdout,
          f"closure/README.md's model-file example does not load: {loaded.stderr}")
finish("README examples")
