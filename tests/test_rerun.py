"""Rerun recordings read back with rerun's own reader: one recording id per run, every
walker's signals and each pair's Δx and phase present and consistent, heights up-positive,
and a default blueprint whose every view shows data that exists (no dead pattern)."""

import numpy as np
import pytest
import rerun.blueprint as rrb
import rerun.chunk as rc
import yaml

from entrain.recording import rerun as rec_rerun
from entrain.scenarios.run import run_scenario
from entrain.scenarios.load import parse_scenario

COUPLED = {"name": "c", "duration": 4.0, "output": {"log_rate": 50, "figures": False},
           "walkers": [{"name": "a"}, {"name": "b", "params": {"l1": 0.52, "l2": 0.624}, "start": {"x": -0.4}}],
           "coupling": {"start": 1.0}}


def _read(path):
    """{entity path: [record batch, ...]} of a recording, static and temporal rows apart."""
    temporal, static = {}, {}
    for chunk in rc.RrdReader(str(path)).stream():
        (static if chunk.is_static else temporal).setdefault(chunk.entity_path, []).append(chunk.to_record_batch())
    return temporal, static


def _column(batches, name):
    """A component column of an entity's temporal rows, as (times in s, values), time-sorted."""
    t = np.concatenate([b.column("sim_time").cast("int64").to_numpy() for b in batches]) * 1e-9
    v = [row for b in batches for row in b.column(name).to_pylist()]
    order = np.argsort(t, kind="stable")
    return t[order], [v[i] for i in order]


@pytest.fixture(scope="module")
def coupled_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("coupled")
    scn = parse_scenario(yaml.safe_dump(COUPLED))
    summary = run_scenario(scn, out / "1", log=lambda m: None)
    run_scenario(scn, out / "2", log=lambda m: None)
    return out, summary


def test_each_run_is_its_own_recording_of_one_application(coupled_run):
    out, summary = coupled_run
    entries = [rc.RrdReader(str(out / d / "c.rrd")).recordings() for d in ("1", "2")]
    assert all(len(e) == 1 for e in entries)
    ids = {e[0].recording_id for e in entries}
    assert len(ids) == 2  # opened together they stay two recordings
    assert {e[0].application_id for e in entries} == {rec_rerun.APPLICATION_ID}
    assert summary["files"]["rerun"] == "c.rrd"


def test_every_walker_signal_and_the_pair_series_are_present(coupled_run):
    out, _ = coupled_run
    temporal, static = _read(out / "1" / "c.rrd")
    for w in ("a", "b"):
        for sig in ("joint_angles", "neural_output", "torques", "ground_forces", "u0", "stride_period"):
            assert f"/signals/{w}/{sig}" in temporal, (w, sig)
        for part in ("trunk", "right_leg", "left_leg", "contacts"):
            assert f"/world/{w}/{part}" in temporal
        _, text = _column(temporal[f"/events/{w}"], "TextLog:text")
        assert all(line[0].startswith(f"{w}: ") for line in text)  # events name their walker
    names = static["/signals/a/neural_output"][0].column("SeriesLines:names").to_pylist()[0]
    assert names[:2] == ["R hip flexor y1", "R hip extensor y2"] and names[-1] == "L ankle extensor y12"
    torque_names = static["/signals/b/torques"][0].column("SeriesLines:names").to_pylist()[0]
    assert all("N·m" in n for n in torque_names)
    t_dx, dx = _column(temporal["/pairs/a/b/dx"], "Scalars:scalars")
    t_ph, phase = _column(temporal["/pairs/a/b/relative_phase"], "Scalars:scalars")
    assert len(t_dx) == 4.0 * 50 and len(t_ph) >= 3  # every 20 ms sample; a phase per stride
    assert all(-180.0 < p[0] <= 180.0 for p in phase)
    # Δx is what it says: b's hip x minus a's, sample by sample
    _, hip_a = _column(temporal["/world/a/trunk"], "Points2D:positions")
    _, hip_b = _column(temporal["/world/b/trunk"], "Points2D:positions")
    np.testing.assert_allclose([d[0] for d in dx], [pb[0][0] - pa[0][0] for pa, pb in zip(hip_a, hip_b)],
                               atol=1e-5)
    scenario, summary = (static[d][0].column("TextDocument:text").to_pylist()[0][0] for d in ("/docs/scenario",
                                                                                             "/docs/summary"))
    assert "coupling:" in scenario and "start: 1.0" in scenario  # the resolved scenario, as YAML
    assert "| a |" in summary and "| a~b |" in summary  # summary.json's figures as tables


def test_heights_are_up_positive(coupled_run):
    out, _ = coupled_run
    temporal, static = _read(out / "1" / "c.rrd")
    for w in ("a", "b"):
        _, hip = _column(temporal[f"/world/{w}/trunk"], "Points2D:positions")
        heights = np.array([p[0][1] for p in hip])
        assert heights.min() > 0.6 and heights.max() < 1.2  # a hip, up-positive, in metres
        _, ankles = _column(temporal[f"/world/{w}/contacts"], "Points2D:positions")
        # a foot in stance sinks into the soft floor (kg: body weight / 10 kN/m ~ 8 cm), never further
        assert -0.1 < min(p[1] for row in ankles for p in row) < 0.0
        floor = static[f"/world/{w}/floor"][-1].column("LineStrips2D:strips").to_pylist()[0][0]
        assert max(abs(p[1]) for p in floor) < 1e-12  # the flat floor at height 0


def _views(container):
    for item in container.contents:
        if isinstance(item, rrb.Container):
            yield from _views(item)
        else:
            yield item


