"""Stage 7: room names from OCR text (the paper's semantic matching), and what is not a name."""

from __future__ import annotations

import itertools
import re
from collections import Counter
from dataclasses import dataclass

import numpy as np

_NUM = r"\d+(?:[.,]\d+)?"
_MARKS = r"[^\w\s]{0,3}"  # feet/inch marks, often read as ' " ° * ’ ”
_LENGTH = rf"{_NUM}\s*{_MARKS}\s*(?:{_NUM}\s*{_MARKS})?\s*(?:m|mm|cm|ft|in)?\.?"
_SIZE = rf"{_LENGTH}\s*[x×X*]\s*{_LENGTH}"
# "4.50 x 2.08m", "(12'8\" x 11'2\")", and metric with imperial in brackets beside it
DIMENSION = re.compile(rf"^\s*(?:{_SIZE}|\(\s*{_SIZE}\s*\))\s*(?:\(\s*{_SIZE}\s*\))?\s*$")
AREA = re.compile(rf"^\s*{_NUM}\s*(?:m2|m²|sq\.?\s*ft|sqft|sf|sq\.?\s*m|ft2|ft²)\.?\s*$", re.I)
ROOM_NUMBER = re.compile(r"^\s*[A-Z]?\d{2,5}[A-Z]?\s*$")
MEASURE = re.compile(rf"^\s*{_NUM}\s*(?:m|mm|cm)?\s*$")
_CJK = "\u3040-\u30ff\u3400-\u4dbf\u4e00-\u9fff\uac00-\ud7af"  # kana, CJK ideographs, Hangul
#: a word: three letters, or two of a script that writes a word in a character or two (Chinese,
#: Japanese, Korean: 厨房, 客厅)
WORD = re.compile(rf"[^\W\d_]{{3}}|[{_CJK}]{{2}}")
#: a plan prints in CJK script where its CJK characters are at least this share of its Latin letters
CJK_SHARE = 0.25
CORRIDOR_WORDS = re.compile(r"\b(corridor|hall|hallway|passage|walkway|circulation)\b", re.I)


def text_role(text: str) -> str:
    """``"dimension"``, ``"area"``, ``"number"``, ``"measure"`` or ``"name"``.

    Examples
    --------
    >>> [text_role(t) for t in ("4.50 x 2.08m", "14'9\\" x 6'10\\"", "120 sq ft", "2504A", "Ward 3")]
    ['dimension', 'dimension', 'area', 'number', 'name']
    """
    if DIMENSION.match(text):
        return "dimension"
    if AREA.match(text):
        return "area"
    if ROOM_NUMBER.match(text):
        return "number"
    if MEASURE.match(text):
        return "measure"
    if sum(c.isalpha() for c in text) < 2:
        return "junk"  # a stray mark, arrow or furniture read as text
    return "name"


def stray_script(texts) -> list:
    """The texts among ``texts`` in CJK script on a plan that prints Latin letters (CJK characters
    under :data:`CJK_SHARE` of its Latin ones): OCR's Chinese model reads hatching and fixtures as
    characters (米米, レフ), which would name rooms."""
    cjk = [len(re.findall(f"[{_CJK}]", t.text)) for t in texts]
    latin = sum(len(re.findall("[A-Za-z]", t.text)) for t in texts)
    if sum(cjk) >= CJK_SHARE * latin:
        return []
    return [t for t, n in zip(texts, cjk) if n]


#: a room number printed this many times on one plan numbers no room
REPEATS = 3


def repeated_numbers(texts) -> list:
    """The texts among ``texts`` that read as room numbers but are printed :data:`REPEATS` times or
    more on the plan: type codes of doors and windows (Chinese CAD prints M0921 on every door 900 x
    2100 mm, C1818 on every such window), door widths, ceiling heights. A room's number is its own."""
    def key(t):
        return "".join(t.text.upper().split())

    numbers = [t for t in texts if text_role(t.text) == "number"]
    counts = Counter(key(t) for t in numbers)
    return [t for t in numbers if counts[key(t)] >= REPEATS]


