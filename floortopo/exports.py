"""Other formats of a map: GraphML (flat attributes) and GeoJSON in image pixel coordinates."""

from __future__ import annotations

import json

from .mapschema import FloorMap

PIXEL_FRAME = "image pixels: x right, y down, origin at the top-left corner (not geographic)"


def to_graphml(fmap: FloorMap) -> str:
    """GraphML text; list and dict attributes (polygons, rooms) become JSON strings, None is dropped."""
    import io

    import networkx as nx

    g = fmap.to_networkx()
    for _, data in list(g.nodes(data=True)) + [(None, d) for *_, d in g.edges(data=True)]:
        for key, value in list(data.items()):
            if value is None:
                del data[key]
            elif isinstance(value, (list, dict, tuple)):
                data[key] = json.dumps(value)
    g.graph = {k: v for k, v in g.graph.items() if isinstance(v, (str, int, float, bool))}
    buf = io.BytesIO()
    nx.write_graphml(g, buf)
    return buf.getvalue().decode("utf-8")


def to_geojson(fmap: FloorMap) -> dict:
    """A FeatureCollection: spaces as Polygons, other nodes as Points, edges as LineStrings."""
    features = []
    pos = {n["id"]: (n["x"], n["y"]) for n in fmap.nodes if "x" in n}
    for n in fmap.nodes:
        props = {k: v for k, v in n.items() if k not in ("polygon", "holes")}
        if n.get("polygon"):
            ring = [list(p) for p in n["polygon"]] + [list(n["polygon"][0])]
            holes = [[list(p) for p in h] + [list(h[0])] for h in n.get("holes", [])]
            geom = {"type": "Polygon", "coordinates": [ring] + holes}
        elif n["id"] in pos:
            geom = {"type": "Point", "coordinates": list(pos[n["id"]])}
        else:
            continue
        features.append({"type": "Feature", "id": n["id"], "geometry": geom, "properties": props})
    for e in fmap.edges:
        if e["source"] in pos and e["target"] in pos:
            geom = {"type": "LineString", "coordinates": [list(pos[e["source"]]), list(pos[e["target"]])]}
            features.append({"type": "Feature", "geometry": geom, "properties": dict(e)})
    return {"type": "FeatureCollection", "properties": {"units": "px", "coordinates": PIXEL_FRAME,
                                                         "width": fmap.width, "height": fmap.height},
            "features": features}
