"""Shortest routes over a map's graph: room -> door -> corridor intersections -> ... -> door -> room."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..errors import ConfigError
from .places import PLACE_TYPES, NoRouteError, PlaceError, find_place, is_type, label


@dataclass
class Step:
    """One instruction: what to do at node ``at`` and how far to walk after it (in the route's unit)."""

    at: str
    turn: str  # left, right, straight, back or none
    distance: float
    text: str

    def to_dict(self) -> dict:
        return {"at": self.at, "turn": self.turn, "distance": self.distance, "text": self.text}


@dataclass
class Route:
    start: str  # node ids
    goal: str
    path: list  # node ids, start to goal, each joined to the next by a map edge
    length_px: float
    m_per_px: float | None = None
    steps: list = field(default_factory=list)

    @property
    def unit(self) -> str:
        return "m" if self.m_per_px else "px"

    def in_unit(self, px: float) -> float:
        """A length in pixels in the route's unit, rounded as directions say it."""
        return round(px * self.m_per_px, 1) if self.m_per_px else round(px)

    @property
    def length(self) -> dict:
        return {"value": self.in_unit(self.length_px), "unit": self.unit}

    def to_dict(self) -> dict:
        return {"from": self.start, "to": self.goal, "path": list(self.path), "length": self.length,
                "steps": [s.to_dict() for s in self.steps]}

    def text(self) -> str:
        """The directions as plain text, one step a line (for screen readers and speech)."""
        return "\n".join(s.text for s in self.steps)


def routing_graph(fmap, *, step_free: bool = False):
    """A ``networkx.Graph`` over the map's nodes, weighted by edge length (px).

    The map's edges join rooms to doors, doors to corridor intersections and to the next door down
    a corridor, intersections to each other. Exits (entrance openings) join the space they open
    from, so ``nearest:exit`` can be reached. ``step_free`` leaves out rooms that are stairs."""
    import networkx as nx
    from shapely.geometry import Point, Polygon

    g = nx.Graph()
    pos = {}
    for n in fmap.nodes:
        if "x" in n and not (step_free and is_type(n, "stairs")):
            g.add_node(n["id"], kind=n["kind"])
            pos[n["id"]] = (float(n["x"]), float(n["y"]))
    for e in fmap.edges:
        a, b = e["source"], e["target"]
        if a in pos and b in pos:
            length = e.get("length_px")
            if length is None:
                length = float(np.hypot(pos[a][0] - pos[b][0], pos[a][1] - pos[b][1]))
            if not g.has_edge(a, b) or length < g[a][b]["weight"]:
                g.add_edge(a, b, weight=float(length))
    inters = [n for n in fmap.nodes_of("intersection") if n["id"] in pos]
    for n in fmap.nodes_of("opening"):
        if n.get("type") != "entrance" or n["id"] not in pos:
            continue
        for sid in n.get("rooms", ()):
            space = fmap.node(sid)
            if space["kind"] == "room" and sid in pos:
                _link(g, pos, n["id"], sid)
            elif space["kind"] == "corridor" and len(space.get("polygon", ())) >= 3:
                poly = Polygon(space["polygon"]).buffer(2)
                inside = [i["id"] for i in inters if poly.contains(Point(i["x"], i["y"]))]
                if inside:
                    _link(g, pos, n["id"], min(inside, key=lambda i: _dist(pos[i], pos[n["id"]])))
    g.graph["pos"] = pos
    return g


def _link(g, pos, a, b) -> None:
    g.add_edge(a, b, weight=_dist(pos[a], pos[b]))


def _dist(p, q) -> float:
    return float(np.hypot(p[0] - q[0], p[1] - q[1]))


def resolve(fmap, query: str, graph, *, origin: str | None = None) -> str:
    """The node id a start or goal names (see :func:`~floortopo.navigation.places.find_place`);
    ``nearest:TYPE`` is the place of that type nearest ``origin`` along the graph."""
    import networkx as nx

    if isinstance(query, str) and query.lower().startswith("nearest:"):
        kind = query.split(":", 1)[1].strip().lower()
        if kind not in PLACE_TYPES:
            raise ConfigError(f"nearest: takes one of {', '.join(sorted(PLACE_TYPES))}, got {kind!r}")
        if origin is None:
            raise ConfigError("nearest:TYPE names a goal; the start must be a place")
        candidates = [n["id"] for n in fmap.nodes if is_type(n, kind) and n["id"] in graph and n["id"] != origin]
        if not candidates:
            raise PlaceError(f"this map has no place of type {kind!r} (named like {', '.join(PLACE_TYPES[kind]) or 'an entrance'})")
        dist = nx.single_source_dijkstra_path_length(graph, origin, weight="weight")
        reachable = [c for c in candidates if c in dist]
        if not reachable:
            raise NoRouteError(f"no {kind} can be reached from {origin}")
        return min(reachable, key=dist.__getitem__)
    node = find_place(fmap, query)
    if node["id"] not in graph:
        raise NoRouteError(f"{label(node)} ({node['id']}) is not on any step-free way" if graph.graph.get("step_free")
                           else f"{label(node)} ({node['id']}) has no position on the map")
    return node["id"]


def route(fmap, start: str, goal: str, *, step_free: bool = False, m_per_px: float | None = None) -> Route:
    """The shortest route from ``start`` to ``goal`` (node ids, names, numbers or ``nearest:TYPE``
    for the goal), with directions. ``m_per_px`` overrides the map's own scale; with neither,
    lengths are in pixels.

    Raises :class:`PlaceError` for an unknown or ambiguous place and :class:`NoRouteError` when no
    route joins them."""
    import networkx as nx

    from .directions import directions

    if not fmap.nodes_of("door") and not fmap.edges:
        raise NoRouteError("this map has no doors or edges to route over")
    g = routing_graph(fmap, step_free=step_free)
    g.graph["step_free"] = step_free
    a = resolve(fmap, start, g)
    b = resolve(fmap, goal, g, origin=a)
    if a == b:
        raise NoRouteError(f"the start and the goal are the same place ({a})")
    try:
        length, path = nx.single_source_dijkstra(g, a, b, weight="weight")
    except nx.NetworkXNoPath:
        why = " without stairs" if step_free else ""
        raise NoRouteError(f"no route{why} from {label(fmap.node(a))} ({a}) to {label(fmap.node(b))} ({b}): "
                           "no chain of doors joins them on this map") from None
    scale = m_per_px if m_per_px is not None else fmap.m_per_px
    if scale is not None and not scale > 0:
        raise ConfigError(f"m_per_px must be > 0, got {scale!r}")
    r = Route(a, b, list(path), float(length), scale)
    r.steps = directions(fmap, r, g)
    return r