def room_texts(texts, rooms: np.ndarray, *, search: int = 4) -> dict:
    """Texts grouped by the room label under their centre: ``{label: [TextBox, ...]}``."""
    h, w = rooms.shape
    out: dict = {}
    for t in texts:
        x, y = (int(round(v)) for v in t.centre)
        if not (0 <= x < w and 0 <= y < h):
            continue
        label = rooms[y, x]
        if label == 0:  # centre on a stroke of the wall or of the text itself: look around
            patch = rooms[max(0, y - search):y + search + 1, max(0, x - search):x + search + 1]
            vals = patch[patch > 0]
            label = np.bincount(vals).argmax() if vals.size else 0
        if label:
            out.setdefault(int(label), []).append(t)
    return out


def name_of(boxes) -> tuple[str | None, str | None, tuple | None]:
    """(name, number, centre of the name lines) from the texts of one room.

    Name lines are joined top to bottom when they stack (multi-line names); dimension and area
    strings are never names; a room number alone names the room.
    """
    numbers = [b for b in boxes if text_role(b.text) == "number"]
    number = numbers[0].text.strip() if numbers else None
    blocks = _name_blocks(boxes)
    if blocks and blocks[0][0]:  # the largest group of lines, unless it is all debris
        text, bounds, _ = blocks[0]
        return text, number, ((bounds[0] + bounds[2]) / 2, (bounds[1] + bounds[3]) / 2)
    return (number, number, numbers[0].centre) if number else (None, None, None)


def _name_blocks(boxes) -> list[tuple[str, tuple, float]]:
    """``(name, (x0, y0, x1, y1), text height)`` of each separate name among the texts of one space
    (groups of stacked lines, see :func:`_blocks`), the largest first; dimension and area strings
    are no names, and a block whose lines are all misread figures has the name ``""``."""
    names = _attach_short_numbers([b for b in boxes if text_role(b.text) == "name"],
                                  [b for b in boxes if SHORT_NUMBER.match(b.text)])
    names.sort(key=lambda b: b.bounds[1])
    out = []
    for block in _blocks(names):
        lines = [w for w in (clean_words(b.text) for b in block) if w]
        # a stacked line joins the name only if it has a word in it ("Station"), not misread figures ("39 55gt")
        lines = [w for w in lines if len(lines) == 1 or sum(c.isalpha() for c in w) >= 3
                 or re.fullmatch(r"[^\W\d_]{1,2}", w) or SHORT_NUMBER.match(w)]
        xs = [v for b in block for v in (b.bounds[0], b.bounds[2])]
        ys = [v for b in block for v in (b.bounds[1], b.bounds[3])]
        height = min(min(b.bounds[3] - b.bounds[1], b.bounds[2] - b.bounds[0]) for b in block)
        out.append((" ".join(lines), (min(xs), min(ys), max(xs), max(ys)), float(height)))
    return out


def separate_names(boxes, *, gap: float) -> tuple[list, bool]:
    """The boxes ``(x0, y0, x1, y1)`` of the names among one space's texts that name rooms of their
    own: each holding a :data:`WORD` (three letters, or two CJK characters), unlike the larger names
    before it, and at least ``gap`` text heights from each of them (see :func:`_name_blocks`; a
    second line OCR reads apart or a name printed twice is no second room). Where the space prints
    room areas ("12,07 m²"), an architect's plan gives each room one: only the name nearest each
    area figure counts (one area printed under "Séjour", "Salon" and "Entrée" is one room with three
    names). Returns those boxes and whether the space prints areas."""
    kept = []
    for text, bounds, height in _name_blocks(boxes):  # a block of debris ("") has no such word
        if not WORD.search(text) or any(text.lower() == t.lower() for t, _ in kept):
            continue
        if all(_box_gap(bounds, b) >= gap * height for _, b in kept):
            kept.append((text, bounds))
    areas = [b.bounds for b in boxes if text_role(b.text) == "area"]
    if areas and kept:
        nearest = {min(range(len(kept)), key=lambda k: _box_gap(kept[k][1], a)) for a in areas}
        kept = [kept[k] for k in sorted(nearest)]
    return [b for _, b in kept], bool(areas)


def _box_gap(a, b) -> float:
    dx = max(0.0, max(a[0], b[0]) - min(a[2], b[2]))
    dy = max(0.0, max(a[1], b[1]) - min(a[3], b[3]))
    return float(np.hypot(dx, dy))


