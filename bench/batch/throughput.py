#!/usr/bin/env python3
"""Throughput of the `cyclik batch` runner: the same job on 1 and 2 threads and on 1 and 2 MPI
ranks, in one run, with the ratio 2 ranks / 1 rank (issue 15's target: at least 1.8 on this
2-core machine).

    bench/batch/throughput.py [--build build] [--repeat 3] [-- COMMAND...]

COMMAND... is a job without the runner's options; the default is the toy job of tests/batch
(build/tests/batch/cyclik_batch_toy toy ...: 120 chunks of ~11 ms). For the reachability map,
126 x-rows of the UR5's 2 cm map at 32 orientations (the must-reach map's chunks, ~0.25 s each):
    bench/batch/throughput.py -- build/bin/cyclik batch reach models/third_party/ur5/ur5.urdf \
        --tip tool0 --resolution 0.02 --directions 32 --bounds -0.9 -0.2 0.2 0.9 0.2 0.3
The throughput is the runner's own figure (work items of the chunks computed per second of
computing, from its summary line: MPI start-up and the output's assembly are not in it; the
wall time of each run, mpirun included, is printed beside it). Each configuration runs
--repeat times; the best is kept (the machine is shared: say how quiet it was).
"""

import argparse
import os
import re
import subprocess
import sys
import tempfile
import time

SUMMARY = re.compile(r"([0-9]+) (\S+) in ([0-9.]+) s on ([0-9]+) workers \(([0-9.e+]+) \S+/s\)")


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    root = os.path.dirname(os.path.dirname(here))
    p = argparse.ArgumentParser(description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--build", default=os.path.join(root, "build"))
    p.add_argument("--repeat", type=int, default=3)
    p.add_argument("--mpiexec", default="mpirun")
    p.add_argument("--mpi-args", default="",
                   help="more mpirun options, e.g. '--bind-to none' (default: Open MPI's binding, "
                        "a rank per core)")
    p.add_argument("command", nargs=argparse.REMAINDER)
    a = p.parse_args()
    command = a.command[1:] if a.command[:1] == ["--"] else a.command
    if not command:
        command = [os.path.join(a.build, "tests", "batch", "cyclik_batch_toy"), "toy",
                   "--chunks", "120", "--items", "40", "--cost", "300000"]
    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
    mpi = [a.mpiexec, "--oversubscribe"] + a.mpi_args.split() + ["-np"]
    configurations = [
        ("1 thread", command + ["--threads", "1"]),
        ("2 threads", command + ["--threads", "2"]),
        ("1 rank", mpi + ["1"] + command),
        ("2 ranks", mpi + ["2"] + command),
    ]
    print("job: " + " ".join(command))
    print("load average before: %.2f %.2f %.2f" % os.getloadavg())
    best = {}
    unit = "items"
    with tempfile.TemporaryDirectory(prefix="cyclik_batch_bench_") as scratch:
        for repeat in range(a.repeat):
            for name, line in configurations:
                out = os.path.join(scratch, "out")
                start = time.monotonic()
                done = subprocess.run(line + ["--out", out], stdout=subprocess.PIPE,
                                      stderr=subprocess.STDOUT, text=True, env=env)
                wall = time.monotonic() - start
                m = SUMMARY.search(done.stdout)
                if done.returncode != 0 or not m:
                    sys.exit("%s failed (status %d):\n%s" % (name, done.returncode, done.stdout))
                unit = m.group(2)
                rate = float(m.group(5))
                if name not in best or rate > best[name][0]:
                    best[name] = (rate, float(m.group(3)), wall, int(m.group(1)))
                os.remove(out)
    print("load average after:  %.2f %.2f %.2f" % os.getloadavg())
    print("%-10s %14s %12s %10s" % ("runner", unit + "/s", "compute s", "wall s"))
    for name, _ in configurations:
        rate, seconds, wall, _ = best[name]
        print("%-10s %14.4g %12.3f %10.3f" % (name, rate, seconds, wall))
    print("2 threads / 1 thread: %.2fx" % (best["2 threads"][0] / best["1 thread"][0]))
    ratio = best["2 ranks"][0] / best["1 rank"][0]
    print("2 ranks / 1 rank:     %.2fx (target >= 1.8x)" % ratio)
    print("run time: %d configurations x %d, %.1f s of wall time in the best runs"
          % (len(configurations), a.repeat, sum(b[2] for b in best.values())))


if __name__ == "__main__":
    main()
