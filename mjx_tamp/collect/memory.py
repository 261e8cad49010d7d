"""The collecting process's memory, reported with each problem so that growth would show."""

from __future__ import annotations

import os
import resource


def resident_mb() -> float:
    """This process's resident set size now [MB] (its peak so far where /proc is missing)."""
    try:
        with open("/proc/self/statm") as f:
            return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE") / 2**20
    except OSError:
        return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024


def peak_resident_mb() -> float:
    """This process's peak resident set size so far [MB] (Linux reports ru_maxrss in KiB)."""
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024


def worker_memory() -> dict:
    """What a worker reports with each problem: its process id, resident and peak memory [MB]."""
    return {"worker_pid": os.getpid(), "worker_rss_mb": resident_mb(), "worker_peak_rss_mb": peak_resident_mb()}
