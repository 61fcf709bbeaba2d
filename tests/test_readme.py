"""The README's commands are the ones CI runs."""

from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def _commands():
    """The commands of the README's first two ``bash`` blocks (the main job, the tests)."""
    import re

    text = (ROOT / "README.md").read_text()
    return [b.strip() for b in re.findall(r"```bash\n(.*?)```", text, re.S)[:2]]


def test_readme_starts_with_two_commands_and_ci_runs_the_test_one():
    cmds = _commands()
    assert len(cmds) == 2 and all("\n" not in c for c in cmds), cmds
    main_job, tests = cmds
    assert main_job.startswith("python3 -m venv") and "entrain run" in main_job
    assert "pytest" in tests
    assert tests in (ROOT / ".ci" / "run").read_text()


def test_the_readme_test_command_installs_what_the_tests_need():
    """Nothing the suite needs is left to a step only CI takes: chromium (the Rerun viewer
    test) is installed by the README's command itself, and .ci/run runs nothing else before
    it but changing into the repository."""
    main_job, tests = _commands()
    assert "apt-get install" in tests and "chromium" in tests and "'.[test]'" in tests
    steps = [l.strip() for l in (ROOT / ".ci" / "run").read_text().splitlines()
             if l.strip() and not l.lstrip().startswith("#")]
    before = steps[:steps.index(tests)]
    assert all(s.startswith(("set -", "cd ")) for s in before), before


def test_readme_says_how_long_the_suite_and_the_fast_loop_take():
    text = (ROOT / "README.md").read_text()
    head = text[:text.index("---")]
    assert '-m "not study"' in head and "min" in head


def _blocks(lang):
    import re

    return re.findall(rf"```{lang}\n(.*?)```", (ROOT / "README.md").read_text(), re.S)


def test_readme_python_tour_runs():
    tour, _ = _blocks("python")
    exec(compile(tour, "README.md", "exec"), {"__name__": "readme_tour"})


def test_readme_coupled_pair_locks_in_step(capsys):
    """The README's pair (b's legs 4% longer, 0.4 m behind, coupled from 10 s) prints what it
    promises: locked and in step over the last 10 s."""
    _, pair = _blocks("python")
    scope = {"__name__": "readme_pair"}
    exec(compile(pair, "README.md", "exec"), scope)
    s = scope["s"]
    assert s.locked and s.in_step and abs(s.relative_phase_deg) < 30 and s.dx_max_late < 0.2
    assert capsys.readouterr().out.startswith("True True")


def test_readme_scenario_is_valid():
    from entrain.scenarios.load import parse_scenario

    (text,) = _blocks("yaml")
    scn = parse_scenario(text, "README.md")
    assert len(scn.walkers) == 2 and scn.coupling is not None
