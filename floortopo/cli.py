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
    p.add_argument("--style", required=True, help="hospital, residential (presets with a fixed look) or varied "
                                                  "(every drawing attribute sampled)")
    p.add_argument("--family", help="varied only: fix how walls are drawn (filled, grey, coloured, hatched, "
                                    "outline, outline-fill, hairline, faint)")
    p.add_argument("--n", type=int, default=10, help="number of plans (default 10)")
    p.add_argument("--seed", type=int, default=0, help="seed; the same seed gives the same bytes (default 0)")
    p.add_argument("--out", required=True, help="output folder")
    p.add_argument("--workers", type=int, default=1, help="processes (default 1)")
    p.set_defaults(func=_synth)

    p = sub.add_parser("map", help="floor plan image to a topological semantic map",
                       description="Segment a plan, read its text and write its map (floortopo.map/1 JSON; "
                                   ".graphml and .geojson by extension).")
    p.add_argument("image", help="plan image (PNG, JPEG, TIFF, ...)")
    p.add_argument("-o", "--output", required=True, help="output map: .json, .graphml or .geojson")
    p.add_argument("--segmenter", help="segmenter name (see: floortopo segmenters)")
    p.add_argument("--ocr", help="OCR backend: rapidocr (default), tesseract or none")
    p.add_argument("--config", help="pipeline config: a .toml/.json file or a preset (default, no-ocr, fast)")
    p.add_argument("--overlay", help="also write an overlay picture (PNG)")
    p.add_argument("--timings", action="store_true", help="print per-stage seconds to stderr")
    p.add_argument("--scale", type=float,
                   help="metres per pixel (default: read off printed room sizes or dimension lines, if any)")
    p.set_defaults(func=_map)

    p = sub.add_parser("segment", help="floor plan image to a class-index mask PNG",
                       description="Write a class-index PNG at the input's size: 0 background, 1 wall, "
                                   "2 door/opening, 3 window.")
    p.add_argument("image")
    p.add_argument("-o", "--output", required=True, help="output mask (.png)")
    p.add_argument("--segmenter", default="auto", help="segmenter name (default auto: see floortopo segmenters)")
    p.set_defaults(func=_segment)

    p = sub.add_parser("eval", help="score predicted maps against truth maps (Table III)",
                       description="PRED and TRUTH are map files, or folders whose maps pair up by file name.")
    p.add_argument("pred")
    p.add_argument("truth")
    p.add_argument("--json", action="store_true", help="print the counts as JSON")
    p.set_defaults(func=_eval)

    p = sub.add_parser("train", help="train a neural segmenter",
                       description="Train a network; writes model.safetensors, config.json, optimizer.pt, "
                                   "state.json, log.csv and log.png into --out. Validation uses the last tenth "
                                   "of the training data (never a test split).")
    p.add_argument("--model", required=True, help="cefrn, unetpp, unet3p, dfpr or deeplabv3p")
    p.add_argument("--data", required=True, help="comma-separated: r3d:PATH (train split), cvc-fp:PATH (its "
                                                 "train families), synth:STYLE:N (hospital, residential, varied), "
                                                 "synth:varied-FAMILY:N")
    p.add_argument("--out", required=True, help="checkpoint folder")
    p.add_argument("--recipe", default="paper", help="paper (default: 512x512, batch 1, Adam 1e-4, 40k steps) or cpu")
    p.add_argument("--steps", type=int, help="override the recipe's number of steps")
    p.add_argument("--val-every", type=int, default=200)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--threads", type=int, help="torch CPU threads")
    p.add_argument("--resume", action="store_true", help="continue from the checkpoint in --out")
    p.add_argument("--max-minutes", type=float, help="stop (after a checkpoint) once this much time has passed")
    p.add_argument("--precision", choices=["fp32", "bf16"],
                   help="override the recipe's (cpu: bf16 autocast, fp32 on a CPU without AVX-512; paper: fp32)")
    p.add_argument("--lr", type=float, help="override the recipe's peak learning rate")
    p.add_argument("--init-from", metavar="FOLDER",
                   help="warm start from these weights (e.g. floortopo/weights/unet): a fresh Adam state and a "
                        "new cosine cycle from their step to --steps")
    p.add_argument("--restart", action="store_true",
                   help="with --resume: start a new cosine cycle at the checkpoint's step, ending at --steps")
    p.add_argument("--resize512-share", type=float,
                   help="cpu recipe: share of crops cut from whole plans resized to 512x512 (default 0)")
    p.add_argument("--rotate-share", type=float,
                   help="share of crops turned by a random angle, -45 to 45 degrees (default 0)")
    p.add_argument("--loss", help="override the recipe's loss: recall, ce, recall+ce (cpu) or recall+ce+skeleton "
                                  "(adds the skeleton recall of walls and doors: breaks in thin walls cost more)")
    p.set_defaults(func=_train)

    p = sub.add_parser("batch", help="map many plans into a folder (resumable; failures recorded)",
                       description="Map every plan of INPUTS (files, folders, globs) into OUT: one map per plan, "
                                   "names mirroring the inputs'. Plans mapped before with the same configuration "
                                   "are skipped (--force redoes them); OUT/summary.csv lists every plan. Exit "
                                   "status 1 when any plan failed.")
    p.add_argument("inputs", nargs="+", help="plan images, folders or glob patterns")
    p.add_argument("-o", "--output", required=True, help="output folder")
    p.add_argument("--workers", type=int, default=1, help="plans mapped at once (default 1)")
    p.add_argument("--engine", default="local", help="local (a process pool, default) or dask")
    p.add_argument("--scheduler", help="dask scheduler address (default: a local cluster of --workers)")
    p.add_argument("--config", help="pipeline config: a .toml/.json file or a preset")
    p.add_argument("--segmenter", help="segmenter name")
    p.add_argument("--ocr", help="OCR backend")
    p.add_argument("--overlay", action="store_true", help="also write <name>_overlay.png")
    p.add_argument("--force", action="store_true", help="map every plan again")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.set_defaults(func=_batch)

    p = sub.add_parser("export", help="a map in another format: GeoJSON, GraphML or an IMDF-style archive",
                       description="Convert a map (floortopo.map/1 JSON) by the output's extension: .geojson and "
                                   ".graphml (pixel coordinates), .imdf.zip (IMDF-style units, openings, amenities "
                                   "and one level, in metres; needs a scale; WGS 84 with --origin).")
    p.add_argument("map", help="MAP.json")
    p.add_argument("-o", "--output", required=True, help="OUT.geojson, OUT.graphml or OUT.imdf.zip")
    p.add_argument("--scale", type=float, help="metres per pixel (overrides the map's own)")
    p.add_argument("--origin", help="LON,LAT of the plan's top-left corner (IMDF georeference; write --origin=LON,LAT "
                                    "when LON is negative)")
    p.add_argument("--rotation", type=float, default=0.0, help="degrees clockwise from north to the plan's up")
    p.set_defaults(func=_export)

    p = sub.add_parser("view", help="a self-contained HTML page of a map over its plan",
                       description="Write one HTML file (no external URL; opens offline) with the plan, the map "
                                   "in SVG, a room search, a room list for screen readers and routes between "
                                   "two picked rooms.")
    p.add_argument("map", help="MAP.json")
    p.add_argument("--image", required=True, help="the plan the map was made from")
    p.add_argument("-o", "--output", required=True, help="output page (.html)")
    p.set_defaults(func=_view)

    p = sub.add_parser("route", help="a route and spoken-style directions between two places on a map",
                       description="Route over a map (floortopo.map/1 JSON) or a building (TOML listing floor "
                                   "maps and the stairs and lifts between them). Places: a node id, a room "
                                   "name or number, 'FLOOR: name' in a building; the goal may be nearest:wc, "
                                   "nearest:lift, nearest:stairs or nearest:exit.")
    p.add_argument("map", help="MAP.json or BUILDING.toml")
    p.add_argument("--from", dest="start", required=True, help="where the route starts")
    p.add_argument("--to", dest="goal", required=True, help="where it ends")
    p.add_argument("--json", action="store_true", help="print the route as JSON instead of text")
    p.add_argument("--overlay", help="also draw the route over the plan (PNG; needs --image)")
    p.add_argument("--image", help="the plan image, for --overlay")
    p.add_argument("--step-free", action="store_true", help="avoid stairs")
    p.add_argument("--scale", type=float, help="metres per pixel (overrides the map's own scale)")
    p.set_defaults(func=_route)

    p = sub.add_parser("segmenters", help="list the available segmenters")
    p.add_argument("--json", action="store_true", help="print [{name, params, weights, description}] as JSON")
    p.set_defaults(func=_segmenters)
    return parser


