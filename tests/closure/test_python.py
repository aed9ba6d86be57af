#!/usr/bin/env python3
"""closure/python/ssdrag.py, the ctypes interface, against the library's C++ side as ssdrag-closure prints it:
g0, K_sb, omega, K_cg, clamped and covered of single cells (ssdrag-closure eval, 17 digits) for the built-in
models and a model file; the batched calls against the single-point ones (the per-cell fields: omega = K / K_sb,
1 where K = 0; the clamp flags and their count), broadcasting and shapes; the models' form, validity box and
coverage against their TOML files; errors as exceptions with the library's message; closure/README.md's
Python example runs.
Run by CTest: test_python.py CLOSURE_CLI SOURCE_DIR VERSION, with SSDRAG_LIBRARY and PYTHONPATH set."""
import math
import subprocess
import sys
import tomllib
from pathlib import Path

try:
    import numpy as np
except ImportError:
    print("SKIPPED: no numpy (Debian's python3-numpy); the batched calls need it")
    sys.exit(77)

import ssdrag

cli, source, version = sys.argv[1], Path(sys.argv[2]), sys.argv[3]
failures = []


def check(ok, what):
    if not ok:
        failures.append(what)
        print("FAILED:", what)


def close(a, b, rel):
    return abs(a - b) <= rel * max(abs(a), abs(b)) + 1e-300


mix = ssdrag.Mixture(d_s=5e-4, d_b=2.5e-3, rho_s=2650.0, rho_b=800.0, restitution=0.9, friction=0.2)
mix_args = ["--d-s", "5e-4", "--d-b", "2.5e-3", "--rho-s", "2650", "--rho-b", "800", "--restitution", "0.9",
            "--friction", "0.2"]
check(ssdrag.version() == version, f"version {ssdrag.version()} != {version}")

# Single cells against ssdrag-closure eval (the C++ API): inside the default's box, clamped, without the
# small phase, and dense (alpha_s 0.4: outside the default's box, inside dense's).
cells = [(0.10, 0.05, 0.5, 6e-3), (0.20, 0.10, 0.3, 1.1e-2), (0.05, 0.02, 0.8, 2e-3), (0.0, 0.1, 0.5, 6e-3),
         (0.40, 0.05, 0.3, 6e-3)]
models = {"default": ssdrag.built_in_model("default"), "dense": ssdrag.built_in_model("dense"),
          "dense.toml": ssdrag.load_model(source / "data/models/dense.toml")}
for name, model in models.items():
    which = ["--model", str(source / "data/models/dense.toml")] if name.endswith(".toml") else ["--built-in", name]
    for a_s, a_b, u, d in cells:
        out = subprocess.run([cli, "eval", "--alpha-s", repr(a_s), "--alpha-b", repr(a_b), "--slip", repr(u),
                              "--delta", repr(d), *mix_args, *which], capture_output=True, text=True, check=True)
        ref = {k.strip(): v.split()[0] for k, v in (line.split("=", 1) for line in out.stdout.splitlines())}
        cell = f"{name} cell {(a_s, a_b, u, d)}"
        check(ssdrag.g0(mix, a_s, a_b) == float(ref["g0"]), f"{cell}: g0")
        check(ssdrag.syamlal(mix, a_s, a_b, u) == float(ref["K_sb"]), f"{cell}: K_sb")
        K, clamped = ssdrag.corrected(model, mix, a_s, a_b, u, d)
        check(K == float(ref["K_cg"]), f"{cell}: K_cg {K} vs {ref['K_cg']}")
        # eval's clamped is omega's point's, shown also where K = 0; the coefficient's is never clamped there
        w, w_clamped = model.omega(d / (mix.d_s + mix.d_b), mix.d_b / mix.d_s, a_s)
        check(w_clamped == (ref["clamped"] == "yes"), f"{cell}: omega clamped {w_clamped} vs {ref['clamped']}")
        check(clamped == (w_clamped and K != 0.0), f"{cell}: K_cg clamped {clamped}")
        check(close(w, float(ref["omega"]), 1e-15), f"{cell}: omega {w} vs {ref['omega']}")
        check(model.covers(d / (mix.d_s + mix.d_b), mix.d_b / mix.d_s, a_s) == (ref["covered"] == "yes") or a_s == 0,
              f"{cell}: covered vs {ref['covered']}")

