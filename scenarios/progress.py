"""Progress display for long runs: simulated time, rate and ETA on stderr."""

from __future__ import annotations

import sys
import time


class Progress:
    """Call with (done, total) in any unit; prints '\\r'-updated lines on a terminal and a
    line every 10% otherwise. Silent for totals below ``min_total``."""

    def __init__(self, label: str, unit: str = "s", min_total: float = 2.0, stream=None):
        self.label, self.unit, self.min_total = label, unit, min_total
        self.stream = stream or sys.stderr
        self.t0 = time.perf_counter()
        self.last_decile = -1
        self.tty = hasattr(self.stream, "isatty") and self.stream.isatty()

    def __call__(self, done: float, total: float):
        if total < self.min_total:
            return
        elapsed = time.perf_counter() - self.t0
        rate = done / elapsed if elapsed > 0 else 0.0
        eta = (total - done) / rate if rate > 0 else float("nan")
        unit = f"sim-{self.unit}" if self.unit == "s" else self.unit
        msg = (f"{self.label}: {done:.6g}/{total:.6g} {self.unit}  {rate:.1f} {unit}/s  "
               f"ETA {eta:.0f} s")
        if self.tty:
            self.stream.write("\r" + msg + ("\n" if done >= total else ""))
            self.stream.flush()
        else:
            decile = int(10 * done / total) if total else 10
            if decile > self.last_decile:
                self.last_decile = decile
                self.stream.write(msg + "\n")
                self.stream.flush()
