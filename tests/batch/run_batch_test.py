#!/usr/bin/env python3
"""The runner of a `cyclik batch` job, end to end, on any command line that runs one.

    run_batch_test.py --workdir DIR [--mpiexec MPIRUN] [--slow ARGS] --other ARGS -- COMMAND...

COMMAND... is the job without the runner's options (`cyclik batch reach robot.urdf ...`, or the
toy program's `cyclik_batch_toy toy ...`); the driver adds --out, --threads, --resume,
--keep-chunks. It checks that
  1. the output is the same, byte for byte, on 1 thread, 3 threads and (with --mpiexec) 1 and 2
     ranks (`MPIRUN --oversubscribe -np 2 COMMAND ...`);
  2. a run killed with SIGKILL once some chunk files exist (2 ranks, or 2 threads), then run
     again with --resume, gives the same file, having resumed some chunks; --slow ARGS are added
     to the killed run to give the kill time (they must not change the job's fingerprint);
  3. a resume against the store of another job (COMMAND with --other ARGS added, which change its
     fingerprint) is refused: non-zero exit, "another job" in the message, the store untouched;
  4. a corrupt chunk file in a kept store is recomputed on --resume with a warning naming it, the
     output the same; a foreign file in the store is refused, named;
  5. on 2 ranks (or threads), a mistake on the command line and (with --failing ARGS) a worker
     that fails mid-run end every process with a non-zero status and one error message.
Exit status 0 when all hold; the first failure is printed.
"""

import argparse
import os
import shlex
import shutil
import signal
import subprocess
import sys
import time


def fail(message):
    sys.exit("FAIL: " + message)


def run(command, expect_ok=True):
    print("$ " + " ".join(shlex.quote(c) for c in command), flush=True)
    done = subprocess.run(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                          timeout=300)
    sys.stdout.write(done.stdout)
    sys.stdout.write(done.stderr)
    if expect_ok and done.returncode != 0:
        fail("exit status %d" % done.returncode)
    return done


def read(path):
    with open(path, "rb") as f:
        return f.read()


