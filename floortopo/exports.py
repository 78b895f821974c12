"""Other formats of a map: GraphML (flat attributes), GeoJSON in image pixel coordinates, and an
IMDF-style archive in metres (optionally georeferenced) that indoor-map tools read."""

from __future__ import annotations

import json

import numpy as np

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


# -- IMDF (Apple's Indoor Mapping Data Format): the files an indoor-map tool reads -----------------

EARTH_RADIUS = 6_378_137.0  # m, WGS 84
_CATEGORY_WORDS = {"restroom": ("wc", "toilet", "toilets", "restroom", "lavatory", "washroom"),
                   "elevator": ("lift", "elevator"), "stairs": ("stairs", "stair", "staircase"),
                   "lobby": ("lobby", "reception", "entrance"), "storage": ("store", "storage", "linen"),
                   "office": ("office", "admin"), "classroom": ("seminar", "classroom", "lecture")}


def _category(node: dict) -> str:
    if node["kind"] == "corridor":
        return "walkway"
    words = set(str(node.get("name") or "").lower().replace("/", " ").split())
    for category, keys in _CATEGORY_WORDS.items():
        if words & set(keys):
            return category
    return "room"


def _frame(fmap: FloorMap, origin, rotation: float):
    """Pixel (x right, y down) -> output coordinates: metres east / north of the plan's top-left
    corner, or WGS 84 longitude / latitude when ``origin`` (lon, lat of that corner) is given;
    ``rotation``: degrees clockwise from north to the plan's up."""
    import math

    m = fmap.m_per_px
    if m is None:
        from .errors import ConfigError

        raise ConfigError("an IMDF export is in metres: the map needs a scale (floortopo map --scale M_PER_PX, "
                          "or printed room sizes or dimension lines it can read)")
    th = math.radians(rotation)

    def to(x, y):
        """One point, or arrays of x and y, in the output frame (lists of two numbers / an (N, 2) array)."""
        x, y = np.asarray(x, float), np.asarray(y, float)
        right, up = x * m, -y * m
        east, north = right * math.cos(th) + up * math.sin(th), -right * math.sin(th) + up * math.cos(th)
        if origin is None:
            out = np.stack([east, north], -1).round(3)
        else:
            lon0, lat0 = origin
            lat = lat0 + np.degrees(north / EARTH_RADIUS)
            lon = lon0 + np.degrees(east / (EARTH_RADIUS * math.cos(math.radians(lat0))))
            out = np.stack([lon, lat], -1).round(9)
        return out.tolist() if out.ndim == 1 else out

    return to


def _feature_id(fmap: FloorMap, key: str) -> str:
    import uuid

    import hashlib

    digest = hashlib.sha1(json.dumps(fmap.to_dict(), sort_keys=True).encode()).hexdigest()
    return str(uuid.uuid5(uuid.uuid5(uuid.NAMESPACE_URL, f"floortopo:{digest}"), key))


