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
