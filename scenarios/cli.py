"""The ``entrain`` command line."""

from __future__ import annotations

import argparse
import json
import sys

EXIT_BAD_INPUT = 2


def _walk(args) -> int:
    from analysis import gait
    from walkers import ParameterError, Start, Walker, WalkerParams

    from .progress import Progress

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
    return ap


def main(argv=None) -> int:
    args = build_parser().parse_args(argv)
    return args.func(args)


if __name__ == "__main__":
    sys.exit(main())
