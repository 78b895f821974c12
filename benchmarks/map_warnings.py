"""Do maps that have collapsed say so? Map warnings (``floortopo.graph.plausibility``) against room recall.

    python benchmarks/map_warnings.py [--sets r3d,cvc-val,varied] [--segmenters auto,classical] [--n 4]
    python benchmarks/map_warnings.py --sets r3d-train,synth,cvc-train --tuning   # what the rules were chosen on

Each plan is mapped (OCR off) and scored (Table III rooms; corridors count as rooms on R3D and
CVC-FP); the table counts, per set, the maps that find under half the plan's rooms, half to 80 %,
and more, and how many of each carry a collapse warning (``few_spaces`` or ``lumped``): a good
rule flags the first and not the last. Held-out sets: R3D test (``r3d``), CVC-FP validation
(``cvc-val``), synthetic test seed 777 of every varied wall family and the hospital preset
(``varied``, ``hospital``: ``--n`` plans each). Tuning sets (``--tuning``; see auto_candidates.py):
``r3d-train``, ``synth``, ``cvc-train`` (its first ``--n`` plans). Writes
benchmarks/results/map_warnings.md: a section per run (held out, or ``--tuning``, and its segmenters).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

from floortopo.evaluate import corridors_as_rooms, score_maps  # noqa: E402
from floortopo.graph.plausibility import COLLAPSE  # noqa: E402
from floortopo.pipeline import Pipeline  # noqa: E402

BANDS = ("under 50 %", "50-80 %", "80 % or more")


def plans(name: str, n: int):
    """(label, truth map, corridors-as-rooms, image) of one set's plans."""
    import topology
    from auto_candidates import plans as tuning_plans
    from floortopo.synth.styles import WALL_FAMILIES

    if name in ("r3d", "cvc-val"):
        for image, truth, rooms_only, _ in topology.plans(name, n, topology.DATA):
            yield name, truth, rooms_only, image
    elif name in ("varied", "hospital"):
        kinds = [f"varied-{f}" for f in WALL_FAMILIES] if name == "varied" else ["hospital"]
        for kind in kinds:
            for image, truth, rooms_only, _ in topology.plans(kind, n, topology.DATA):
                yield kind, truth, rooms_only, image
    else:
        for k, (truth, _, image) in enumerate(tuning_plans(name)):
            if name == "cvc-train" and k >= n:
                return
            yield name, truth, name != "synth", image


def band(recall: float) -> str:
    return BANDS[0] if recall < 0.5 else BANDS[1] if recall < 0.8 else BANDS[2]


def run(sets: list, segmenters: list, n: int) -> list[dict]:
    rows = []
    for seg in segmenters:
        pipe = Pipeline.from_config({"segmenter": seg, "ocr": "none"})
        for name in sets:
            for label, truth, rooms_only, image in plans(name, n):
                result = pipe.run(image)
                pred = corridors_as_rooms(result.map) if rooms_only else result.map
                rooms = score_maps(pred, truth).rooms
                codes = {w["code"] for w in result.map.meta.get("warnings", [])}
                rows.append({"segmenter": seg, "set": label, "band": band(rooms.tp / max(1, rooms.truth)),
                             "collapse": bool(codes & set(COLLAPSE)), "unreachable": "unreachable" in codes})
                print(seg, label, rows[-1]["band"], sorted(codes), flush=True)
    return rows


def table(rows: list) -> str:
    lines = ["| segmenter | set | plans | " + " | ".join(f"flagged of maps finding {b} of rooms" for b in BANDS)
             + " | maps with unreachable spaces |", "|---|---|---|---|---|---|---|"]
    keys = list(dict.fromkeys((r["segmenter"], r["set"]) for r in rows))
    for seg, name in keys:
        mine = [r for r in rows if (r["segmenter"], r["set"]) == (seg, name)]
        cells = []
        for b in BANDS:
            in_band = [r for r in mine if r["band"] == b]
            cells.append(f"{sum(r['collapse'] for r in in_band)} / {len(in_band)}")
        lines.append(f"| {seg} | {name} | {len(mine)} | " + " | ".join(cells)
                     + f" | {sum(r['unreachable'] for r in mine)} |")
    return "\n".join(lines)


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--sets", default="r3d,cvc-val,varied,hospital")
    ap.add_argument("--segmenters", default="auto")
    ap.add_argument("--n", type=int, default=4, help="plans per synthetic family (and CVC-FP training plans)")
    ap.add_argument("--tuning", action="store_true", help="the sets are tuning sets: write the tuning table")
    args = ap.parse_args()
    rows = run(args.sets.split(","), args.segmenters.split(","), args.n)
    text = table(rows)
    print(text)
    out = HERE / "results" / "map_warnings.md"
    head = f"## {'Tuning sets (the rules were chosen on these)' if args.tuning else 'Held out'}: {args.segmenters}"
    command = f"`python benchmarks/map_warnings.py {' '.join(sys.argv[1:])}`"
    sections = _sections(out.read_text() if out.is_file() else "")
    sections[head] = f"{head}\n\n{command}\n\n{text}\n"  # a run replaces its own section
    out.write_text(INTRO + "\n" + "\n".join(sections.values()))


INTRO = """# Map warnings: do collapsed maps say so?

A map that missed the plan's walls carries a warning (`map.meta["warnings"]`, printed by `floortopo map`):
`few_spaces` (two spaces or fewer) or `lumped` (one space holds 80 % of the floor or more); see
`floortopo/graph/plausibility.py`. Each cell: maps flagged / maps in that band of room recall (Table III
rooms, OCR off). A good rule flags the maps that find under half the rooms and leaves the rest alone.
`unreachable` (spaces no door joins to the rest) is a fact about the map, not a guess, and is counted apart.
"""


def _sections(text: str) -> dict:
    """The file's ``## `` sections by heading (each with its body)."""
    parts, out = text.split("\n## "), {}
    for part in parts[1:]:
        head = "## " + part.split("\n", 1)[0]
        out[head] = "## " + part.rstrip() + "\n"
    return out


if __name__ == "__main__":
    main()
