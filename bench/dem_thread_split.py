#!/usr/bin/python3
"""How the DEM's two-thread split shares a shear run's work, redone from its snapshots.

usage: /usr/bin/python3 bench/dem_thread_split.py RUN [STRAIN ...]

World sorts the grains into cells of 2 r_max + 0.2 r_min, slowest axis first (sort_axes in
src/dem/spatial_sort.cpp), and gives each of two threads the pairs of a contiguous range of first
particles, split at equal shares of the pairs within a widened reach (r_i + r_j + 2 r_max;
ThreadSplit::plan in src/dem/thread_split.cpp). This script redoes both on RUN/snapshots/strain_0.000.csv for the sort with z
slowest (the order before commit 623dd3d) and with y slowest (the shear's order since), and counts
each thread's share of the grains, of the pairs the list holds (the default skin) and of the
touching pairs in RUN/snapshots/contacts_STRAIN.csv (default: 0.000 and the last snapshot). The
World is built from the compacted packing before the platens settle, so the shares are close to,
not identical with, the run's own.
"""
import glob
import os
import sys

import numpy as np
from scipy.spatial import cKDTree


def read_csv(path, columns=None):
    lines = [l for l in open(path) if not l.startswith("#")]
    names = lines[0].strip().split(",")
    use = [names.index(c) for c in columns] if columns else None
    a = np.loadtxt(lines[1:], delimiter=",", usecols=use, ndmin=2)
    return {n: a[:, k] for k, n in enumerate(columns or names)}


def box_of(path):
    for l in open(path):
        if l.startswith("# box:"):
            v = [float(x) for x in l.split(":", 1)[1].split(",")]
            return np.array(v[:3]), np.array(v[3:])
    raise SystemExit(f"{path}: no '# box:' line; is this a snapshot of `shearperm shear`?")


def main():
    if len(sys.argv) < 2:
        raise SystemExit(__doc__)
    run = sys.argv[1]
    start = os.path.join(run, "snapshots", "strain_0.000.csv")
    if not os.path.exists(start):
        raise SystemExit(f"{start}: missing; give the directory of a finished `shearperm shear` run")
    strains = sys.argv[2:] or ["0.000", sorted(glob.glob(os.path.join(run, "snapshots", "contacts_*.csv")))[-1].rsplit("_", 1)[1][:-4]]
    s = read_csv(start, ["x", "y", "z", "r", "platen"])
    x, r, platen = np.c_[s["x"], s["y"], s["z"]], s["r"], s["platen"].astype(int)
    lo, hi = box_of(start)
    r_max, r_min = r.max(), r.min()
    # all pairs within the widened reach; periodic in x and z, y (between the platens) shifted clear of its wrap
    length = np.array([hi[0] - lo[0], 10.0, hi[2] - lo[2]])
    xp = x - lo + np.array([0.0, 1.0, 0.0])
    pairs = cKDTree(xp, boxsize=length).query_pairs(4 * r_max, output_type="ndarray")
    d = xp[pairs[:, 1]] - xp[pairs[:, 0]]
    d -= length * np.round(d / length)
    gap = np.linalg.norm(d, axis=1) - r[pairs[:, 0]] - r[pairs[:, 1]]
    other_body = ~((platen[pairs[:, 0]] > 0) & (platen[pairs[:, 0]] == platen[pairs[:, 1]]))
    near, listed = pairs[(gap < 2 * r_max) & other_body], pairs[(gap < 0.2 * r_min) & other_body]
    contacts = {e: read_csv(os.path.join(run, "snapshots", f"contacts_{e}.csv"), ["i", "j"]) for e in strains}
    cell = 2 * r_max + 0.2 * r_min
    c = ((x - x.min(0)) / cell).astype(np.uint64)
    print(f"{len(r)} grains; first thread's share (the second has the rest)")
    for name, axes in (("z slowest (before 623dd3d)", (2, 1, 0)), ("y slowest (since)", (1, 2, 0))):
        key = (c[:, axes[0]] << np.uint64(42)) | (c[:, axes[1]] << np.uint64(21)) | c[:, axes[2]]
        internal = np.empty(len(r), dtype=np.int64)
        internal[np.argsort(key, kind="stable")] = np.arange(len(r))
        first = lambda i, j: np.minimum(internal[i.astype(int)], internal[j.astype(int)])
        split = np.sort(first(near[:, 0], near[:, 1]))[len(near) // 2]
        row = [f"grains {split / len(r):.1%}", f"listed pairs {np.mean(first(listed[:, 0], listed[:, 1]) < split):.1%}"]
        row += [f"touching at {e} {np.mean(first(t['i'], t['j']) < split):.1%}" for e, t in contacts.items()]
        print(f"{name}: " + ", ".join(row))


if __name__ == "__main__":
    main()
