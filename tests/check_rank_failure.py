#!/usr/bin/env python3
"""A failure on one rank ends the whole MPI job with that rank's message
(source/main.cc, fail): RICOCHET_TEST_FAIL_ON_RANK makes the last rank fail
alone right before the run while the others go on into their first
collective call, where they would otherwise wait forever. Checks that the
job ends within a time limit, with a non-zero exit code and the message of
the failing rank, naming it. Then a bad entry (every rank fails alike)
must give its message once, from rank 0, and exit code 1 without an abort.

  check_rank_failure.py RICOCHET STUDY RANKS"""
import os
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from check_tools import finish, mpi_environment, recorder, write_study  # noqa: E402

if len(sys.argv) != 4:
    sys.exit(__doc__)
exe, study, ranks = sys.argv[1], sys.argv[2], int(sys.argv[3])
if ranks < 2:
    sys.exit("FAIL: needs at least 2 ranks")
results = []
check = recorder(results, digits=4)
# The grace period the other ranks get to reach an error (5 s by default).
grace = 1.0
limit = 120.0

with tempfile.TemporaryDirectory() as work:
    ok_study = os.path.join(work, "study.prm")
    write_study(study, ok_study, {"Output directory": os.path.join(work, "out")})
    env = mpi_environment(RICOCHET_TEST_FAIL_ON_RANK=str(ranks - 1),
                          RICOCHET_ERROR_GRACE_SECONDS=str(grace),
                          OMPI_MCA_mpi_yield_when_idle="1")
    start = time.monotonic()
    try:
        run = subprocess.run(["mpirun", "-np", str(ranks), exe, ok_study],
                             env=env, capture_output=True, text=True,
                             timeout=limit)
        seconds = time.monotonic() - start
        output = run.stdout + run.stderr
        code = run.returncode
    except subprocess.TimeoutExpired:
        seconds, output, code = limit, "", 0
        print(f"FAIL: the job still ran after {limit} s (the other ranks "
              "hang when one fails alone)")
    check("rank failure: job ended, seconds", seconds, 0, limit - 1)
    check("rank failure: exit code is non-zero", float(code != 0), 1, 0)
    named = f"rank {ranks - 1} of {ranks} failed alone"
    check(f"rank failure: output names it ('{named}')",
          float(named in output), 1, 0)
    check("rank failure: output holds the rank's message",
          float("this rank fails alone (a test)" in output), 1, 0)

    # Every rank meets a bad entry: one message, no abort.
    bad_study = os.path.join(work, "bad.prm")
    write_study(study, bad_study, {"Output directory": os.path.join(work, "out"),
                                   "End time": "-1"})
    run = subprocess.run(["mpirun", "-np", str(ranks), exe, bad_study],
                         env=mpi_environment(RICOCHET_ERROR_GRACE_SECONDS="60"),
                         capture_output=True, text=True, timeout=limit)
    output = run.stdout + run.stderr
    check("bad entry on every rank: exit code", run.returncode, 1, 0)
    check("bad entry on every rank: messages 'ricochet: error in'",
          output.count("ricochet: error in"), 1, 0)
    check("bad entry on every rank: no abort",
          float("failed alone" in output or "MPI_ABORT" in output), 0, 0)
    if not all(results):
        print(output)
finish(results)
