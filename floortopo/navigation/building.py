"""Buildings of several floors: a TOML file listing floor maps in order and the stairs and lifts
that join them; routes cross floors through those.

.. code-block:: toml

    [[floors]]
    name = "G"
    map = "ground.json"       # relative to this file
    scale = 0.02              # metres per pixel (optional: the map's own scale otherwise)

    [[floors]]
    name = "2"
    map = "level2.json"

    [[connections]]
    kind = "stairs"           # or "lift"
    nodes = ["G:Stairs", "2:Stairs"]   # FLOOR:place, a place as routes take it
    length = 8.0              # optional, metres (stairs 8, lifts 15 by default: a lift's wait)

Node ids in a building route are ``FLOOR:node id``. ``step_free`` leaves stairs out.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from ..errors import ConfigError
from .places import NoRouteError, PlaceError, find_place
from .route import Route, Step, routing_graph

CONNECTION_KINDS = {"stairs": 8.0, "lift": 15.0}  # default length, metres
PX_PER_M_WITHOUT_SCALE = 50.0  # floors with no scale at all: lengths stay pixels, joined at this rate


@dataclass
class Floor:
    name: str
    map: object  # FloorMap
    m_per_px: float | None


@dataclass
class Building:
    floors: list
    connections: list = field(default_factory=list)  # (kind, "F:node id", "F:node id", length in the unit)

    @property
    def unit(self) -> str:
        return "m" if all(f.m_per_px for f in self.floors) else "px"

    def floor(self, name: str) -> Floor:
        for f in self.floors:
            if f.name == name:
                return f
        raise PlaceError(f"no floor {name!r} in this building; floors: {', '.join(f.name for f in self.floors)}")

    def place(self, query: str) -> str:
        """``FLOOR: place`` (or a place found on exactly one floor) as ``FLOOR:node id``."""
        if not isinstance(query, str) or not query.strip():
            raise PlaceError(f"a place must be FLOOR: name, got {query!r}")
        head, sep, rest = query.partition(":")
        names = [f.name for f in self.floors]
        if sep and head.strip() in names:
            f = self.floor(head.strip())
            return f"{f.name}:{find_place(f.map, rest.strip())['id']}"
        hits = []
        for f in self.floors:
            try:
                hits.append(f"{f.name}:{find_place(f.map, query)['id']}")
            except PlaceError:
                continue
        if len(hits) == 1:
            return hits[0]
        if hits:
            raise PlaceError(f"{query!r} is on several floors ({', '.join(hits)}); write it as FLOOR: {query}")
        raise PlaceError(f"no place called {query!r} on any floor ({', '.join(names)}); write it as FLOOR: name")


def load_building(path) -> Building:
    """Read a building TOML file (see the module docstring); maps are read and validated."""
    import tomllib

    from ..mapschema import read_map

    path = Path(path)
    if not path.is_file():
        raise ConfigError(f"{path}: no such building file")
    try:
        doc = tomllib.loads(path.read_text(encoding="utf-8"))
    except (ValueError, UnicodeDecodeError) as exc:
        raise ConfigError(f"{path}: cannot parse ({exc})") from None
    unknown = set(doc) - {"floors", "connections"}
    if unknown:
        raise ConfigError(f"{path}: unknown key {sorted(unknown)[0]!r}; valid keys: connections, floors")
    floors = []
    for i, f in enumerate(doc.get("floors", [])):
        if not isinstance(f, dict) or not isinstance(f.get("name"), str) or not isinstance(f.get("map"), str):
            raise ConfigError(f"{path}: floors[{i}] needs a name and a map (strings), got {f!r}")
        fmap = read_map(path.parent / f["map"])
        scale = f.get("scale", fmap.m_per_px)
        if scale is not None and (isinstance(scale, bool) or not isinstance(scale, (int, float)) or scale <= 0):
            raise ConfigError(f"{path}: floors[{i}].scale must be metres per pixel > 0, got {scale!r}")
        floors.append(Floor(f["name"], fmap, float(scale) if scale else None))
    if not floors:
        raise ConfigError(f"{path}: a building needs at least one [[floors]] entry")
    if len({f.name for f in floors}) != len(floors):
        raise ConfigError(f"{path}: floor names must differ")
    building = Building(floors)
    for i, c in enumerate(doc.get("connections", [])):
        kind = c.get("kind") if isinstance(c, dict) else None
        if kind not in CONNECTION_KINDS or not isinstance(c.get("nodes"), list) or len(c["nodes"]) != 2:
            raise ConfigError(f"{path}: connections[{i}] needs kind (stairs or lift) and two nodes, got {c!r}")
        a, b = (building.place(n) for n in c["nodes"])
        metres = float(c.get("length", CONNECTION_KINDS[kind]))
        length = metres if building.unit == "m" else metres * PX_PER_M_WITHOUT_SCALE
        building.connections.append((kind, a, b, length))
    return building


def route_building(building: Building, start: str, goal: str, *, step_free: bool = False) -> Route:
    """The shortest route across the building's floors, with directions per floor and a step at
    each stairs or lift. Lengths are metres when every floor has a scale, else pixels."""
    import networkx as nx

    from .directions import directions

    g = nx.Graph()
    graphs = {}
    for f in building.floors:
        fg = routing_graph(f.map, step_free=step_free)
        graphs[f.name] = fg
        rate = f.m_per_px if building.unit == "m" else 1.0
        for a, b, data in fg.edges(data=True):
            g.add_edge(f"{f.name}:{a}", f"{f.name}:{b}", weight=data["weight"] * rate)
        g.add_nodes_from(f"{f.name}:{n}" for n in fg.nodes)
    for kind, a, b, length in building.connections:
        if kind == "stairs" and step_free:
            continue
        g.add_edge(a, b, weight=length, connection=kind)
    a, b = building.place(start), building.place(goal)
    for end in (a, b):
        if end not in g:
            raise NoRouteError(f"{end} is not on any {'step-free ' if step_free else ''}way")
    try:
        length, path = nx.single_source_dijkstra(g, a, b, weight="weight")
    except nx.NetworkXNoPath:
        raise NoRouteError(f"no route{' without stairs' if step_free else ''} from {start!r} to {goal!r}: no "
                           "stairs or lift joins their floors, or no doors join them") from None
    # the graph is weighted in the building's unit already: metres (a scale of 1) or pixels
    route = Route(a, b, path, float(length), 1.0 if building.unit == "m" else None)
    route.steps = _floor_steps(building, graphs, g, path, directions)
    return route


def _floor_steps(building, graphs, g, path, directions) -> list:
    """Directions floor by floor, with a step at each change of floor."""
    steps, run = [], [path[0]]
    for prev, node in zip(path, path[1:]):
        if g[prev][node].get("connection"):
            steps += _run_steps(building, graphs, run, directions)
            kind = g[prev][node]["connection"]
            floor = node.split(":", 1)[0]
            words = "Take the stairs" if kind == "stairs" else "Take the lift"
            steps.append(Step(prev, "none", 0.0, f"{words} to floor {floor}."))
            run = [node]
        else:
            run.append(node)
    return steps + _run_steps(building, graphs, run, directions)


def _run_steps(building, graphs, run, directions) -> list:
    floor_name = run[0].split(":", 1)[0]
    f = building.floor(floor_name)
    ids = [n.split(":", 1)[1] for n in run]
    if len(ids) < 2:
        return []
    sub = Route(ids[0], ids[-1], ids, 0.0, f.m_per_px)
    steps = directions(f.map, sub, graphs[floor_name])
    for s in steps:
        s.at = f"{floor_name}:{s.at}"
    if len(building.floors) > 1:
        steps[0].text = f"On floor {floor_name}: " + steps[0].text[0].lower() + steps[0].text[1:]
    return steps
