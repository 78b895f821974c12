"""A map's scale (metres per pixel) read off what a plan prints: room sizes (``4.50 x 2.08m``,
``14'9" x 6'10"``) matched against the extent of the room the text stands in, and dimension lines
(``3.68``, ``2160`` mm over a line between two ticks) against the span between their ticks."""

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


#: the median space of a floor plan at its scale lies within these m² (a scale that makes it a
#: tenth of a square metre read centimetre figures as millimetres)
ROOM_M2 = (1.0, 1000.0)


def plausible(fmap, m_per_px: float) -> bool:
    """Whether a scale gives the map's median room or corridor a floor area a room can have
    (true for a map with no spaces: nothing to judge it by)."""
    areas = [float(n["area_px"]) for n in fmap.nodes if n["kind"] in ("room", "corridor") and n.get("area_px")]
    if not areas:
        return True
    return ROOM_M2[0] <= float(np.median(areas)) * m_per_px ** 2 <= ROOM_M2[1]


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


#: a dimension's printed length alone in its text: "3.68", "26.34 m", "4,50", "2160" (mm), "450 mm"
LENGTH = re.compile(r"^\s*(\d+(?:[.,]\d+)?)\s*(mm|cm|m)?\s*$", re.IGNORECASE)


def parse_length(text: str) -> float | None:
    """The length (metres) a dimension text gives alone, or None. A bare whole number of 100 or more
    is millimetres, as CAD drawings print them; a bare decimal is metres.

    Examples
    --------
    >>> parse_length("3.68"), parse_length("26.34 m"), parse_length("2160"), parse_length("Ward 3")
    (3.68, 26.34, 2.16, None)
    """
    m = LENGTH.match(text)
    if not m:
        return None
    raw, unit = m.group(1), (m.group(2) or "").lower()
    value = float(raw.replace(",", "."))
    if unit == "mm" or (not unit and "." not in raw and "," not in raw and value >= 100):
        value /= 1000
    elif unit == "cm":
        value /= 100
    elif not unit and "." not in raw and "," not in raw:
        return None  # a bare small whole number is a room number or a label, not a length
    return value if value > 0 else None


def scale_from_dimension_lines(texts, rgb: np.ndarray) -> dict | None:
    """``{"m_per_px", "source": "dimension-line", "confidence", "lines"}`` from dimension lines with
    their length printed beside them, or None when there are none.

    For each horizontal text that is a length alone (:func:`parse_length`), the drawn line running
    under or over it (ink along the text's whole width, within two text heights) is followed to the
    tick marks (strokes across it) nearest either side of the text: the span between them is the
    length printed. Figures printed inside rooms, and figures that take another chain's line, give
    spans that agree with nothing, so the scale is the median of the largest set of values within
    5 % of one of them, and the confidence grows with that set's size: full where it holds
    half the values (or five), and under one half for two (two figures that agree may have measured
    one wrong line twice; three are needed for a scale the map uses)."""
    figures, values = _dimension_readings(texts, rgb)
    if not values:
        return None
    agreeing = _agreeing(values)
    scale = float(np.median([values[k] for k in agreeing]))
    out = {"m_per_px": round(scale, 6), "source": "dimension-line",
           "confidence": round(min(1.0, len(agreeing) / max(5.0, len(values) / 2)), 3), "lines": len(values)}
    if all(re.fullmatch(r"\s*\d+\s*", figures[k].text) for k in agreeing):
        out["figures"] = "mm"  # bare whole numbers: millimetres as CAD prints them, or centimetres
    return out


def dimension_figures(texts, rgb: np.ndarray) -> list:
    """The texts among ``texts`` that are figures of the plan's dimension lines: lengths over a line
    between two ticks (as :func:`scale_from_dimension_lines` reads them) whose spans agree on one
    scale, three or more (a room number over a wall line between two junctions gives a scale that
    agrees with nothing, unless by chance: 1 of some 250 room numbers on 21 synthetic plans). They
    measure the drawing, so they name no room, though a bare ``2160`` reads like a room number.
    (The class map does not tell a chain from a wall: networks read one drawn along a wardrobe's
    front as wall.)"""
    figures, values = _dimension_readings(texts, rgb)
    agreeing = _agreeing(values) if values else []
    return [figures[k] for k in agreeing] if len(agreeing) >= 3 else []


