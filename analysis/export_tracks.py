#!/usr/bin/python3
"""Export the virtual camera of an edsim run file ([sample] camera_frames) as a CSV track table in
the trackpy convention, for tools that read tracked particles (trackpy, pandas, a lab's own code):

    /usr/bin/python3 analysis/export_tracks.py RUN.h5 -o TRACKS.csv [--no-velocities]

One row per frame and sphere, with the header frame,particle,t,x,y,z[,vx,vy,vz] (analysis/README.md,
"Track tables"); numbers in their shortest exact form, so `edstat track TRACKS.csv` gives the same
numbers as `edstat track RUN.h5`. --no-velocities leaves out the true velocities, as a real camera
would. Bad input exits 2 naming the file and the problem; the output is written beside its name and
renamed when complete, so a failure leaves nothing.
"""
import argparse
import os
import sys
import tempfile

EXIT_BAD_INPUT = 2
EXIT_WRITE_FAILED = 4
COLUMNS = ("frame", "particle", "t", "x", "y", "z")
VELOCITIES = ("vx", "vy", "vz")


def fail(message, status=EXIT_BAD_INPUT):
    print(f"export_tracks: error: {message}", file=sys.stderr)
    sys.exit(status)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("run", help="an edsim run file with a camera")
    parser.add_argument("-o", "--output", required=True, help="the CSV table to write")
    parser.add_argument("--no-velocities", action="store_true", help="leave out vx, vy, vz")
    arguments = parser.parse_args()
    try:
        import h5py
    except ImportError as error:
        fail(f"needs h5py (Debian: python3-h5py): {error}")
    if not os.path.isfile(arguments.run):
        fail(f"{arguments.run}: not a regular file")
    names = COLUMNS + (() if arguments.no_velocities else VELOCITIES)
    try:
        with h5py.File(arguments.run, "r") as f:
            if "results/camera/frame" not in f:
                fail(f"{arguments.run}: no /results/camera: run it with [sample] camera_frames > 0")
            columns = [f["results/camera/" + name][...] for name in names]
    except OSError as error:
        fail(f"{arguments.run}: not an HDF5 file ({error})")
    rows = len(columns[0])
    if any(len(c) != rows for c in columns):
        fail(f"{arguments.run}: the camera's columns differ in length")
    directory = os.path.dirname(os.path.abspath(arguments.output))
    handle, partial = tempfile.mkstemp(dir=directory, prefix=os.path.basename(arguments.output) + ".", suffix=".partial")
    try:
        with os.fdopen(handle, "w") as out:
            out.write(",".join(names) + "\n")
            integers = columns[:2]
            reals = columns[2:]
            for k in range(rows):
                out.write(f"{int(integers[0][k])},{int(integers[1][k])}," + ",".join(repr(float(c[k])) for c in reals) + "\n")
            out.flush()
            os.fsync(out.fileno())
        os.replace(partial, arguments.output)
    except OSError as error:
        if os.path.exists(partial):
            os.remove(partial)
        fail(f"{arguments.output}: {error}", EXIT_WRITE_FAILED)


if __name__ == "__main__":
    main()
