#!/usr/bin/python3
"""Snakemake --cluster-status for SLURM without accounting (no sacct): ask squeue, then
scontrol. Prints running, success or failed. A job that SLURM killed (time limit, memory,
scancel, node failure) is reported as failed, so Snakemake notices it."""
import subprocess
import sys

RUNNING = {"PENDING", "RUNNING", "COMPLETING", "CONFIGURING", "SUSPENDED", "REQUEUED", "REQUEUE_FED",
           "REQUEUE_HOLD", "RESIZING", "SIGNALING", "STAGE_OUT", "RESV_DEL_HOLD", "SPECIAL_EXIT"}


def state_from_squeue(jobid):
    p = subprocess.run(["squeue", "-h", "-t", "all", "-j", jobid, "-o", "%T"], text=True, capture_output=True)
    states = p.stdout.split()
    return (states[0] if states else None), p


def state_from_scontrol(jobid):
    p = subprocess.run(["scontrol", "show", "job", "-o", jobid], text=True, capture_output=True)
    for field in p.stdout.split():
        if field.startswith("JobState="):
            return field.split("=", 1)[1], p
    return None, p


def main(jobid):
    state, p = state_from_squeue(jobid)
    if state is None:
        state, p = state_from_scontrol(jobid)
    if state is None:
        message = (p.stderr or "").strip()
        if "Invalid job id" in message:
            # Purged from the controller (MinJobAge) before we saw it end: we cannot
            # know how it ended. Say failed; Snakemake reruns it or stops.
            print(f"status.py: job {jobid} unknown to SLURM", file=sys.stderr)
            return "failed"
        print(f"status.py: cannot query job {jobid} ({message}); will ask again", file=sys.stderr)
        return "running"
    state = state.rstrip("+")
    if state in RUNNING:
        return "running"
    if state == "COMPLETED":
        return "success"
    return "failed"  # FAILED, CANCELLED, TIMEOUT, OUT_OF_MEMORY, NODE_FAIL, PREEMPTED, BOOT_FAIL, DEADLINE


if __name__ == "__main__":
    print(main(sys.argv[1]))