MAP_SUFFIXES = (".json", ".graphml", ".geojson")


def _map(args) -> int:
    from pathlib import Path

    from .errors import ConfigError
    from .pipeline import Pipeline

    if Path(args.output).suffix.lower() not in MAP_SUFFIXES:
        raise ConfigError(f"output must end in one of {', '.join(MAP_SUFFIXES)}, got {args.output!r}")
    if args.overlay and not args.overlay.lower().endswith(".png"):
        raise ConfigError(f"--overlay must be a .png path, got {args.overlay!r}")
    pipeline = Pipeline.from_config(args.config, segmenter=args.segmenter, ocr=args.ocr, scale=args.scale)
    result = pipeline.run(args.image)
    picture = result.overlay() if args.overlay else None  # everything is computed before anything is written
    result.save(args.output)
    if picture is not None:
        from .imageio import save_png

        save_png(args.overlay, picture)
    counts = {k: len(result.map.nodes_of(k)) for k in ("room", "corridor", "door", "opening", "intersection")}
    print(f"{args.output}: " + ", ".join(f"{v} {k}s" for k, v in counts.items()))
    for warning in result.warnings:
        print(f"floortopo: warning: {warning['message']}", file=sys.stderr)
    if args.timings:
        for stage, seconds in result.timings.items():
            print(f"{stage:>14}: {seconds * 1000:8.1f} ms", file=sys.stderr)
    return 0