def naming_texts(texts) -> list:
    """The texts that can name a room (the only ones :func:`name_of` reads), in order: names, room
    numbers and the short numbers it attaches to names."""
    return [t for t in texts if text_role(t.text) in ("name", "number") or SHORT_NUMBER.match(t.text)]


def _attach_short_numbers(names: list, short: list) -> list:
    """OCR often reads "Exam 1" as two boxes: a 1-2 digit number of the same text height just right
    of a name line joins that line; one under a name stacks with it (``_blocks`` joins stacked
    lines). Taller "digits" are furniture read as text."""
    from ..ocr.base import TextBox

    names = list(names)
    for s in short:
        sx0, sy0, sx1, sy1 = s.bounds
        for k, b in enumerate(names):
            x0, y0, x1, y1 = b.bounds
            height = y1 - y0
            if not 0.6 * height <= sy1 - sy0 <= 1.4 * height:
                continue
            if min(y1, sy1) - max(y0, sy0) > 0.5 * height and 0 <= sx0 - x1 <= 2 * height:
                quad = ((x0, min(y0, sy0)), (sx1, min(y0, sy0)), (sx1, max(y1, sy1)), (x0, max(y1, sy1)))
                names[k] = TextBox(f"{b.text} {s.text.strip()}", quad, min(b.score, s.score))
                break
            if 0 <= sy0 - y1 < height and min(sx1, x1) > max(sx0, x0):
                names.append(s)
                break
    return names


SHORT_NUMBER = re.compile(r"^\s*\d{1,2}[A-Za-z]?\s*$")
_JUNK = re.compile(r"^[\W\d_]*$")  # no letter of any script
_UNITS = {"m2", "m²", "sqft", "sq", "ft", "ft2", "m"}


def clean_words(text: str) -> str:
    """A name line without OCR debris: tokens with no letters go unless short numbers ("Ward 3");
    a leading zero before letters is an O ("0ffice"), a digit inside a word goes ("W2ard"), an
    underscore is a space ("Exam_2")."""
    words = []
    for w in text.replace("_", " ").split():
        if re.fullmatch(r"0[a-z]{2,}", w):
            w = "O" + w[1:]
        w = re.sub(r"(?<=[A-Za-z])\d(?=[a-z]{2,})", "", w)  # "W2ard": a digit inside a word is debris
        if _JUNK.match(w) and not SHORT_NUMBER.match(w):
            continue
        if sum(c.isalpha() for c in w) < 0.5 * len(w) and not re.fullmatch(r"[A-Za-z]?\d{1,3}[A-Za-z]?", w):
            continue  # "26...8."
        if (len(w) <= 2 and not w.isalnum()) or w.lower() in _UNITS:
            continue  # "[O", a lone "m2"
        words.append(w)
    return " ".join(words)


#: words of one line are at most this many text heights apart (hand lettering spaces them widely,
#: and a letter OCR drops widens the gap), stacked lines of one name at most this many; boxes within
#: SNAP degrees of level or upright are taken as level or upright, and lines as parallel
WORD_GAP = 2.0
LINE_GAP = 1.0
SNAP = 15


@dataclass
class _Line:
    """Words read along one line of a name: its reading direction ``u``, the direction of the next
    line ``n`` (``u`` turned a right angle clockwise), and its extent along each."""

    boxes: list
    u: np.ndarray
    n: np.ndarray
    along: tuple
    across: tuple

    @property
    def thickness(self) -> float:
        return self.across[1] - self.across[0]

    @property
    def size(self) -> float:
        return (self.along[1] - self.along[0]) * self.thickness

    def box(self):
        """The line as one text box: its words in reading order, the bounds of them all."""
        from ..ocr.base import TextBox

        words = sorted(self.boxes, key=lambda b: float(np.dot(b.centre, self.u)))
        pts = np.asarray([p for b in words for p in b.quad], float)
        (x0, y0), (x1, y1) = pts.min(axis=0), pts.max(axis=0)
        return TextBox(" ".join(b.text for b in words), ((x0, y0), (x1, y0), (x1, y1), (x0, y1)),
                       min(b.score for b in words))


