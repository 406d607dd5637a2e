#!/usr/bin/python3
"""Snakemake --cluster command for SLURM: refuse a job that no node can run, else sbatch it.

    submit.py --cpus N --mem MB --time MIN JOBSCRIPT

SLURM accepts a job that asks for more CPUs than any node of the partition has and keeps
it PENDING (Reason=PartitionConfig) forever; Snakemake would wait with it. So before
sbatch, the request is compared with the largest node (`sinfo -N -h -o '%c %m'`); a job
that cannot fit is refused with one line naming what it asks and what the nodes have,
and Snakemake reports the submission as failed. The profile's `cores` bounds what a group
job asks for (docs/workflow.md, Profiles). A job that still cannot start for a reason that
only an administrator can change is caught by status.py.
"""
import argparse
import os
import subprocess
import sys


def nodes():
    """(cpus, memory_mb) of every node SLURM knows, or None when sinfo cannot tell."""
    try:
        p = subprocess.run(["sinfo", "-N", "-h", "-o", "%c %m"], text=True, capture_output=True, timeout=60)
    except (OSError, subprocess.TimeoutExpired):
        return None
    if p.returncode != 0:
        return None
    found = []
    for line in p.stdout.splitlines():
        fields = line.split()
        try:
            found.append((int(fields[0]), int(fields[1].rstrip("+"))))
        except (IndexError, ValueError):
            continue
    return found or None


def refusal(cpus, mem_mb, known):
    """Why no node can take the job, or None if one can (or the nodes are unknown)."""
    if known is None or any(c >= cpus and m >= mem_mb for c, m in known):
        return None
    most_cpus = max(c for c, _ in known)
    most_mem = max(m for _, m in known)
    return (f"submit.py: the job asks for {cpus} CPUs and {mem_mb} MB, but the largest node has "
            f"{most_cpus} CPUs and {most_mem} MB: it would pend forever; run snakemake with "
            f"--cores {min(most_cpus, cpus)} (a group job asks at most --cores CPUs) or give the "
            f"rule fewer resources (docs/workflow.md, Profiles)")


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cpus", type=int, required=True)
    parser.add_argument("--mem", type=int, required=True, help="MB")
    parser.add_argument("--time", type=int, required=True, help="minutes")
    parser.add_argument("jobscript")
    args = parser.parse_args(argv)
    why = refusal(args.cpus, args.mem, nodes())
    if why:
        # stdout: Snakemake prints a failed submission's output in its error message.
        print(why)
        print(why, file=sys.stderr)
        return 1
    os.makedirs(".snakemake/slurm-logs", exist_ok=True)
    command = ["sbatch", "--parsable", "--job-name=jammap", f"--cpus-per-task={args.cpus}",
               f"--mem={args.mem}", f"--time={args.time}", "--output=.snakemake/slurm-logs/%j.log",
               args.jobscript]
    p = subprocess.run(command, text=True, capture_output=True)
    sys.stderr.write(p.stderr)
    if p.returncode != 0:
        print(f"submit.py: sbatch failed (exit {p.returncode}): {p.stderr.strip()}")
        return 1
    print(p.stdout.strip().split(";")[0])  # --parsable: "jobid[;cluster]"
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