def _segment(args) -> int:
    from .errors import ConfigError
    from .imageio import save_png
    from .segment import create_segmenter

    if not args.output.lower().endswith(".png"):
        raise ConfigError(f"output must be a .png path, got {args.output!r}")
    classes = create_segmenter(args.segmenter).segment(args.image)
    save_png(args.output, classes)
    print(f"wrote {args.output} ({classes.shape[1]}x{classes.shape[0]})")
    return 0


def _eval(args) -> int:
    import json
    from pathlib import Path

    from .errors import SchemaError
    from .evaluate import TopologyScore, score_maps
    from .mapschema import read_map

    pred, truth = Path(args.pred), Path(args.truth)
    if pred.is_dir() != truth.is_dir():
        raise SchemaError("PRED and TRUTH must both be files or both be folders")
    if pred.is_dir():
        pairs = [(p, truth / p.name) for p in sorted(pred.glob("*.json")) if (truth / p.name).is_file()]
        if not pairs:
            raise SchemaError(f"no map in {pred} has a truth map of the same name in {truth}")
    else:
        pairs = [(pred, truth)]
    total = TopologyScore()
    for p, t in pairs:
        total.add(score_maps(read_map(p), read_map(t)))
    if args.json:
        print(json.dumps({"plans": len(pairs), **total.as_dict()}, indent=1))
    else:
        print(f"{len(pairs)} plan(s)")
        print(total.table())
    return 0


def _train(args) -> int:
    from .segment.neural import MODELS
    from .errors import UnknownComponentError

    if args.model not in MODELS:
        raise UnknownComponentError("model", args.model, MODELS)
    from .segment.neural.train import train

    out = train(model_name=args.model, data=args.data, out=args.out, recipe=args.recipe, steps=args.steps,
                val_every=args.val_every, seed=args.seed, resume=args.resume, threads=args.threads,
                max_minutes=args.max_minutes, precision=args.precision, lr=args.lr, restart=args.restart,
                resize512_share=args.resize512_share, rotate_share=args.rotate_share, loss=args.loss,
                init_from=args.init_from)
    print(f"checkpoint in {out}")
    return 0


def _segmenters(args) -> int:
    import json

    from .segment import list_segmenters

    items = list_segmenters()
    if args.json:
        print(json.dumps(items, indent=1))
    else:
        for item in items:
            print(f"{item['name']:<12} {item['description']}")
    return 0


def _batch(args) -> int:
    from .batch import map_plans

    rows = map_plans(args.inputs, args.output, config=args.config,
                     overrides={"segmenter": args.segmenter, "ocr": args.ocr}, workers=args.workers,
                     engine=args.engine, scheduler=args.scheduler, overlay=args.overlay, force=args.force,
                     progress=not args.quiet)
    counts = {s: sum(r["status"] == s for r in rows) for s in ("mapped", "skipped", "failed")}
    print(f"{args.output}: " + ", ".join(f"{v} {k}" for k, v in counts.items()) + f"; see {args.output}/summary.csv")
    return 1 if counts["failed"] else 0


