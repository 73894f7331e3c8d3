#!/usr/bin/env python3
"""Start files for test_start_file.cpp, written as other programs write them (numpy and h5py).

    write_start_files.py lattice OUT.xyz     simple cubic lattice, name column, Lattice= box, no velocities
    write_start_files.py random OUT.xyz      random dilute spheres with velocities, box=L
    write_start_files.py h5md OUT.h5         generic H5MD: group "atoms", two frames, fixed box edges
    write_start_files.py h5md-timed OUT.h5   the same with time-dependent edges and float32 positions
    write_start_files.py no-particles OUT.h5 an HDF5 file that is not H5MD
"""
import sys

import numpy as np


def lattice(out):
    # 5^3 spheres 1.5 apart: phi = 125 pi / (6 * 7.5^3) = 0.155.
    k, a = 5, 1.5
    L = k * a
    sites = [(a * (i + 0.5), a * (j + 0.5), a * (l + 0.5)) for i in range(k) for j in range(k) for l in range(k)]
    with open(out, "w") as f:
        f.write(f"{len(sites)}\n")
        f.write(f'Lattice="{L} 0 0 0 {L} 0 0 0 {L}" comment="simple cubic"\n')
        for x, y, z in sites:
            f.write(f"S {x:.17g} {y:.17g} {z:.17g}\n")


def random_spheres(rng, n, L):
    """Random sequential addition: each new centre at least 1.01 from every other (minimum image)."""
    placed = np.empty((0, 3))
    while len(placed) < n:
        r = rng.uniform(0.0, L, 3)
        d = placed - r
        d -= L * np.round(d / L)
        if len(placed) == 0 or np.min(np.einsum("ij,ij->i", d, d)) > 1.01**2:
            placed = np.vstack([placed, r])
    return placed


def random_xyz(out):
    rng = np.random.default_rng(7)
    n, L = 200, 12.0
    r = random_spheres(rng, n, L)
    v = rng.normal(0.0, 1.0, (n, 3))
    v -= v.mean(axis=0)
    with open(out, "w") as f:
        f.write(f"{n}\nbox={L!r} written by write_start_files.py\n")
        for p, u in zip(r, v):
            f.write(" ".join(f"{c:.17g}" for c in (*p, *u)) + "\n")


def h5md(out, timed):
    import h5py

    rng = np.random.default_rng(11)
    n, L, frames = 150, 11.0, 2
    positions = np.stack([random_spheres(rng, n, L) for _ in range(frames)])
    velocities = rng.normal(0.0, 1.5, (frames, n, 3))
    with h5py.File(out, "w") as f:
        h = f.create_group("h5md")
        h.attrs["version"] = np.array([1, 0], dtype=np.int32)
        h.create_group("author").attrs["name"] = "test"
        creator = h.create_group("creator")
        creator.attrs["name"] = "write_start_files.py"
        creator.attrs["version"] = "1"
        atoms = f.create_group("particles/atoms")
        box = atoms.create_group("box")
        box.attrs["dimension"] = 3
        box.attrs["boundary"] = ["periodic", "periodic", "periodic"]  # variable-length strings
        if timed:
            edges = box.create_group("edges")
            edges["value"] = np.full((frames, 3), L)
            edges["step"] = np.array([0, 10])
            edges["time"] = np.array([0.0, 1.0])
        else:
            box["edges"] = np.full(3, L)
        for name, data in (("position", positions), ("velocity", velocities)):
            element = atoms.create_group(name)
            element["value"] = data.astype(np.float32) if timed and name == "position" else data
            element["step"] = np.array([0, 10])
            element["time"] = np.array([0.0, 1.0])


def no_particles(out):
    import h5py

    with h5py.File(out, "w") as f:
        f["data"] = np.arange(10.0)


def main():
    kind, out = sys.argv[1], sys.argv[2]
    if kind == "lattice":
        lattice(out)
    elif kind == "random":
        random_xyz(out)
    elif kind in ("h5md", "h5md-timed"):
        h5md(out, kind == "h5md-timed")
    elif kind == "no-particles":
        no_particles(out)
    else:
        sys.exit(f"unknown kind {kind}")


if __name__ == "__main__":
    main()
