"""Figures say what they show: legends name the way the parameter moved, maps mark in-step
cells apart from 1:1 locks at another phase."""

import matplotlib

matplotlib.use("Agg")

from entrain.analysis import bifurcation, figures  # noqa: E402


def _rows(values, direction, gait="walk"):
    return [{"u0": v, "direction": direction, "status": "ok", "gait": gait, "speed": 1.3,
             "stride_length": 1.4 + 0.01 * v, "stride_period": 1.1, "stride_lengths": f"{1.4 + 0.01 * v}"}
            for v in values]


def _legend_texts(monkeypatch, draw, *args):
    captured = {}
    real_save = figures.save_figure

    def keep(fig, path):
        captured["labels"] = [t.get_text() for ax in fig.axes if ax.get_legend() for t in ax.get_legend().get_texts()]
        return real_save(fig, path)

    monkeypatch.setattr(bifurcation, "save_figure", keep)
    monkeypatch.setattr(figures, "save_figure", keep)
    draw(*args)
    return captured["labels"]


def test_the_branch_coming_down_is_labelled_going_down(tmp_path, monkeypatch):
    # u0 5.5 -> 8.2 up, then back down to 3.0 (the Fig. 11 study): the second pass goes down
    records = _rows([5.5, 6.0, 6.5], "up") + _rows([8.0, 7.0, 6.0], "down", "run")
    labels = _legend_texts(monkeypatch, bifurcation.hysteresis_plot, records, "u0", tmp_path / "b.png")
    assert sorted(labels) == ["run, going down", "walk, going up"]
    labels = _legend_texts(monkeypatch, bifurcation.bifurcation_diagram, records, "u0", tmp_path / "d.png")
    assert sorted(labels) == ["going down", "going up"]


def test_a_grid_continued_downward_first_is_labelled_going_down(tmp_path, monkeypatch):
    records = _rows([4.45, 4.40, 4.35], "up")  # the wavelength continued from 4.45 m down
    labels = _legend_texts(monkeypatch, bifurcation.bifurcation_diagram, records, "u0", tmp_path / "d.png")
    assert labels == ["going down"]


def test_entrainment_map_marks_in_step_apart_from_other_locks(tmp_path, monkeypatch):
    def row(x, y, locked, in_step, status="ok"):
        return {"leg": x, "k": y, "sync.plv": 1.0, "sync.locked": str(locked), "sync.in_step": str(in_step),
                "a.status": "ok", "b.status": status}

    records = [row(1.0, 1.0, True, True), row(1.15, 1.0, True, False), row(1.0, 0.0, False, False),
               row(1.2, 0.0, False, False, "fell")]
    labels = _legend_texts(monkeypatch, figures.outcome_map, records, "leg", "k", "sync.plv",
                           tmp_path / "m.png", "t", "PLV", 0, 1, ("sync.in_step", "sync.locked"))
    assert labels == ["in step (|φ| ≤ 30°, |Δx| ≤ 0.2 m)",
                      "1:1 locked, not in step (another phase, or apart)", "fell"]
    assert (tmp_path / "m.png").stat().st_size > 0


def test_the_floor_figure_names_every_walker_beside_its_axes(tmp_path, monkeypatch):
    """floor.png: one legend entry per walker measured, in the walker's colour, right of the
    axes where it covers no point (floor_crowd.png once put eight entries over its data)."""
    import numpy as np
    from matplotlib.colors import to_rgb

    from entrain.recording import palette

    names = [f"w{i}" for i in range(12)]
    t = np.linspace(0.0, 10.0, 1001)
    phases = {w: (np.arange(1.0, 10.0, 0.55), np.full(17, 10.0 * i - 60.0)) for i, w in enumerate(names[1:], 1)}
    seen = {}
    real_save = figures.save_figure

    def keep(fig, path):
        fig.canvas.draw()
        ax = fig.axes[2]
        legend = ax.get_legend()
        seen["labels"] = [x.get_text() for x in legend.get_texts()]
        seen["outside"] = legend.get_window_extent().x0 >= ax.get_window_extent().x1
        seen["colours"] = {line.get_label(): line.get_color() for line in ax.get_lines()}
        return real_save(fig, path)

    monkeypatch.setattr(figures, "save_figure", keep)
    figures.floor_plot(t, 0.005 * np.sin(t), -0.005 * np.sin(t), phases, names, tmp_path / "floor.png")
    assert seen["labels"] == names[1:] and seen["outside"]  # w0 was not measured: not in the legend
    for i, w in enumerate(names[1:], 1):
        assert to_rgb(seen["colours"][w]) == to_rgb(palette.hex_color(palette.walker_color(i)))
