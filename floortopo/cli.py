"""The ``floortopo`` command. Every handled failure is one line on stderr and exit code 2."""

from __future__ import annotations

import argparse
import sys

from .errors import FloortopoError


class _Parser(argparse.ArgumentParser):
    def error(self, message):  # one line, exit code 2, as for every other bad input
        self.exit(2, f"{self.prog}: error: {message} (see {self.prog} --help)\n")


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="floortopo", description="Floor plans to segmentations and topological semantic maps.")
    from . import __version__

    parser.add_argument("--version", action="version", version=f"floortopo {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    sub.required = True

    p = sub.add_parser("synth", help="write synthetic plans with exact truth",
                       description="Write synthetic plans: <id>.png, <id>_mask.png (classes 0 background, "
                                   "1 wall, 2 door, 3 window) and <id>.json (truth map, floortopo.map/1).")
    p.add_argument("--style", required=True, help="hospital or residential")
    p.add_argument("--n", type=int, default=10, help="number of plans (default 10)")
    p.add_argument("--seed", type=int, default=0, help="seed; the same seed gives the same bytes (default 0)")
    p.add_argument("--out", required=True, help="output folder")
    p.add_argument("--workers", type=int, default=1, help="processes (default 1)")
    p.set_defaults(func=_synth)
    return parser


def _synth(args) -> int:
    from .synth import write_plans

    ids = write_plans(args.out, style=args.style, n=args.n, seed=args.seed, workers=args.workers)
    print(f"wrote {len(ids)} {args.style} plans to {args.out}")
    return 0


def main(argv=None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return args.func(args)
    except FloortopoError as exc:
        print(f"floortopo: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("floortopo: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
