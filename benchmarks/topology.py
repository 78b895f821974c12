"""Table III on our data: room, door and intersection nodes, names and door adjacency.

    python benchmarks/topology.py [--segmenters classical,cefrn] [--n 50] [--residential 20]
                                  [--ocr rapidocr] [--ocr-cache DIR] [--weights cefrn=FOLDER,...]

Synthetic hospital (and residential) plans come from test seed 777 (never used for tuning; tuning
used TUNING_SEEDS). R3D test plans (53) are scored on rooms and doors derived from their labels; R3D has
no corridor truth, so predicted corridors are scored as rooms there.

Results are kept per segmenter in benchmarks/results/topology.json (a run replaces only the
segmenters it ran), and benchmarks/results/topology.md is written from all of them. ``--ocr-cache``
keeps each plan's whole-plan OCR texts on disk, so comparing segmenters reads every plan once.
"""

from __future__ import annotations

import argparse
import hashlib
import json
import pickle
import time
from pathlib import Path

from floortopo.datasets import R3D
from floortopo.datasets.truth import truth_map_from_labels
from floortopo.evaluate import TopologyScore, score_maps
from floortopo.pipeline import Pipeline
from floortopo.synth import generate_plan

RESULTS = Path(__file__).parent / "results"
TEST_SEED = 777
TUNING_SEEDS = (5000, 6000, 8000, 9100, 9200, 9300, 9400, 9500, 9600)  # what the classical segmenter was tuned on
TARGETS = "rooms >= 99 %, doors >= 98 %, intersections >= 95 %, FP <= 2 %, names >= 95 %, adjacency >= 97 %"
SETS = {"hospital": "synthetic hospital plans", "residential": "synthetic residential plans (no targets set)",
        "r3d": "R3D test (rooms and doors only)"}


class CachedOcr:
    """Whole-plan ``read`` answered from DIR/<ocr>-<image hash>.pkl when present; regions are read live."""

    def __init__(self, ocr, folder: Path):
        self.ocr, self.folder = ocr, folder
        folder.mkdir(parents=True, exist_ok=True)

    def read(self, rgb):
        key = hashlib.sha1(rgb.tobytes() + str(rgb.shape).encode() + repr(self.ocr).encode()).hexdigest()[:20]
        path = self.folder / f"{self.ocr.name}-{key}.pkl"
        if path.is_file():
            return pickle.loads(path.read_bytes())
        texts = self.ocr.read(rgb)
        path.write_bytes(pickle.dumps(texts))
        return texts

    def read_region(self, *args, **kwargs):
        return self.ocr.read_region(*args, **kwargs)


def plans(kind: str, n: int, r3d_root: Path):
    """(image, truth map, corridors-as-rooms) for one benchmark set."""
    if kind == "r3d":
        for sample in R3D(r3d_root, split="test"):
            yield sample.image, truth_map_from_labels(sample), True
        return
    for i in range(n):
        plan = generate_plan(kind, seed=TEST_SEED, index=i)
        yield plan.image, plan.map, False


def run_set(pipe: Pipeline, kind: str, n: int, r3d_root: Path) -> dict:
    total, count, t0 = TopologyScore(), 0, time.perf_counter()
    for image, truth, corridors_as_rooms in plans(kind, n, r3d_root):
        pred = pipe.run(image).map
        if corridors_as_rooms:
            for node in pred.nodes:
                if node["kind"] == "corridor":
                    node["kind"] = "room"
        total.add(score_maps(pred, truth))
        count += 1
    return {**total.as_dict(), "plans": count, "s_per_plan": round((time.perf_counter() - t0) / max(1, count), 2)}


def render(raw: dict) -> str:
    lines = ["# Topology (Table III on our data)", "",
             f"Synthetic plans: seed {TEST_SEED} (test seed; tuning used seeds {', '.join(map(str, TUNING_SEEDS))}). Targets for `classical` on the "
             f"hospital set: {TARGETS}. Times: seconds per plan on 2 cores, OCR included (whole-plan OCR from the cache where a run used one; runs that shared the cores with others read slower).", "",
             "## Summary (TP %; intersections also FP %)", "",
             "| segmenter | set | plans | rooms | doors | intersections | inters. FP | names | adjacency | s/plan |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    fmt = lambda v: "-" if v is None else f"{v:.1f}"  # noqa: E731
    for name, sets in raw.items():
        for kind, d in sets.items():
            if kind in SETS:
                p = TopologyScore.from_dict(d).percentages()
                lines.append(f"| {name} | {kind} | {d['plans']} | {fmt(p['rooms'])} | {fmt(p['doors'])} | {fmt(p['intersections'])} | "
                             f"{fmt(p['intersection_fp'])} | {fmt(p['names'])} | {fmt(p['adjacency'])} | "
                             f"{d['s_per_plan']} |")
    for name, sets in raw.items():
        lines += ["", f"## `{name}`", "", f"Command: `{sets['command']}`"]
        for kind, d in sets.items():
            if kind in SETS:
                lines += ["", f"### {SETS[kind]}: {d['plans']} plans", "", TopologyScore.from_dict(d).table()]
    return "\n".join(lines) + "\n"


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--segmenters", default="classical")
    ap.add_argument("--weights", default="", help="name=FOLDER,... for networks trained outside the package")
    ap.add_argument("--n", type=int, default=50)
    ap.add_argument("--ocr", default="rapidocr")
    ap.add_argument("--ocr-cache", help="folder for cached whole-plan OCR texts")
    ap.add_argument("--residential", type=int, default=20, help="residential plans too (0: none)")
    ap.add_argument("--r3d", default=str(Path(__file__).resolve().parents[2] / "shared" / "data" / "r3d"))
    args = ap.parse_args()
    weights = dict(w.split("=", 1) for w in args.weights.split(",") if w)
    json_path = RESULTS / "topology.json"
    ran = {}
    for name in args.segmenters.split(","):
        params = {"weights": weights[name]} if name in weights else {}
        pipe = Pipeline.from_config(segmenter=name, ocr=args.ocr, segmenter_params=params)
        if args.ocr_cache:
            pipe.ocr = CachedOcr(pipe.ocr, Path(args.ocr_cache))
        command = (f"python benchmarks/topology.py --segmenters {name} --n {args.n} --residential {args.residential} "
                   f"--ocr {args.ocr}")
        result = {"command": command}
        for kind, n in (("hospital", args.n), ("residential", args.residential), ("r3d", 1)):
            if n and (kind != "r3d" or Path(args.r3d).is_dir()):
                result[kind] = run_set(pipe, kind, n, Path(args.r3d))
                print(name, kind, "\n" + TopologyScore.from_dict(result[kind]).table(), flush=True)
        ran[name] = result
    RESULTS.mkdir(exist_ok=True)  # read just before writing, so runs of other segmenters in parallel are kept
    raw = {**(json.loads(json_path.read_text()) if json_path.is_file() else {}), **ran}
    json_path.write_text(json.dumps(raw, indent=1) + "\n")
    (RESULTS / "topology.md").write_text(render(raw))


if __name__ == "__main__":
    main()
