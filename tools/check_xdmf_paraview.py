"""Opens a run's XDMF file with ParaView's reader (pvpython) and prints what ParaView sees: the time steps
and, at the first, middle and last one, the point count, the point arrays and the z range. Exits non-zero if
ParaView reads no time steps, no points at t = 0, or misses an attribute the run file has.

    pvpython tools/check_xdmf_paraview.py RUN.xmf        # Debian: apt-get install -y paraview
"""
import sys

from paraview.simple import XDMFReader, servermanager

EXPECTED = ["velocity", "angular_velocity", "diameter", "density", "fixed", "id", "material"]


def main(path):
    reader = XDMFReader(FileNames=[path])
    reader.UpdatePipelineInformation()
    times = list(reader.TimestepValues)
    if not times:
        print(f"{path}: ParaView reads no time steps", file=sys.stderr)
        return 1
    print(f"{path}: {len(times)} time steps, t = {times[0]:.6g} .. {times[-1]:.6g} s")
    status = 0
    for k, t in enumerate(sorted({times[0], times[len(times) // 2], times[-1]})):
        reader.UpdatePipeline(t)
        data = servermanager.Fetch(reader)
        if data.IsA("vtkMultiBlockDataSet"):
            data = data.GetBlock(0)
        points = data.GetNumberOfPoints()
        arrays = [data.GetPointData().GetArrayName(i) for i in range(data.GetPointData().GetNumberOfArrays())]
        lo, hi = data.GetBounds()[4:6] if points else (float("nan"), float("nan"))
        print(f"  t = {t:.6g} s: {points} points, arrays {arrays}, z in [{lo:.6g}, {hi:.6g}] m")
        missing = [a for a in EXPECTED if a not in arrays]
        if missing:
            print(f"  missing point arrays: {missing}", file=sys.stderr)
            status = 1
        if k == 0 and points == 0:
            print("  no points at the first time step", file=sys.stderr)
            status = 1
    return status


if __name__ == "__main__":
    if len(sys.argv) != 2:
        print(__doc__, file=sys.stderr)
        sys.exit(2)
    sys.exit(main(sys.argv[1]))
