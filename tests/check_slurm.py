#!/usr/bin/env python3
"""The Slurm example of docs/checks.md under a real Slurm (issue 18): a one-node cluster started
here (munged, slurmctld and slurmd on localhost, private key, ports and state in a temporary
folder; run as root), then the example's two sbatch lines as written there but for the quick
study, two shares of one CPU and a folder of its own: the job array of bench/study.sbatch, and the merge
job (merge + report.py) after it. The merged results must be a plain run's of the same study
(tests/study_compare.py), with the report written.

usage: check_slurm.py RECONBENCH (from the repository's root; Debian packages slurmctld,
slurmd, slurm-client and munge)"""
import os
import re
import shlex
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time

from study_compare import same_as_single

BINARY = sys.argv[1]
STUDY, SHARES = "bench/study-quick.txt", 2
DAEMONS = ("munged", "slurmctld", "slurmd", "sbatch", "sinfo")


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def slurm_conf(tmp):
    node = socket.gethostname().split(".")[0]
    return f"""ClusterName=reconbench-ci
SlurmctldHost={node}
SlurmctldPort={free_port()}
SlurmdPort={free_port()}
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket={tmp}/munge.socket
CredType=cred/munge
StateSaveLocation={tmp}/state
SlurmdSpoolDir={tmp}/spool
SlurmctldPidFile={tmp}/slurmctld.pid
SlurmdPidFile={tmp}/slurmd.pid
SlurmctldLogFile={tmp}/slurmctld.log
SlurmdLogFile={tmp}/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
JobAcctGatherType=jobacct_gather/none
MpiDefault=none
ReturnToService=2
NodeName={node} CPUs={os.cpu_count()} State=UNKNOWN
PartitionName=ci Nodes=ALL Default=YES MaxTime=INFINITE State=UP
"""


def start(tmp, env):
    """munged, slurmctld and slurmd, each daemonising; returns once the node is idle."""
    key = os.path.join(tmp, "munge.key")
    with open(os.open(key, os.O_WRONLY | os.O_CREAT, 0o600), "wb") as f:
        f.write(os.urandom(1024))
    subprocess.run(["munged", "--force", f"--socket={tmp}/munge.socket", f"--key-file={key}",
                    f"--log-file={tmp}/munged.log", f"--pid-file={tmp}/munged.pid",
                    f"--seed-file={tmp}/munged.seed"], check=True)
    for folder in ("state", "spool"):
        os.mkdir(os.path.join(tmp, folder))
    with open(env["SLURM_CONF"], "w") as f:
        f.write(slurm_conf(tmp))
    for daemon in ("slurmctld", "slurmd"):
        subprocess.run([daemon, "-f", env["SLURM_CONF"]], check=True, env=env)
    for _ in range(120):
        state = subprocess.run(["sinfo", "-h", "-o", "%T"], capture_output=True, text=True, env=env)
        if state.stdout.strip() == "idle":
            return
        time.sleep(0.5)
    sys.exit(f"the one-node Slurm did not come up: sinfo says {state.stdout.strip() or state.stderr}")


def stop(tmp):
    """Each daemon sent SIGTERM and waited for (munged writes its seed file as it exits)."""
    for name in ("slurmd", "slurmctld", "munged"):
        try:
            with open(os.path.join(tmp, f"{name}.pid")) as f:
                pid = int(f.read())
            os.kill(pid, signal.SIGTERM)
            for _ in range(100):
                with open(f"/proc/{pid}/stat") as f:  # raises once it is gone
                    if f.read().rsplit(")", 1)[1].split()[0] == "Z":
                        break  # exited; a parent that does not reap it leaves it a zombie
                time.sleep(0.1)
        except (OSError, ValueError):
            pass


EXAMPLE = "docs/checks.md"


def example_lines():
    """The two sbatch lines of the Slurm example (EXAMPLE), as argument lists."""
    with open(EXAMPLE, encoding="utf-8") as f:
        text = f.read()
    block = re.search(r"With Slurm:\n\n```sh\n(.*?)```", text, re.S)
    lines = [shlex.split(line, comments=True) for line in block.group(1).splitlines()
             if line.startswith("sbatch ")] if block else []
    if len(lines) != 2 or "--array=1-8" not in lines[0] or "--wrap" not in lines[1]:
        sys.exit(f"{EXAMPLE}: no Slurm example of two sbatch lines (array, merge) found: {lines}")
    return lines


def submit(tmp, env, out):
    """The example's lines with the quick study, SHARES shares of one CPU and folder out."""
    array, merge = example_lines()
    logs = f"--output={tmp}/slurm-%A_%a.out"
    array = [a if a != "--array=1-8" else f"--array=1-{SHARES}" for a in array]
    array[1:1] = ["--parsable", "--cpus-per-task=1", logs]
    array += [STUDY, out]
    job = subprocess.run(array, check=True, capture_output=True, text=True, env=env).stdout.strip()
    merge = [a.replace("JOBID", job).replace("results", out) for a in merge]
    merge[1:1] = ["--wait", "--kill-on-invalid-dep=yes", logs]
    print(" ".join(shlex.quote(a) for a in array))
    print(" ".join(shlex.quote(a) for a in merge))
    done = subprocess.run(merge, env=env, timeout=1200)
    if done.returncode != 0:
        for name in sorted(os.listdir(tmp)):
            if name.startswith("slurm-") or name.endswith(".log"):
                with open(os.path.join(tmp, name), errors="replace") as f:
                    print(f"--- {name}\n{f.read()[-3000:]}")
        sys.exit(f"the merge job failed (exit {done.returncode}): logs above")


def main():
    missing = [d for d in DAEMONS if shutil.which(d) is None]
    if missing:
        sys.exit(f"check_slurm.py needs {', '.join(missing)}: apt-get install -y slurmctld slurmd "
                 "slurm-client munge")
    tmp = tempfile.mkdtemp(prefix="reconbench-slurm.")
    env = dict(os.environ, SLURM_CONF=os.path.join(tmp, "slurm.conf"))
    try:
        start(tmp, env)
        sharded, single = os.path.join(tmp, "sharded"), os.path.join(tmp, "single")
        submit(tmp, env, sharded)
        subprocess.run([BINARY, "bench", STUDY, "-o", single], check=True, capture_output=True)
        same_as_single(single, sharded, SHARES)
        for name in ("summary.csv", "README.md"):
            assert os.path.exists(os.path.join(sharded, name)), f"the merge job wrote no {name}"
        print(f"Slurm: {SHARES} shares of {STUDY} as a job array, then the merge job: the plain "
              "run's results; run.csv the whole study; the report written")
    finally:
        stop(tmp)
        shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    main()
