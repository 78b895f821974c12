"""Where a route starts and ends: a node id, a room name or number, or the nearest place of a type."""

from __future__ import annotations

import difflib
import re

from ..errors import FloortopoError

#: ``nearest:TYPE`` -> words a room's name holds for that type ("exit" is an entrance opening)
PLACE_TYPES = {
    "wc": ("wc", "toilet", "toilets", "restroom", "lavatory", "washroom", "accessible wc"),
    "lift": ("lift", "lifts", "elevator", "elevators"),
    "stairs": ("stairs", "stair", "staircase", "stairwell"),
    "exit": (),
    "reception": ("reception", "lobby", "information"),
}


class PlaceError(FloortopoError, LookupError):
    """A route's start or goal names no place on the map, or names several."""


class NoRouteError(FloortopoError):
    """No route joins the start and the goal (or the map has no doors)."""


def normalise(text) -> str:
    """Case, spaces and punctuation dropped: ``"Staff Room"``, ``"staff-room"`` -> ``"staffroom"``."""
    return re.sub(r"[\W_]+", "", str(text or "")).lower()


def label(node: dict) -> str:
    """How a place is called in directions: its name, else its number, else its kind."""
    if node.get("name"):
        return str(node["name"])
    if node.get("number"):
        return f"room {node['number']}"
    if node["kind"] == "opening":
        return "the opening" if node.get("type") == "passage" else "the exit"
    return {"corridor": "the corridor", "room": "the unnamed room"}.get(node["kind"], f"the {node['kind']}")


def is_type(node: dict, kind: str) -> bool:
    """Whether ``node`` is a place of ``kind`` (a key of :data:`PLACE_TYPES`)."""
    if kind == "exit":
        return node["kind"] == "opening" and node.get("type") == "entrance"
    if node["kind"] not in ("room", "corridor"):
        return False
    words = PLACE_TYPES[kind]
    name = str(node.get("name") or "").lower()
    tokens = set(re.findall(r"[a-z]+", name))
    return node.get("type") == kind or any(w in tokens or (" " in w and w in name) for w in words)


def named_places(fmap) -> list[dict]:
    return [n for n in fmap.nodes if n["kind"] in ("room", "corridor") and (n.get("name") or n.get("number"))]


def find_place(fmap, query: str) -> dict:
    """The one room or corridor ``query`` names: its node id, its name or number (case, spaces and
    punctuation ignored), a unique part of its name, or a unique close spelling. Raises
    :class:`PlaceError` with the candidates when none or several fit."""
    if not isinstance(query, str) or not query.strip():
        raise PlaceError(f"a place must be a node id, room name or number, got {query!r}")
    ids = {n["id"]: n for n in fmap.nodes}
    if query in ids:
        return ids[query]
    key = normalise(query)
    places = named_places(fmap)
    for field in ("number", "name"):
        hits = [n for n in places if normalise(n.get(field)) == key]
        if len(hits) == 1:
            return hits[0]
        if len(hits) > 1:
            raise PlaceError(f"{query!r} names {len(hits)} places: {_listing(hits)}; give a room number or node id")
    part = [n for n in places if key and key in normalise(n.get("name"))]
    if len(part) == 1:
        return part[0]
    if part:
        raise PlaceError(f"{query!r} is not one place on this map; did you mean {_listing(part)}?")
    # a misspelling of the whole name or of one of its words ("Radiolgy", "Waitng")
    keys = {}
    for n in places:
        words = [normalise(n.get("name"))] + [normalise(w) for w in str(n.get("name") or "").split() if len(w) >= 3]
        for k in words:
            keys.setdefault(k, []).append(n)
    close = difflib.get_close_matches(key, list(keys), n=4, cutoff=0.75)
    guesses = list({id(n): n for c in close for n in keys[c]}.values())
    if len(guesses) == 1:
        return guesses[0]
    if guesses:
        raise PlaceError(f"{query!r} is not one place on this map; did you mean {_listing(guesses)}?")
    nearby = difflib.get_close_matches(key, list(keys), n=3, cutoff=0.4)
    hint = f"; did you mean {_listing(list({id(n): n for c in nearby for n in keys[c]}.values()))}?" if nearby else ""
    raise PlaceError(f"no place called {query!r} on this map ({len(places)} named places){hint}")


def _listing(nodes) -> str:
    def one(n):
        extra = [str(n[k]) for k in ("number",) if n.get(k) and n.get("name")]
        return f"{n.get('name') or n.get('number')!s} ({', '.join(extra + [n['id']])})"

    return ", ".join(one(n) for n in nodes[:6])