@pytest.mark.parametrize("n", [1, 2, 4])
def test_every_view_of_the_blueprint_shows_logged_entities(tmp_path, n):
    """Every view's contents match entities the recording has (the old `/signals/*/u0`
    matched nothing); one grid per walker, a synchrony tab from two walkers on."""
    names = [f"w{i}" for i in range(n)]
    scn = parse_scenario(yaml.safe_dump({
        "name": "v", "duration": 2.0, "output": {"log_rate": 50, "figures": False},
        "walkers": [{"name": w, "start": {"x": -0.4 * i}} for i, w in enumerate(names)],
        **({"coupling": {"start": 1.0}} if n > 1 else {})}))
    run_scenario(scn, tmp_path, log=lambda m: None)
    temporal, static = _read(tmp_path / "v.rrd")
    entities = set(temporal) | set(static)
    bp = rec_rerun.blueprint(names, coupled=n > 1, duration=2.0)
    views = list(_views(bp.root_container))
    for v in views:
        exprs = [v.contents] if isinstance(v.contents, str) else list(v.contents)
        for e in exprs:
            e = e.replace("$origin", str(v.origin))
            assert "*" not in e.rstrip("*").rstrip("/"), e  # only a trailing /** is a pattern
            if e.endswith("/**"):
                base = e[:-3]
                assert any(x == base or x.startswith(base + "/") for x in entities), (v.name, e)
            else:
                assert e in entities, (v.name, e)
    titles = [str(v.name) for v in views]
    for w in names:
        assert sum(t.startswith(f"{w}: ") for t in titles) == 6  # angles, neural, torques, forces, u0, period
    assert any("relative phase" in t for t in titles) == (n > 1)


def test_walker_colours_are_distinct_and_readable_on_both_themes():
    def luminance(c):
        r, g, b = (x / 255 for x in c)
        return 0.2126 * r + 0.7152 * g + 0.0722 * b

    colors = [rec_rerun.walker_color(i) for i in range(4)]
    assert len(set(colors)) == 4
    for c in colors:  # mid-luminance: neither lost on white nor on the dark theme's near-black
        assert 0.15 < luminance(c) < 0.6, c


def test_a_sweep_records_each_point_when_its_base_asks(tmp_path):
    from entrain.scenarios.sweep import run_sweep

    base = {"name": "p", "duration": 1.5, "walkers": [{"name": "a"}],
            "output": {"rerun": True, "figures": False, "log_rate": 50}}
    sw = parse_scenario(yaml.safe_dump({"name": "s", "kind": "sweep", "base": base,
                                        "vary": [{"path": "walkers.0.u0", "values": [5.4, 5.6]}]}))
    summary = run_sweep(sw, tmp_path / "s", workers=1)
    assert summary["complete"]
    files = sorted(p.name for p in (tmp_path / "s" / "recordings").iterdir())
    assert files == ["0000_walkers.0.u0=5.4.rrd", "0001_walkers.0.u0=5.6.rrd"]
    ids = {rc.RrdReader(str(tmp_path / "s" / "recordings" / f)).recordings()[0].recording_id for f in files}
    assert len(ids) == 2
    quiet = parse_scenario(yaml.safe_dump({"name": "q", "kind": "sweep", "base": {**base, "output": {"figures": False}},
                                           "vary": [{"path": "walkers.0.u0", "values": [5.5]}]}))
    run_sweep(quiet, tmp_path / "q", workers=1)
    assert not (tmp_path / "q" / "recordings").exists()  # a sweep records nothing unless asked


def test_live_viewing_streams_and_still_writes_the_file(tmp_path):
    """--web: a web viewer's gRPC server on 127.0.0.1 receives the run while the .rrd is
    written; --connect to nothing is refused up front (exit 2), not a failed run."""
    import socket

    from entrain.recording.rerun import LiveViewers
    from entrain.scenarios.cli import main

    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    live = LiveViewers(web_port=port)
    try:
        assert live.serving and live.web_url.startswith(f"http://127.0.0.1:{port}/?url=rerun%2Bhttp")
        scn = parse_scenario(yaml.safe_dump({**COUPLED, "duration": 2.0}))
        run_scenario(scn, tmp_path / "live", log=lambda m: None, sinks=live.sinks)
    finally:
        live.close()
    assert not live.serving
    temporal, _ = _read(tmp_path / "live" / "c.rrd")
    assert "/pairs/a/b/dx" in temporal and "/signals/b/torques" in temporal
    (tmp_path / "x.yaml").write_text(yaml.safe_dump({**COUPLED, "name": "x"}))
    assert main(["run", str(tmp_path / "x.yaml"), "--out", str(tmp_path / "x"), "--connect", "127.0.0.1:1"]) == 2
    assert main(["run", str(tmp_path / "x.yaml"), "--out", str(tmp_path / "x"), "--connect", "no-port"]) == 2
    assert not (tmp_path / "x").exists()  # refused before anything ran


def test_a_walker_blowing_up_with_rerun_on_is_a_result_and_every_output_is_written(tmp_path):
    """A ground 10,000x stiffer at dt 1 ms blows the walker up within a few steps: its last
    samples are finite but ~1e50 m (they once made the floor line a 1e51-point array). The run
    ends with the walker's status and reason, and the recording and figures are all written."""
    scn = parse_scenario("name: blowup\nduration: 1.0\ndt: 0.001\n"
                         "walkers: [{name: a, params: {kg: 1.0e7, bg: 1.0e5}}]\n")
    summary = run_scenario(scn, tmp_path / "out", log=lambda m: None)
    a = summary["walkers"]["a"]
    assert a["status"] in ("fell", "diverged") and a["reason"] and a["fall_time"] < 0.1
    assert (tmp_path / "out" / "blowup.rrd").stat().st_size > 0
    assert {"blowup.rrd", "sticks.png", "summary.json"} <= {p.name for p in (tmp_path / "out").iterdir()}
