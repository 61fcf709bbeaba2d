"""Rerun recordings read back with rerun's own reader: one recording id per run, every
walker's signals and each pair's Δx and phase present and consistent, heights up-positive,
a default blueprint whose every view shows data that exists (no dead pattern), legends that
hold every series beside the data, colours that never repeat inside a plot and match the
figures', and a moving floor in the walkers' recording."""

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
    assert summary.files["rerun"] == "c.rrd"


def test_every_walker_signal_and_the_pair_series_are_present(coupled_run):
    out, _ = coupled_run
    temporal, static = _read(out / "1" / "c.rrd")
    for w in ("a", "b"):
        for sig in ("joint_angles", "neural_output/hip", "neural_output/knee", "neural_output/ankle", "torques",
                    "ground_forces", "u0", "stride_period"):
            assert f"/signals/{w}/{sig}" in temporal, (w, sig)
        for part in ("trunk", "right_leg", "left_leg", "contacts"):
            assert f"/world/{w}/{part}" in temporal
        _, text = _column(temporal[f"/events/{w}"], "TextLog:text")
        assert all(line[0].startswith(f"{w}: ") for line in text)  # events name their walker
    names = [n for j in ("hip", "knee", "ankle")
             for n in static[f"/signals/a/neural_output/{j}"][0].column("SeriesLines:names").to_pylist()[0]]
    assert names[:2] == ["R hip flexor y1", "R hip extensor y2"] and names[-1] == "L ankle extensor y12"
    assert len(set(names)) == 12 and all(n.endswith(f"y{k + 1}") for k, n in enumerate(names))
    torque_names = static["/signals/b/torques"][0].column("SeriesLines:names").to_pylist()[0]
    assert [n.split()[-1] for n in torque_names] == [f"Tr{k}" for k in range(1, 7)]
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
        if w == "a":  # the default build walking (second half): a hip at 1.00-1.05 m (docs/rerun.md)
            late = np.percentile(heights[len(heights) // 2:], [1, 99])
            assert 0.99 < late[0] < 1.01 and 1.04 < late[1] < 1.06, late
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
        # angles, 3 x neurons, torques, forces, u0, (coupling inputs,) stride period
        assert sum(t.startswith(f"{w}: ") for t in titles) == 8 + (n > 1)
    assert any("relative phase" in t for t in titles) == (n > 1)


def test_walker_colours_are_distinct_and_readable_on_both_themes():
    def luminance(c):
        r, g, b = (x / 255 for x in c)
        return 0.2126 * r + 0.7152 * g + 0.0722 * b

    colors = [rec_rerun.walker_color(i) for i in range(16)]
    assert len(set(colors)) == 16
    for c in colors:  # mid-luminance: neither lost on white nor on the dark theme's near-black
        assert 0.15 < luminance(c) < 0.6, c


def test_a_sweep_records_each_point_when_its_base_asks(tmp_path):
    from entrain.scenarios.sweep import run_sweep

    base = {"name": "p", "duration": 1.5, "walkers": [{"name": "a"}],
            "output": {"rerun": True, "figures": False, "log_rate": 50}}
    sw = parse_scenario(yaml.safe_dump({"name": "s", "kind": "sweep", "base": base,
                                        "vary": [{"path": "walkers.0.u0", "values": [5.4, 5.6]}]}))
    summary = run_sweep(sw, tmp_path / "s", workers=1)
    assert summary.complete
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
    a = summary.walkers["a"]
    assert a.status in ("fell", "diverged") and a.reason and a.fall_time < 0.1
    assert (tmp_path / "out" / "blowup.rrd").stat().st_size > 0
    assert {"blowup.rrd", "sticks.png", "summary.json"} <= {p.name for p in (tmp_path / "out").iterdir()}


# --- the layout: legible for 1 to 16 walkers ---------------------------------------------------
def _prop(view, archetype, field):
    """A blueprint property of a view as plain Python (None when not set)."""
    arch = view.properties.get(archetype)
    batch = getattr(arch, field, None) if arch is not None else None
    return None if batch is None else batch.as_arrow_array().to_pylist()


def _tabs(bp):
    return {str(t.name): t for t in bp.root_container.contents[1].contents}


def _series_count(path, coupled=True):
    """How many series an entity of the layout draws (from the names logged for it)."""
    from entrain.recording import palette

    if path.endswith("/joint_angles") or path.endswith("/torques"):
        return 6
    if "/neural_output/" in path or path.endswith("/ground_forces"):
        return 4
    if path.endswith("/u0") or path.startswith("/signals/coupling/"):
        return 2
    assert not path.endswith("**") or path.startswith("/signals/coupling/"), path
    return 1


# pixels in Rerun's web viewer at 1600x1000 (measured on the screenshots of docs/rerun.md):
# the area below the top bar and above the collapsed time panel, a tab bar, a view's title
# bar, a legend's row and what a plot's axes and the legend's frame take of its height
SCREEN_HEIGHT, TAB_BAR, TITLE_BAR, LEGEND_ROW, PLOT_MARGIN = 940, 25, 25, 23, 60


def _view_heights(item, height, out):
    """[(view, its plot's height in px)] of a layout's views, splitting ``height`` as the
    containers do (Vertical by its row shares, Grid by rows, Tabs below their bar)."""
    kind = getattr(getattr(item, "kind", None), "name", None)  # a container's ContainerKind
    if kind is None:
        out.append((item, height - TITLE_BAR))
        return out
    items = list(item.contents)
    if kind == "Vertical":
        shares = list(item.row_shares or [1.0] * len(items))
        for it, share in zip(items, shares):
            _view_heights(it, height * share / sum(shares), out)
    elif kind == "Grid":
        rows = -(-len(items) // (item.grid_columns or 1))
        for it in items:
            _view_heights(it, height / rows, out)
    else:  # Horizontal: the full height; Tabs: below the tab bar
        for it in items:
            _view_heights(it, height - (TAB_BAR if kind == "Tabs" else 0), out)
    return out


@pytest.mark.parametrize("n, coupled", [(1, False), (2, True), (4, True), (6, False), (8, True), (16, True)])
def test_every_series_is_in_a_legend_that_fits_beside_the_data(n, coupled):
    """No legend drops series: every time-series view shows its legend, and the legend's rows
    fit the plot's height at 1600x1000 (the old layout showed 2 of 3 Δx pairs, 3 of 6
    walkers, 5 of 12 neurons; a walker tab of five rows showed 4 of 6 angles); the legend
    is in the right-hand corner, past the data: the whole-run plots extend 30% past the
    run's end, the windowed ones AHEAD s past the time cursor. 16 walkers get their 15 pairs
    in synchrony tabs of at most MAX_PAIRS pairs, and every pair is in one of them."""
    names = [f"w{i}" for i in range(n)]
    bp = rec_rerun.blueprint(names, coupled=coupled, duration=40.0, floor=True)
    plots = [(v, h) for v, h in _view_heights(bp.root_container, SCREEN_HEIGHT, [])
             if isinstance(v, rrb.TimeSeriesView)]
    assert plots
    for v, height in plots:
        assert _prop(v, "PlotLegend", "visible") == [True], v.name
        assert _prop(v, "PlotLegend", "corner") == [_prop(rrb.TimeSeriesView(plot_legend=rrb.PlotLegend(
            corner="RightTop")), "PlotLegend", "corner")[0]], v.name
        contents = [v.contents] if isinstance(v.contents, str) else list(v.contents)
        rows = sum(_series_count(c) for c in contents)
        assert rows * LEGEND_ROW + PLOT_MARGIN <= height, (v.name, rows, round(height))
        (x_range,) = _prop(v, "TimeAxis", "view_range")
        windowed = _prop(v, "VisibleTimeRanges", "ranges")
        if windowed:  # the data end at the cursor; the axis goes on AHEAD s
            assert windowed[0]["range"]["end"] == 0 and x_range["end"] == rec_rerun.AHEAD * 1e9
            assert x_range["start"] == windowed[0]["range"]["start"] == -rec_rerun.WINDOW * 1e9
        else:
            assert x_range["end"] >= 1.25 * 40.0 * 1e9, v.name
    dx = {c for v, _ in plots if str(v.name).startswith("Δx") for c in v.contents if c.startswith("/pairs/")}
    assert dx == {f"/pairs/w{i}/w{i + 1}/dx" for i in range(n - 1)}  # every pair, once
    tabs = _tabs(bp)
    assert list(tabs)[0] == "floor" and list(tabs)[-1] == "run"
    assert sum(t.startswith("synchrony") for t in tabs) == (0 if n == 1 else -(-(n - 1) // rec_rerun.MAX_PAIRS))


def test_walker_plots_show_a_window_and_their_colours_never_repeat(tmp_path):
    """The walker tab's signal plots show the last WINDOW s before the cursor (40 s of a 1 Hz
    gait was a solid band); inside each plot no two series share a colour (R thigh and R knee
    were both olive), and they are the palette's, read back from the recording."""
    from entrain.recording import palette

    scn = parse_scenario(yaml.safe_dump({**COUPLED, "duration": 2.0}))
    run_scenario(scn, tmp_path, log=lambda m: None)
    _, static = _read(tmp_path / "c.rrd")

    def colours(path):
        col = "SeriesPoints:colors" if "SeriesPoints:colors" in static[path][0].schema.names else "SeriesLines:colors"
        return [tuple(int(c).to_bytes(4, "big")[:3]) for c in static[path][0].column(col).to_pylist()[0]]

    bp = rec_rerun.blueprint(["a", "b"], coupled=True, duration=2.0)
    for w in ("a", "b"):
        tab = _tabs(bp)[f"walker {w}"]
        views = list(_views(tab))
        assert len(views) == 9  # angles, 3 x neurons, torques, forces, u0, coupling inputs, stride period
        for v in views:
            cols = []
            for c in v.contents:
                paths = [p for p in static if p == c or (c.endswith("/**") and p.startswith(c[:-3] + "/"))]
                for p in paths:
                    cols += colours(p)
            assert cols and len(set(cols)) == len(cols), (v.name, cols)
            if "stride period" not in str(v.name):
                assert _prop(v, "VisibleTimeRanges", "ranges")[0]["range"]["start"] == -rec_rerun.WINDOW * 1e9
    assert colours("/signals/a/joint_angles") == [c for _, c in palette.JOINT_ANGLES]
    assert colours("/signals/b/neural_output/knee") == [c for _, c in palette.NEURONS[4:8]]


def _simulated(doc):
    """A scenario simulated once, as the Run its outputs are written from."""
    from entrain.scenarios.outputs import Run
    from entrain.scenarios.run import simulate_scenario

    scn = parse_scenario(yaml.safe_dump(doc))
    summary, runs, system = simulate_scenario(scn)
    return Run(scn, summary, runs, system, system.walkers[0].terrain)


def test_a_walker_and_its_pair_have_one_colour_in_rerun_and_in_sync_png(tmp_path, monkeypatch):
    """Walker k, its stride periods and the pair (k-1, k) are walker_color(k) in the viewer
    and in sync.png alike (sync.png drew b blue where Rerun drew it orange)."""
    from matplotlib.colors import to_rgb

    from entrain.analysis import figures
    from entrain.recording import palette
    from entrain.scenarios.outputs import RerunRecording

    names = ["a", "b", "c"]
    run = _simulated({"name": "k", "duration": 2.5, "output": {"log_rate": 50}, "coupling": {"start": 1.0},
                      "walkers": [{"name": w, "start": {"x": -0.4 * i}} for i, w in enumerate(names)]})
    drawn = {}
    real_save = figures.save_figure

    def keep(fig, path):
        drawn.update({(i, line.get_label()): line.get_color() for i, ax in enumerate(fig.axes)
                      for line in ax.get_lines()})
        return real_save(fig, path)

    monkeypatch.setattr(figures, "save_figure", keep)
    figures.sync_plot(run.runs, tmp_path / "sync.png", 1.0)
    RerunRecording().write(run, tmp_path)
    _, static = _read(tmp_path / "k.rrd")

    def rerun_colour(path):
        batch = static[path][0]
        col = next(c for c in batch.schema.names if c.endswith(":colors"))
        return tuple(int(batch.column(col).to_pylist()[0][0]).to_bytes(4, "big")[:3])

    for k, (a, b) in enumerate(zip(names, names[1:]), start=1):
        want = palette.walker_color(k)
        assert rerun_colour(f"/pairs/{a}/{b}/dx") == rerun_colour(f"/pairs/{a}/{b}/relative_phase") == want
        assert to_rgb(drawn[(0, f"Δx {b} − {a}")]) == to_rgb(palette.hex_color(want))
        assert to_rgb(drawn[(2, f"phase of {b} in {a}'s stride")]) == to_rgb(palette.hex_color(want))
    for k, w in enumerate(names):
        assert rerun_colour(f"/signals/{w}/stride_period") == palette.walker_color(k)
        assert to_rgb(drawn[(1, w)]) == to_rgb(palette.hex_color(palette.walker_color(k)))


def test_the_walker_palette_is_distinct_for_sixteen_walkers():
    import itertools

    from entrain.recording import palette

    colors = [palette.walker_color(i) for i in range(16)]
    for c1, c2 in itertools.combinations(colors, 2):  # and none is the floor's or the deck's grey
        assert np.linalg.norm(np.subtract(c1, c2)) >= 50, (c1, c2)
    for c in colors:
        assert min(np.linalg.norm(np.subtract(c, g)) for g in (palette.GREY, palette.DECK)) >= 50, c
    assert palette.walker_color(16) == palette.walker_color(0)


@pytest.mark.parametrize("values, least", [([-0.98, 0.97], 0.0), ([-0.0075, 0.0072], 0.0), ([1.12, 1.1201], 0.1),
                                           ([5.5, 5.5], 1.0), ([0.0, 4.2], 0.0), ([-210.0, 290.0], 10.0),
                                           ([1.1, np.nan, np.inf, 1.3], 0.0)])
def test_axis_ranges_hold_the_data_and_two_labelled_ticks(values, least):
    """A fitted y axis holds the data, is at least ``least`` wide and holds two multiples of
    the power of ten the viewer labels at that span, clear of the edges (the Δx axis had one
    tick "0", the stride period one "1.1")."""
    import math

    lo, hi = rec_rerun.value_range(values, least)
    finite = [v for v in values if np.isfinite(v)]
    assert lo < min(finite) and max(finite) < hi and hi - lo >= least
    step = 10.0 ** math.floor(math.log10(hi - lo))
    ticks = [k * step for k in range(math.ceil(lo / step), math.floor(hi / step) + 1)]
    inside = [t for t in ticks if lo + 0.02 * (hi - lo) <= t <= hi - 0.02 * (hi - lo)]
    assert len(inside) >= 2, (lo, hi, ticks)
    assert rec_rerun.value_range([np.nan, np.inf]) is None
    assert rec_rerun.value_range([1.12], 0.1) == (0.99, 1.21)  # the example of docs/rerun.md
    assert rec_rerun.value_range([-0.98, 0.97]) == (-1.1, 1.1)


FLOOR = {"name": "deck", "duration": 2.5, "output": {"log_rate": 50},
         "floor": {"type": "bridge", "start": -2.0, "length": 30.0, "mass": 5000.0, "frequency": 1.8},
         "integration": {"method": "rk4", "locate_events": False},
         "walkers": [{"name": "a"}, {"name": "b", "start": {"x": -0.6, "lead": "left"}}]}


def test_a_floor_run_is_one_recording_with_the_deck_beside_the_walkers(tmp_path):
    """One run, one recording: the deck (under every lane), its displacement and acceleration
    and each walker's phase to it are in <name>.rrd, under the walkers' recording id (the
    floor once went to a second file with another id); the stored layout (one) has the floor
    tab first, its views on entities the file has; the floor figure is floor.png."""
    from entrain.scenarios.outputs import OUTPUTS, FloorFigure, RerunRecording

    run = _simulated(FLOOR)
    assert any(isinstance(o, FloorFigure) and o.wanted(run.scn) for o in OUTPUTS)  # a floor run writes it
    files = {**RerunRecording().write(run, tmp_path), **FloorFigure().write(run, tmp_path)}
    assert sorted(p.name for p in tmp_path.iterdir()) == ["deck.rrd", "floor.png"] == sorted(files.values())
    reader = rc.RrdReader(str(tmp_path / "deck.rrd"))
    assert len(reader.recordings()) == 1 and len(reader.blueprints()) == 1
    temporal, static = _read(tmp_path / "deck.rrd")
    entities = set(temporal) | set(static)
    for path in ("/world/a/deck", "/world/b/deck", "/signals/floor/point/displacement",
                 "/signals/floor/point/acceleration", "/signals/floor/displacement", "/signals/a/floor_phase",
                 "/signals/a/joint_angles", "/pairs/a/b/dx"):
        assert path in temporal, path
    t, d = _column(temporal["/signals/floor/point/displacement"], "Scalars:scalars")
    assert len(t) > 100 and 0.0 < np.ptp([v[0] for v in d]) < 0.1  # the deck moves, by centimetres at most
    _, deck = _column(temporal["/world/a/deck"], "LineStrips2D:strips")
    assert max(abs(p[1]) for p in deck[-1][0]) < 0.5  # up-positive, as the floor: near 0 m, never a lane away
    bp = rec_rerun.blueprint(["a", "b"], duration=2.5, floor=True)
    assert list(_tabs(bp))[0] == "floor"
    for v in _views(_tabs(bp)["floor"]):
        for c in v.contents:
            assert c in entities, (v.name, c)


def test_floor_recording_holds_the_deck_and_the_phases(tmp_path):
    """log_floor: every floor record sample, the deck at most 25 times a second under each
    lane, a phase per touchdown."""
    import rerun as rr

    from entrain.recording.floor_rerun import log_floor
    from entrain.walkers import Flat
    from entrain.walkers.floor import Bridge

    fl = Bridge(0.0, 10.0, 5000.0, 2.0)
    t = np.arange(0, 2, 0.01)
    z = 0.01 * np.sin(2 * np.pi * 2 * t)
    record = np.c_[t, z, np.gradient(z, t), -((2 * np.pi * 2) ** 2) * z]
    stream = rr.RecordingStream("entrain", recording_id="f")
    stream.save(tmp_path / "f.rrd")
    out = log_floor(stream, fl, record, Flat(), -1.0, 12.0, lanes=["a", "b"],
                    floor_phases={"a": (np.array([0.5, 1.0]), np.array([10.0, 12.0]))}, point_x=5.0)
    stream.flush()
    stream.disconnect()
    np.testing.assert_allclose(out["signals/floor/point/displacement"], z, atol=1e-12)  # mid-span: shape 1
    rows = {}
    for chunk in rc.RrdReader(str(tmp_path / "f.rrd")).store().stream():
        rows[chunk.entity_path] = rows.get(chunk.entity_path, 0) + chunk.num_rows
    assert rows["/signals/floor/displacement"] - 1 == len(t)
    assert rows["/signals/floor/point/acceleration"] - 1 == len(t)
    assert rows["/world/a/deck"] - 1 == rows["/world/b/deck"] - 1 == len(t[::4])  # at most 25 Hz
    assert rows["/signals/a/floor_phase"] - 1 == 2


NOISY_PAIR = {"name": "np", "duration": 14.0, "output": {"log_rate": 50, "figures": False},
              "walkers": [{"name": "a", "params": {"neural_sd": 0.1, "drive_sd": 0.5, "motor_sd": 1.0, "noise_seed": 1,
                                                   "noise_start": 1.0}},
                          {"name": "b", "start": {"x": -0.4},
                           "params": {"neural_sd": 0.1, "drive_sd": 0.5, "motor_sd": 1.0, "noise_seed": 2,
                                      "noise_start": 1.0}}],
              "coupling": {"start": 2.0, "tonic": None, "pulse": {"amplitude": 1.0}}, "analysis": {"start": 3.0}}


def test_a_noisy_run_marks_its_synchronized_steps_beside_the_relative_phase(tmp_path):
    """A noisy pair's recording has b's synchronized steps (sync.locked_steps_mask: the locked
    bouts) in the relative phase plot, at the times and phases the analysis gives; a run
    without noise has no such series and keeps its layout."""
    from entrain.analysis import sync
    from entrain.scenarios.outputs import RerunRecording

    run = _simulated(NOISY_PAIR)
    RerunRecording().write(run, tmp_path)
    temporal, _ = _read(tmp_path / "np.rrd")
    t, phase = _column(temporal["/pairs/a/b/synchronized_steps"], "Scalars:scalars")
    times, psi, locked = sync.locked_steps_mask(dict(run.runs)["a"], dict(run.runs)["b"])
    assert locked.sum() >= 3 and np.allclose(t, times[locked], atol=1e-6)
    assert np.allclose([p[0] for p in phase], psi[locked])
    bp = rec_rerun.blueprint(["a", "b"], duration=14.0, synchronized=True)
    phase_views = [v for v in _views(_tabs(bp)["synchrony"]) if str(v.name).startswith("relative phase")]
    assert "/pairs/a/b/synchronized_steps" in list(phase_views[0].contents)
    plain = rec_rerun.blueprint(["a", "b"], duration=14.0)
    assert all("/pairs/a/b/synchronized_steps" not in list(v.contents)
               for v in _views(_tabs(plain)["synchrony"]) if isinstance(v, rrb.TimeSeriesView))
