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
    real_save = figures._save

    def keep(fig, path):
        captured["labels"] = [t.get_text() for ax in fig.axes if ax.get_legend() for t in ax.get_legend().get_texts()]
        return real_save(fig, path)

    monkeypatch.setattr(bifurcation, "_save", keep)
    monkeypatch.setattr(figures, "_save", keep)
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
