"""The truth map of a drawn layout, in the floortopo.map/1 schema."""

from __future__ import annotations

import numpy as np
from shapely.geometry import LineString, Point
from shapely.ops import polylabel

from ..mapschema import FloorMap


def truth_map(layout, drawing, labels: np.ndarray, matrix: np.ndarray) -> FloorMap:
    """Nodes for every space, opening and corridor node; indoor, branch and trunk edges."""
    (a, b, e), (c, d, f) = matrix.tolist()

    def pt(p):
        x, y = float(p[0]), float(p[1])
        return [round(float(a * x + b * y + e), 2), round(float(c * x + d * y + f), 2)]

    def ring(coords):
        return [pt(p) for p in list(coords)[:-1]]

    fmap = FloorMap(layout.width, layout.height)
    if drawing.px_per_m and any(s.extra_lines for s in layout.spaces):  # the scale the printed sizes imply
        fmap.scale = {"m_per_px": round(1 / drawing.px_per_m, 6), "source": "truth", "confidence": 1.0}
    areas = np.bincount(labels.ravel(), minlength=len(layout.spaces) + 1)
    ids, counters = {}, {"room": 0, "corridor": 0}
    for k, space in enumerate(layout.spaces):
        nid = f"{space.kind}:{counters[space.kind]}"
        counters[space.kind] += 1
        ids[k] = nid
        poly = space.polygon
        anchor = drawing.anchors.get(k) or polylabel(poly, 2).coords[0]
        node = {"id": nid, "kind": space.kind, "x": pt(anchor)[0], "y": pt(anchor)[1], "name": space.name,
                "type": space.type, "polygon": ring(poly.exterior.coords), "area_px": int(areas[k + 1])}
        if poly.interiors:
            node["holes"] = [ring(r.coords) for r in poly.interiors]
        if space.number:
            node["number"] = space.number
        if space.extra_lines:
            node["dimension_text"] = space.extra_lines[0]
        if k in drawing.name_boxes:
            x0, y0, x1, y1 = drawing.name_boxes[k]
            corners = np.array([pt(p) for p in ((x0, y0), (x1, y0), (x1, y1), (x0, y1))])
            node["name_box"] = [round(v, 2) for v in (*corners.min(0), *corners.max(0))]
        if k in layout.railings:
            node["railing"] = True
        fmap.add_node(node)
    net = layout.corridors
    for i, p in enumerate(net.nodes):
        fmap.add_node({"id": f"intersection:{i}", "kind": "intersection", "x": pt(p)[0], "y": pt(p)[1],
                       "tol": float(net.node_width(i)), "degree": net.degree(i)})
    for a_, b_, w in net.edges:
        length = float(np.hypot(*np.subtract(net.nodes[a_], net.nodes[b_])))
        fmap.add_edge(f"intersection:{a_}", f"intersection:{b_}", "trunk", length)
    _openings(fmap, layout, ids, pt)
    return fmap


def _openings(fmap, layout, ids, pt) -> None:
    from ..graph.topology import add_along_edges

    net = layout.corridors
    counts = {"door": 0, "opening": 0}
    along = {}
    for op in layout.openings:
        kind = "door" if op.kind == "door" else "opening"
        nid = f"{kind}:{counts[kind]}"
        counts[kind] += 1
        x, y = pt(op.centre)
        node = {"id": nid, "kind": kind, "x": x, "y": y, "width": round(float(op.width), 2),
                "rooms": [ids[s] for s in op.spaces], "symbol": op.symbol}
        if kind == "opening":
            node["type"] = "window" if op.kind == "window" else "entrance"
        fmap.add_node(node)
        if kind != "door":
            continue
        for s in op.spaces:
            if layout.spaces[s].kind == "room":
                fmap.add_edge(ids[s], nid, "indoor", _dist((x, y), _anchor(fmap, ids[s])))
        if any(layout.spaces[s].kind == "corridor" for s in op.spaces):
            k, edge = min(enumerate(net.edges), key=lambda e: LineString([net.nodes[e[1][0]], net.nodes[e[1][1]]]).distance(
                Point(*op.centre)))
            for end in edge[:2]:
                fmap.add_edge(nid, f"intersection:{end}", "branch", _dist(op.centre, net.nodes[end]))
            line = LineString([net.nodes[edge[0]], net.nodes[edge[1]]])
            along.setdefault((0, k), []).append((line.project(Point(*op.centre)), nid, (x, y)))
    add_along_edges(fmap, along)


def _anchor(fmap, nid):
    n = fmap.node(nid)
    return n["x"], n["y"]


def _dist(p, q) -> float:
    return float(np.hypot(p[0] - q[0], p[1] - q[1]))