def to_imdf(fmap: FloorMap, *, origin=None, rotation: float = 0.0) -> dict:
    """IMDF-style feature collections, ``{file name: FeatureCollection}``: one ``level``, a ``unit``
    per room and corridor, an ``opening`` per door and entrance (a line its width long on the unit
    boundary it stands on), an ``amenity`` point per named room; ``manifest.json`` says the frame."""
    from shapely import ops
    from shapely.geometry import Point, Polygon

    to = _frame(fmap, origin, rotation)
    level_id = _feature_id(fmap, "level")
    units, polys = [], {}
    for n in fmap.nodes:
        if n["kind"] not in ("room", "corridor") or len(n.get("polygon", ())) < 3:
            continue
        poly = Polygon(n["polygon"], [h for h in n.get("holes", []) if len(h) >= 3]).buffer(0)
        if poly.is_empty:
            continue
        if poly.geom_type != "Polygon":
            poly = max(poly.geoms, key=lambda g: g.area)
        polys[n["id"]] = poly
        units.append(_feature(_feature_id(fmap, n["id"]), "unit", _transform(poly, to),
                              {"category": _category(n), "name": {"en": n["name"]} if n.get("name") else None,
                               "alt_name": {"en": str(n["number"])} if n.get("number") else None,
                               "level_id": level_id, "display_point": {"type": "Point", "coordinates": to(n["x"], n["y"])},
                               "floortopo_id": n["id"]}))
    openings = []
    for n in fmap.nodes_of("door") + fmap.nodes_of("opening"):
        spaces = [polys[r] for r in n.get("rooms", ()) if r in polys]
        if not spaces:
            continue
        edge = _boundary_segment(spaces[0], Point(n["x"], n["y"]), float(n.get("width", 20.0)))
        category = "pedestrian" if n["kind"] == "door" or n.get("type") in ("entrance", "passage") else "window"
        openings.append(_feature(_feature_id(fmap, n["id"]), "opening", _transform(edge, to),
                                 {"category": category, "level_id": level_id,
                                  "floortopo_id": n["id"], "joins": list(n.get("rooms", ()))}))
    amenities = [_feature(_feature_id(fmap, "amenity:" + n["id"]), "amenity",
                          {"type": "Point", "coordinates": to(n["x"], n["y"])},
                          {"category": _category(n), "name": {"en": n["name"]}, "unit_ids": [_feature_id(fmap, n["id"])],
                           "floortopo_id": n["id"]})
                 for n in fmap.nodes if n["kind"] in ("room", "corridor") and n.get("name") and n["id"] in polys]
    outline = ops.unary_union(list(polys.values()))
    if not outline.is_empty:  # the level is the rooms with the walls between them closed
        grow = max(2.0, 0.01 * max(fmap.width, fmap.height))
        outline = outline.buffer(grow, join_style="mitre").buffer(-grow, join_style="mitre")
    level = [_feature(level_id, "level", _transform(outline, to) if not outline.is_empty else None,
                      {"category": "unspecified", "ordinal": 0, "name": {"en": "Level 0"}, "short_name": {"en": "0"},
                       "outdoor": False})]
    manifest = {"version": "1.0.0", "created": "floortopo", "language": "en",
                "coordinates": "WGS 84 longitude, latitude" if origin else
                "metres east, north of the plan's top-left corner (no georeference given)",
                "m_per_px": fmap.m_per_px, "rotation_deg": rotation, "origin": list(origin) if origin else None}
    collect = lambda fs: {"type": "FeatureCollection", "features": fs}  # noqa: E731
    return {"manifest.json": manifest, "level.geojson": collect(level), "unit.geojson": collect(units),
            "opening.geojson": collect(openings), "amenity.geojson": collect(amenities)}


def _feature(fid: str, feature_type: str, geometry, properties: dict) -> dict:
    return {"type": "Feature", "id": fid, "feature_type": feature_type, "geometry": geometry, "properties": properties}


def _transform(geom, to) -> dict:
    import shapely
    from shapely.geometry import mapping

    return mapping(shapely.transform(geom, lambda xy: to(xy[:, 0], xy[:, 1])))


def _boundary_segment(poly, centre, width: float):
    """A line ``width`` long on ``poly``'s boundary, centred where ``centre`` projects onto it."""
    from shapely.geometry import LineString

    ring = poly.exterior
    s = ring.project(centre)
    half = min(width / 2, ring.length / 4)
    pts = [ring.interpolate((s + d) % ring.length) for d in (-half, 0.0, half)]
    return LineString([(p.x, p.y) for p in pts])


def write_imdf(fmap: FloorMap, path, *, origin=None, rotation: float = 0.0) -> None:
    """An IMDF-style archive (a .zip of the files of :func:`to_imdf`), written atomically."""
    import io
    import zipfile

    from .imageio import write_atomic

    files = to_imdf(fmap, origin=origin, rotation=rotation)
    buf = io.BytesIO()
    with zipfile.ZipFile(buf, "w", zipfile.ZIP_DEFLATED) as zf:
        for name, doc in files.items():
            zf.writestr(name, json.dumps(doc, indent=1))
    write_atomic(path, buf.getvalue())
