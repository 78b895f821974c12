"""Stage 7: room names from OCR text (the paper's semantic matching), and what is not a name."""

from __future__ import annotations

import re

import numpy as np

_NUM = r"\d+(?:[.,]\d+)?"
_MARKS = r"[^\w\s]{0,3}"  # feet/inch marks, often read as ' " ° * ’ ”
_LENGTH = rf"{_NUM}\s*{_MARKS}\s*(?:{_NUM}\s*{_MARKS})?\s*(?:m|mm|cm|ft|in)?\.?"
DIMENSION = re.compile(rf"^\s*{_LENGTH}\s*[x×X*]\s*{_LENGTH}\s*$")
AREA = re.compile(rf"^\s*{_NUM}\s*(?:m2|m²|sq\.?\s*ft|sqft|sf|sq\.?\s*m|ft2|ft²)\.?\s*$", re.I)
ROOM_NUMBER = re.compile(r"^\s*[A-Z]?\d{2,5}[A-Z]?\s*$")
MEASURE = re.compile(rf"^\s*{_NUM}\s*(?:m|mm|cm)?\s*$")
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
    names = _attach_short_numbers([b for b in boxes if text_role(b.text) == "name"],
                                  [b for b in boxes if SHORT_NUMBER.match(b.text)])
    numbers = [b for b in boxes if text_role(b.text) == "number"]
    number = numbers[0].text.strip() if numbers else None
    if not names:
        if number:
            return number, number, numbers[0].centre
        return None, None, None
    names.sort(key=lambda b: b.bounds[1])
    block = _main_block(names)
    lines = [w for w in (clean_words(b.text) for b in block) if w]
    # a stacked line joins the name only if it has a word in it ("Station"), not misread figures ("39 55gt")
    lines = [w for k, w in enumerate(lines) if len(lines) == 1 or sum(c.isalpha() for c in w) >= 3
             or re.fullmatch(r"[A-Za-z]{1,2}", w) or SHORT_NUMBER.match(w)]
    text = " ".join(lines)
    if not text:
        return (number, number, numbers[0].centre) if number else (None, None, None)
    xs = [v for b in block for v in (b.bounds[0], b.bounds[2])]
    ys = [v for b in block for v in (b.bounds[1], b.bounds[3])]
    return text, number, ((min(xs) + max(xs)) / 2, (min(ys) + max(ys)) / 2)


def naming_texts(texts) -> list:
    """The texts that can name a room (the only ones :func:`name_of` reads), in order: names, room
    numbers and the short numbers it attaches to names."""
    return [t for t in texts if text_role(t.text) in ("name", "number") or SHORT_NUMBER.match(t.text)]


def _attach_short_numbers(names: list, short: list) -> list:
    """OCR often reads "Exam 1" as two boxes: a 1-2 digit number of the same text height just right
    of a name line joins that line; one under a name stacks with it (``_main_block`` joins stacked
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
_JUNK = re.compile(r"^[^A-Za-z]*$")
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


def _main_block(names: list) -> list:
    """The largest group of vertically stacked, horizontally overlapping lines."""
    groups: list[list] = []
    for b in names:
        x0, y0, x1, y1 = b.bounds
        for g in groups:
            gx0, _, gx1, gy1 = g[-1].bounds
            height = max(y1 - y0, g[-1].bounds[3] - g[-1].bounds[1])
            if y0 - gy1 < 0.8 * height and min(x1, gx1) - max(x0, gx0) > 0:
                g.append(b)
                break
        else:
            groups.append([b])
    return max(groups, key=lambda g: sum((b.bounds[3] - b.bounds[1]) * (b.bounds[2] - b.bounds[0]) for b in g))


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
