#!/usr/bin/python3
"""check_slurm_job.py RICOCHET PRM RANKS [--set ENTRY=VALUE ...]

scripts/slurm-job (issue 35 item 6) run here with the scheduler stubbed:
`srun` is mpirun on RANKS ranks and `sbatch` queues the job it is given, which
this test then runs as the scheduler would. The first job gets SIGUSR1 (as
from --signal=B:USR1@300) once the study has written a checkpoint: it must
pass the signal to ricochet, see it stop with exit code 75 and submit the
next job (RICOCHET_JOB_NUMBER=2); that job must continue from the
checkpoint, finish the study and submit nothing. The study's results equal
a run without interruption bit for bit (timeseries.csv, summary.json but
for its clock entries). A chain limited to one job (RICOCHET_MAX_JOBS=1)
stops with exit code 1 and submits nothing.
"""
import json
import os
import re
import shlex
import signal
import subprocess
import sys
import tempfile
import time

here = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(here))
import check_tools  # noqa: E402

exe, template = [os.path.abspath(a) for a in sys.argv[1:3]]
ranks = int(sys.argv[3])
job_script = os.path.join(os.path.dirname(os.path.dirname(here)), "scripts",
                          "slurm-job")
entries, _ = check_tools.set_options(sys.argv[4:])

root = tempfile.mkdtemp()
stubs = os.path.join(root, "stubs")
os.makedirs(stubs)
queue = os.path.join(root, "queue")
with open(os.path.join(stubs, "srun"), "w") as f:
    f.write(f'#!/bin/bash\nexec mpirun -np {ranks} "$@"\n')
with open(os.path.join(stubs, "sbatch"), "w") as f:
    # One line per submission: the arguments, shell-quoted.
    f.write('#!/bin/bash\nprintf "%q " "$@" >> "$RICOCHET_TEST_QUEUE"\n'
            'echo >> "$RICOCHET_TEST_QUEUE"\necho "Submitted batch job 1"\n')
for name in ("srun", "sbatch"):
    os.chmod(os.path.join(stubs, name), 0o755)
ENV = check_tools.mpi_environment(
    RICOCHET=exe, PATH=stubs + os.pathsep + os.environ["PATH"],
    RICOCHET_TEST_QUEUE=queue)
for name in ("RICOCHET_JOB_NUMBER", "RICOCHET_MAX_JOBS", "RICOCHET_TOP",
             "RICOCHET_CHECKPOINT", "RICOCHET_LAUNCH", "SLURM_SUBMIT_DIR"):
    ENV.pop(name, None)
results = []
check = check_tools.boolean_checker(results)


def study(folder):
    os.makedirs(folder)
    path = os.path.join(folder, "study.prm")
    check_tools.write_study(template, path, dict(entries, **{
        "Output directory": "out",
        "Simulation/Checkpoint/Step interval": "3000"}))
    return path


def submitted():
    """The queued submissions (each an argument list), emptying the queue."""
    if not os.path.exists(queue):
        return []
    jobs = [shlex.split(line) for line in open(queue) if line.strip()]
    os.remove(queue)
    return jobs


def job_environment(arguments):
    """The environment of a queued job (its --export list) and its command."""
    env = dict(ENV)
    command = []
    for word in arguments:
        if word.startswith("--export="):
            for item in word[len("--export="):].split(","):
                if "=" in item:
                    key, value = item.split("=", 1)
                    env[key] = value
        else:
            command.append(word)
    return env, command


def start_job(folder, command, env):
    return subprocess.Popen(["bash"] + command, cwd=folder, env=env,
                            text=True, stdout=subprocess.PIPE,
                            stderr=subprocess.STDOUT, start_new_session=True)


def summary_and_series(folder):
    out = os.path.join(folder, "out")
    summary = json.load(open(os.path.join(out, "summary.json")))
    series = open(os.path.join(out, "timeseries.csv"), "rb").read()
    clock = re.compile(r"(wall_time|seconds|kernel_time|checkpoint)")
    return {k: v for k, v in summary.items() if not clock.search(k)}, series


# The reference: the study without interruption.
reference = os.path.join(root, "reference")
path = study(reference)
r = subprocess.run(["mpirun", "-np", str(ranks), exe, path], cwd=reference, env=ENV,
                   capture_output=True, text=True)
if r.returncode != 0:
    sys.exit(f"FAIL: the uninterrupted run failed:\n{r.stdout}{r.stderr}")

# Job 1, signalled once the first checkpoint is there.
chain = os.path.join(root, "chain")
path = study(chain)
process = start_job(chain, [job_script, path], ENV)
marker = os.path.join(chain, "out", "checkpoint", "state.txt")
while not os.path.exists(marker) and process.poll() is None:
    time.sleep(0.01)
process.send_signal(signal.SIGUSR1)
log, _ = process.communicate()
jobs = submitted()
check("job 1: SIGUSR1 passed on, ricochet stopped after a checkpoint and "
      "job 2 was submitted",
      process.returncode == 0 and "submitting job 2" in log and len(jobs) == 1
      and "RICOCHET_JOB_NUMBER=2" in " ".join(jobs[0] if jobs else []),
      f"exit code {process.returncode}, queue {jobs}:\n{log[-1500:]}")
if len(jobs) == 1:
    env, command = job_environment(jobs[0])
    process = start_job(chain, command, env)
    log, _ = process.communicate()
    check("job 2: continued from the checkpoint, finished, submitted nothing",
          process.returncode == 0 and "--restart" in log and
          "the study is done" in log and not submitted(),
          f"exit code {process.returncode}:\n{log[-1500:]}")
    a, b = summary_and_series(reference), summary_and_series(chain)
    check("the chain's timeseries.csv equals the uninterrupted run's byte "
          "for byte", a[1] == b[1], "they differ")
    unequal = [k for k in a[0] if a[0][k] != b[0].get(k)]
    check(f"the chain's summary equals the uninterrupted run's ({len(a[0])} "
          "entries)", not unequal and len(a[0]) >= 20, f"differ: {unequal}")

# A chain at its limit stops instead of resubmitting.
limited = os.path.join(root, "limited")
path = study(limited)
process = start_job(limited, [job_script, path],
                    dict(ENV, RICOCHET_MAX_JOBS="1"))
marker = os.path.join(limited, "out", "checkpoint", "state.txt")
while not os.path.exists(marker) and process.poll() is None:
    time.sleep(0.01)
process.send_signal(signal.SIGUSR1)
log, _ = process.communicate()
check("RICOCHET_MAX_JOBS=1: exit code 1, nothing submitted",
      process.returncode == 1 and not submitted() and "not resubmitting" in log,
      f"exit code {process.returncode}:\n{log[-800:]}")
check_tools.finish(results)
