"""Cohorts: a sweep axis whose members draw their values from declared distributions — the
populations human studies report (per-member rows, then the cohort's mean ± SD)."""

from __future__ import annotations

import csv

import pytest
import yaml

from entrain.scenarios.load import ScenarioError, parse_scenario
from entrain.scenarios.spec import Cohort
from entrain.scenarios.sweep import run_sweep

PAIR = {"name": "p", "duration": 4.0, "walkers": [{"name": "a"}, {"name": "b", "start": {"x": -0.4}}],
        "coupling": {"start": 1.0}, "analysis": {"start": 2.0, "variability": True}}
DRAW = {"walkers.1.params.l1": {"normal": [0.5, 0.01], "min": 0.45, "max": 0.55},
        "walkers.0.u0": {"uniform": [5.4, 5.6]},
        "walkers.0.params.noise_seed": "seed", "walkers.1.params.noise_seed": "seed"}


def _sweep(cohort=None, extra_axes=(), base=PAIR):
    return {"name": "c", "kind": "sweep", "base": base,
            "vary": [{"label": "pair", "cohort": cohort or {"size": 3, "seed": 7, "draw": DRAW}}, *extra_axes]}


def test_members_draw_their_values_by_seed_member_and_path_alone():
    c = Cohort(size=50, seed=7, draw=DRAW)
    members = [c.values(k) for k in range(50)]
    assert members == [Cohort(size=50, seed=7, draw=DRAW).values(k) for k in range(50)]  # reproducible
    l1 = [m["walkers.1.params.l1"] for m in members]
    assert all(0.45 <= v <= 0.55 for v in l1) and len(set(l1)) == 50
    assert 0.495 < sum(l1) / 50 < 0.505
    seeds = [m[p] for m in members for p in ("walkers.0.params.noise_seed", "walkers.1.params.noise_seed")]
    assert len(set(seeds)) == 100 and all(isinstance(s, int) and 0 <= s < 2 ** 53 for s in seeds)
    other = Cohort(size=50, seed=8, draw=DRAW).values(0)
    assert other["walkers.1.params.l1"] != members[0]["walkers.1.params.l1"]
    # a member's values do not depend on the other paths drawn
    alone = Cohort(size=50, seed=7, draw={"walkers.0.u0": DRAW["walkers.0.u0"]}).values(3)
    assert alone["walkers.0.u0"] == members[3]["walkers.0.u0"]


def test_the_same_member_has_the_same_values_whatever_the_other_axes(tmp_path):
    axis = {"path": "coupling.pulse.amplitude", "values": [0.0, 1.5]}
    sw = parse_scenario(yaml.safe_dump(_sweep(extra_axes=[axis])))
    from entrain.scenarios.grid import assignment, points
    grid = points(sw)
    by_member = {}
    for pt in grid:
        a = assignment(sw, pt)
        drawn = {k: v for k, v in a.items() if k in DRAW}
        by_member.setdefault(pt[0], []).append(drawn)
    assert all(v[0] == v[1] for v in by_member.values())


@pytest.mark.parametrize("cohort,where,words", [
    ({"size": 0, "draw": DRAW}, "vary[0].cohort.size", "greater than or equal to 1"),
    ({"size": 10 ** 6, "draw": DRAW}, "vary[0].cohort", "the limit of 10000 members (MAX_COHORT)"),
    ({"size": 2, "draw": {"walkers.0.u0": {"normal": [5.5, -1]}}}, "vary[0].cohort.draw", "sd must be >= 0"),
    ({"size": 2, "draw": {"walkers.0.u0": {"uniform": [6, 5]}}}, "vary[0].cohort.draw", "low 6.0 is above high 5.0"),
    ({"size": 2, "draw": {"walkers.0.u0": {"normal": [5.5, 0.1], "uniform": [5, 6]}}}, "vary[0].cohort.draw",
     "exactly one of normal, uniform or choice"),
    ({"size": 2, "draw": {"walkers.0.u0": "sead"}}, "vary[0].cohort.draw", ""),
    ({"size": 2, "draw": {"walkers.9.u0": {"uniform": [5, 6]}}}, "vary[0]", "walkers.9"),
    ({"size": 2, "draw": {"walkers.0.params.l1": {"normal": [0.5, 5.0]}}}, "", "l1"),  # a drawn value out of bounds
])
def test_bad_cohorts_are_refused_with_the_key(cohort, where, words):
    with pytest.raises(ScenarioError) as e:
        parse_scenario(yaml.safe_dump(_sweep(cohort)), "c.yaml")
    text = str(e.value)
    assert where in text and words in text, text


def test_a_cohort_axis_takes_no_path_or_values():
    bad = _sweep()
    bad["vary"][0]["values"] = [1, 2]
    with pytest.raises(ScenarioError, match="a cohort axis draws its values: give no values"):
        parse_scenario(yaml.safe_dump(bad), "c.yaml")


def test_a_cohort_sweep_writes_a_row_per_member_with_the_human_measures(tmp_path):
    sw = parse_scenario(yaml.safe_dump(_sweep({"size": 2, "seed": 1, "draw": DRAW})))
    summary = run_sweep(sw, tmp_path / "out")
    assert summary.complete and summary.n_rows == 2
    with open(tmp_path / "out" / "rows.csv") as f:
        rows = list(csv.DictReader(f))
    assert [r["pair"] for r in rows] == ["0", "1"]
    for col in ("a.stride_time_cv", "b.dfa_alpha", "sync.percent_synchronized", "sync.mean_bout_steps",
                "sync.in_phase_share"):
        assert col in rows[0]
    assert summary.cohort["n_members"] == 2
    assert set(summary.cohort["mean"]) >= {"sync.percent_synchronized", "a.speed"}


def test_a_cohort_cannot_be_continued_and_a_bad_draw_is_placed_at_the_draw():
    cont = {"name": "c", "kind": "sweep", "mode": "continuation", "base": {"name": "b", "duration": 2.0,
            "walkers": [{"name": "a"}]}, "vary": [{"cohort": {"size": 3, "draw": {"walkers.0.u0": {"uniform": [5.4, 5.6]}}}}]}
    with pytest.raises(ScenarioError, match=r"vary\[0\]\.cohort: a continuation holds one system"):
        parse_scenario(yaml.safe_dump(cont), "c.yaml")
    bad = _sweep({"size": 2, "draw": {"walkers.0.params.noise_seed": {"uniform": [0, 5]}}})
    with pytest.raises(ScenarioError, match=r"vary\[0\]\.cohort\.draw: at grid point 0 .*noise_seed: must be an integer"):
        parse_scenario(yaml.safe_dump(bad), "c.yaml")