def kill_session(leader):
    """SIGKILL to every process of the session `leader` started: mpirun puts its ranks into
    process groups of their own, so killing its group would leave them running."""
    victims = []
    for entry in os.listdir("/proc"):
        if not entry.isdigit():
            continue
        try:
            with open("/proc/%s/stat" % entry) as f:
                fields = f.read().rsplit(")", 1)[1].split()
        except OSError:
            continue
        if int(fields[3]) == leader:  # the session id, after state, ppid, pgrp
            victims.append(int(entry))
    for pid in victims:
        try:
            os.kill(pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
    return len(victims)


def chunk_files(store):
    try:
        return [n for n in os.listdir(store) if n.startswith("chunk-")]
    except FileNotFoundError:
        return []


def main():
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--workdir", required=True)
    parser.add_argument("--mpiexec", default="", help="mpirun (empty: threads only)")
    parser.add_argument("--slow", default="", help="arguments added to the run that is killed")
    parser.add_argument("--other", required=True, help="arguments that make another job")
    parser.add_argument("--failing", default="",
                        help="arguments that make a worker fail mid-run (optional)")
    parser.add_argument("--kill-after", type=int, default=3,
                        help="kill once this many chunk files exist")
    parser.add_argument("command", nargs=argparse.REMAINDER)
    a = parser.parse_args()
    command = a.command[1:] if a.command[:1] == ["--"] else a.command
    if not command:
        parser.error("no command after --")
    shutil.rmtree(a.workdir, ignore_errors=True)
    os.makedirs(a.workdir)
    out = lambda name: os.path.join(a.workdir, name)
    mpi = [a.mpiexec, "--oversubscribe", "-np"] if a.mpiexec else None

    # 1. The same output however the work is spread.
    run(command + ["--out", out("reference"), "--threads", "1"])
    reference = read(out("reference"))
    if not reference:
        fail("the output is empty")
    if os.path.exists(out("reference.chunks")):
        fail("the chunk store stayed after the output was written")
    runs = {"threads3": command + ["--threads", "3"]}
    if mpi:
        runs["ranks1"] = mpi + ["1"] + command
        runs["ranks2"] = mpi + ["2"] + command
    for name, line in runs.items():
        run(line + ["--out", out(name)])
        if read(out(name)) != reference:
            fail("%s: the output differs from the one of 1 thread" % name)
        print("ok: %s gives the same %d bytes" % (name, len(reference)), flush=True)

    # 2. Killed mid-way with SIGKILL, then resumed.
    killed = out("killed")
    line = (mpi + ["2"] + command if mpi else command + ["--threads", "2"])
    line = line + shlex.split(a.slow) + ["--out", killed]
    print("$ " + " ".join(shlex.quote(c) for c in line) + "   (to be killed)", flush=True)
    process = subprocess.Popen(line, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                               start_new_session=True)
    deadline = time.monotonic() + 120
    while len(chunk_files(killed + ".chunks")) < a.kill_after:
        if process.poll() is not None:
            fail("the run ended (status %s) before %d chunk files existed: give --slow more"
                 % (process.returncode, a.kill_after))
        if time.monotonic() > deadline:
            kill_session(process.pid)
            fail("no %d chunk files after 120 s" % a.kill_after)
        time.sleep(0.005)
    killed_processes = kill_session(process.pid)
    process.wait()
    time.sleep(0.2)  # the ranks' ends (they are not our children)
    if os.path.exists(killed):
        fail("the killed run wrote its output: it was not killed mid-way (give --slow more)")
    left = len(chunk_files(killed + ".chunks"))
    print("ok: %d processes killed with %d chunk files in the store" % (killed_processes, left),
          flush=True)
    done = run((mpi + ["2"] + command if mpi else command) + ["--out", killed, "--resume"])
    if read(killed) != reference:
        fail("the resumed run's output differs from the one of 1 thread")
    resumed = [w for w in done.stdout.replace(";", ",").split(",") if w.strip().endswith("resumed")]
    if not resumed or int(resumed[0].split()[0]) == 0:
        fail("the resumed run resumed no chunk: %r" % done.stdout)
    print("ok: resumed (%s), the same output" % resumed[0].strip(), flush=True)

    # 3. A resume against another job's store is refused.
    kept = out("kept")
    run(command + ["--out", kept, "--keep-chunks", "--threads", "2"])
    store = kept + ".chunks"
    before = sorted(chunk_files(store))
    done = run(command + shlex.split(a.other) + ["--out", kept, "--resume"], expect_ok=False)
    if done.returncode == 0 or "another job" not in done.stderr:
        fail("a resume against another job's store: status %d, message %r"
             % (done.returncode, done.stderr))
    if sorted(chunk_files(store)) != before:
        fail("the refused resume changed the store")
    print("ok: another job's store refused", flush=True)

    # 4. A corrupt chunk is recomputed with a warning; a foreign file is refused.
    victim = os.path.join(store, before[len(before) // 2])
    with open(victim, "r+b") as f:
        f.seek(-1, os.SEEK_END)
        last = f.read(1)
        f.seek(-1, os.SEEK_END)
        f.write(bytes([last[0] ^ 0xFF]))
    os.remove(kept)
    done = run(command + ["--out", kept, "--resume", "--keep-chunks"])
    if victim not in done.stderr or "recomputed" not in done.stderr:
        fail("no warning naming the corrupt chunk %s: %r" % (victim, done.stderr))
    if read(kept) != reference:
        fail("the output after recomputing a corrupt chunk differs")
    print("ok: a corrupt chunk recomputed, named in a warning", flush=True)
    foreign = os.path.join(store, "notes.txt")
    with open(foreign, "w") as f:
        f.write("not a chunk\n")
    done = run(command + ["--out", kept, "--resume"], expect_ok=False)
    if done.returncode == 0 or foreign not in done.stderr:
        fail("a foreign file in the store: status %d, message %r" % (done.returncode, done.stderr))
    print("ok: a foreign file refused, named", flush=True)

    # 5. Errors: one message, a non-zero status, no hang (run() times out after 300 s).
    errors = [("a bad option", ["--no-such-option"], 2)]
    if a.failing:
        errors.append(("a failing worker", shlex.split(a.failing), 1))
    for what, extra, status in errors:
        line = (mpi + ["2"] + command if mpi else command + ["--threads", "2"])
        done = run(line + extra + ["--out", out("failing")], expect_ok=False)
        messages = [l for l in done.stderr.splitlines() if ": error:" in l]
        if done.returncode != status or len(messages) != 1:
            fail("%s: status %d (not %d), %d error messages (not 1)"
                 % (what, done.returncode, status, len(messages)))
        print("ok: %s: status %d, one message" % (what, status), flush=True)
    shutil.rmtree(a.workdir, ignore_errors=True)
    print("all checks passed")


if __name__ == "__main__":
    main()
