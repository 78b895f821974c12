"""A map's scale (metres per pixel) read off the room sizes a plan prints: ``4.50 x 2.08m``,
``14'9" x 6'10"``, matched against the extent of the room the text stands in."""

from __future__ import annotations

import re

import numpy as np

FOOT = 0.3048
_NUM = r"(\d+(?:[.,]\d+)?)"
_TIMES = r"\s*[xX×*]\s*"
#: "4.50 x 2.08m", "4.50m x 2.08m", "4,50 x 2,08 m"
METRIC = re.compile(_NUM + r"\s*(?:m(?![²2a-z]))?" + _TIMES + _NUM + r"\s*m(?![²2a-z])", re.IGNORECASE)
_FEET = r"(\d+)\s*['’′]\s*(?:(\d+(?:\.\d+)?)\s*(?:\"|”|″|''|’’)?)?"
#: 14'9" x 6'10", 14' x 6'
IMPERIAL = re.compile(_FEET + _TIMES + _FEET)
AGREE = 0.12  # the two sides of one room must give scales this close (relative) to count


def parse_dimensions(text: str) -> tuple[float, float] | None:
    """The two lengths (metres) a room-size text gives, or None when it gives none.

    Examples
    --------
    >>> parse_dimensions("4.50 x 2.08m")
    (4.5, 2.08)
    >>> [round(v, 3) for v in parse_dimensions("14'9\\" x 6'10\\"")]
    [4.496, 2.083]
    """
    m = METRIC.search(text)
    if m:
        a, b = (float(v.replace(",", ".")) for v in m.groups())
        return (a, b) if a > 0 and b > 0 else None
    m = IMPERIAL.search(text)
    if m:
        fa, ia, fb, ib = (float(v) if v else 0.0 for v in m.groups())
        a, b = (fa + ia / 12) * FOOT, (fb + ib / 12) * FOOT
        return (a, b) if a > 0 and b > 0 else None
    return None


def scale_from_room_sizes(fmap, texts) -> dict | None:
    """``{"m_per_px", "source": "dimension-text", "confidence", "rooms"}`` from the room-size texts
    among ``texts`` (OCR boxes), or None when no room's printed size fits its extent.

    Each size is matched to the room (or corridor) whose polygon holds the text's centre; of the two
    ways its lengths can pair with the room's width and height, the one whose two scales agree
    better is kept, when they agree within 12 %. The scale is the median over rooms; the confidence
    is the share of rooms within 5 % of it, less when fewer than three rooms printed a size."""
    from shapely.geometry import Point, Polygon

    spaces = [(Polygon(n["polygon"]).buffer(0), n) for n in fmap.nodes
              if n["kind"] in ("room", "corridor") and len(n.get("polygon", ())) >= 3]
    by_space = {}
    for t in texts:
        dims = parse_dimensions(t.text)
        if dims is None:
            continue
        pt = Point(*t.centre)
        for poly, node in spaces:
            if poly.contains(pt):
                by_space.setdefault(node["id"], (poly, dims))
                break
    values = []
    for poly, (a, b) in by_space.values():
        x0, y0, x1, y1 = poly.bounds
        w, h = x1 - x0, y1 - y0
        if w < 1 or h < 1:
            continue
        pairs = [(a / w, b / h), (a / h, b / w)]
        s1, s2 = min(pairs, key=lambda p: abs(p[0] - p[1]) / max(p))
        if abs(s1 - s2) / max(s1, s2) <= AGREE:
            values.append((s1 + s2) / 2)
    if not values:
        return None
    scale = float(np.median(values))
    agree = float(np.mean([abs(v - scale) / scale <= 0.05 for v in values]))
    confidence = agree * min(1.0, len(values) / 3)
    return {"m_per_px": round(scale, 6), "source": "dimension-text", "confidence": round(confidence, 3),
            "rooms": len(values)}
