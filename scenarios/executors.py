"""Executors: run sweep points and yield their rows as they finish.

``run_points(tasks, ...)`` takes (index, base scenario data, assignment[, recording path])
tuples and yields (index, row) as the runs finish, on local processes or on Dask; the sweep
does not care which. A point that raises becomes a row with status ``error`` and its message,
so one bad point never ends the sweep. Pool workers ignore Ctrl-C (the parent handles it and
stops them) and die with their parent (Linux: PR_SET_PDEATHSIG).

Points are packed into **batches** (``pack``): a job of up to ``BATCH_WALKERS`` walkers whose
points are built one by one (a point that cannot be built is its error row), advanced together
by the batch engine (``walkers.run_batch`` for single walkers, ``coupling.system.run_together``
for coupled systems with the same coupling rules and input changes) and summarised one by one.
Lanes of a batch equal runs alone to the last bit, so the rows are those of one run per point.
Points whose cost is not the run, or that need their run's objects (a moving floor, a Rerun
recording, ``analysis.dynamics``), run one at a time as before.
"""

from __future__ import annotations

import json
import math
import os
import signal
from pathlib import Path
import sys
from typing import Iterable, Iterator

from entrain.coupling.system import run_together
from entrain.walkers import run_batch
from entrain.walkers.inputs import breakpoints
from entrain.walkers.layout import LANES

from .build import build_system
from .grid import point_scenario
from .results import error_row, result_columns, result_row
from .run import simulate_scenario, summarise
from .spec import Scenario

# walkers per batch job and thread: two blocks of LANES. One block gives the vector units'
# whole speed-up for single walkers (1.1 ms of CPU per walker-sim-second on one thread for
# jobs of 16, 32, 64 or 128 walkers alike); coupled systems gain from more per call
# (entrainment_map: jobs of 5 pairs took 1.17x the CPU of jobs of 10, one pair at a time 1.6x).
# A larger job delays its rows and loses more when a sweep is killed.
BATCH_WALKERS = 2 * LANES
# recorded samples a job may hold (59 floats each, ~0.5 GB): long runs share smaller batches
# (a 10 s walk at the default 100 samples/s is 1,000; a run alone may record up to 1e7)
MAX_JOB_SAMPLES = 1_000_000
# assignment paths (first part) whose values decide whether two points can share a batch:
# their run's length and sampling, and, for coupled systems, the coupling rules and the
# times at which inputs change (kernel calls end there for the whole batch)
# local worker processes a sweep may start (--workers is refused above it; each process costs
# ~100 MB and a fork), and never more than the sweep has jobs
MAX_WORKERS = 256
_SHARED = ("duration", "dt", "integration", "output")
_SHARED_COUPLED = _SHARED + ("coupling", "perturbations", "schedule")


def _failed(base: dict, e: Exception) -> dict:
    return error_row(result_columns(Scenario.model_validate(base)), f"{type(e).__name__}: {e}")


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
        return _failed(base, e)


def batchable(scn: Scenario) -> bool:
    """Whether a point's run can share a batch: not with a moving floor (its own engine) or
    ``analysis.dynamics`` (its cost is the Floquet analysis after the run, one walker at a time)."""
    return scn.floor is None and not scn.analysis.dynamics


def _group_key(scn: Scenario, walkers) -> tuple:
    """Points with the same key advance as one batch (``run_job``)."""
    w = walkers[0]
    same = (scn.duration, w.dt, w.method, w.locate_events, w.record_every)
    if scn.coupling is None and len(walkers) == 1:
        return ("walkers",) + same  # run_batch: each lane with its own terrain, inputs and cuts
    # run_together: one clock, kernel calls end at every input change of any of its walkers
    cuts = sorted({round(t / w.dt) for v in walkers for t in breakpoints(v.pushes, v.schedule)})
    rules = None if scn.coupling is None else json.dumps(
        scn.coupling.model_dump(mode="json", exclude={"edges", "topology", "leader"}), sort_keys=True)
    return ("systems",) + same + (tuple(cuts), rules)


def run_job(job: list, threads: int = 0) -> list[tuple[int, dict]]:
    """(index, row) of each task of a job, run as batches (a job of one task: ``run_point``).
    ``threads``: run the batch engine on that many of numba's threads (0: its one-thread path;
    see ``forked_threads``)."""
    if threads:
        import numba

        numba.set_num_threads(min(threads, numba.config.NUMBA_NUM_THREADS))
    if len(job) == 1:
        index, *task = job[0]
        return [(index, run_point(*task))]
    rows, groups = {}, {}
    for index, base, assignment, *record in job:
        try:
            scn = point_scenario(base, assignment)
            if record or not batchable(scn):
                rows[index] = run_point(base, assignment, *record)
                continue
            system = build_system(scn)
            walkers = system.walkers
        except Exception as e:  # this point's error row; the others go on
            rows[index] = _failed(base, e)
            continue
        groups.setdefault(_group_key(scn, walkers), []).append((index, base, assignment, scn, walkers, system))
    for key, group in groups.items():
        try:
            if key[0] == "walkers":
                run_batch([w for *_, walkers, _ in group for w in walkers], key[1], threads=threads > 0)
            else:
                run_together([system for *_, system in group], key[1])
        except Exception:  # not the batch's to decide which point failed: each alone
            for index, base, assignment, *_ in group:
                rows[index] = run_point(base, assignment)
            continue
        for index, base, _, scn, walkers, system in group:
            try:
                rows[index] = result_row(scn, summarise(scn, walkers, system))
            except Exception as e:
                rows[index] = _failed(base, e)
    return [(index, rows[index]) for index, *_ in job]


