"""The ``floortopo.map/1`` document: one data model for predictions and truth alike.

Coordinates are pixels, x right and y down, origin at the top-left corner of the image.
Nodes and edges stay plain dicts so truth files can carry extra fields (a room's ``type``,
an intersection's match radius ``tol``); :func:`validate` checks what every stage relies on.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from pathlib import Path

from .errors import SchemaError

FORMAT = "floortopo.map/1"
NODE_KINDS = ("room", "corridor", "door", "opening", "intersection")
#: indoor: room-door; branch: door-intersection; trunk: intersection-intersection; along: door-door,
#: consecutive doors down one corridor chain (a walk between them need not go round by an intersection)
EDGE_KINDS = ("indoor", "branch", "trunk", "along")
OPENING_TYPES = ("window", "entrance", "passage")  # passage: an open way between two spaces, no door drawn
SPACE_KINDS = ("room", "corridor")
#: where a map's scale came from: given by the user, read off room dimension text, a dimension line
#: or a scale bar, or known (a synthetic plan's truth)
SCALE_SOURCES = ("user", "dimension-text", "dimension-line", "scale-bar", "truth")


@dataclass
class FloorMap:
    """A topological semantic map of one plan.

    Examples
    --------
    >>> m = FloorMap(100, 80)
    >>> m.add_node({"id": "room:0", "kind": "room", "x": 10.0, "y": 20.0, "name": None})
    >>> FloorMap.from_dict(m.to_dict()).nodes[0]["id"]
    'room:0'
    """

    width: int
    height: int
    nodes: list[dict] = field(default_factory=list)
    edges: list[dict] = field(default_factory=list)
    units: str = "px"
    meta: dict = field(default_factory=dict)  # free-form facts about the plan (a synthetic plan's style); "warnings":
    # [{"code", "message"}] where the map has probably collapsed (see graph.plausibility.map_warnings)
    scale: dict | None = None  # {"m_per_px", "source" (SCALE_SOURCES), "confidence" (0-1)}, when known

    @property
    def m_per_px(self) -> float | None:
        """Metres per pixel, or None when the map has no scale."""
        return float(self.scale["m_per_px"]) if self.scale else None

    # -- building -------------------------------------------------------------------------
    def add_node(self, node: dict) -> None:
        self.nodes.append(node)

    def add_edge(self, source: str, target: str, kind: str, length_px: float | None = None) -> None:
        edge = {"source": source, "target": target, "kind": kind}
        if length_px is not None:
            edge["length_px"] = round(float(length_px), 2)
        self.edges.append(edge)

    def nodes_of(self, kind: str) -> list[dict]:
        return [n for n in self.nodes if n["kind"] == kind]

    def node(self, node_id: str) -> dict:
        for n in self.nodes:
            if n["id"] == node_id:
                return n
        raise KeyError(node_id)

    # -- conversions ----------------------------------------------------------------------
    def to_dict(self) -> dict:
        doc = {
            "format": FORMAT,
            "image": {"width": int(self.width), "height": int(self.height)},
            "units": self.units,
            "nodes": self.nodes,
            "edges": self.edges,
        }
        if self.meta:
            doc["meta"] = self.meta
        if self.scale:
            doc["scale"] = self.scale
        return doc

    @classmethod
    def from_dict(cls, doc: dict) -> "FloorMap":
        validate(doc)
        return cls(
            width=int(doc["image"]["width"]),
            height=int(doc["image"]["height"]),
            nodes=[dict(n) for n in doc["nodes"]],
            edges=[dict(e) for e in doc["edges"]],
            units=doc.get("units", "px"),
            meta=dict(doc.get("meta", {})),
            scale=dict(doc["scale"]) if doc.get("scale") else None,
        )

    def to_json(self, *, indent: int | None = 1) -> str:
        doc = self.to_dict()
        validate(doc)
        return json.dumps(doc, indent=indent, ensure_ascii=False)

    def to_networkx(self):
        """A ``networkx.Graph`` with node attributes from the map; ``kind`` marks nodes and edges."""
        import networkx as nx

        g = nx.Graph(format=FORMAT, width=self.width, height=self.height, units=self.units)
        for n in self.nodes:
            g.add_node(n["id"], **{k: v for k, v in n.items() if k != "id"})
        for e in self.edges:
            g.add_edge(e["source"], e["target"], **{k: v for k, v in e.items() if k not in ("source", "target")})
        return g

    @classmethod
    def from_networkx(cls, g) -> "FloorMap":
        import networkx as nx

        data = nx.node_link_data(g, edges="edges")
        doc = {
            "format": FORMAT,
            "image": {"width": g.graph["width"], "height": g.graph["height"]},
            "units": g.graph.get("units", "px"),
            "nodes": data["nodes"],
            "edges": [{k: v for k, v in e.items() if k != "key"} for e in data["edges"]],
        }
        return cls.from_dict(doc)


def validate(doc: dict) -> None:
    """Raise :class:`SchemaError` naming the first node or edge that breaks the schema."""
    if not isinstance(doc, dict):
        raise SchemaError(f"a map document must be a JSON object, got {type(doc).__name__}")
    if doc.get("format") != FORMAT:
        raise SchemaError(f"expected format {FORMAT!r}, got {doc.get('format')!r}")
    image = doc.get("image")
    if not isinstance(image, dict) or not all(_is_size(image.get(k)) for k in ("width", "height")):
        raise SchemaError(f"'image' must be {{'width': int, 'height': int}}, got {image!r}")
    if doc.get("units", "px") != "px":
        raise SchemaError(f"units must be 'px', got {doc.get('units')!r}")
    if not isinstance(doc.get("meta", {}), dict):
        raise SchemaError(f"'meta' must be an object, got {doc.get('meta')!r}")
    warnings = doc.get("meta", {}).get("warnings", [])
    if not isinstance(warnings, list) or not all(isinstance(w, dict) and isinstance(w.get("code"), str) and
                                                 isinstance(w.get("message"), str) for w in warnings):
        raise SchemaError(f"'meta.warnings' must be a list of {{'code': str, 'message': str}}, got {warnings!r}")
    if doc.get("scale") is not None:
        _check_scale(doc["scale"])
    nodes, edges = doc.get("nodes"), doc.get("edges")
    if not isinstance(nodes, list) or not isinstance(edges, list):
        raise SchemaError("'nodes' and 'edges' must be lists")
    kinds = {}
    for node in nodes:
        _check_node(node, kinds)
        kinds[node["id"]] = node["kind"]
    for node in nodes:
        for room in node.get("rooms", ()) if node["kind"] in ("door", "opening") else ():
            if kinds.get(room) not in SPACE_KINDS:
                raise SchemaError(f"node {node['id']!r}: 'rooms' names {room!r}, which is not a room or corridor")
    for i, edge in enumerate(edges):
        _check_edge(i, edge, kinds)


def _check_scale(scale) -> None:
    if not isinstance(scale, dict) or not (_is_number(scale.get("m_per_px")) and scale["m_per_px"] > 0):
        raise SchemaError(f"'scale' must be {{'m_per_px': number > 0, 'source': ..., 'confidence': 0-1}}, got {scale!r}")
    if scale.get("source") not in SCALE_SOURCES:
        raise SchemaError(f"scale source must be one of {', '.join(SCALE_SOURCES)}, got {scale.get('source')!r}")
    conf = scale.get("confidence", 1.0)
    if not (_is_number(conf) and 0 <= conf <= 1):
        raise SchemaError(f"scale confidence must be a number in [0, 1], got {conf!r}")


def _is_size(v) -> bool:
    return isinstance(v, int) and not isinstance(v, bool) and v >= 0


def _is_number(v) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


def _check_node(node, kinds: dict) -> None:
    if not isinstance(node, dict) or not isinstance(node.get("id"), str):
        raise SchemaError(f"every node needs a string 'id', got {node!r:.80}")
    nid, kind = node["id"], node.get("kind")
    if nid in kinds:
        raise SchemaError(f"node {nid!r} appears twice")
    if kind not in NODE_KINDS:
        raise SchemaError(f"node {nid!r}: unknown kind {kind!r}; valid: {', '.join(NODE_KINDS)}")
    needs_point = kind != "corridor"
    if needs_point and not (_is_number(node.get("x")) and _is_number(node.get("y"))):
        raise SchemaError(f"node {nid!r}: a {kind} needs numeric 'x' and 'y'")
    if "polygon" in node:
        poly = node["polygon"]
        if not isinstance(poly, list) or not all(
            isinstance(p, (list, tuple)) and len(p) == 2 and all(map(_is_number, p)) for p in poly
        ):
            raise SchemaError(f"node {nid!r}: 'polygon' must be a list of [x, y] pairs")
    if kind == "corridor" and "polygon" not in node and not ("x" in node and "y" in node):
        raise SchemaError(f"node {nid!r}: a corridor needs a 'polygon' or 'x' and 'y'")
    if kind in ("room", "corridor") and node.get("name") is not None and not isinstance(node["name"], str):
        raise SchemaError(f"node {nid!r}: 'name' must be a string or null")
    if kind == "door":
        rooms = node.get("rooms")
        if not isinstance(rooms, list) or len(rooms) == 0:
            raise SchemaError(f"node {nid!r}: a door needs 'rooms', the ids of the spaces it joins")
    if kind == "opening":
        if node.get("type") not in OPENING_TYPES:
            raise SchemaError(f"node {nid!r}: an opening's 'type' must be one of {OPENING_TYPES}, got {node.get('type')!r}")
        if not isinstance(node.get("rooms", []), list):
            raise SchemaError(f"node {nid!r}: 'rooms' must be a list")
    if "width" in node and not _is_number(node["width"]):
        raise SchemaError(f"node {nid!r}: 'width' must be a number")


def _check_edge(i: int, edge, kinds: dict) -> None:
    if not isinstance(edge, dict):
        raise SchemaError(f"edge #{i} must be an object")
    src, dst, kind = edge.get("source"), edge.get("target"), edge.get("kind")
    for end in (src, dst):
        if end not in kinds:
            raise SchemaError(f"edge #{i} ({src!r} - {dst!r}): dangling end {end!r} is not a node")
    if kind not in EDGE_KINDS:
        raise SchemaError(f"edge #{i} ({src!r} - {dst!r}): unknown kind {kind!r}; valid: {', '.join(EDGE_KINDS)}")
    if "length_px" in edge and not (_is_number(edge["length_px"]) and edge["length_px"] >= 0):
        raise SchemaError(f"edge #{i} ({src!r} - {dst!r}): 'length_px' must be a non-negative number")


def read_map(path) -> FloorMap:
    """Load and validate a map JSON file."""
    path = Path(path)
    try:
        doc = json.loads(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise SchemaError(f"{path}: no such map file") from None
    except (UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise SchemaError(f"{path}: not valid JSON ({exc})") from None
    try:
        return FloorMap.from_dict(doc)
    except SchemaError as exc:
        raise SchemaError(f"{path}: {exc}") from None


def write_map(fmap: FloorMap, path) -> None:
    """Validate, then write atomically."""
    from .imageio import write_atomic

    write_atomic(path, fmap.to_json().encode("utf-8"))
