"""Table III on our data, per drawing-style family, with what each segmenter was tuned on beside it.

    python benchmarks/topology.py [--segmenters classical,unet] [--n 50] [--residential 20]
                                  [--families 6] [--ocr rapidocr] [--ocr-cache DIR] [--weights unet=FOLDER,...]

Sets (each row of the tables says whether the segmenter was tuned or trained on it, or it was held out):
- ``hospital``, ``residential``: the generator's two presets, test seed 777;
- ``varied-FAMILY``: plans of the ``varied`` style with that wall family, test seed 777;
- ``r3d``: R3D test (53 real plans; rooms and doors derived from its labels; R3D has no corridor truth,
  so predicted corridors count as rooms there);
- ``cvc-val``: the CVC-FP plans of the families kept for validation (never trained on);
- ``simp-lab``: a real office floor drawn as an occupancy map, with its room segmentation.
Where a set has truth room labels, rooms are also matched by overlap (IoU >= 0.5): recall and precision.
Seeds: test seed 777 is never used for tuning or training (classical was tuned on TUNING_SEEDS, the
networks trained on seed 1000).

Results are kept per segmenter in benchmarks/results/topology.json (a run replaces only the
segmenters it ran, and with ``--sets`` only those sets' rows of them), and
benchmarks/results/topology.md is written from all of them. ``--ocr-cache``
keeps each plan's whole-plan OCR texts on disk, so comparing segmenters reads every plan once.
"""

from __future__ import annotations

import argparse
import hashlib
import json
import pickle
import time
from pathlib import Path

import numpy as np

from floortopo.datasets import CVCFP, R3D
from floortopo.datasets.truth import truth_map_from_labels
from floortopo.evaluate import RegionScore, TopologyScore, corridors_as_rooms, score_maps, score_regions
from floortopo.pipeline import Pipeline
from floortopo.synth import generate_plan
from floortopo.synth.styles import WALL_FAMILIES

RESULTS = Path(__file__).parent / "results"
DATA = Path(__file__).resolve().parents[2] / "shared" / "data"
TEST_SEED = 777
TUNING_SEEDS = (5000, 6000, 8000, 9100, 9200, 9300, 9400, 9500, 9600)  # what the classical segmenter was tuned on
TARGETS = "rooms >= 99 %, doors >= 98 %, intersections >= 95 %, FP <= 2 %, names >= 95 %, adjacency >= 97 %"
#: what each segmenter was tuned or trained on, as set names (prefixes match: "varied-" is every family)
TUNED_ON = {
    # classical: its rules were fitted on the presets and on the varied style's tuning seed 5000, its
    # wide swing doors on CVC-FP's training families (whose validation families stay held out)
    "classical": ("hospital", "residential", *(f"varied-{f}" for f in WALL_FAMILIES)),
    # the shipped unet: R3D train, CVC-FP's training families, the presets and the varied style's wall
    # families but outline-fill, all at seed 1000 (see floortopo/weights/unet/config.json)
    "unet": ("hospital", "residential", "varied-filled", "varied-grey", "varied-coloured", "varied-hatched",
             "varied-outline", "varied-hairline", "varied-faint"),
    "cefrn": (), "unetpp": (),  # R3D train only: every set here is held out
    # auto: both of them, and its rule was chosen on rows of every synthetic set (benchmarks/chooser.py,
    # seeds 5000 and 9600), R3D train and CVC-FP's training families
    "auto": ("hospital", "residential", *(f"varied-{f}" for f in WALL_FAMILIES)),
}
SET_NAMES = {"hospital": "synthetic hospital plans (preset)", "residential": "synthetic residential plans (preset)",
             "r3d": "R3D test (rooms and doors only)", "cvc-val": "CVC-FP validation families (IIb, Ic; doors are the drawn ones, its Separations passages, since 2026-12-25)",
             "simp-lab": "SIMP lab floor, occupancy map (real)",
             **{f"varied-{f}": f"varied style, {f} walls" for f in WALL_FAMILIES}}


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

    def read_regions(self, *args, **kwargs):
        return self.ocr.read_regions(*args, **kwargs)