def pack(tasks: list, workers: int, batch: int = BATCH_WALKERS) -> list[list]:
    """The tasks as jobs of at most ``batch`` walkers, points that can share a batch together
    (grouped by the values of the fields that decide it, in grid order), and at least
    ``workers`` jobs where there are that many points. Tasks with a recording, and points of a
    base that cannot be batched, are jobs of one."""
    bases, groups, jobs = {}, {}, []
    for task in tasks:
        base, assignment = task[1], task[2]
        if id(base) not in bases:
            try:
                scn = Scenario.model_validate(base)
                bases[id(base)] = scn if batchable(scn) else None
            except Exception:
                bases[id(base)] = None  # its points say why, one by one
        scn = bases[id(base)]
        if len(task) > 3 or scn is None or batch <= 1:
            jobs.append([task])
            continue
        single = scn.coupling is None and len(scn.walkers) == 1
        shared = _SHARED if single else _SHARED_COUPLED
        key = (id(base), json.dumps({p: v for p, v in assignment.items() if p.split(".")[0] in shared},
                                    sort_keys=True, default=repr))
        if key not in groups:  # the points of a group have the same duration and sampling
            try:
                samples = len(scn.walkers) * float(assignment.get("duration", scn.duration)) \
                    * float(assignment.get("output.log_rate", scn.output.log_rate))
                per_job = max(1, min(batch // len(scn.walkers), int(MAX_JOB_SAMPLES // max(samples, 1.0))))
            except (TypeError, ValueError):
                per_job = 1  # a value the point itself will refuse
            groups[key] = (per_job, [])
        groups[key][1].append(task)
    for per_job, group in groups.values():
        n = math.ceil(len(group) / per_job)
        jobs += [group[k * len(group) // n:(k + 1) * len(group) // n] for k in range(n)]
    while len(jobs) < workers and max(map(len, jobs)) > 1:  # every worker busy
        big = max(range(len(jobs)), key=lambda k: len(jobs[k]))
        job = jobs.pop(big)
        jobs[big:big] = [job[:len(job) // 2], job[len(job) // 2:]]
    return jobs


def forked_threads(workers: int) -> int:
    """numba threads for each of ``workers`` forked pool workers: the cores numba may use
    (NUMBA_NUM_THREADS, default all) shared out, at least one; 0 (the engine's one-thread path)
    when this process has already started OpenMP's threads, which do not survive a fork
    ("fork() called from a process already using GNU OpenMP": the worker would die)."""
    import numba

    try:
        if numba.threading_layer() == "omp":
            return 0
    except ValueError:  # no thread pool started in this process
        pass
    return max(1, numba.config.NUMBA_NUM_THREADS // workers)


def _worker_init():
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)  # not the command line's handler (forked with it)
    if sys.platform.startswith("linux"):
        try:
            import ctypes

            ctypes.CDLL("libc.so.6", use_errno=True).prctl(1, signal.SIGKILL)  # PR_SET_PDEATHSIG
        except OSError:
            pass


def _local(jobs, workers, threads) -> Iterator[tuple[int, dict]]:
    from concurrent.futures import ProcessPoolExecutor, as_completed

    pool = ProcessPoolExecutor(max_workers=workers, initializer=_worker_init)
    finished = False
    try:
        futures = [pool.submit(run_job, job, threads) for job in jobs]
        for fut in as_completed(futures):
            yield from fut.result()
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


def _dask(jobs, address, workers) -> Iterator[tuple[int, dict]]:
    from distributed import Client, LocalCluster, as_completed

    cluster = None
    if address is None:
        cluster = LocalCluster(n_workers=workers or os.cpu_count(), threads_per_worker=1, processes=True,
                               dashboard_address=None)
        client = Client(cluster)
    else:
        client = Client(address)
    try:
        futures = [client.submit(run_job, job, 1, pure=False) for job in jobs]  # a worker process a thread
        for fut in as_completed(futures):
            yield from fut.result()
    finally:
        client.close()
        if cluster is not None:
            cluster.close()


def run_points(tasks: Iterable[tuple[int, dict, dict]], *, workers: int | None = None, dask: bool = False,
               address: str | None = None, batch: int | None = None) -> Iterator[tuple[int, dict]]:
    """(index, row) for each (index, base, assignment[, recording path]) task, as the runs
    finish. ``workers``: local processes (default: one per core), each running its batches on
    its share of numba's threads (``forked_threads``); on Dask, one thread per worker process.
    ``batch``: walkers per batch job (default BATCH_WALKERS per thread; 1: one run per point)."""
    tasks = list(tasks)
    if not tasks:
        return iter(())
    workers = min(workers or os.cpu_count() or 1, MAX_WORKERS, len(tasks))
    threads = 1 if dask or address else forked_threads(workers)
    jobs = pack(tasks, workers, batch or BATCH_WALKERS * max(1, threads))
    workers = min(workers, len(jobs))  # no process without a job (--workers 4096 for 2 points: 2)
    if dask or address:
        return _dask(jobs, address, workers)
    return _local(jobs, workers, threads)
