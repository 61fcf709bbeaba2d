"""What the benchmark scripts share: median wall time of a call, and the printed table."""

from __future__ import annotations

import statistics
import time


def median_seconds(fn, repeats: int) -> float:
    """Median wall-clock seconds of ``repeats`` calls of fn (machines here are noisy)."""
    times = []
    for _ in range(repeats):
        t = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t)
    return statistics.median(times)


def print_table(title: str, rows, value_width: int = 12) -> None:
    """A title line, then one '  name  value' line per (name, value) row."""
    width = max(len(r[0]) for r in rows)
    print(title)
    for name, value in rows:
        print(f"  {name:<{width}}  {value:>{value_width}}")
