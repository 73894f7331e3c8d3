#!/usr/bin/python3
"""The camera's CSV export (analysis/export_tracks.py) is the same track table as the run file: edstat
track gives the same numbers from either; without velocities it has no true_ columns; a run file
without a camera is refused with exit 2 and nothing written.

    check_export_tracks.py EDSIM EDSTAT EXPORT_TRACKS   (exit 1 on a failure)
"""
import subprocess
import sys
import tempfile
from pathlib import Path

edsim, edstat, export = sys.argv[1:4]
CONFIG = ("[system]\nparticles = 108\npacking_fraction = 0.4\nstart = \"compressed\"\n[dynamics]\nrestitution = 0.9\n"
          "shear_rate = 1.0\n[run]\nseed = 2\nequilibration = 50\nproduction = 150\nblocks = 4\ncheckpoint_interval = 0\n"
          "[sample]\ninterval = 0.01\n")
failures = []


def check(condition, message):
    if not condition:
        failures.append(message)


def rows(path):
    return [line for line in Path(path).read_text().splitlines() if not line.startswith('#')]


with tempfile.TemporaryDirectory(prefix="check_export_tracks.") as work:
    work = Path(work)
    (work / "filmed.toml").write_text(CONFIG + "camera_frames = 40\ncamera_interval = 0.05\ncamera_noise = 0.02\n")
    (work / "plain.toml").write_text(CONFIG)
    for name in ("filmed", "plain"):
        subprocess.run([edsim, "run", "-q", str(work / f"{name}.toml"), "-o", str(work / f"{name}.h5")], check=True)
    subprocess.run([sys.executable, export, str(work / "filmed.h5"), "-o", str(work / "filmed.csv")], check=True)
    subprocess.run([sys.executable, export, str(work / "filmed.h5"), "-o", str(work / "blind.csv"), "--no-velocities"],
                   check=True)
    header = (work / "filmed.csv").read_text().splitlines()[0]
    check(header == "frame,particle,t,x,y,z,vx,vy,vz", f"header {header}")
    check(len((work / "filmed.csv").read_text().splitlines()) == 1 + 40 * 108, "one row per frame and sphere")
    for source, out in (("filmed.h5", "from_h5"), ("filmed.csv", "from_csv"), ("blind.csv", "blind")):
        subprocess.run([edstat, "track", str(work / source), "--layers", "4", "--max-lag", "10", "-o", str(work / out)],
                       check=True)
    for table in ("layers.tsv", "psi-layer-1.tsv", "msd-layer-2.tsv", "profile.tsv", "density.tsv"):
        check(rows(work / "from_h5" / table) == rows(work / "from_csv" / table), f"{table}: the CSV and the run file differ")
    check("true_psi_xz" not in rows(work / "blind" / "psi-layer-1.tsv")[0], "--no-velocities still has true_ columns")
    refused = subprocess.run([sys.executable, export, str(work / "plain.h5"), "-o", str(work / "plain.csv")],
                             capture_output=True, text=True)
    check(refused.returncode == 2 and "camera_frames" in refused.stderr, f"no camera: {refused.returncode} {refused.stderr}")
    check(not (work / "plain.csv").exists() and not list(work.glob("plain.csv.*")), "a refused export left a file")

for failure in failures:
    print("FAIL:", failure)
print(f"{len(failures)} failures")
sys.exit(1 if failures else 0)
