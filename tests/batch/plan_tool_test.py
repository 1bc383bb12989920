#!/usr/bin/env python3
"""`cyclik batch plan` through the tool, on the vendored MBM problems.

    plan_tool_test.py --cyclik CYCLIK --mbm-dir models/third_party/mbm_panda --workdir DIR
                      [--mpiexec MPIRUN]

It unpacks the problems into DIR, plans the first 2 of table_pick (1 s, both goals,
--simplify-time 0, chunks of 1), and checks four things:
  1. --threads 1, --threads 2 and (with --mpiexec) 2 ranks give the same rows in every column
     but the two times, for the rows that are reproducible in both, and the same path files.
     There must be at least one such row.
  2. A run with --keep-chunks, then --resume from its chunks, gives the same CSV, summary and
     paths, byte for byte.
  3. Every row parses, and the summary is on standard output.
  4. A missing list file fails with status 1 and names the file. --mbm with --list is a usage
     error (status 2).
Exit status 0 when all of these hold; otherwise the first failure is printed.
"""

import argparse
import csv
import os
import shlex
import shutil
import subprocess
import sys


def fail(message):
    sys.exit("FAIL: " + message)


def run(command, expect=0):
    print("$ " + " ".join(shlex.quote(c) for c in command), flush=True)
    done = subprocess.run(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                          timeout=300)
    sys.stdout.write(done.stdout)
    sys.stdout.write(done.stderr)
    if done.returncode != expect:
        fail("exit status %d, expected %d" % (done.returncode, expect))
    return done


def read(path):
    with open(path, "rb") as f:
        return f.read()


def rows(path):
    with open(path, newline="") as f:
        return list(csv.reader(f))


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--cyclik", required=True)
    parser.add_argument("--mbm-dir", required=True)
    parser.add_argument("--workdir", required=True)
    parser.add_argument("--mpiexec")
    a = parser.parse_args()
    shutil.rmtree(a.workdir, ignore_errors=True)
    os.makedirs(a.workdir)
    subprocess.run(["tar", "-xjf", os.path.join(a.mbm_dir, "panda_problems.tar.bz2"), "-C",
                    a.workdir], check=True)
    job = [a.cyclik, "batch", "plan", "--mbm",
           os.path.join(a.workdir, "problems", "table_pick_panda"),
           "--urdf", os.path.join(a.mbm_dir, "panda.urdf"),
           "--srdf", os.path.join(a.mbm_dir, "panda.srdf"),
           "--base", "panda_link0", "--tip", "panda_hand", "--first", "2", "--time-limit", "1",
           "--simplify-time", "0", "--chunk", "1"]

    def out(name):
        return os.path.join(a.workdir, name, "runs.csv")

    runs = {"threads1": job + ["--threads", "1"], "threads2": job + ["--threads", "2"]}
    if a.mpiexec:
        runs["ranks2"] = [a.mpiexec, "--oversubscribe", "-np", "2"] + job
    for name, command in runs.items():
        os.makedirs(os.path.dirname(out(name)))
        done = run(command + ["--out", out(name)])
        if "| table_pick_panda | meshes | cartesian |" not in done.stdout:
            fail(name + ": the summary is not on standard output")

    # 1. The deterministic columns.
    reference = rows(out("threads1"))
    header = reference[0]
    times = {header.index("planning_time"), header.index("simplification_time")}
    reproducible = header.index("reproducible")
    path_file = header.index("path_file")
    if len(reference) != 1 + 2 * 2:
        fail("%d rows, expected 4 and the header" % (len(reference) - 1))
    for name in runs:
        other = rows(out(name))
        if len(other) != len(reference) or other[0] != header:
            fail(name + ": not the same rows as threads1")
        compared = 0
        for x, y in zip(reference[1:], other[1:]):
            if len(x) != len(header) or len(y) != len(header):
                fail(name + ": a row does not have %d columns" % len(header))
            if x[reproducible] != "1" or y[reproducible] != "1":
                continue
            for c in range(len(header)):
                if c not in times and x[c] != y[c]:
                    fail("%s: %s of %s %s: %r, threads1 %r" % (name, header[c], x[1], x[4], y[c],
                                                              x[c]))
            if x[path_file]:
                if read(os.path.join(os.path.dirname(out("threads1")), x[path_file])) != read(
                        os.path.join(os.path.dirname(out(name)), y[path_file])):
                    fail(name + ": the path of %s %s differs" % (x[1], x[4]))
            compared += 1
        if compared == 0:
            fail(name + ": no row reproducible in both runs")

    # 2. The same chunks give the same bytes.
    kept = out("kept")
    os.makedirs(os.path.dirname(kept))
    run(job + ["--threads", "2", "--keep-chunks", "--out", kept])
    first = {p: read(kept + p) for p in ["", ".summary.md"]}
    paths = {f: read(os.path.join(kept + ".paths", f)) for f in os.listdir(kept + ".paths")}
    done = run(job + ["--resume", "--out", kept])
    if "2 resumed" not in done.stdout + done.stderr:
        fail("the resumed run did not resume the two chunks")
    for p, content in first.items():
        if read(kept + p) != content:
            fail("the resumed output " + kept + p + " differs")
    for f, content in paths.items():
        if read(os.path.join(kept + ".paths", f)) != content:
            fail("the resumed path " + f + " differs")

    # 4. Bad input.
    missing = os.path.join(a.workdir, "missing.json")
    done = run([a.cyclik, "batch", "plan", "--list", missing, "--out", out("bad")], expect=1)
    if missing not in done.stderr:
        fail("the error does not name " + missing)
    run([a.cyclik, "batch", "plan", "--list", missing, "--mbm", a.workdir, "--out", out("bad")],
        expect=2)
    print("OK")


if __name__ == "__main__":
    main()
