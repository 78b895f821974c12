"""Room names printed on a real plan that its map attaches to the spaces they name: the issue's
criterion for public-building plans (at least 80 % of the printed names on room or corridor nodes,
each name on a space of its own).

    python benchmarks/names_real.py [--truth benchmarks/truth/cleveland_floor_1_names.json] [--map MAP.json]

Truth (``benchmarks/truth/*_names.json``): every name printed inside the building, hand-checked,
with a point in the space it names. A name is found when the smallest room or corridor polygon of
the map that holds its point (or the nearest within ``REACH`` px) carries it: every word of it,
lower-cased, in any order, a close spelling allowed (an OCR's "Maii Facilities" is Mail
Facilities), at most one word more; and no truth name before it took that node. Without ``--map``
the plan is mapped with the default command's pipeline. No rule was tuned on these plans' names
before the first run; say in the results which runs came after a change looked at on them. Writes
a section of benchmarks/results/names_real.md.
"""

from __future__ import annotations

import argparse
import difflib
import json
import re
import time
from pathlib import Path

DATA = Path(__file__).resolve().parents[2] / "shared" / "data"
HERE = Path(__file__).resolve().parent
#: a truth word is read when a word of the node's name is at least this alike (OCR's "Maii" is "Mail")
LIKE = 0.75
#: px from a name's point to the space it names, where the point falls on ink no space covers
REACH = 20


def words(text: str) -> list:
    return re.findall(r"[a-z]+", text.lower().replace("'s", ""))


def same_name(truth: str, name: str | None) -> bool:
    """Every word of the truth name in the node's name, in any order, and at most one word more
    (a name run together with its neighbour's is not the name)."""
    want, got = words(truth), words(name or "")
    alike = lambda a, b: difflib.SequenceMatcher(None, a, b).ratio() >= LIKE  # noqa: E731
    return bool(got) and len(got) <= len(want) + 1 and all(any(alike(w, g) for g in got) for w in want)


def node_at(fmap: dict, x: float, y: float) -> dict | None:
    """The smallest room or corridor polygon holding (x, y), else the nearest within ``REACH`` px
    (a point on the name's own letters may fall on ink that no space covers)."""
    from shapely.geometry import Point, Polygon

    point, holding, near = Point(x, y), [], []
    for n in fmap["nodes"]:
        if n["kind"] in ("room", "corridor") and len(n.get("polygon") or []) >= 3:
            shape = Polygon(n["polygon"]).buffer(0)
            if shape.contains(point):
                holding.append((shape.area, n["id"], n))
            elif shape.distance(point) <= REACH:
                near.append((shape.distance(point), n["id"], n))
    best = min(holding) if holding else min(near) if near else None
    return best[2] if best else None


def score(fmap: dict, names: list) -> list:
    """(truth name, the node at its point or None, found) per truth name, in order."""
    taken, rows = set(), []
    for t in names:
        node = node_at(fmap, t["x"], t["y"])
        found = node is not None and node["id"] not in taken and same_name(t["name"], node.get("name"))
        if found:
            taken.add(node["id"])
        rows.append((t["name"], node, found))
    return rows


def render(truth: dict, rows: list, how: str) -> str:
    found = sum(f for _, _, f in rows)
    lines = [f"## {truth['plan']}", "", how, "",
             f"**{found} of {len(rows)} printed names found ({100 * found / len(rows):.1f} %)**", "",
             "| printed name | map node at its point | its name | found |", "|---|---|---|---|"]
    for name, node, f in rows:
        lines.append(f"| {name} | {node['id'] if node else '(no space)'} | {(node or {}).get('name') or ''} | "
                     f"{'yes' if f else ''} |")
    return "\n".join(lines) + "\n"


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--truth", default=str(HERE / "truth" / "cleveland_floor_1_names.json"))
    ap.add_argument("--map", help="a map JSON of the plan (default: map it now with the default pipeline)")
    ap.add_argument("--note", default="", help="a line saying what was run, added under the heading")
    ap.add_argument("--out", default=str(HERE / "results" / "names_real.md"))
    args = ap.parse_args()
    truth = json.loads(Path(args.truth).read_text())
    if args.map:
        fmap, how = json.loads(Path(args.map).read_text()), f"Map: `{args.map}`."
    else:
        from floortopo.pipeline import Pipeline

        t0 = time.perf_counter()
        fmap = Pipeline.from_config({}).run(str(DATA / truth["plan"])).map.to_dict()
        how = f"Mapped with the default pipeline (segmenter auto, RapidOCR) in {time.perf_counter() - t0:.0f} s."
    rows = score(fmap, truth["names"])
    section = render(truth, rows, f"{how} {args.note}".strip())
    print(section)
    out = Path(args.out)
    head = "# Printed room names found on real plans\n\nHand-checked names (`benchmarks/truth/`), `benchmarks/names_real.py`.\n\n"
    old = out.read_text() if out.exists() else head
    kept = re.split(r"(?m)^## ", old)
    body = [s for s in kept[1:] if not s.startswith(truth["plan"])]
    out.write_text(kept[0] + "".join("## " + s for s in body) + section)


if __name__ == "__main__":
    main()
