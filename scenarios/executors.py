"""Executors: run sweep points and yield their rows as they finish.

``run_points(tasks, ...)`` takes (index, base scenario data, assignment) tuples and yields
(index, row) in completion order, on a pool of local processes or on Dask; the sweep does
not care which. A point that raises becomes a row with status ``error`` and its message, so
one bad point never ends the sweep. Pool workers ignore Ctrl-C (the parent handles it and
stops them) and die with their parent (Linux: PR_SET_PDEATHSIG).
"""

from __future__ import annotations

import os
import signal
from pathlib import Path
import sys
from typing import Iterable, Iterator

from .grid import point_scenario
from .results import error_row, result_columns, result_row
from .run import simulate_scenario
from .spec import Scenario


def run_point(base: dict, assignment: dict, record_to: str | None = None) -> dict:
    """Run one grid point (in a worker process) and return its result columns; any failure
    is the row's status ``error`` with the message. ``record_to``: write the point's Rerun
    recording there (.rrd)."""
    try:
        scn = point_scenario(base, assignment)
        summary, runs, system = simulate_scenario(scn)
        if record_to is not None:
            from .outputs import RerunRecording, Run, open_recording

            path = Path(record_to)
            run = Run(scn, summary, runs, system, system.walkers[0].terrain, open_recording(scn, path))
            RerunRecording().write(run, path.parent)
        return result_row(scn, summary)
    except Exception as e:  # a point that cannot run is a result, not the end of the sweep
        return error_row(result_columns(Scenario.model_validate(base)), f"{type(e).__name__}: {e}")


def _worker_init():
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)  # not the command line's handler (forked with it)
    if sys.platform.startswith("linux"):
        try:
            import ctypes

            ctypes.CDLL("libc.so.6", use_errno=True).prctl(1, signal.SIGKILL)  # PR_SET_PDEATHSIG
        except OSError:
            pass


def _local(tasks, workers) -> Iterator[tuple[int, dict]]:
    from concurrent.futures import ProcessPoolExecutor, as_completed

    pool = ProcessPoolExecutor(max_workers=workers, initializer=_worker_init)
    finished = False
    try:
        futures = {pool.submit(run_point, *task[1:]): task[0] for task in tasks}
        for fut in as_completed(futures):
            yield futures[fut], fut.result()
        finished = True
    finally:  # also on Ctrl-C or when the consumer stops early: no worker outlives the sweep
        if finished:
            pool.shutdown(wait=True)
            return
        procs = list(getattr(pool, "_processes", {}).values())
        pool.shutdown(wait=False, cancel_futures=True)
        for p in procs:
            if p.is_alive():
                p.terminate()
        for p in procs:
            p.join(timeout=5)


def _dask(tasks, address, workers) -> Iterator[tuple[int, dict]]:
    from distributed import Client, LocalCluster, as_completed

    cluster = None
    if address is None:
        cluster = LocalCluster(n_workers=workers or os.cpu_count(), threads_per_worker=1, processes=True,
                               dashboard_address=None)
        client = Client(cluster)
    else:
        client = Client(address)
    try:
        futures = {client.submit(run_point, *task[1:], pure=False): task[0] for task in tasks}
        for fut in as_completed(list(futures)):
            yield futures[fut], fut.result()
    finally:
        client.close()
        if cluster is not None:
            cluster.close()


def run_points(tasks: Iterable[tuple[int, dict, dict]], *, workers: int | None = None, dask: bool = False,
               address: str | None = None) -> Iterator[tuple[int, dict]]:
    """(index, row) for each (index, base, assignment[, recording path]) task, as the runs finish."""
    tasks = list(tasks)
    if not tasks:
        return iter(())
    if dask or address:
        return _dask(tasks, address, workers)
    return _local(tasks, workers)