def plans(kind: str, n: int, data: Path):
    """(image, truth map or None, corridors-as-rooms, truth room labels or None) for one set."""
    from floortopo.imageio import load_image

    if kind == "r3d":
        for sample in R3D(data / "r3d", split="test"):
            yield sample.image, truth_map_from_labels(sample), True, sample.rooms
    elif kind == "cvc-val":
        for sample in CVCFP(data / "cvc-fp", split="val"):
            yield sample.image, sample.map, True, sample.rooms
    elif kind == "simp-lab":
        folder = data / "real-dev" / "simp-lab-floor"
        yield load_image(folder / "Map.png"), None, True, load_image(folder / "roomseg.png")[:, :, 0].astype(np.int32)
    elif kind.startswith("varied-"):
        for i in range(n):
            plan = generate_plan("varied", seed=TEST_SEED, index=i, family=kind[len("varied-"):])
            yield plan.image, plan.map, False, None
    else:
        for i in range(n):
            plan = generate_plan(kind, seed=TEST_SEED, index=i)
            yield plan.image, plan.map, False, None


def run_set(pipe: Pipeline, kind: str, n: int, data: Path) -> dict:
    total, regions, count, t0 = TopologyScore(), RegionScore(), 0, time.perf_counter()
    for image, truth, rooms_only, labels in plans(kind, n, data):
        result = pipe.run(image)
        pred = corridors_as_rooms(result.map) if rooms_only else result.map
        if truth is not None:
            total.add(score_maps(pred, truth))
        if labels is not None:
            regions.add(score_regions(result.rooms, labels))
        count += 1
    out = {**total.as_dict(), "plans": count, "s_per_plan": round((time.perf_counter() - t0) / max(1, count), 2)}
    if regions.truth:
        out["regions"] = {"truth": regions.truth, "predicted": regions.predicted, "matched": regions.matched}
    return out


def held_out(segmenter: str, kind: str) -> str:
    tuned = TUNED_ON.get(segmenter)
    if tuned is None:
        return "?"
    return "tuned" if kind in tuned else "held out"


