#!/usr/bin/python3
"""Export the snapshots of an edsim run file to GSD (HOOMD-blue's format), so that OVITO, HOOMD and
freud users can open them.

    /usr/bin/python3 analysis/export_gsd.py RUN.h5 -o RUN.gsd

Each snapshot becomes one GSD frame: the box as HOOMD's (Lx, Ly, Lz, xy, xz, yz) with the sheared
box's tilt factor xy = tilt / L (the Lees-Edwards offset reduced into (-L/2, L/2]), positions moved
into HOOMD's tilted box centred on the origin (so y = 0 is the box's middle, where the mean flow is 0), image flags such that position + image . box vectors is the
continuous trajectory, velocities in the lab frame, diameter 1, mass 1, one type "A". The step of
a frame is the collision count at its time. Bad input exits 2 naming the file and the problem;
the output is written beside its name and renamed when complete.
"""
import argparse
import os
import sys
import tempfile

EXIT_BAD_INPUT = 2
EXIT_WRITE_FAILED = 4


def fail(message, status=EXIT_BAD_INPUT):
    print(f"export_gsd: error: {message}", file=sys.stderr)
    sys.exit(status)


def read_run(path, np, h5py):
    """Positions, images, velocities, edges, steps of every snapshot, checked for shape."""
    if not os.path.isfile(path):
        fail(f"{path}: not a regular file")
    try:
        with h5py.File(path, "r") as f:
            group = f["particles/all"]
            data = {
                "position": group["position/value"][...],
                "image": group["image/value"][...],
                "velocity": group["velocity/value"][...],
                "edges": group["box/edges/value"][...],
                "step": group["position/step"][...],
            }
    except (OSError, KeyError) as error:
        fail(f"{path}: not an edsim run file with snapshots ({error})")
    frames = len(data["position"])
    if frames == 0:
        fail(f"{path}: the run file holds no snapshot")
    shapes_ok = (data["position"].ndim == 3 and data["position"].shape[2] == 3
                 and data["image"].shape == data["position"].shape
                 and data["velocity"].shape == data["position"].shape
                 and data["edges"].shape == (frames, 3, 3) and data["step"].shape == (frames,))
    if not shapes_ok:
        fail(f"{path}: the snapshot datasets do not agree in shape")
    return data


def hoomd_frame(position, image, velocity, edges, step, np, gsd_hoomd):
    """One snapshot in HOOMD's conventions (see the module's text)."""
    L = edges[0, 0]
    tilt = edges[1, 0]
    if not (np.isclose(edges[1, 1], L) and np.isclose(edges[2, 2], L)):
        fail("the box is not cubic, which this export assumes")
    xy = tilt / L
    # Origin at the box centre, as in HOOMD: then the mean flow is shear_rate * y, y in [-L/2, L/2).
    unwrapped = position + image.astype(np.float64) @ edges - 0.5 * L
    # Wrap into HOOMD's box: fractional coordinates of the tilted lattice, centred on 0.
    fractional_y = unwrapped[:, 1] / L
    fractional_z = unwrapped[:, 2] / L
    fractional_x = (unwrapped[:, 0] - xy * unwrapped[:, 1]) / L
    fractional = np.stack([fractional_x, fractional_y, fractional_z], axis=1)
    wraps = np.floor(fractional + 0.5)
    inside = fractional - wraps
    snapshot = gsd_hoomd.Snapshot()
    snapshot.configuration.step = int(step)
    snapshot.configuration.dimensions = 3
    snapshot.configuration.box = [L, L, L, xy, 0.0, 0.0]
    n = len(position)
    snapshot.particles.N = n
    snapshot.particles.types = ["A"]
    snapshot.particles.typeid = np.zeros(n, dtype=np.uint32)
    snapshot.particles.position = np.stack(
        [(inside[:, 0] + xy * inside[:, 1]) * L, inside[:, 1] * L, inside[:, 2] * L], axis=1).astype(np.float32)
    snapshot.particles.image = wraps.astype(np.int32)
    snapshot.particles.velocity = velocity.astype(np.float32)
    snapshot.particles.diameter = np.ones(n, dtype=np.float32)
    snapshot.particles.mass = np.ones(n, dtype=np.float32)
    return snapshot


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("run", help="the edsim run file (HDF5)")
    parser.add_argument("-o", "--output", required=True, help="the GSD file to write")
    arguments = parser.parse_args()
    try:
        import gsd.hoomd as gsd_hoomd
        import h5py
        import numpy as np
    except ImportError as error:
        fail(f"needs Debian's python3-gsd, python3-h5py and python3-numpy ({error})")
    output = arguments.output
    if not output or output.endswith("/") or os.path.isdir(output):
        fail(f"{output!r}: the output must name a file")
    if os.path.exists(output) and (not os.path.isfile(output) or os.path.samefile(output, arguments.run)):
        fail(f"{output}: the output exists and is not a regular file, or is the input")
    directory = os.path.dirname(os.path.abspath(output))
    if not os.path.isdir(directory):
        fail(f"{output}: the output directory {directory} does not exist")
    data = read_run(arguments.run, np, h5py)
    handle, partial = tempfile.mkstemp(prefix=os.path.basename(output) + ".", suffix=".partial", dir=directory)
    os.close(handle)
    try:
        with gsd_hoomd.open(partial, "wb") as trajectory:
            for k in range(len(data["position"])):
                trajectory.append(hoomd_frame(data["position"][k], data["image"][k], data["velocity"][k],
                                              data["edges"][k], data["step"][k], np, gsd_hoomd))
        os.replace(partial, output)
    except OSError as error:
        os.unlink(partial)
        fail(f"{output}: cannot write ({error.strerror})", EXIT_WRITE_FAILED)
    print(f"export_gsd: {output}: {len(data['position'])} frames of {data['position'].shape[1]} spheres")


if __name__ == "__main__":
    main()
