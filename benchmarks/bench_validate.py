"""Validation cost: every shipped example, and sweep files of 10,000 grid points (one axis of
10,000 values; a 100 x 100 product over two sections; a coupled pair 100 x 100), each point
checked, measured side by side in one run (median of --repeats).

    python benchmarks/bench_validate.py [--repeats 5]
"""

from __future__ import annotations

import argparse
import sys
import tempfile
from pathlib import Path

import yaml

sys.path.insert(0, str(Path(__file__).resolve().parent))
from common import median_seconds, print_table  # noqa: E402

from entrain.scenarios.load import load_scenario  # noqa: E402

EXAMPLES = sorted((Path(__file__).resolve().parents[1] / "scenarios" / "examples").glob("*.yaml"))
BASE = {"name": "b", "duration": 10.0, "walkers": [{"name": "a"}]}
PAIR = {"name": "b", "duration": 30.0, "walkers": [{"name": "a"}, {"name": "b", "start": {"x": -0.4}}],
        "coupling": {}}


def _sweeps(folder: Path) -> dict:
    one = [round(5.0 + 1e-4 * i, 6) for i in range(10_000)]
    hundred = [round(0.5 + 0.001 * i, 6) for i in range(100)]
    files = {
        "10,000 values of walkers.0.u0": {"vary": [{"path": "walkers.0.u0", "values": one}], "base": BASE},
        "100 l1 x 100 start spreads": {"vary": [{"path": "walkers.0.params.l1", "values": hundred},
                                               {"path": "walkers.0.start.spread",
                                                "values": [round(0.001 * i, 6) for i in range(100)]}],
                                      "base": BASE},
        "pair: 100 leg lengths x 100 gains": {"vary": [{"path": "walkers.1.params.l1", "values": hundred},
                                                       {"path": "coupling.tonic.kx", "values": hundred}],
                                              "base": PAIR},
    }
    out = {}
    for name, body in files.items():
        path = folder / f"{len(out)}.yaml"
        path.write_text(yaml.safe_dump({"name": "s", "kind": "sweep", **body}))
        out[name] = path
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=5)
    args = ap.parse_args()
    for p in EXAMPLES:  # warm: imports, pydantic's first validation
        load_scenario(p)
    with tempfile.TemporaryDirectory() as d:
        sweeps = _sweeps(Path(d))
        rows = [(f"all {len(EXAMPLES)} shipped examples", median_seconds(lambda: [load_scenario(p) for p in EXAMPLES],
                                                                         args.repeats))]
        rows += [(name, median_seconds(lambda p=p: load_scenario(p), args.repeats)) for name, p in sweeps.items()]
    print_table(f"validation (entrain validate's work), median of {args.repeats}",
                [(n, f"{t * 1e3:.0f} ms") for n, t in rows])
    n = sum(load_scenario(p).n_points() for p in EXAMPLES if load_scenario(p).kind == "sweep")
    print(f"  (the examples hold {n} sweep grid points; a 10,000-point sweep costs "
          f"{rows[1][1] / 10_000 * 1e6:.0f} us a point)")


if __name__ == "__main__":
    main()
