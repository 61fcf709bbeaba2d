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
