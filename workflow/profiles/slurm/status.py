#!/usr/bin/env python3
"""Snakemake --cluster-status for Slurm: prints running, success or failed for a job id.

Reads `scontrol show job` (jobs stay there for MinJobAge after they end), then `sacct` when
accounting is on; a job neither knows about is reported as failed, never as running forever.
"""
import subprocess
import sys
import time

RUNNING = {"PENDING", "CONFIGURING", "RUNNING", "COMPLETING", "SUSPENDED", "REQUEUED",
           "RESIZING", "REQUEUE_HOLD", "REQUEUE_FED", "SIGNALING", "STAGE_OUT", "STOPPED"}


def run(args):
    try:
        return subprocess.run(args, capture_output=True, text=True, timeout=30).stdout
    except (OSError, subprocess.TimeoutExpired):
        return ""


def state(job):
    out = run(["scontrol", "show", "job", "-o", job])
    for field in out.split():
        if field.startswith("JobState="):
            return field.split("=", 1)[1]
    out = run(["sacct", "-n", "-X", "-P", "-j", job, "-o", "State"])
    return out.strip().split()[0].rstrip("+") if out.strip() else ""


def main():
    job = sys.argv[1].split(";")[0]
    s = state(job)
    if s in RUNNING:
        print("running")
    elif s == "COMPLETED":
        print("success")
    elif s == "":
        # Slurm may briefly not know a job it has just accepted: ask again once.
        time.sleep(2)
        s = state(job)
        print("running" if s in RUNNING else ("success" if s == "COMPLETED" else "failed"))
    else:
        print("failed")


if __name__ == "__main__":
    main()