def render(raw: dict) -> str:
    lines = ["# Topology (Table III on our data), per drawing-style family", "",
             f"Synthetic plans: seed {TEST_SEED} (a test seed: `classical` was tuned on seeds "
             f"{', '.join(map(str, TUNING_SEEDS))}, the networks trained on seed 1000). The column *tuning* says "
             "whether the segmenter was tuned or trained on plans of that set's family (other seeds) or the set "
             "was held out: only held-out rows measure how a segmenter generalises. Targets for `classical` on "
             f"the hospital set: {TARGETS}. Times: seconds per plan on 2 cores, OCR included (whole-plan OCR "
             "from the cache where a run used one; runs that shared the machine with other work are slower: "
             "`stage_timing.md` has clean times).", "",
             ]
    header = ["| segmenter | set | tuning | plans | rooms | doors | intersections | inters. FP | names | adjacency | "
              "rooms by IoU R / P | s/plan |", "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    fmt = lambda v: "-" if v is None else f"{v:.1f}"  # noqa: E731
    rows = []  # (held out?, line)
    for name, sets in raw.items():
        for kind, d in sets.items():
            if kind not in SET_NAMES:
                continue
            p = TopologyScore.from_dict(d).percentages()
            r = d.get("regions")
            iou = "-" if not r else (f"{100 * r['matched'] / r['truth']:.1f} / "
                                     f"{100 * r['matched'] / max(1, r['predicted']):.1f}")
            rows.append((held_out(name, kind) == "held out",
                         f"| {name} | {kind} | {held_out(name, kind)} | {d['plans']} | {fmt(p['rooms'])} | "
                         f"{fmt(p['doors'])} | {fmt(p['intersections'])} | {fmt(p['intersection_fp'])} | "
                         f"{fmt(p['names'])} | {fmt(p['adjacency'])} | {iou} | {d['s_per_plan']} |"))
    lines += ["## Held out: the headline (sets the segmenter was neither tuned nor trained on)", "", *header,
              *(line for out, line in rows if out), "",
              "## All sets (TP %; intersections also FP %; rooms by overlap: recall / precision at IoU 0.5)", "",
              *header, *(line for _, line in rows)]
    for name, sets in raw.items():
        lines += ["", f"## `{name}`", "", f"Command: `{sets['command']}`"]
        if "rerun" in sets:
            lines += ["", f"Rows rerun since: `{sets['rerun']}`"]
        for kind, d in sets.items():
            if kind in SET_NAMES and TopologyScore.from_dict(d).rooms.truth:
                lines += ["", f"### {SET_NAMES[kind]}: {d['plans']} plans ({held_out(name, kind)})", "",
                          TopologyScore.from_dict(d).table()]
    return "\n".join(lines) + "\n"


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--segmenters", default="classical")
    ap.add_argument("--weights", default="", help="name=FOLDER,... for networks trained outside the package")
    ap.add_argument("--n", type=int, default=50, help="hospital preset plans (0: none)")
    ap.add_argument("--residential", type=int, default=20, help="residential preset plans (0: none)")
    ap.add_argument("--families", type=int, default=6, help="varied plans per wall family (0: none)")
    ap.add_argument("--real", action="store_true", default=True, help="R3D test, CVC-FP validation, SIMP lab")
    ap.add_argument("--no-real", dest="real", action="store_false")
    ap.add_argument("--ocr", default="rapidocr")
    ap.add_argument("--ocr-cache", help="folder for cached whole-plan OCR texts")
    ap.add_argument("--data", default=str(DATA))
    ap.add_argument("--sets", help="comma-separated set names to run (e.g. cvc-val): only their rows are "
                                   "replaced, each segmenter's other rows kept")
    args = ap.parse_args()
    data = Path(args.data)
    weights = dict(w.split("=", 1) for w in args.weights.split(",") if w)
    json_path = RESULTS / "topology.json"
    ran = {}
    sets = [("hospital", args.n), ("residential", args.residential)]
    sets += [(f"varied-{f}", args.families) for f in WALL_FAMILIES]
    if args.real and data.is_dir():
        sets += [("r3d", 1), ("cvc-val", 1), ("simp-lab", 1)]
    if args.sets:
        sets = [(kind, n) for kind, n in sets if kind in args.sets.split(",")]
    old = json.loads(json_path.read_text()) if json_path.is_file() else {}
    for name in args.segmenters.split(","):
        params = {"weights": weights[name]} if name in weights else {}
        pipe = Pipeline.from_config(segmenter=name, ocr=args.ocr, segmenter_params=params)
        if args.ocr_cache:
            pipe.ocr = CachedOcr(pipe.ocr, Path(args.ocr_cache))
        command = (f"python benchmarks/topology.py --segmenters {name} --n {args.n} --residential {args.residential} "
                   f"--families {args.families} --ocr {args.ocr}" + ("" if args.real else " --no-real"))
        result = {"command": command}
        if args.sets:  # the segmenter's other rows stay as their run made them
            result = {**old.get(name, result), "rerun": f"{command} --sets {args.sets}"}
        for kind, n in sets:
            if n:
                result[kind] = run_set(pipe, kind, n, data)
                print(name, kind, held_out(name, kind), "\n" + TopologyScore.from_dict(result[kind]).table(),
                      result[kind].get("regions", ""), flush=True)
        ran[name] = result
    RESULTS.mkdir(exist_ok=True)  # read just before writing, so runs of other segmenters in parallel are kept
    raw = {**(json.loads(json_path.read_text()) if json_path.is_file() else {}), **ran}
    json_path.write_text(json.dumps(raw, indent=1) + "\n")
    (RESULTS / "topology.md").write_text(render(raw))


if __name__ == "__main__":
    main()
