"""Cached compiled code is dropped when a file it calls into changes (numba alone would keep
running the old machine code)."""

from entrain.walkers.jitcache import drop_stale


def test_cache_dropped_when_a_dependency_changes(tmp_path):
    module, dep = tmp_path / "system.py", tmp_path / "kernel.py"
    module.write_text("")
    dep.write_text("v1")
    cache = tmp_path / "__pycache__"
    drop_stale(str(module), str(dep))
    entry = cache / "system.simulate-10.py311.nbi"
    entry.write_text("compiled against v1")
    other = cache / "kernel.rhs-5.py311.nbi"
    other.write_text("the dependency's own cache")
    drop_stale(str(module), str(dep))
    assert entry.exists()  # unchanged dependency: kept
    dep.write_text("v2")
    drop_stale(str(module), str(dep))
    assert not entry.exists() and other.exists()


def _in_fresh_process(code: str) -> str:
    import subprocess
    import sys
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr[-2000:]
    return out.stdout


def test_importing_the_kernel_modules_touches_no_cache():
    """Importing changes nothing on disk: the stale-cache check runs at the first call into
    compiled code, not at import."""
    out = _in_fresh_process(
        "import entrain.walkers.jitcache as j\n"
        "def boom(*a): raise SystemExit('drop_stale ran at import: ' + a[0])\n"
        "j.drop_stale = boom\n"
        "import entrain.walkers, entrain.walkers.kernel, entrain.walkers.batch, entrain.walkers.floor_kernel\n"
        "import entrain.coupling, entrain.coupling.env, entrain.scenarios.cli\n"
        "print(sorted(p.rsplit('/', 1)[-1] for p in j._watched))\n")
    assert "'batch.py'" in out and "'kernel.py'" in out and "'system.py'" in out and "'floor_kernel.py'" in out


def test_a_run_checks_every_watched_module_before_it_compiles():
    out = _in_fresh_process(
        "import entrain.walkers.jitcache as j\n"
        "seen = []\n"
        "real = j.drop_stale\n"
        "j.drop_stale = lambda m, *d: (seen.append(m.rsplit('/', 1)[-1]), real(m, *d))\n"
        "from entrain.coupling import CoupledSystem, Coupling\n"
        "from entrain.walkers import Start, Walker\n"
        "Walker().run(0.001)\n"
        "print(sorted(seen))\n"
        "CoupledSystem([Walker(name='a'), Walker(name='b', start=Start(x=-0.4))], Coupling()).run(0.001)\n"
        "print(len(seen), len(set(seen)), len(j._watched))\n")
    first, counts = out.split("\n")[:2]
    assert all(f"'{m}'" in first for m in ("batch.py", "kernel.py", "floor_kernel.py", "system.py", "noise.py"))
    seen, distinct, watched = map(int, counts.split())
    assert seen == distinct == watched  # every watched module, once per module and process


def test_a_module_is_refreshed_when_a_file_its_callees_call_into_changes():
    """The coupling layer's compiled loop calls the engine, which calls the per-lane code and the
    floor's stage: a change to any of them drops the coupling layer's cached code too."""
    from entrain.coupling import system
    from entrain.walkers import floor, integrators, jitcache, lanes, noise

    deps = set(jitcache.closure(system.__file__))
    for module in (lanes, floor, integrators, noise):
        assert module.__file__ in deps, module.__name__
    assert system.__file__ not in deps
