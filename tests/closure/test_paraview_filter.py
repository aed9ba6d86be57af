"""closure/python/examples/paraview_correction_filter.py as a ParaView Programmable Filter (run by pvbatch): on
an image of 5 x 4 x 3 cells of 1 cm with random fractions and velocities, the filter keeps the input's arrays
and adds K_sb, K_cg, omega, omega_clamped and omega_covered equal to the Python interface's single-cell values
at Delta = 1 cm and slip = |U_b - U_s| computed here.
Run by CTest: pvbatch test_paraview_filter.py EXAMPLE, with SSDRAG_LIBRARY and PYTHONPATH set."""
import sys

import numpy as np
import vtk
from paraview import simple, servermanager
from paraview.vtk.numpy_interface import dataset_adapter as dsa

import ssdrag

image = vtk.vtkImageData()
image.SetDimensions(6, 5, 4)  # points: 5 x 4 x 3 cells
image.SetSpacing(0.01, 0.01, 0.01)
n = image.GetNumberOfCells()
rng = np.random.default_rng(3)
alpha_s, alpha_b = rng.uniform(0.0, 0.3, n), rng.uniform(0.0, 0.2, n)
alpha_s[:2] = 0.0
U_s, U_b = rng.normal(0.0, 0.3, (n, 3)), rng.normal(0.0, 0.3, (n, 3))
wrapped = dsa.WrapDataObject(image)
for name, values in (("alpha_s", alpha_s), ("alpha_b", alpha_b), ("U_s", U_s), ("U_b", U_b)):
    wrapped.CellData.append(values, name)
source = simple.TrivialProducer()
source.GetClientSideObject().SetOutput(image)
flt = simple.ProgrammableFilter(Input=source)
flt.Script = open(sys.argv[1]).read()
flt.UpdatePipeline()
out = dsa.WrapDataObject(servermanager.Fetch(flt)).CellData

failures = []
names = set(out.keys())
want = {"alpha_s", "alpha_b", "U_s", "U_b", "K_sb", "K_cg", "omega", "omega_clamped", "omega_covered"}
if names != want:
    failures.append(f"arrays {sorted(names)}, not {sorted(want)}")
else:
    mix = ssdrag.Mixture(d_s=5e-4, d_b=5e-3, rho_s=2500.0, rho_b=2500.0, restitution=0.95, friction=0.15)  # the example's
    model = ssdrag.built_in_model("default")
    for i in range(n):
        slip = float(np.linalg.norm(U_b[i] - U_s[i]))
        K, clamped = ssdrag.corrected(model, mix, alpha_s[i], alpha_b[i], slip, 0.01)
        K_sb = ssdrag.syamlal(mix, alpha_s[i], alpha_b[i], slip)
        D = 0.01 / (mix.d_s + mix.d_b)
        covered = K == 0.0 or model.covers(D, mix.d_b / mix.d_s, alpha_s[i])
        got = {k: float(out[k][i]) for k in ("K_sb", "K_cg", "omega", "omega_clamped", "omega_covered")}
        ok = (abs(got["K_cg"] - K) <= 1e-12 * K and abs(got["K_sb"] - K_sb) <= 1e-12 * K_sb and
              got["omega_clamped"] == float(clamped) and got["omega_covered"] == float(covered) and
              abs(got["omega"] - (K / K_sb if K > 0.0 else 1.0)) <= 1e-12)
        if not ok:
            failures.append(f"cell {i}: {got} vs K_cg {K}, K_sb {K_sb}, clamped {clamped}, covered {covered}")
            break
    if not (0 < int(np.asarray(out["omega_clamped"]).sum()) < n):
        failures.append("no cell clamped, or all: the example's cells should have both")
for f in failures:
    print("FAILED:", f)
if failures:
    sys.exit(1)
print(f"test_paraview_filter: the filter's {n} cells carry the interface's values (ParaView {simple.GetParaViewVersion()})")
