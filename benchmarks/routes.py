"""Route success: does a route on the predicted map go the way the route on the truth map goes?

    python benchmarks/routes.py [--segmenters classical] [--n 30] [--pairs 12] [--style hospital]

On synthetic plans with truth (test seed 777, never tuned on), room pairs are sampled and banded
short / medium / long by the tertiles of their truth route length (over all pairs of all plans).
Each pair is routed on the truth map and on the predicted map (its endpoints the predicted rooms
matched to the truth rooms); a route succeeds when the predicted route goes through the same
sequence of rooms and doors (rooms and doors matched as in the topology benchmark). A pair whose
endpoints were not found on the predicted map, or that has no route there, fails. OCR is off:
routes here are between matched rooms, not names. Results: benchmarks/results/routes.md.
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import numpy as np

from floortopo.evaluate import match_nodes
from floortopo.navigation import NoRouteError, route
from floortopo.navigation.directions import decision_points
from floortopo.pipeline import Pipeline
from floortopo.synth import generate_plan

RESULTS = Path(__file__).parent / "results"
TEST_SEED = 777
FLOORPLAN2GUIDE = {"short": 92, "medium": 77, "long": 62}  # route success %, Floorplan2Guide (2025)
TARGETS = {"short": 95, "medium": 90, "long": 85}


def signature(fmap, r) -> list:
    """The rooms and doors a route goes through, in order (doors only walked past are left out)."""
    kinds = {n["id"]: n["kind"] for n in fmap.nodes}
    return [r.path[i] for i in decision_points(fmap, r.path) if kinds[r.path[i]] in ("room", "door")]


def run(segmenter: str, style: str, n: int, pairs: int, rng) -> dict:
    pipe = Pipeline.from_config(segmenter=segmenter, ocr="none")
    trials = []  # (truth length, success)
    t0 = time.perf_counter()
    for i in range(n):
        plan = generate_plan(style, seed=TEST_SEED, index=i)
        pred = pipe.run(plan.image).map
        to_truth = match_nodes(pred, plan.map)
        from_truth = {t: p for p, t in to_truth.items()}
        rooms = [r["id"] for r in plan.map.nodes_of("room")]
        for _ in range(pairs):
            a, b = (str(x) for x in rng.choice(rooms, 2, replace=False))
            truth_route = route(plan.map, a, b)
            want = signature(plan.map, truth_route)
            ok = False
            if a in from_truth and b in from_truth:
                try:
                    got_route = route(pred, from_truth[a], from_truth[b])
                    got = [to_truth.get(x, f"unmatched:{x}") for x in signature(pred, got_route)]
                    ok = got == want
                except NoRouteError:
                    ok = False
            trials.append((truth_route.length_px, ok))
    return {"trials": trials, "s_per_plan": round((time.perf_counter() - t0) / max(1, n), 2)}


def bands(trials: list, edges) -> dict:
    out = {}
    for name, lo, hi in (("short", -np.inf, edges[0]), ("medium", edges[0], edges[1]), ("long", edges[1], np.inf)):
        sel = [ok for length, ok in trials if lo <= length < hi]
        out[name] = {"pairs": len(sel), "success": int(sum(sel))}
    return out


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--segmenters", default="classical")
    ap.add_argument("--style", default="hospital")
    ap.add_argument("--n", type=int, default=30, help="plans")
    ap.add_argument("--pairs", type=int, default=12, help="room pairs per plan")
    args = ap.parse_args()
    results = {}
    for name in args.segmenters.split(","):
        results[name] = run(name, args.style, args.n, args.pairs, np.random.default_rng(0))
    lengths = [length for r in results.values() for length, _ in r["trials"]]
    edges = np.percentile(lengths, [100 / 3, 200 / 3])
    command = f"python benchmarks/routes.py --segmenters {args.segmenters} --style {args.style} --n {args.n} --pairs {args.pairs}"
    lines = ["# Route success", "", f"Command: `{command}`", "",
             f"{args.n} synthetic {args.style} plans of test seed {TEST_SEED} (this seed was never tuned or trained "
             f"on; other seeds of the {args.style} preset were: `classical` was tuned on them, the networks trained "
             "on them), "
             f"{args.pairs} room pairs each, the same pairs for every segmenter. Bands by the truth route's length: "
             f"short < {edges[0]:.0f} px <= medium < {edges[1]:.0f} px <= long. Success: the route on the "
             "predicted map goes through the same rooms and doors as the route on the truth map (the route on "
             "the truth map succeeds by definition: 100 %). OCR off. Floorplan2Guide (2025) reports 92 / 77 / 62 %; "
             f"targets {TARGETS['short']} / {TARGETS['medium']} / {TARGETS['long']} %.", "",
             "| segmenter | short | medium | long | all | s/plan |", "|---|---|---|---|---|---|"]
    raw = {}
    for name, r in results.items():
        b = bands(r["trials"], edges)
        raw[name] = {"bands": b, "s_per_plan": r["s_per_plan"], "command": command}
        cells = [f"{100 * v['success'] / max(1, v['pairs']):.1f} ({v['success']}/{v['pairs']})" for v in b.values()]
        total = sum(v["success"] for v in b.values()), sum(v["pairs"] for v in b.values())
        lines.append(f"| {name} | {' | '.join(cells)} | {100 * total[0] / max(1, total[1]):.1f} | {r['s_per_plan']} |")
    lines.append("| Floorplan2Guide (their plans) | 92 | 77 | 62 | | |")
    RESULTS.mkdir(exist_ok=True)
    (RESULTS / "routes.md").write_text("\n".join(lines) + "\n")
    (RESULTS / "routes.json").write_text(json.dumps(raw, indent=1) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
