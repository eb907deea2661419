"""Microseconds per call, for the benchmarks (never for the tests)."""
from __future__ import annotations

import timeit


def rhs_microseconds(f, repeat=5, min_time=0.2):
    """Best of ``repeat`` timings of one call, in microseconds (timeit's autorange per repeat)."""
    timer = timeit.Timer(f)
    number, _ = timer.autorange()
    number = max(number, int(number * min_time / 0.2))
    return min(timer.repeat(repeat=repeat, number=number)) / number * 1e6


def interleaved_microseconds(calls: dict, rounds=9) -> dict:
    """{name: best microseconds per call} of several callables timed in turn, round after round,
    so that a busy moment of the machine costs each of them alike (this VM's timings move by a
    third between runs; one after the other, a burst could land on one side only)."""
    timers = {k: timeit.Timer(f) for k, f in calls.items()}
    numbers = {k: t.autorange()[0] for k, t in timers.items()}
    best = {k: float("inf") for k in calls}
    for _ in range(rounds):
        for k, t in timers.items():
            best[k] = min(best[k], t.timeit(numbers[k]) / numbers[k])
    return {k: v * 1e6 for k, v in best.items()}
