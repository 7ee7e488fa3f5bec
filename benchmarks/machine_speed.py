"""The machine's speed at the moment a benchmark runs, printed beside its figures.

The development machine is a shared virtual machine whose speed changed 3x within one session
(the same POST: 1.9 ms of API CPU, an hour later 6.2 ms), which the load average does not show.
A fixed pure-Python loop, timed before a benchmark, lets two runs be compared: scale a figure by
the ratio of the loop times before comparing it with one of another run.
"""
from __future__ import annotations

import time

#: additions in the reference loop
LOOP_N = 1_000_000


def python_loop_ms(repeats: int = 5) -> float:
    """Best-of-``repeats`` time of ``LOOP_N`` integer additions in a Python loop, ms."""
    best = float("inf")
    for _ in range(repeats):
        start = time.perf_counter()
        total = 0
        for i in range(LOOP_N):
            total += i
        best = min(best, time.perf_counter() - start)
    return 1000 * best


def describe() -> str:
    """One line: the reference loop's time (the benchmarks print the load average on their own line)."""
    return f"machine: {LOOP_N:.0e}-addition Python loop {python_loop_ms():.0f} ms (best of 5)"