def _export(args) -> int:
    import json

    from .config import check_scale
    from .errors import ConfigError
    from .exports import to_geojson, to_graphml, write_imdf
    from .imageio import write_atomic
    from .mapschema import read_map

    fmap = read_map(args.map)
    if args.scale is not None:
        fmap.scale = {"m_per_px": check_scale(args.scale, "--scale"), "source": "user", "confidence": 1.0}
    out = args.output.lower()
    if out.endswith(".imdf.zip"):
        origin = None
        if args.origin:
            try:
                origin = tuple(float(v) for v in args.origin.split(","))
            except ValueError:
                origin = ()
            if len(origin) != 2 or not (-180 <= origin[0] <= 180 and -90 <= origin[1] <= 90):
                raise ConfigError(f"--origin must be LON,LAT in degrees, got {args.origin!r}")
        write_imdf(fmap, args.output, origin=origin, rotation=args.rotation)
    elif out.endswith(".geojson"):
        write_atomic(args.output, json.dumps(to_geojson(fmap), indent=1).encode("utf-8"))
    elif out.endswith(".graphml"):
        write_atomic(args.output, to_graphml(fmap).encode("utf-8"))
    else:
        raise ConfigError(f"output must end in .geojson, .graphml or .imdf.zip, got {args.output!r}")
    print(f"wrote {args.output}")
    _warn_collapsed(fmap)
    return 0


def _warn_collapsed(fmap, where: str = "") -> None:
    """The map's collapse warnings on stderr (see graph.plausibility): what is made from it is in doubt."""
    from .graph.plausibility import collapse_warnings

    for warning in collapse_warnings(fmap):
        print(f"floortopo: warning: {where}this map may be wrong: {warning['message']}", file=sys.stderr)


def _view(args) -> int:
    from pathlib import Path

    from .imageio import load_image
    from .mapschema import read_map
    from .viewer import write_html

    write_html(read_map(args.map), load_image(args.image), args.output, title=Path(args.map).stem)
    print(f"wrote {args.output}")
    return 0


def _route(args) -> int:
    import json
    from pathlib import Path

    from .config import check_scale
    from .errors import ConfigError

    if args.overlay and not (args.overlay.lower().endswith(".png") and args.image):
        raise ConfigError("--overlay needs a .png path and --image PLAN (the picture to draw the route on)")
    scale = check_scale(args.scale, "--scale") if args.scale is not None else None
    if Path(args.map).suffix.lower() == ".toml":
        from .navigation.building import load_building, route_building

        if scale is not None or args.overlay:
            raise ConfigError("--scale and --overlay apply to one map; a building file gives each floor's scale")
        building = load_building(args.map)
        result = route_building(building, args.start, args.goal, step_free=args.step_free)
        fmap = None
        maps = [(f"floor {f.name}: ", f.map) for f in building.floors]
    else:
        from .mapschema import read_map
        from .navigation import route

        fmap = read_map(args.map)
        result = route(fmap, args.start, args.goal, step_free=args.step_free, m_per_px=scale)
        maps = [("", fmap)]
    picture = None
    if args.overlay:
        from .imageio import load_image
        from .render import route_overlay

        image = load_image(args.image)
        if image.shape[:2] != (fmap.height, fmap.width):
            raise ConfigError(f"--image is {image.shape[1]}x{image.shape[0]} px but the map is of a "
                              f"{fmap.width}x{fmap.height} plan")
        picture = route_overlay(image, fmap, result.path)
    print(json.dumps(result.to_dict(), indent=1) if args.json else result.text())
    for where, m in maps:  # a route on a map that has probably collapsed may lead through walls
        _warn_collapsed(m, where)
    if picture is not None:
        from .imageio import save_png

        save_png(args.overlay, picture)
    return 0


def _synth(args) -> int:
    from .synth import write_plans

    ids = write_plans(args.out, style=args.style, n=args.n, seed=args.seed, workers=args.workers,
                      family=args.family)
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
    except MemoryError:
        print("floortopo: error: out of memory (is the image very large?)", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("floortopo: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
