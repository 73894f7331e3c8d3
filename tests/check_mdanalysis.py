#!/usr/bin/python3
"""Other tools open edsim's files: MDAnalysis's H5MD reader loads every snapshot of a run file with
the right positions and the sheared (tilted) box, through the route README documents
(Universe.empty(N).load_new(path, format="H5MD", convert_units=False)); its distance search finds
every close pair of a sheared frame and none closer than contact; and the GSD export opens with the
gsd module and with MDAnalysis, with the same trajectory. Exit 77 (skipped) without MDAnalysis."""
import subprocess
import sys
import tempfile
import warnings
from pathlib import Path

warnings.simplefilter("ignore")
try:
    import h5py
    import numpy as np
    import MDAnalysis as mda
    from MDAnalysis.coordinates.H5MD import H5MDReader
    from MDAnalysis.lib.distances import self_capped_distance
except ImportError as error:
    print(f"skipped: {error}")
    sys.exit(77)

edsim = sys.argv[1]
export_gsd = sys.argv[2]


def close_pairs_brute_force(x, L, tilt, cutoff):
    """Pairs closer than cutoff through the Lees-Edwards nearest image, from first principles:
    across y the images are displaced by the tilt in x; float64 throughout."""
    d = x[None, :, :] - x[:, None, :]
    shift_y = np.round(d[:, :, 1] / L)
    d[:, :, 0] -= shift_y * tilt
    d[:, :, 1] -= shift_y * L
    d[:, :, 0] -= np.round(d[:, :, 0] / L) * L
    d[:, :, 2] -= np.round(d[:, :, 2] / L) * L
    r = np.sqrt((d ** 2).sum(axis=2))
    i, j = np.nonzero(np.triu(r < cutoff, k=1))
    return set(zip(i.tolist(), j.tolist())), r[i, j]


def check_sheared_frame(exact, positions, box, L, tilt, label):
    """MDAnalysis's distance search on one sheared frame (`positions`, single precision, as the
    reader gives them) against the brute force on the run file's double-precision `exact` ones."""
    expected, distances = close_pairs_brute_force(exact, L, tilt, 1.4)
    assert len(expected) > 3 * len(positions), (label, len(expected))
    assert distances.min() > 1 - 1e-9, (label, distances.min())
    pairs, found = self_capped_distance(positions.astype(np.float32), 1.4, box=box)
    found_pairs = {tuple(sorted(p)) for p in pairs.tolist()}
    # MDAnalysis works in single precision: pairs within 1e-5 of the cutoff may go either way.
    missing = expected - found_pairs
    assert len(missing) <= 0.002 * len(expected) + 2, (label, len(missing), len(expected))
    assert found.min() > 1 - 1e-5, (label, found.min())
    return len(expected), len(found_pairs)

