"""The README's commands are the ones CI runs."""

from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def _commands():
    lines = (ROOT / "README.md").read_text().splitlines()
    return [l.strip() for l in lines[:40] if l.startswith("python3 -m venv")]


def test_readme_starts_with_two_commands_and_ci_runs_the_test_one():
    cmds = _commands()
    assert len(cmds) == 2, cmds
    main_job, tests = cmds
    assert "entrain" in main_job and "pytest" in tests
    assert tests in (ROOT / ".ci" / "run").read_text()


def _blocks(lang):
    import re

    return re.findall(rf"```{lang}\n(.*?)```", (ROOT / "README.md").read_text(), re.S)


def test_readme_python_tour_runs():
    (code,) = _blocks("python")
    exec(compile(code, "README.md", "exec"), {"__name__": "readme_tour"})


def test_readme_scenario_is_valid():
    from entrain.scenarios.load import parse_scenario

    (text,) = _blocks("yaml")
    scn = parse_scenario(text, "README.md")
    assert len(scn.walkers) == 2 and scn.coupling is not None
