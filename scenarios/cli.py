"""The ``entrain`` command line."""

from __future__ import annotations

import argparse
import json
import sys

EXIT_BAD_INPUT = 2


def _note_first_compile(module: str = "walkers", function: str = "kernel.simulate"):
    """Say so when the compiled code a command uses is not cached yet (the first run on a
    machine, or after the kernel changed): `walk` runs kernel.simulate, `run` the coupled
    system's simulate_coupled."""
    import importlib.util
    from pathlib import Path

    cache = Path(importlib.util.find_spec(module).origin).parent / "__pycache__"
    if not list(cache.glob(f"{function}-*.nbi")):
        print("entrain: compiling the simulation kernel — the first run on this machine takes "
              "10-20 s; later runs load it in under a second", file=sys.stderr, flush=True)


def _walk(args) -> int:
    from analysis import gait
    from walkers import ParameterError, Start, Walker, WalkerParams

    from .progress import Progress

    _note_first_compile()
    try:
        params = WalkerParams(u0=args.u0)
        walker = Walker(params, start=Start(lead=args.lead), dt=args.dt,
                        locate_events=args.locate_events)
        if not args.duration > 0:
            raise ParameterError(f"parameter duration must be > 0, got {args.duration}")
    except (ParameterError, ValueError) as e:
        print(f"entrain walk: {e}", file=sys.stderr)
        return EXIT_BAD_INPUT
    tr = walker.run(args.duration, progress=None if args.json else Progress("walk", min_total=20))
    s = gait.summary(tr)
    if args.json:
        print(json.dumps({"walker": walker.name, **s}))
        return 0
    print(f"u0 = {args.u0}, dt = {args.dt} s, {args.duration} s, {args.lead} leg in front")
    print(f"status: {s['status']}" + (f" — {tr.reason}" if tr.reason else ""))
    if s["n_strides"]:
        print(f"gait: {s['gait']}   (figures over the second half: {s['n_strides']} strides)")
        print(f"  speed          {s['speed']:.3f} m/s")
        print(f"  stride length  {s['stride_length']:.3f} m")
        print(f"  stride period  {s['stride_period']:.3f} s")
        print(f"  duty factor    {s['duty_factor']:.3f}")
        print(f"  double support {100 * s['double_support']:.1f} % of the stride")
        print(f"  flight         {100 * s['flight']:.1f} % of the stride")
    else:
        print("no complete stride in the second half of the run")
    return 0


def _load(path):
    from .schema import ScenarioError, load_scenario

    try:
        return load_scenario(path), None
    except ScenarioError as e:
        for p in e.problems:
            print(p, file=sys.stderr)
        return None, EXIT_BAD_INPUT


def _describe(scn) -> str:
    if scn.kind == "sweep":
        axes = ", ".join(f"{v.column} ({len(v.grid())} values)" for v in scn.vary)
        return f"{scn.mode} sweep '{scn.name}' over {axes}"
    return f"{scn.kind} '{scn.name}', {len(scn.walkers)} walker(s), {scn.duration} s"


def _validate(args) -> int:
    status = 0
    for path in args.files:
        scn, err = _load(path)
        if err:
            status = err
        else:
            print(f"{path}: ok ({_describe(scn)})")
    return status


def _run(args) -> int:
    from pathlib import Path

    from .progress import Progress
    from .runner import run_scenario

    scn, err = _load(args.file)
    if err:
        return err
    out = Path(args.out) if args.out else Path("runs") / scn.name
    _note_first_compile("coupling", "system.simulate_coupled")
    if scn.kind == "sweep":
        from .sweep import continued_parameter, rows_table, run_sweep

        unit = "values" if scn.mode == "continuation" else "runs"
        summary = run_sweep(scn, out, workers=args.workers, dask=args.dask, address=args.address,
                            progress=Progress(scn.name, unit=unit, min_total=0))
        if (out / "rows.csv").exists():
            axes = [v.column for v in scn.vary]
            if scn.mode == "continuation":  # its rows name the parameter itself
                axes.append(continued_parameter(scn.vary[0].paths[0])[1])
            print(rows_table(out / "rows.csv", axes))
        print(f"{scn.name}: {summary['n_rows']}/{summary['n_grid']} rows in {out}/rows.csv"
              + ("" if summary["complete"] else " (incomplete: run again to resume)"))
        for k, v in summary.items():
            if k not in ("per_value", "sweep", "rows", "n_rows", "n_grid", "vary", "mode"):
                print(f"  {k}: {v}")
        return 0
    summary = run_scenario(scn, out, progress=Progress(scn.name, min_total=2.0),
                           log=lambda m: print(m, file=sys.stderr))
    for name, s in summary["walkers"].items():
        figs = (f"speed {s['speed']:.3f} m/s, stride {s['stride_length']:.3f} m / {s['stride_period']:.3f} s, "
                f"{s['gait']}" if s["n_strides"] else "no complete stride")
        print(f"{name}: {s['status']}" + (f" ({s['reason']})" if s["reason"] else "") + f" — {figs}")
    print(f"outputs in {out}/: " + ", ".join(summary["files"].values()) + ", summary.json")
    return 0


def _schema(args) -> int:
    from .schema import Scenario

    print(json.dumps(Scenario.model_json_schema(), indent=2))
    return 0


def build_parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(prog="entrain", description="Neuro-musculo-skeletal walkers (Taga 1991).")
    sub = ap.add_subparsers(dest="command", required=True)
    w = sub.add_parser("walk", help="walk one walker from the standard start and print its gait")
    w.add_argument("--u0", type=float, default=5.5, help="tonic input (5.5 walks)")
    w.add_argument("--duration", type=float, default=10.0, help="simulated seconds")
    w.add_argument("--dt", type=float, default=2.5e-4, help="RK4 step (s)")
    w.add_argument("--lead", choices=("right", "left"), default="right", help="leg in front at the start")
    w.add_argument("--locate-events", action="store_true", help="exact contact-event times")
    w.add_argument("--json", action="store_true", help="print one JSON object per walker")
    w.set_defaults(func=_walk)
    r = sub.add_parser("run", help="run a scenario file and write its outputs")
    r.add_argument("file")
    r.add_argument("--out", help="output folder (default runs/<name>/)")
    r.add_argument("--workers", type=int, help="sweeps: local worker processes (default: all cores)")
    r.add_argument("--dask", action="store_true", help="sweeps: run on a local Dask cluster")
    r.add_argument("--address", help="sweeps: run on the Dask scheduler at this address (tcp://host:8786)")
    r.set_defaults(func=_run)
    v = sub.add_parser("validate", help="check scenario files without running them")
    v.add_argument("files", nargs="+")
    v.set_defaults(func=_validate)
    s = sub.add_parser("schema", help="print the JSON schema of scenario files")
    s.set_defaults(func=_schema)
    return ap


def main(argv=None) -> int:
    args = build_parser().parse_args(argv)
    return args.func(args)


if __name__ == "__main__":
    sys.exit(main())
