"""Sweeps run as batches: the rows equal those of one run per point (bit for bit: the same
CSV text), a failing point is its own row, a killed batched sweep resumes to the rows of an
uninterrupted one, and the pool survives a parent that already runs OpenMP threads."""

import csv
import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest
import yaml

from entrain.scenarios import executors
from entrain.scenarios.grid import assignment, points
from entrain.scenarios.load import parse_scenario
from entrain.scenarios.sweep import run_sweep
from entrain.walkers import Walker, WalkerParams, run_batch

# single walkers that differ per lane in drive, push time and floor; a ramped schedule (its
# updates are input changes) and a push; low drives fall (a fall is a result, not an error)
SINGLE = {"name": "single", "kind": "sweep",
          "base": {"name": "b", "duration": 4.0, "walkers": [{"name": "a"}],
                   "terrain": {"type": "slope", "grade": 0.0},
                   "perturbations": [{"walker": "a", "body": "trunk", "force": [15.0, 0.0], "start": 2.0,
                                      "duration": 0.1}],
                   "schedule": [{"walker": "a", "time": 1.0, "ramp": 0.5, "set": {"pfh": 14.0}}],
                   "output": {"figures": False}},
          "vary": [{"path": "walkers.0.u0", "values": [4.0, 5.3, 5.6, 5.9, 6.2]},
                   {"path": "perturbations.0.start", "values": [2.0, 2.3]},
                   {"path": "terrain.grade", "values": [0.0, 0.01]}]}
# coupled pairs: the leg scale (walker fields) shares batches, the coupling strength (the
# coupling rules) does not
PAIRS = {"name": "pairs", "kind": "sweep",
         "base": {"name": "p", "duration": 6.0,
                  "walkers": [{"name": "a", "start": {"spread": 0.25}},
                              {"name": "b", "start": {"x": -0.4, "lead": "right", "spread": 0.25}}],
                  "coupling": {"start": 1.0, "pulse": {"amplitude": 1.5, "latency": 0.2, "duration": 0.05},
                               "tonic": {"kx": 6.0, "ramp": 2.0}},
                  "analysis": {"start": 3.0}, "output": {"figures": False}},
         "vary": [{"path": ["walkers.1.params.l1", "walkers.1.params.l2"], "scale": [0.5, 0.6],
                   "label": "leg_scale_b", "values": [1.0, 1.04, 1.08, 1.2]},
                  {"path": ["coupling.pulse.amplitude", "coupling.tonic.kx"], "scale": [1.5, 6.0],
                   "label": "coupling_strength", "values": [0.0, 1.0]}]}


def _parse(data):
    return parse_scenario(yaml.safe_dump(data))


