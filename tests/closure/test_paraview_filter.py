"""closure/python/examples/paraview_correction_filter.py as a ParaView Programmable Filter (run by pvbatch), with
"Copy Arrays" on as its instructions say, on three inputs of 1 cm cells with random fractions and velocities: a
3D image (5 x 4 x 3 cells), a 2D one (5 x 4 cells: Delta from the area) and a multiblock dataset (OpenFOAM's
readers give one) of a 3D image and a block without the arrays (left as it is). The filter keeps the input's
arrays and adds K_sb, K_cg, omega, omega_clamped and omega_covered equal to the Python interface's single-cell
values at Delta = 1 cm and slip = |U_b - U_s| computed here; the input is not changed.
Run by CTest: pvbatch test_paraview_filter.py EXAMPLE, with SSDRAG_LIBRARY and PYTHONPATH set."""
import sys

import numpy as np
import vtk
from paraview import simple, servermanager
from paraview.vtk.numpy_interface import dataset_adapter as dsa

import ssdrag

INPUT = ["alpha_s", "alpha_b", "U_s", "U_b"]
ADDED = ["K_sb", "K_cg", "omega", "omega_clamped", "omega_covered"]
rng = np.random.default_rng(3)
failures = []


def image(points):
    data = vtk.vtkImageData()
    data.SetDimensions(*points)
    data.SetSpacing(0.01, 0.01, 0.01)
    n = data.GetNumberOfCells()
    a_s, a_b = rng.uniform(0.0, 0.3, n), rng.uniform(0.0, 0.2, n)
    a_s[:2] = 0.0
    wrapped = dsa.WrapDataObject(data)
    for name, values in zip(INPUT, (a_s, a_b, rng.normal(0.0, 0.3, (n, 3)), rng.normal(0.0, 0.3, (n, 3)))):
        wrapped.CellData.append(values, name)
    return data


def run_filter(data):
    source = simple.TrivialProducer()
    source.GetClientSideObject().SetOutput(data)
    flt = simple.ProgrammableFilter(Input=source)
    flt.CopyArrays = 1
    flt.Script = open(sys.argv[1]).read()
    flt.UpdatePipeline()
    return servermanager.Fetch(flt)


def check_block(what, given, got, rel=1e-12):
    """`got` has the input's arrays and the added ones, the latter equal to the interface's per cell (within
    `rel`: ParaView's cell areas are good to ~1e-8, its volumes to rounding)."""
    cells_in, cells = dsa.WrapDataObject(given).CellData, dsa.WrapDataObject(got).CellData
    if list(cells.keys()) != INPUT + ADDED or list(cells_in.keys()) != INPUT:
        failures.append(f"{what}: arrays {list(cells.keys())} (input now {list(cells_in.keys())})")
        return
    mix = ssdrag.Mixture(d_s=5e-4, d_b=5e-3, rho_s=2500.0, rho_b=2500.0, restitution=0.95, friction=0.15)  # the example's
    model = ssdrag.built_in_model("default")
    a_s, a_b = np.asarray(cells_in["alpha_s"]), np.asarray(cells_in["alpha_b"])
    U_s, U_b = np.asarray(cells_in["U_s"]), np.asarray(cells_in["U_b"])
    clamped_cells = 0
    for i in range(a_s.size):
        slip = float(np.linalg.norm(U_b[i] - U_s[i]))
        K, clamped = ssdrag.corrected(model, mix, a_s[i], a_b[i], slip, 0.01)
        K_sb = ssdrag.syamlal(mix, a_s[i], a_b[i], slip)
        covered = K == 0.0 or model.covers(0.01 / (mix.d_s + mix.d_b), mix.d_b / mix.d_s, a_s[i])
        row = {k: float(cells[k][i]) for k in ADDED}
        ok = (abs(row["K_cg"] - K) <= rel * K and abs(row["K_sb"] - K_sb) <= 1e-12 * K_sb and
              row["omega_clamped"] == float(clamped) and row["omega_covered"] == float(covered) and
              abs(row["omega"] - (K / K_sb if K > 0.0 else 1.0)) <= rel)
        if not ok:
            failures.append(f"{what} cell {i}: {row} vs K_cg {K}, K_sb {K_sb}, clamped {clamped}, covered {covered}")
            return
        clamped_cells += clamped
    if not 0 < clamped_cells < a_s.size:
        failures.append(f"{what}: {clamped_cells} of {a_s.size} cells clamped; the random cells should have both")


for what, points, rel in (("3D image", (6, 5, 4), 1e-12), ("2D image", (6, 5, 1), 1e-6)):
    given = image(points)
    check_block(what, given, run_filter(given), rel)
blocks = vtk.vtkMultiBlockDataSet()
blocks.SetBlock(0, image((5, 4, 3)))
bare = vtk.vtkImageData()
bare.SetDimensions(3, 3, 3)
blocks.SetBlock(1, bare)
got = run_filter(blocks)
if not got.IsA("vtkMultiBlockDataSet") or got.GetNumberOfBlocks() != 2:
    failures.append(f"multiblock: got a {got.GetClassName()}")
else:
    check_block("multiblock block 0", blocks.GetBlock(0), got.GetBlock(0))
    if got.GetBlock(1).GetCellData().GetNumberOfArrays() != 0:
        failures.append("multiblock block 1 (no arrays): arrays were added")
for f in failures:
    print("FAILED:", f)
if failures:
    sys.exit(1)
print(f"test_paraview_filter: 3D, 2D and multiblock inputs carry the interface's values "
      f"(ParaView {simple.GetParaViewVersion()})")
