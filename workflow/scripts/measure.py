#!/usr/bin/env python3
"""Runs a command and appends its peak memory and wall time to a log (benchmarks only).

usage: measure.py LOG RULE -- COMMAND...
LOG gets one line per job: rule<TAB>peak_rss_kb<TAB>wall_s<TAB>exit status. The peak is the
largest resident set of the command's processes (getrusage of the children), so a rule's
memory is measured the same way locally and inside a Slurm job.
"""
import resource
import subprocess
import sys
import time


def main(argv):
    if len(argv) < 5 or argv[3] != "--":
        sys.exit("usage: measure.py LOG RULE -- COMMAND...")
    log, rule, command = argv[1], argv[2], argv[4:]
    start = time.monotonic()
    status = subprocess.call(command)
    wall = time.monotonic() - start
    peak_kb = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
    with open(log, "a") as f:  # one short write per line: safe with concurrent jobs
        f.write(f"{rule}\t{peak_kb}\t{wall:.3f}\t{status}\n")
    sys.exit(status)


if __name__ == "__main__":
    main(sys.argv)
