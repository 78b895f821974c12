"""The overlay picture of a map (the paper's Fig. 6 look): rooms, doors, intersections and the
three edge kinds in distinct colours, drawn over a faded plan."""

from __future__ import annotations

import numpy as np

from .mapschema import FloorMap

COLOURS = {  # RGB
    "room": (40, 120, 230), "corridor": (150, 150, 150), "door": (230, 50, 50), "opening": (250, 160, 30),
    "intersection": (30, 170, 60), "indoor": (40, 120, 230), "branch": (230, 50, 50), "trunk": (30, 170, 60),
}


def overlay(image: np.ndarray, fmap: FloorMap, *, rooms: np.ndarray | None = None) -> np.ndarray:
    """An (H, W, 3) uint8 RGB picture of ``fmap`` over ``image``; ``rooms`` tints room regions."""
    import cv2

    out = (0.45 * image.astype(np.float32) + 0.55 * 255).astype(np.uint8)
    if rooms is not None and rooms.max() > 0:
        rng = np.random.default_rng(0)
        palette = np.vstack([[255, 255, 255], rng.integers(150, 240, (int(rooms.max()), 3))]).astype(np.uint8)
        tint = palette[rooms]
        mask = rooms > 0
        out[mask] = (0.5 * out[mask] + 0.5 * tint[mask]).astype(np.uint8)
    scale = max(1.0, max(image.shape[:2]) / 1200)
    lw = max(1, int(round(2 * scale)))
    pos = {n["id"]: (n["x"], n["y"]) for n in fmap.nodes if "x" in n}
    for e in fmap.edges:
        if e["kind"] in COLOURS and e["source"] in pos and e["target"] in pos:  # the paper's three kinds
            p, q = (tuple(int(round(v)) for v in pos[k]) for k in (e["source"], e["target"]))
            cv2.line(out, p, q, COLOURS[e["kind"]], lw, cv2.LINE_AA)
    for n in fmap.nodes:
        if "x" not in n:
            continue
        c = (int(round(n["x"])), int(round(n["y"])))
        r = int(round({"room": 6, "corridor": 5, "door": 4, "opening": 3, "intersection": 5}[n["kind"]] * scale))
        if n["kind"] == "intersection":
            cv2.rectangle(out, (c[0] - r, c[1] - r), (c[0] + r, c[1] + r), COLOURS["intersection"], -1)
        else:
            cv2.circle(out, c, r, COLOURS[n["kind"]], -1, cv2.LINE_AA)
        if n["kind"] in ("room", "corridor") and n.get("name"):
            cv2.putText(out, n["name"][:24], (c[0] + r + 2, c[1] - r), cv2.FONT_HERSHEY_SIMPLEX, 0.4 * scale,
                        (20, 20, 20), max(1, int(scale)), cv2.LINE_AA)
    _collapse_banner(out, fmap, scale)
    return out


def _collapse_banner(out: np.ndarray, fmap: FloorMap, scale: float) -> None:
    """A red band across the top of ``out`` (in place) where the map says it has probably collapsed
    (see :func:`~floortopo.graph.plausibility.map_warnings`): whoever looks at the picture sees it."""
    import cv2

    from .graph.plausibility import collapse_warnings

    codes = [w["code"] for w in collapse_warnings(fmap)]
    if not codes:
        return
    text = "MAP MAY BE WRONG: " + ("rooms run together" if "lumped" in codes else "walls not read")
    size = 0.5 * scale
    (tw, th), base = cv2.getTextSize(text, cv2.FONT_HERSHEY_SIMPLEX, size, max(1, int(scale)))
    band = min(out.shape[0], th + base + int(8 * scale))
    out[:band] = (200, 30, 30)
    cv2.putText(out, text, (int(4 * scale), band - base - int(3 * scale)), cv2.FONT_HERSHEY_SIMPLEX, size,
                (255, 255, 255), max(1, int(scale)), cv2.LINE_AA)


def route_overlay(image: np.ndarray, fmap: FloorMap, path) -> np.ndarray:
    """The map's overlay with a route drawn over it: a thick line along ``path`` (node ids), the
    start in green and the goal in red."""
    import cv2

    out = overlay(image, fmap)
    pos = {n["id"]: (int(round(n["x"])), int(round(n["y"]))) for n in fmap.nodes if "x" in n}
    points = np.array([pos[p] for p in path if p in pos], np.int32)
    if len(points) == 0:
        return out
    scale = max(1.0, max(image.shape[:2]) / 1200)
    cv2.polylines(out, [points], False, (255, 255, 255), int(round(9 * scale)), cv2.LINE_AA)
    cv2.polylines(out, [points], False, (120, 0, 200), int(round(5 * scale)), cv2.LINE_AA)
    for p, colour in ((points[0], (0, 170, 0)), (points[-1], (220, 0, 0))):
        cv2.circle(out, tuple(int(v) for v in p), int(round(10 * scale)), colour, -1, cv2.LINE_AA)
    return out
