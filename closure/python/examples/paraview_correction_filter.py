# ParaView Programmable Filter: the coarse-grid corrected solid-solid drag of a solver's cells, as cell arrays
# K_sb, K_cg, omega (the factor applied, K_cg / K_sb; 1 where K = 0), omega_clamped (the cell's point was moved
# into the model's validity box) and omega_covered (omega rests on the model's data there, not an extrapolation).
#
# Use: Filters > Programmable Filter on the solver's output (cell data), Output Data Set Type "Same as Input",
# Script: this file's text (or `exec(open("/path/to/paraview_correction_filter.py").read())`). ParaView's
# Python must find the module and the library: start ParaView with
#   PYTHONPATH=<prefix>/lib/python3.11/dist-packages   (where `cmake --install` put ssdrag.py)
# or, from a build tree, PYTHONPATH=<source>/closure/python SSDRAG_LIBRARY=<build>/closure/libssdrag.so.
# The cell size Delta is the cube root of each cell's volume; slip = |U_b - U_s|. Edit the names and the
# mixture below to your solver's and your particles'.
import numpy as np
from paraview.vtk.numpy_interface import algorithms as algs

import ssdrag

ALPHA_S, ALPHA_B = "alpha_s", "alpha_b"  # volume fractions of the small and the big phase (cell arrays)
U_S, U_B = "U_s", "U_b"                  # their velocities [m/s] (3-vector cell arrays)
MIXTURE = ssdrag.Mixture(d_s=5e-4, d_b=5e-3, rho_s=2500.0, rho_b=2500.0, restitution=0.95, friction=0.15)
MODEL = ssdrag.built_in_model("default")  # or "dense", or ssdrag.load_model("model.toml")

output.VTKObject.ShallowCopy(inputs[0].VTKObject)  # noqa: F821 (the input's arrays stay; inputs, output: the filter's)
cells = inputs[0].CellData  # noqa: F821
alpha_s, alpha_b = np.asarray(cells[ALPHA_S]), np.asarray(cells[ALPHA_B])
slip = np.linalg.norm(np.asarray(cells[U_B]) - np.asarray(cells[U_S]), axis=1)
delta = np.cbrt(np.asarray(algs.volume(inputs[0])))  # noqa: F821
corrected = ssdrag.corrected_cells(MODEL, MIXTURE, alpha_s, alpha_b, slip, delta)
K_sb = ssdrag.syamlal_cells(MIXTURE, alpha_s, alpha_b, slip)
output.CellData.append(K_sb, "K_sb")  # noqa: F821
output.CellData.append(corrected.K, "K_cg")  # noqa: F821
output.CellData.append(corrected.omega, "omega")  # noqa: F821
output.CellData.append(corrected.clamped.astype(np.uint8), "omega_clamped")  # noqa: F821
covered = ssdrag.covered_cells(MODEL, MIXTURE, alpha_s, alpha_b, slip, delta)
output.CellData.append(covered.astype(np.uint8), "omega_covered")  # noqa: F821
print(f"ssdrag: {corrected.n_clamped} of {alpha_s.size} cells clamped into the validity box, "
      f"{int((~covered).sum())} not covered by the model's data")