def _dimension_readings(texts, rgb: np.ndarray) -> tuple[list, list]:
    """(the level texts that are a length alone over or under a line between ticks, the metres a
    pixel each gives)."""
    from ..raster import dark_ink

    ink, figures, values = None, [], []
    for t in texts:
        metres = parse_length(t.text)
        x0, y0, x1, y1 = t.bounds
        if metres is None or x1 - x0 <= y1 - y0:
            continue
        ink = dark_ink(rgb) if ink is None else ink  # only for plans that print a length
        span = _dimension_span(ink, x0, y0, x1, y1)
        if span:
            figures.append(t)
            values.append(metres / span)
    return figures, values


def _agreeing(values: list) -> list:
    """The indices of the largest set of ``values`` within 5 % of one of them."""
    return max(([k for k, w in enumerate(values) if abs(w - v) <= 0.05 * v] for v in values), key=len)


def checked_scale(fmap, scale: dict | None) -> dict | None:
    """A dimension-line scale as the map can use it: as read where it gives the map's rooms a room's
    size (:func:`plausible`); read in centimetres where its figures were bare whole numbers taken as
    millimetres and only centimetres give rooms a room's size (French and Spanish plans print
    ``350`` for 3.50 m); else None."""
    if scale is None or plausible(fmap, scale["m_per_px"]):
        return scale
    if scale.get("figures") == "mm" and plausible(fmap, 10 * scale["m_per_px"]):
        return {**scale, "m_per_px": round(10 * scale["m_per_px"], 6), "figures": "cm"}
    return None


def _dimension_span(ink: np.ndarray, x0: float, y0: float, x1: float, y1: float) -> float | None:
    """Pixels between the ticks either side of a dimension text's centre, on the line nearest under
    or over the text; None when there is no such line with a tick each side."""
    h, w = ink.shape
    th = max(2, int(round(y1 - y0)))
    cx = int(round((x0 + x1) / 2))
    a, b = max(0, int(x0)), min(w, int(np.ceil(x1)))
    if b - a < 4:
        return None
    # rows from the text's middle outwards: OCR's box often takes in the line the figure sits on.
    # A line under the text has clear paper under it, one over the text clear paper over it
    mid = int(round((y0 + y1) / 2))
    rows = [(r, 3) for r in range(mid, int(y1) + 2 * th + 4)] + [(r, -3) for r in range(int(y0) - 2 * th - 4, mid)]
    for r, away in sorted(rows, key=lambda row: abs(row[0] - mid)):
        # a thin line (not a wall or the text's own strokes) along the text's whole width
        if not (4 <= r < h - 4) or ink[r, a:b].mean() < 0.9 or ink[r + away, a:b].mean() > 0.3:
            continue
        left, right = _tick(ink, r, cx, -1, longest=4 * th), _tick(ink, r, cx, 1, longest=4 * th)
        if left is not None and right is not None and right - left > b - a:
            return float(right - left)
    return None


def _tick(ink: np.ndarray, row: int, start: int, step: int, *, longest: int, reach: int = 3) -> int | None:
    """Walking along ``row`` from ``start`` by ``step`` while the line goes on (gaps of a pixel
    bridged), the first column with ink ``reach`` px both above and below the line: a tick. A stroke
    across longer than ``longest`` px is a wall the line meets, and ends the walk."""
    w = ink.shape[1]
    c, misses = start, 0
    while 0 <= c < w and misses <= 1:
        if ink[row - reach:row, c].all() and ink[row + 1:row + 1 + reach, c].all():
            col = ink[max(0, row - longest):row + longest + 1, c]
            return c if not col.all() else None
        misses = 0 if ink[row, c] else misses + 1
        c += step
    return None
