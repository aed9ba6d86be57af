#!/usr/bin/python3
"""Turn a LIGGGHTS run of the paper's case into an ssdrag run file, so that `ssdrag-dem average` computes
LIGGGHTS' omega per control volume exactly as it does ours (issue 6: "the steady omega per CV agrees with
LIGGGHTS within statistical uncertainty").

    bench_dem_fast_case CASE.toml --liggghts-deck DIR --liggghts-cv K     # writes DIR/in.deck, DIR/data.lmp
    (cd DIR && mkdir -p cv && liggghts -in in.deck -screen screen.txt)   # writes force_every.txt, cv/d.*.txt
    /usr/bin/python3 tools/liggghts_to_run.py CASE.toml DIR -o DIR/liggghts.h5
    ssdrag-dem average DIR/liggghts.h5 --source snapshots

What goes in (docs/averaging.md, "Recomputing from a run file"): the root attributes case_toml, time_step and
steps; /force/time and /force/big as means over every K steps (force_every = K; no /force/contacts: LIGGGHTS' per-atom
contact count would cost a neighbour-list build every step, and only the "contacts" normalisation uses it); one
/snapshots/<k> per dump (the particles of a box holding the largest CV, the big sphere included), with
position, velocity, angular_velocity, diameter, density, fixed, id and material. Atom type 1 is the big
sphere (the case's [big] material), type 2 the stream ([stream] material), as the deck writes them.
The file is written as OUT.partial and renamed when complete.
"""
import argparse
import os
import re
import sys
import tomllib

import h5py
import numpy as np


def fail(msg):
    print(f"liggghts_to_run: {msg}", file=sys.stderr)
    sys.exit(1)


def read_force(path):
    rows = []
    with open(path) as f:
        for line in f:
            if line.startswith("#") or not line.strip():
                continue
            v = line.split()
            if len(v) != 4:
                fail(f"{path}: expected 'step fx fy fz' per line, got {line.strip()!r}")
            rows.append([float(x) for x in v])
    if not rows:
        fail(f"{path}: no force rows")
    return np.array(rows)


def read_dump(path):
    """One LIGGGHTS 'dump custom' file: (step, column names, rows)."""
    with open(path) as f:
        lines = f.read().splitlines()
    try:
        step = int(lines[lines.index("ITEM: TIMESTEP") + 1])
        n = int(lines[lines.index("ITEM: NUMBER OF ATOMS") + 1])
        head = next(i for i, l in enumerate(lines) if l.startswith("ITEM: ATOMS"))
    except (ValueError, StopIteration, IndexError):
        fail(f"{path}: not a LIGGGHTS custom dump (TIMESTEP / NUMBER OF ATOMS / ATOMS items)")
    cols = lines[head].split()[2:]
    data = np.array([[float(x) for x in l.split()] for l in lines[head + 1:head + 1 + n]]).reshape(n, len(cols))
    return step, cols, data


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("case", help="the case file the deck was generated from")
    ap.add_argument("dir", help="the LIGGGHTS run directory (force_every.txt, cv/d.<step>.txt)")
    ap.add_argument("-o", "--output", required=True, help="run file to write")
    a = ap.parse_args()

    with open(a.case, "rb") as f:
        case_text = f.read().decode()
    case = tomllib.loads(case_text)
    try:
        dt = float(case["time"]["step"])
        steps = int(round(float(case["time"]["end"]) / dt))
        materials = list(case["materials"].keys())
        big_mat, stream_mat = case["big"]["material"], case["stream"]["material"]
    except KeyError as e:
        fail(f"{a.case}: needs [time] step/end, [materials], [big] material and [stream] material (missing {e})")
    density = {1: float(case["materials"][big_mat]["density"]), 2: float(case["materials"][stream_mat]["density"])}
    mat_index = {1: materials.index(big_mat), 2: materials.index(stream_mat)}

    force = read_force(os.path.join(a.dir, "force_every.txt"))
    every = int(force[1, 0] - force[0, 0]) if len(force) > 1 else int(force[0, 0])
    dumps = []
    pat = re.compile(r"d\.(\d+)\.txt$")
    cvdir = os.path.join(a.dir, "cv")
    for name in os.listdir(cvdir):
        m = pat.match(name)
        if m:
            dumps.append((int(m.group(1)), os.path.join(cvdir, name)))
    dumps.sort()
    if not dumps:
        fail(f"{cvdir}: no d.<step>.txt dumps")

    partial = a.output + ".partial"
    with h5py.File(partial, "w") as h:
        h.attrs["case_toml"] = case_text
        h.attrs["time_step"] = dt
        h.attrs["steps"] = np.uint64(steps)
        h.attrs["source"] = "LIGGGHTS 3.8 (tools/liggghts_to_run.py)"
        g = h.create_group("force")
        g.attrs["force_every"] = np.uint64(every)
        g.attrs["sampling"] = f"means over every {every} steps (LIGGGHTS fix ave/time of fix freeze's force)"
        g.create_dataset("time", data=force[:, 0] * dt).attrs["units"] = "s"
        g.create_dataset("big", data=force[:, 1:4]).attrs["units"] = "N"
        sg = h.create_group("snapshots")
        for k, (step, path) in enumerate(dumps):
            s, cols, d = read_dump(path)
            if s != step:
                fail(f"{path}: TIMESTEP {s} differs from the file name")
            c = {name: i for i, name in enumerate(cols)}
            for need in ("id", "type", "radius", "x", "y", "z", "vx", "vy", "vz", "omegax", "omegay", "omegaz"):
                if need not in c:
                    fail(f"{path}: column {need} missing")
            types = d[:, c["type"]].astype(int)
            if not np.all(np.isin(types, (1, 2))):
                fail(f"{path}: atom types other than 1 (big) and 2 (stream)")
            q = sg.create_group(str(k))
            q.attrs["step"] = np.uint64(step)
            q.attrs["time"] = step * dt
            q.create_dataset("position", data=d[:, [c["x"], c["y"], c["z"]]])
            q.create_dataset("velocity", data=d[:, [c["vx"], c["vy"], c["vz"]]])
            q.create_dataset("angular_velocity", data=d[:, [c["omegax"], c["omegay"], c["omegaz"]]])
            q.create_dataset("diameter", data=2.0 * d[:, c["radius"]])
            q.create_dataset("density", data=np.array([density[t] for t in types]))
            q.create_dataset("fixed", data=(types == 1).astype(np.uint8))
            q.create_dataset("id", data=d[:, c["id"]].astype(np.uint64))
            q.create_dataset("material", data=np.array([mat_index[t] for t in types], dtype=np.uint64))
        h.flush()
    os.replace(partial, a.output)
    print(f"{a.output}: {len(force)} force rows (every {every} steps), {len(dumps)} snapshots")


if __name__ == "__main__":
    main()