# Batched: the single-point results per cell, the per-cell fields, shapes kept, inputs broadcast.
rng = np.random.default_rng(7)
shape = (40, 30)
a_s = rng.uniform(0.0, 0.35, shape)
a_s[0, :5] = 0.0
a_b = rng.uniform(0.0, 0.2, shape)
u = rng.uniform(0.0, 1.0, shape)
u[1, :3] = 0.0
d = rng.uniform(2e-3, 2e-2, shape)
model = models["default"]
res = ssdrag.corrected_cells(model, mix, a_s, a_b, u, d)
K_sb = ssdrag.syamlal_cells(mix, a_s, a_b, u)
check(res.K.shape == shape and res.omega.shape == shape and res.clamped.shape == shape, "batched shapes")
check(res.clamped.dtype == bool and res.n_clamped == int(res.clamped.sum()), "clamped flags and their count")
check(0 < res.n_clamped < res.K.size, f"some cells clamped, not all: {res.n_clamped}")
for i, j in np.ndindex(shape):
    K1, c1 = ssdrag.corrected(model, mix, a_s[i, j], a_b[i, j], u[i, j], d[i, j])
    if not close(res.K[i, j], K1, 4e-15):
        check(False, f"batched K at {(i, j)}: {res.K[i, j]} vs single {K1}")
        break
    if res.clamped[i, j] != c1 or K_sb[i, j] != ssdrag.syamlal(mix, a_s[i, j], a_b[i, j], u[i, j]):
        check(False, f"batched clamped / K_sb at {(i, j)}")
        break
    want = 1.0 if K1 == 0.0 else res.K[i, j] / K_sb[i, j]
    if not close(res.omega[i, j], want, 1e-15):
        check(False, f"omega at {(i, j)}: {res.omega[i, j]} vs K / K_sb {want}")
        break
check(bool(np.all(res.omega[0, :5] == 1.0)) and bool(np.all(res.K[0, :5] == 0.0)), "no small phase: K 0, omega 1")
covered = ssdrag.covered_cells(model, mix, a_s, a_b, u, d)
check(covered.shape == shape and covered[0, :5].all() and not covered.all(), "covered cells")
one_size = ssdrag.corrected_cells(model, mix, a_s, a_b, u, 6e-3)  # a constant cell size: one number
check(np.array_equal(one_size.K, ssdrag.corrected_cells(model, mix, a_s, a_b, u, np.full(shape, 6e-3)).K),
      "a scalar delta broadcast")

# Models: form, validity box and coverage as their TOML files say.
for name in ("default", "dense"):
    toml = tomllib.loads((source / f"data/models/{name}.toml").read_text())
    m = models[name]
    check(m.form == toml["model"]["form"], f"{name}: form {m.form}")
    check(m.validity == {k: tuple(toml["validity"][k]) for k in ("delta_star", "ratio", "alpha_s")},
          f"{name}: validity {m.validity}")
    check(m.has_coverage and m.coverage() == toml["coverage"], f"{name}: coverage")

# Errors: the status's exception with the library's message.
bad = a_s.copy()
bad.flat[5] = -0.1
try:
    ssdrag.corrected_cells(model, mix, bad, a_b, u, d)
    check(False, "a negative alpha_s went through")
except ssdrag.InvalidArgument as e:
    check(e.status == 1 and str(e).startswith("cell 5: alpha_s = -0.1"), f"bad cell message: {e}")
try:
    ssdrag.built_in_model("sand")
    check(False, "an unknown built-in model loaded")
except ssdrag.UnknownName as e:
    check(str(e) == "no built-in model 'sand' (built in: default, dense)", f"unknown name message: {e}")
try:
    ssdrag.load_model("/no/such/model.toml")
    check(False, "a missing model file loaded")
except ssdrag.ModelFileError as e:
    check("/no/such/model.toml" in str(e) and "No such file" in str(e), f"missing file message: {e}")
strict = ssdrag.built_in_model("default")
strict.set_strict(True)
try:
    ssdrag.corrected(strict, mix, 0.5, 0.05, 0.5, 6e-3)
    check(False, "strict mode let alpha_s = 0.5 through")
except ssdrag.OutOfValidity as e:
    check("alpha_s = 0.5" in str(e), f"strict message: {e}")
try:
    ssdrag.syamlal(ssdrag.Mixture(5e-4, 2.5e-3, 2650.0, 800.0, 0.9, 0.2, rdf="percus"), 0.1, 0.1, 0.5)
    check(False, "an unknown g0 form went through")
except ssdrag.InvalidArgument as e:
    check("lebowitz, mansoori, carnahan_starling" in str(e), f"rdf message: {e}")
check(math.isfinite(ssdrag.g0(mix, 0.3, 0.3)), "g0 near packing finite")

# A wrong $SSDRAG_LIBRARY: an ImportError naming the variable and the path.
import os  # noqa: E402
bad_env = dict(os.environ, SSDRAG_LIBRARY="/no/such/libssdrag.so")
r = subprocess.run([sys.executable, "-c", "import ssdrag"], capture_output=True, text=True, env=bad_env)
check(r.returncode != 0 and "ImportError: ssdrag: cannot load the library /no/such/libssdrag.so ($SSDRAG_LIBRARY)"
      in r.stderr, f"a wrong SSDRAG_LIBRARY: {r.stderr[-300:]}")

# closure/README.md's Python example runs as written (its print lines too).
readme = (source / "closure/README.md").read_text()
example = readme.split("## Python and ParaView", 1)[1].split("```python\n", 1)[1].split("```", 1)[0]
try:
    exec(compile(example, "closure/README.md's Python example", "exec"), {})
except Exception as e:  # noqa: BLE001 (any failure of the example is the finding)
    check(False, f"closure/README.md's Python example: {type(e).__name__}: {e}")

if failures:
    print(f"test_python: {len(failures)} failure(s)")
    sys.exit(1)
print("test_python: the Python interface gives the library's values, fields and errors")
