"""What the tests that start processes read of them (the process table in /proc, Linux), and
how they start one that is to be interrupted."""

from __future__ import annotations

import signal
from pathlib import Path


def interruptible() -> None:
    """``preexec_fn`` of a command the test interrupts (SIGINT): Ctrl-C restored to its default in
    the child, so that Python turns it into KeyboardInterrupt. A command started in the background
    by a non-interactive shell inherits SIGINT ignored (so did this suite when CI's script was
    started with ``&``), and a Ctrl-C test would then see the command run on to its end."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def processes():
    """(pid, state, parent pid, process group) of every process, from /proc/<pid>/stat."""
    for stat in Path("/proc").glob("[0-9]*/stat"):
        try:
            fields = stat.read_text().rsplit(")", 1)[1].split()
        except OSError:  # it ended meanwhile
            continue
        yield int(stat.parent.name), fields[0], int(fields[1]), int(fields[2])


def children(pid: int) -> list[int]:
    return [p for p, _, parent, _ in processes() if parent == pid]


def live_members(pgid: int) -> list[int]:
    """The processes of a group that are not zombies."""
    return [p for p, state, _, group in processes() if group == pgid and state != "Z"]
