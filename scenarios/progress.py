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
        self.first = None  # (time, done) at the first report: rates are measured from there
        self.last_decile = -1
        self.tty = hasattr(self.stream, "isatty") and self.stream.isatty()

    def __call__(self, done: float, total: float):
        if total < self.min_total:
            return
        now = time.perf_counter()
        if self.first is None:  # the first report includes one-off costs (compiling, setup)
            self.first = (now, done)
        t_ref, done_ref = self.first
        unit = f"sim-{self.unit}" if self.unit == "s" else self.unit
        msg = f"{self.label}: {done:.6g}/{total:.6g} {self.unit}"
        if now > t_ref and done > done_ref:
            rate = (done - done_ref) / (now - t_ref)
            msg += f"  {rate:.3g} {unit}/s  ETA {(total - done) / rate:.0f} s"
        if self.tty:
            self.stream.write("\r" + msg + ("\n" if done >= total else ""))
            self.stream.flush()
        else:
            decile = int(10 * done / total) if total else 10
            if decile > self.last_decile:
                self.last_decile = decile
                self.stream.write(msg + "\n")
                self.stream.flush()