def _rows(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def _tasks(doc):
    sw = _parse(doc)
    grid = points(sw)
    return [(i, sw.base, assignment(sw, grid[i])) for i in range(len(grid))]


@pytest.fixture(scope="module")
def alone(tmp_path_factory):
    """The rows of one run per point (batch=1: each point through simulate_scenario)."""
    out = tmp_path_factory.mktemp("alone")
    for doc in (SINGLE, PAIRS):
        run_sweep(_parse(doc), out / doc["name"], workers=2, batch=1)
    return out


@pytest.mark.parametrize("doc", [SINGLE, PAIRS], ids=["single", "pairs"])
def test_batched_rows_equal_one_run_per_point(tmp_path, alone, doc):
    run_sweep(_parse(doc), tmp_path, workers=2)
    text = (tmp_path / "rows.csv").read_text()
    assert text == (alone / doc["name"] / "rows.csv").read_text()
    rows = _rows(tmp_path / "rows.csv")
    statuses = {r.get("status") or r["a.status"] for r in rows}
    assert "ok" in statuses and "error" not in statuses
    if doc is SINGLE:
        assert "fell" in statuses and all(r["n_strides"] != "0" for r in rows if r["status"] == "ok")


def test_batches_are_batches_and_both_engine_paths_give_the_rows(monkeypatch):
    """In one process: the jobs really advance many points per call (run_batch lanes, or
    coupled systems together), on the one-thread path and on numba's threads, with the rows
    of each point run alone."""
    sizes = []
    real_batch, real_together = executors.run_batch, executors.run_together
    monkeypatch.setattr(executors, "run_batch", lambda ws, *a, **kw: (sizes.append(len(ws)), real_batch(ws, *a, **kw)))
    monkeypatch.setattr(executors, "run_together",
                        lambda ss, *a, **kw: (sizes.append(len(ss)), real_together(ss, *a, **kw)))
    for doc in (SINGLE, PAIRS):
        tasks = _tasks(doc)[:8]
        alone = [row for t in tasks for row in executors.run_job([t])]
        assert executors.run_job(tasks, threads=0) == executors.run_job(tasks, threads=1) == alone
    # SINGLE: 8 walkers in one batch (twice); PAIRS: its 8 points are 2 coupling strengths
    assert sizes == [8, 8, 4, 4, 4, 4]


def test_pack_groups_points_that_share_batches():
    tasks = _tasks(PAIRS)
    jobs = executors.pack(tasks, workers=2, batch=16)
    assert sorted(t[0] for job in jobs for t in job) == list(range(len(tasks)))
    for job in jobs:  # one coupling strength per job, at most 16 walkers
        assert len({t[2]["coupling.pulse.amplitude"] for t in job}) == 1 and 2 * len(job) <= 16
    single = _tasks(SINGLE)
    jobs = executors.pack(single, workers=2, batch=16)
    assert [len(j) for j in jobs] == [10, 10] and sorted(t[0] for j in jobs for t in j) == list(range(20))
    assert len(executors.pack(single[:3], workers=4, batch=16)) == 3  # every worker busy
    assert all(len(j) == 1 for j in executors.pack(single, workers=2, batch=1))
    long = {**SINGLE["base"], "duration": 4000.0}  # 400,000 samples a walker (100 per s): 2 per job
    assert [len(j) for j in executors.pack([(i, long, a) for i, _, a in single[:6]], workers=2)] == [2, 2, 2]
    recorded = [(*t, f"/tmp/{t[0]}.rrd") for t in single[:4]]  # a recording needs its run: alone
    assert all(len(j) == 1 for j in executors.pack(recorded, workers=2, batch=16))
    floor = {**SINGLE["base"], "floor": {"type": "platform",
                                         "motion": {"type": "sine", "amplitude": 0.01, "frequency": 1.8}}}
    assert all(len(j) == 1 for j in executors.pack([(i, floor, a) for i, _, a in single[:4]], workers=2))


def test_a_bad_point_in_a_batch_is_its_own_error_row():
    tasks = _tasks(SINGLE)[:6]
    bad = (tasks[2][0], tasks[2][1], {**tasks[2][2], "walkers.0.params.l1": -0.5})  # fails to build
    rows = dict(executors.run_points([*tasks[:2], bad, *tasks[3:]], workers=2))
    assert rows[2]["status"] == "error" and "l1" in rows[2]["error"] and "must be > 0" in rows[2]["error"]
    good = dict(executors.run_points(tasks, workers=2, batch=1))
    assert all(rows[i] == good[i] for i in good if i != 2)


def test_a_batch_that_raises_runs_its_points_alone(tmp_path, alone, monkeypatch):
    def broken(*a, **kw):  # the pool forks: the workers inherit the patch
        raise RuntimeError("the batch engine failed")

    monkeypatch.setattr(executors, "run_batch", broken)
    run_sweep(_parse(SINGLE), tmp_path, workers=2)
    assert (tmp_path / "rows.csv").read_text() == (alone / "single" / "rows.csv").read_text()


def test_progress_counts_every_row(tmp_path):
    seen = []
    run_sweep(_parse(SINGLE), tmp_path, workers=2, progress=lambda done, total: seen.append((done, total)))
    assert seen[0] == (0, 20) and seen[-1] == (20, 20) and [d for d, _ in seen] == list(range(21))


def test_sweeps_run_after_this_process_started_openmp_threads(tmp_path, alone):
    """OpenMP's threads do not survive a fork: once this process has used them, the pool's
    workers take the engine's one-thread path instead of dying."""
    run_batch([Walker(WalkerParams(u0=u)) for u in np.linspace(5.4, 6.0, 2 * 16 + 1)], 0.02, threads=True)
    assert executors.forked_threads(2) == 0
    run_sweep(_parse(SINGLE), tmp_path, workers=2)
    assert (tmp_path / "rows.csv").read_text() == (alone / "single" / "rows.csv").read_text()


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="process groups and /proc")
def test_a_killed_batched_sweep_resumes_to_the_uninterrupted_rows(tmp_path):
    n = 128  # eight batches of 16: killed after the first
    doc = {**SINGLE, "name": "long", "base": {**SINGLE["base"], "duration": 5.0},
           "vary": [{"path": "walkers.0.u0", "values": np.round(np.linspace(5.3, 6.3, n), 6).tolist()}]}
    path = tmp_path / "long.yaml"
    path.write_text(yaml.safe_dump(doc))
    out = tmp_path / "killed"
    cmd = [sys.executable, "-m", "entrain", "run", str(path), "--out", str(out), "--workers", "2"]
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)
    deadline = time.time() + 300
    while time.time() < deadline and proc.poll() is None:
        if (out / "rows.csv").exists() and len((out / "rows.csv").read_text().splitlines()) > 1:
            break  # the first batch's rows are in
        time.sleep(0.01)
    os.killpg(proc.pid, signal.SIGKILL)  # the command and its workers, with no chance to clean up
    proc.wait()
    kept = _rows(out / "rows.csv")
    assert 0 < len(kept) < n
    resumed = subprocess.run(cmd, capture_output=True, text=True, timeout=600)
    assert resumed.returncode == 0, resumed.stderr
    run_sweep(_parse(doc), tmp_path / "whole", workers=2)
    assert (out / "rows.csv").read_text() == (tmp_path / "whole" / "rows.csv").read_text()
    assert all(r in _rows(out / "rows.csv") for r in kept)  # nothing done was redone differently
