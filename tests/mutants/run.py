#!/usr/bin/python3
"""Mutation testing: plant each mutant of tests/mutants/mutants.toml alone in a copy of the
source tree, rebuild, and run the unit, physics, edstat, CLI and robustness tests (never the
golden hashes of the study tests). A mutant is killed when a test fails (or the code no longer
compiles), survives when every test passes. Prints a table and writes it to DIR/report.tsv.

    tests/mutants/run.py [--check] [--only ID ...] [--work DIR]

--check only verifies that every mutant's `find` text occurs exactly once (seconds, no build).
Exit status: 0 when every mutant not marked equivalent is killed, 1 otherwise, 2 on a bad list.
"""
import argparse
import fcntl
import os
import shutil
import subprocess
import sys
import time
import tomllib
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
LIST = Path(__file__).resolve().parent / "mutants.toml"
# What each mutant faces: every test but the study DAG's (which compare golden hashes).
TEST_SELECTIONS = [
    ["-L", "^(unit|physics)$"],
    ["-R", r"^(Edstat\.|Cli\.|Camera\.|Track\.|preset\.|EdsimRobustness\.|ProgressReporter\.|CollapseMessage\.|EdstatFuzz|study_preset-errors$)"],
]


def fail(message):
    print(f"mutants: error: {message}", file=sys.stderr)
    sys.exit(2)


def load_mutants():
    try:
        mutants = tomllib.loads(LIST.read_text())["mutant"]
    except (OSError, KeyError, tomllib.TOMLDecodeError) as error:
        fail(f"{LIST}: {error}")
    ids = [m.get("id") for m in mutants]
    if len(set(ids)) != len(ids) or None in ids:
        fail(f"{LIST}: every mutant needs an id of its own")
    for m in mutants:
        if not m.get("what") or not m.get("edits"):
            fail(f"{LIST}: mutant {m['id']} needs `what` and `edits`")
    return mutants


def check_edits(mutant, tree):
    """The files' texts with the mutant's edits applied, after checking each find is unique."""
    changed = {}
    for edit in mutant["edits"]:
        path = tree / edit["file"]
        text = changed.get(path, path.read_text() if path.exists() else None)
        if text is None:
            fail(f"mutant {mutant['id']}: no file {edit['file']}")
        count = text.count(edit["find"])
        if count != 1:
            fail(f"mutant {mutant['id']}: `{edit['find']}` occurs {count} times in {edit['file']}, not once")
        changed[path] = text.replace(edit["find"], edit["replace"])
    return changed


def copy_tree(work):
    """The tracked files of the working tree, copied into WORK/src."""
    files = subprocess.run(["git", "ls-files"], cwd=ROOT, check=True, capture_output=True, text=True).stdout.split()
    source = work / "src"
    for name in files:
        target = source / name
        target.parent.mkdir(parents=True, exist_ok=True)
        if not target.exists() or target.read_bytes() != (ROOT / name).read_bytes():
            shutil.copy2(ROOT / name, target)
    return source


def build(source, build_dir, log):
    if not (build_dir / "CMakeCache.txt").exists():
        subprocess.run(["cmake", "-S", str(source), "-B", str(build_dir), "-DCMAKE_BUILD_TYPE=Release"],
                       check=True, stdout=log, stderr=log)
    return subprocess.run(["cmake", "--build", str(build_dir), "-j", str(os.cpu_count() or 2)],
                          stdout=log, stderr=log).returncode == 0


def first_failure(build_dir, log):
    """The name of the first failing test, or None when all pass."""
    for selection in TEST_SELECTIONS:
        result = subprocess.run(["ctest", "--stop-on-failure", "-j", str(os.cpu_count() or 2), "--timeout", "600",
                                 *selection], cwd=build_dir, capture_output=True, text=True)
        log.write(result.stdout + result.stderr)
        if result.returncode != 0:
            for line in result.stdout.splitlines():
                if "***" in line or "(Failed)" in line or "(Timeout)" in line:
                    return line.split(":", 1)[-1].strip().split()[0]
            return "ctest"
    return None


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--check", action="store_true", help="only check that every find occurs once")
    parser.add_argument("--only", nargs="*", help="the mutants to run (by id)")
    parser.add_argument("--work", default=str(ROOT / "build" / "mutants"), help="scratch folder (a copy and its build)")
    arguments = parser.parse_args()
    mutants = load_mutants()
    if arguments.only:
        unknown = set(arguments.only) - {m["id"] for m in mutants}
        if unknown:
            fail(f"no mutants {sorted(unknown)}")
        mutants = [m for m in mutants if m["id"] in arguments.only]
    for m in mutants:
        check_edits(m, ROOT)
    if arguments.check:
        print(f"mutants: {len(mutants)} mutants, every find occurs exactly once")
        return 0
    work = Path(arguments.work)
    work.mkdir(parents=True, exist_ok=True)
    # One run at a time in a work folder: two would plant mutants in each other's copy.
    lock = open(work / "run.lock", "w")
    try:
        fcntl.flock(lock, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except BlockingIOError:
        fail(f"{work} is in use by another mutants run")
    source = copy_tree(work)
    build_dir = work / "build"
    with open(work / "baseline.log", "w") as log:
        if not build(source, build_dir, log) or first_failure(build_dir, log) is not None:
            fail(f"the unmutated tree does not build or pass its tests: see {work / 'baseline.log'}")
    rows = []
    started_all = time.time()
    for m in mutants:
        started = time.time()
        changed = check_edits(m, source)
        originals = {path: path.read_text() for path in changed}
        with open(work / f"{m['id']}.log", "w") as log:
            try:
                for path, text in changed.items():
                    path.write_text(text)
                if not build(source, build_dir, log):
                    result, killer = "killed", "(does not compile)"
                else:
                    killer = first_failure(build_dir, log)
                    result = "killed" if killer else "survived"
            finally:
                for path, text in originals.items():
                    path.write_text(text)
        if result == "survived" and m.get("equivalent"):
            result = "equivalent"
        rows.append((m["id"], m["what"], result, killer or m.get("equivalent", ""), time.time() - started))
        print(f"mutants: {m['id']}: {result} {killer or ''} ({time.time() - started:.0f} s)", flush=True)
    with open(work / "report.tsv", "w") as out:
        out.write("id\twhat\tresult\tkilled_by_or_reason\tseconds\n")
        for row in rows:
            out.write("\t".join([row[0], row[1], row[2], row[3], f"{row[4]:.0f}"]) + "\n")
    print("\n| mutant | what it plants | result | killed by |\n| --- | --- | --- | --- |")
    for row in rows:
        print(f"| {row[0]} | {row[1]} | {row[2]} | {row[3]} |")
    survivors = [row for row in rows if row[2] == "survived"]
    killed = sum(row[2] == "killed" for row in rows)
    print(f"\nmutants: {killed} killed, {len(survivors)} survived, "
          f"{sum(row[2] == 'equivalent' for row in rows)} equivalent, in {time.time() - started_all:.0f} s")
    # Leave the copy unmutated for the next run's incremental build.
    build(source, build_dir, open(os.devnull, "w"))
    return 1 if survivors else 0


if __name__ == "__main__":
    sys.exit(main())