def _reading(box) -> np.ndarray:
    """A text box's reading direction (unit vector) from its quad's long side: left to right, and
    bottom to top where it stands upright (as plans letter vertical text); within ``SNAP`` degrees of
    level or upright it is taken as level or upright (a scan is often askew). One or two characters,
    or a box under 1.3 times as long as it is thick, read left to right (a glyph is taller than wide)."""
    q = np.asarray(box.quad, float)
    a, b = q[1] - q[0], q[2] - q[1]
    if np.hypot(*b) > np.hypot(*a):
        a, b = b, a
    if len(box.text.strip()) < 3 or np.hypot(*a) < 1.3 * np.hypot(*b):
        return np.array([1.0, 0.0])
    u = a / np.hypot(*a)
    if abs(u[0]) < np.sin(np.radians(SNAP)):  # upright: reads upwards
        return np.array([0.0, -1.0])
    if abs(u[1]) < np.sin(np.radians(SNAP)):  # level, on a plan scanned a little askew
        return np.array([1.0, 0.0])
    return u if u[0] > 0 else -u


def _extent(boxes, v) -> tuple:
    proj = [float(np.dot(p, v)) for b in boxes for p in b.quad]
    return min(proj), max(proj)


def _lines(names: list) -> list:
    """Name boxes joined into lines: boxes read the same way, side by side along it, at most
    ``WORD_GAP`` text heights apart (OCR reads "Baggage Room" as two boxes as often as one)."""
    lines = []
    for b in names:
        u = _reading(b)
        n = np.array([-u[1], u[0]])
        lines.append(_Line([b], u, n, _extent([b], u), _extent([b], n)))
    joined = True
    while joined:  # until no two lines join: a line's words may come in any order
        joined = False
        for i, j in itertools.combinations(range(len(lines)), 2):
            if _same_line(lines[i], lines[j]):
                first, other = lines[i], lines.pop(j)
                first.boxes += other.boxes
                first.along, first.across = _extent(first.boxes, first.u), _extent(first.boxes, first.n)
                joined = True
                break
    return lines


def _parallel(u, v) -> bool:
    return abs(float(np.dot(u, v))) >= np.cos(np.radians(SNAP))


def _same_line(line: _Line, other: _Line) -> bool:
    if not _parallel(line.u, other.u):
        return False
    a0, a1 = _extent(other.boxes, line.u)
    c0, c1 = _extent(other.boxes, line.n)
    height = max(c1 - c0, line.thickness)
    if abs((c0 + c1 - sum(line.across)) / 2) >= 0.5 * height:
        return False
    overlap = min(a1, line.along[1]) - max(a0, line.along[0])  # one over the other is two lines
    return -WORD_GAP * height < overlap <= 0.5 * min(a1 - a0, line.along[1] - line.along[0])


def _blocks(names: list) -> list:
    """Groups of stacked lines (each next line under the last, overlapping it along its reading
    direction), each as one text box per line in reading order, the largest group first."""
    groups: list[list] = []
    for line in sorted(_lines(names), key=lambda ln: ln.across[0]):  # parallel lines share a frame
        for g in groups:
            last = g[-1]
            if not _parallel(line.u, last.u):
                continue
            c0, c1 = _extent(line.boxes, last.n)
            a0, a1 = _extent(line.boxes, last.u)
            height = max(c1 - c0, last.thickness)
            if last.across[0] < c0 and c0 - last.across[1] < LINE_GAP * height \
                    and min(a1, last.along[1]) - max(a0, last.along[0]) > 0:
                g.append(line)
                break
        else:
            groups.append([line])
    groups.sort(key=lambda g: -sum(line.size for line in g))  # stable: equal sizes keep their order
    return [[line.box() for line in g] for g in groups]


def is_corridor_name(name: str | None) -> bool:
    """"Corridor 2600", "Hall", "Passage B" — and OCR slips such as "Carridor" (close matches)."""
    import difflib

    if not name:
        return False
    if CORRIDOR_WORDS.search(name):
        return True
    words = re.findall(r"[a-z]{5,}", name.lower())
    return any(difflib.get_close_matches(w, ("corridor", "hallway", "passage", "walkway"), n=1, cutoff=0.75)
               for w in words)