with tempfile.TemporaryDirectory() as tmp:
    config = Path(tmp) / "run.toml"
    config.write_text("[system]\nparticles = 108\npacking_fraction = 0.4\n"
                      "[dynamics]\nrestitution = 0.9\nshear_rate = 1.0\n"
                      "[run]\nequilibration = 20\nproduction = 2000\n"
                      "[sample]\nsnapshot_interval = 0.5\ncorrelator = \"off\"\n")
    run = Path(tmp) / "run.h5"
    subprocess.run([edsim, "run", str(config), "-o", str(run)], check=True)
    with h5py.File(run, "r") as f:
        positions = f["particles/all/position/value"][...]
        times = f["particles/all/position/time"][...]
        edges = f["particles/all/box/edges/value"][...]
        images = f["particles/all/image/value"][...]
        f_velocity = f["particles/all/velocity/value"][...]
    reader = H5MDReader(str(run), convert_units=False)
    assert reader.n_frames == len(positions) > 5, (reader.n_frames, len(positions))
    assert reader.n_atoms == 108
    for k, ts in enumerate(reader):
        assert abs(ts.time - times[k]) < 1e-9 * max(1.0, times[k]), (k, ts.time, times[k])
        # MDAnalysis keeps positions in single precision.
        assert np.abs(ts.positions - positions[k]).max() < 1e-5 * edges[k][0][0], k
        assert np.allclose(ts.triclinic_dimensions, edges[k], rtol=1e-6), (k, ts.triclinic_dimensions, edges[k])
    # position + image . edges is the continuous trajectory. Less the mean flow shear_rate (y - L/2)
    # at its mean height, a sphere moves between frames 0.5 apart by about its thermal speed times
    # 0.5; a wrong image count across the sheared boundary would show as a jump of a box or more.
    L = edges[0][0][0]
    unwrapped = positions + np.einsum("fni,fij->fnj", images.astype(float), edges)
    dt = np.diff(times)[:, None]
    mean_height = 0.5 * (unwrapped[1:, :, 1] + unwrapped[:-1, :, 1])
    relative = np.diff(unwrapped[:, :, 0], axis=0) - 1.0 * (mean_height - L / 2) * dt
    assert np.abs(relative).max() < 0.5 * L, np.abs(relative).max()

    # The route README documents: an empty universe of N atoms, then the H5MD trajectory.
    universe = mda.Universe.empty(108, trajectory=True).load_new(str(run), format="H5MD", convert_units=False)
    assert universe.trajectory.n_frames == len(positions)
    # A frame late in the run, sheared through many box lengths: the tilt is reduced.
    universe.trajectory[-1]
    tilt = edges[-1][1][0]
    assert -L / 2 < tilt <= L / 2, tilt
    assert abs(times[-1] * L) > 2 * L, "the run should shear the box through several lengths"
    expected, found = check_sheared_frame(positions[-1], universe.atoms.positions, universe.dimensions, L, tilt, "H5MD")

    # The GSD export, opened by the gsd module and by MDAnalysis.
    try:
        import gsd.hoomd
    except ImportError as error:
        print(f"skipped the GSD part: {error}")
        sys.exit(77)
    out = Path(tmp) / "run.gsd"
    subprocess.run(["/usr/bin/python3", export_gsd, str(run), "-o", str(out)], check=True)
    with gsd.hoomd.open(str(out), "rb") as trajectory:
        assert len(trajectory) == len(positions)
        for k, frame in enumerate(trajectory):
            Lx, Ly, Lz, xy, xz, yz = frame.configuration.box
            assert np.isclose(Lx, L) and xz == 0 and yz == 0
            assert np.isclose(xy * L, edges[k][1][0], atol=1e-5), (k, xy * L, edges[k][1][0])
            vectors = np.array([[Lx, 0, 0], [xy * Ly, Ly, 0], [0, 0, Lz]])
            continuous = frame.particles.position + frame.particles.image @ vectors + L / 2
            assert np.abs(continuous - unwrapped[k]).max() < 1e-4 * L, k
            assert np.abs(frame.particles.velocity - f_velocity[k]).max() < 1e-5 * np.abs(f_velocity[k]).max()
        last = trajectory[len(trajectory) - 1]
    gsd_universe = mda.Universe(str(out))
    assert gsd_universe.atoms.n_atoms == 108 and gsd_universe.trajectory.n_frames == len(positions)
    gsd_universe.trajectory[-1]
    assert np.array_equal(gsd_universe.atoms.positions, last.particles.position)
    # MDAnalysis 2.4's GSD reader takes HOOMD's tilt factors for cosines of the box angles, so its
    # box is wrong for a sheared frame (right for an unsheared one); the box from the vectors is
    # what a user must set (README, "Opening run files elsewhere").
    Lx, Ly, Lz, xy, _, _ = last.configuration.box
    box = mda.lib.mdamath.triclinic_box([Lx, 0, 0], [xy * Ly, Ly, 0], [0, 0, Lz])
    check_sheared_frame(positions[-1], gsd_universe.atoms.positions, box, L, tilt, "GSD")
    print(f"MDAnalysis read {reader.n_frames} frames of 108 spheres with the sheared box; "
          f"its distance search found {found} of {expected} pairs within 1.4 d; the GSD export reads back")
