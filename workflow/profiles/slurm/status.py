#!/usr/bin/python3
"""Snakemake --cluster-status for SLURM without accounting (no sacct): ask squeue, then
scontrol. Prints running, success or failed. A job that SLURM killed (time limit, memory,
scancel, node failure) is reported as failed, so Snakemake notices it. A job that pends
for a reason that waiting cannot cure (it asks for more than the partition's nodes or
limits allow: Reason=PartitionConfig, BadConstraints, ...) is cancelled and reported as
failed with one line saying why, instead of pending forever."""
import subprocess
import sys

RUNNING = {"PENDING", "RUNNING", "COMPLETING", "CONFIGURING", "SUSPENDED", "REQUEUED", "REQUEUE_FED",
           "REQUEUE_HOLD", "RESIZING", "SIGNALING", "STAGE_OUT", "RESV_DEL_HOLD", "SPECIAL_EXIT"}

# Pending reasons that no amount of waiting changes: the request exceeds what the partition,
# its nodes or the job's QOS/association allow (squeue's %r; slurm's job_reason list).
NEVER_STARTS = {"PartitionConfig", "PartitionNodeLimit", "PartitionTimeLimit", "BadConstraints",
                "InvalidAccount", "InvalidQOS", "QOSMaxCpuPerJobLimit", "QOSMaxMemoryPerJob",
                "QOSMaxNodePerJobLimit", "QOSMaxWallDurationPerJobLimit", "AssocMaxCpuPerJobLimit",
                "AssocMaxNodePerJobLimit", "AssocMaxWallDurationPerJobLimit", "MaxCpuPerAccount",
                "MaxMemPerLimit", "DependencyNeverSatisfied"}


def state_from_squeue(jobid):
    p = subprocess.run(["squeue", "-h", "-t", "all", "-j", jobid, "-o", "%T %r"], text=True, capture_output=True)
    fields = p.stdout.split()
    if not fields:
        return None, p
    if fields[0] == "PENDING" and len(fields) > 1 and fields[1] in NEVER_STARTS:
        subprocess.run(["scancel", jobid], capture_output=True)
        print(f"status.py: job {jobid} cannot start (Reason={fields[1]}: it asks for more than the "
              f"partition's nodes or limits allow); cancelled it (docs/workflow.md, Profiles)", file=sys.stderr)
        return "NEVER_STARTS", p
    return fields[0], p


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
