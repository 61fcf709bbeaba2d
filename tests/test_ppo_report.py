"""The PPO baselines' table (benchmarks/ppo_report.py) shows what the run files hold and nothing
else: a queued job without a file is listed as not run, a failed one as failed, and every
number of a row comes from its file. (The SB3 runs themselves are benchmarks, not tests.)"""

import importlib.util
import json
from pathlib import Path

BENCH = Path(__file__).resolve().parents[1] / "benchmarks"


def _module(name):
    spec = importlib.util.spec_from_file_location(f"bench_{name}", BENCH / f"{name}.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


RUN = {"task": "anti_phase", "path": "adapter", "seed": 1, "budget": 1000, "success": 0.375, "falls": 2,
       "return": -4.25, "terms": {"abreast": -3.5, "fall": -2.0}, "phase": 171.0, "train_wall_s": 12.0,
       "env_us_per_agent_step": 150.0, "policy_us_per_agent_step": 90.0, "update_us_per_agent_step": 230.0,
       "first_reset_s": 1.5,
       "curve": [[8192, -5.0]]}


def test_the_table_lists_unrun_and_failed_jobs_and_takes_every_number_from_the_files(tmp_path):
    report = _module("ppo_report")
    (tmp_path / "ppo").mkdir()
    (tmp_path / "ppo" / "anti_phase__adapter__seed1__1000.json").write_text(json.dumps(RUN))
    (tmp_path / "ppo" / "anti_phase__supersuit__seed0__1000.failed.json").write_text(
        json.dumps({"job": ["anti_phase", "supersuit", 0, 1000], "rc": 1}))
    queue = tmp_path / "queue.txt"
    queue.write_text("# a comment\nanti_phase adapter 1 1000\nanti_phase adapter 2 1000  # later\n"
                     "anti_phase adapter 3 1000\nanti_phase supersuit 0 1000\n")
    jobs = report.queued(queue)
    assert jobs == [("anti_phase", "adapter", 1, 1000), ("anti_phase", "adapter", 2, 1000),
                    ("anti_phase", "adapter", 3, 1000), ("anti_phase", "supersuit", 0, 1000)]
    refs = [{"task": "anti_phase", "row": "zero actions", "success": 0.0, "falls": 0, "return": -25.3,
             "terms": {"abreast": -20.1}, "phase": 60.0, "wall": 21.3}]
    text = report.table(refs, report.runs(tmp_path), jobs, report.failed(tmp_path))
    rows = [line for line in text.splitlines() if line.startswith("| `anti_phase`")]
    assert rows[0].startswith("| `anti_phase` | zero actions | 0% | 0 | -25.3 | abreast -20.1 | 60° |")
    assert rows[1] == ("| `anti_phase` | PPO, adapter (`sb3_vec_env`), 1,000 agent steps, seed 1 | 38% | 2 | -4.2 | "
                       "abreast -3.5, fall -2.0 | 171° | 12 s | 150 / 90 / 230 |")
    assert "seeds 2, 3 | not run |" in rows[2]
    assert "PPO, SuperSuit, 1,000 agent steps, seed 0 | failed" in rows[3]
    assert len(rows) == 4
    old = {k: v for k, v in RUN.items() if k != "first_reset_s"}  # a run whose env time held its first reset
    assert report.split(old) == "(first reset not timed apart)"
    for other in ("sync_no_builtin", "lock_to_floor"):  # no reference rows, no runs: said so
        assert f"| `{other}` | zero actions, built-in coupling | not run |" in text


def test_success_at_a_glance_is_the_mean_of_the_seeds_in_the_files():
    report = _module("ppo_report")
    runs = [dict(RUN, seed=s, success=v) for s, v in ((2, 0.5), (0, 1.0), (1, 0.0))]
    runs.append(dict(RUN, path="supersuit", seed=0, success=0.25))
    refs = [{"task": "anti_phase", "row": "zero actions", "success": 0.0},
            {"task": "anti_phase", "row": "built-in coupling", "success": 1.0}]
    lines = report.at_a_glance(refs, runs).splitlines()
    assert lines[0] == "| task | zero actions | built-in coupling | PPO adapter (`sb3_vec_env`), 0.001M | PPO SuperSuit, 0.001M |"
    row = next(line for line in lines if line.startswith("| `anti_phase`"))
    assert row == "| `anti_phase` | 0% | 100% | 50% (100%, 0%, 50%; 3 seeds) | 25% (25%; 1 seed) |"
    assert next(line for line in lines if line.startswith("| `lock_to_floor`")) == "| `lock_to_floor` | — | — | — | — |"


def test_the_queue_skips_jobs_with_a_result_or_a_failure(tmp_path, monkeypatch):
    queue = _module("ppo_queue")
    monkeypatch.setattr(queue, "jobs", lambda commit: [("a", "adapter", 0, 10), ("a", "adapter", 1, 10),
                                                       ("a", "supersuit", 0, 10)])
    assert queue.next_job("c", tmp_path) == ("a", "adapter", 0, 10)
    (tmp_path / "a__adapter__seed0__10.json").write_text("{}")
    (tmp_path / "a__adapter__seed1__10.failed.json").write_text("{}")
    assert queue.next_job("c", tmp_path) == ("a", "supersuit", 0, 10)
    (tmp_path / "a__supersuit__seed0__10.json").write_text("{}")
    assert queue.next_job("c", tmp_path) is None
    monkeypatch.syspath_prepend(str(BENCH))  # bench_ppo imports SB3 only inside its functions
    assert _module("bench_ppo").result_name("a", "adapter", 0, 10) == queue.name("a", "adapter", 0, 10) + ".json"
