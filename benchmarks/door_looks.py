"""Door recall by how each door is drawn (the synthetic truth says: swing, arc, on the wall line, ...).

    python benchmarks/door_looks.py [--segmenters auto,unet] [--n 30]

Maps the first N varied synthetic plans of the tuning seed (5000) and of the test seed (777) with
each segmenter (OCR off) and counts, per door look, the truth doors a map's door matches (Table
III's matching). Writes benchmarks/results/door_looks.md.
"""

from __future__ import annotations

import argparse
import collections
from pathlib import Path

from floortopo.evaluate import match_nodes
from floortopo.pipeline import Pipeline
from floortopo.synth import generate_plan
from floortopo.synth.styles import DOOR_LOOKS

RESULTS = Path(__file__).parent / "results"
SEEDS = ((5000, "tuning"), (777, "held out"))


def door_counts(segmenter: str, seed: int, n: int) -> tuple[collections.Counter, collections.Counter, int]:
    """(found, total) per door look over the first ``n`` varied plans of ``seed``, and the false doors."""
    pipe = Pipeline.from_config(segmenter=segmenter, ocr="none")
    found, total, false = collections.Counter(), collections.Counter(), 0
    for i in range(n):
        plan = generate_plan("varied", seed, i)
        pred = pipe.run(plan.image).map
        matched = match_nodes(pred, plan.map)
        hit = set(matched.values())
        false += sum(d["id"] not in matched for d in pred.nodes_of("door"))
        for d in plan.map.nodes_of("door"):
            total[d["symbol"]] += 1
            found[d["symbol"]] += d["id"] in hit
    return found, total, false


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--segmenters", default="auto,unet")
    ap.add_argument("--n", type=int, default=30)
    args = ap.parse_args()
    head = "| segmenter | seed | set | " + " | ".join(DOOR_LOOKS) + " | all | false doors |"
    lines = [head, "|" + "---|" * (len(DOOR_LOOKS) + 5)]
    for name in args.segmenters.split(","):
        for seed, role in SEEDS:
            found, total, false = door_counts(name, seed, args.n)
            cells = [f"{100 * found[k] / total[k]:.1f} ({found[k]}/{total[k]})" if total[k] else "-" for k in DOOR_LOOKS]
            all_found, all_total = sum(found.values()), sum(total.values())
            lines.append(f"| {name} | {seed} | {role} | " + " | ".join(cells)
                         + f" | {100 * all_found / all_total:.1f} | {false} ({100 * false / all_total:.1f} %) |")
            print(lines[-1], flush=True)
    text = (f"# Door recall by door look\n\n`python benchmarks/door_looks.py --segmenters {args.segmenters} "
            f"--n {args.n}`: the first {args.n} varied synthetic plans of the tuning seed 5000 (the graph "
            "rules were chosen on it) and of the test seed 777 (held out), OCR off. A door look is how the "
            "generator drew the door (`floortopo.synth.styles.DOOR_LOOKS`): `swing` leaf and arc in a gap, "
            "`arc` arc only, `online` arc on an unbroken wall line, `bare` a plain gap, `double`, `sliding`, "
            "`mark` a coloured door mark. Cells: % of truth doors found (found / truth); false doors as a "
            "share of the truth doors.\n\n" + "\n".join(lines) + "\n")
    (RESULTS / "door_looks.md").write_text(text)


if __name__ == "__main__":
    main()
