# ParaView Programmable Filter: the coarse-grid corrected solid-solid drag of a solver's cells, as cell arrays
# K_sb, K_cg, omega (the factor applied, K_cg / K_sb; 1 where K = 0), omega_clamped (the cell's point was moved
# into the model's validity box) and omega_covered (omega rests on the model's data there, not an extrapolation).
#
# Use: Filters > Programmable Filter on the solver's output (cell data; a multiblock dataset, as the OpenFOAM,
# EnSight or CGNS readers give, is done block by block, blocks without the arrays are left as they are), Output
# Data Set Type "Same as Input", "Copy Arrays" ticked (to keep the input's arrays), Script: this file's text (or
# `exec(open("/path/to/paraview_correction_filter.py").read())`). ParaView's Python must find the module and
# the library: start ParaView with
#   PYTHONPATH=<prefix>/lib/python3.X/dist-packages   (where `cmake --install` put ssdrag.py: it says so)
# or, from a build tree, PYTHONPATH=<source>/closure/python SSDRAG_LIBRARY=<build>/closure/libssdrag.so.
# The cell size Delta is DELTA if set, else the cube root of each cell's volume (the square root of its area
# for the cells of a 2D mesh); slip = |U_b - U_s|. Edit the names, the mixture and the model below.
# (The filter runs this with numpy_interface.algorithms' names in scope: its all, any, sum, min, max shadow the
# builtins, so the script uses none of them.)
import numpy as np
from paraview.vtk.numpy_interface import algorithms as algs
from paraview.vtk.numpy_interface import dataset_adapter as dsa

import ssdrag

ALPHA_S, ALPHA_B = "alpha_s", "alpha_b"  # volume fractions of the small and the big phase (cell arrays)
U_S, U_B = "U_s", "U_b"                  # their velocities [m/s] (3-vector cell arrays)
DELTA = None                             # the cell size [m] for every cell, or None: from each cell's size
MIXTURE = ssdrag.Mixture(d_s=5e-4, d_b=5e-3, rho_s=2500.0, rho_b=2500.0, restitution=0.95, friction=0.15)
MODEL = ssdrag.built_in_model("default")  # or "dense", or ssdrag.load_model("model.toml")


def cell_size(block):
    """Delta per cell [m]: DELTA, or the cube root of the cell's volume, or for a 2D cell the square root of
    its area."""
    n = block.GetNumberOfCells()
    if DELTA is not None:
        return np.full(n, float(DELTA))
    volume = np.asarray(algs.volume(block), dtype=float).reshape(n)
    area = np.asarray(algs.area(block), dtype=float).reshape(n)
    return np.where(volume > 0.0, np.cbrt(volume), np.sqrt(np.clip(area, 0.0, None)))  # area: < 0 for 3D cells


def correct(block_in, block_out):
    """Adds the arrays to one dataset; returns (cells, clamped, not covered), or None without the arrays."""
    cells = block_in.CellData
    if not {ALPHA_S, ALPHA_B, U_S, U_B} <= set(cells.keys()):
        return None
    alpha_s, alpha_b = np.asarray(cells[ALPHA_S]), np.asarray(cells[ALPHA_B])
    slip = np.linalg.norm(np.asarray(cells[U_B]) - np.asarray(cells[U_S]), axis=1)
    delta = cell_size(block_in)
    corrected = ssdrag.corrected_cells(MODEL, MIXTURE, alpha_s, alpha_b, slip, delta)
    covered = ssdrag.covered_cells(MODEL, MIXTURE, alpha_s, alpha_b, slip, delta)
    out = block_out.CellData
    out.append(ssdrag.syamlal_cells(MIXTURE, alpha_s, alpha_b, slip), "K_sb")
    out.append(corrected.K, "K_cg")
    out.append(corrected.omega, "omega")
    out.append(corrected.clamped.astype(np.uint8), "omega_clamped")
    out.append(covered.astype(np.uint8), "omega_covered")
    return alpha_s.size, corrected.n_clamped, int((~covered).sum())


# inputs and output are the Programmable Filter's; a composite dataset's blocks in the same order in both
if isinstance(inputs[0], dsa.CompositeDataSet):  # noqa: F821
    pairs = zip(inputs[0], output)  # noqa: F821
else:
    pairs = [(inputs[0], output)]  # noqa: F821
counts = [c for c in (correct(b_in, b_out) for b_in, b_out in pairs) if c is not None]
if not counts:
    print(f"ssdrag: no block has the cell arrays {ALPHA_S}, {ALPHA_B}, {U_S}, {U_B} (names at the script's top)")
else:
    n, clamped, uncovered = np.sum(np.array(counts), axis=0)
    print(f"ssdrag: {clamped} of {n} cells clamped into the validity box, {uncovered} not covered by the "
          f"model's data ({len(counts)} block(s))")
