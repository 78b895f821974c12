"""CubiCasa5K: ``<id>/F1_scaled.png`` with its ``model.svg`` (polygons in the PNG's pixel frame)."""

from __future__ import annotations

import re
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np

from ..classes import DOOR, WALL, WINDOW
from ..errors import DatasetError
from ..imageio import load_image
from ..mapschema import FloorMap
from .sample import PlanDataset, Sample

TYPE_NAMES = ("background", "outdoor", "kitchen", "livingroom", "bedroom", "bath", "entry", "storage",
              "garage", "closet", "dining", "utility", "room", "undefined")
_ELEMENTS = ("Wall", "Door", "Window", "Space")
_NUMBER = r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?"


class CubiCasa5K(PlanDataset):
    """Plans in CubiCasa5K's layout: every folder under ``root`` holding a ``model.svg``."""

    name = "cubicasa5k"

    def __init__(self, root):
        self.root = Path(root)
        if not self.root.is_dir():
            raise DatasetError(f"CubiCasa5K folder not found: {self.root}")
        self.ids = sorted(p.parent for p in self.root.rglob("model.svg"))
        if not self.ids:
            raise DatasetError(f"no model.svg under {self.root}")

    def __getitem__(self, index: int) -> Sample:
        folder = self.ids[index]
        png = folder / "F1_scaled.png"
        if not png.is_file():
            raise DatasetError(f"CubiCasa5K plan image missing: {png}")
        image = load_image(png)
        elements = parse_svg(folder / "model.svg")
        mask, room_types, rooms, fmap = _rasterise(elements, image.shape[:2])
        sid = str(folder.relative_to(self.root))
        return Sample(sid, image, mask, room_types, rooms, TYPE_NAMES, fmap, self.name)


def parse_svg(path: Path) -> list[tuple[str, str, np.ndarray]]:
    """``(element, detail, polygon)`` for every wall, door, window and space; polygons in pixels."""
    try:
        root = ET.parse(path).getroot()
    except (ET.ParseError, OSError) as exc:
        raise DatasetError(f"{path}: not a readable SVG ({exc})") from None
    out: list = []
    _walk(root, np.eye(3), out)
    return out


def _walk(elem, matrix: np.ndarray, out: list) -> None:
    matrix = matrix @ _transform(elem.get("transform"))
    words = (elem.get("class") or "").split()
    if words and words[0] == "FixedFurniture":
        return  # furniture has its own "Doors" and panels that are not the plan's
    if words and words[0] in _ELEMENTS:
        poly = next((c for c in elem if c.tag.endswith("polygon")), None)
        if poly is not None:
            pts = np.array(re.findall(_NUMBER, poly.get("points", "")), float).reshape(-1, 2)
            pts = (matrix @ np.c_[pts, np.ones(len(pts))].T).T[:, :2]
            if len(pts) >= 3:
                out.append((words[0], " ".join(words[1:]), pts))
    for child in elem:
        _walk(child, matrix, out)


def _transform(text: str | None) -> np.ndarray:
    m = np.eye(3)
    if not text:
        return m
    for name, args in re.findall(r"(matrix|translate|scale)\s*\(([^)]*)\)", text):
        v = [float(x) for x in re.findall(_NUMBER, args)]
        t = np.eye(3)
        if name == "matrix" and len(v) == 6:
            t[:2] = [[v[0], v[2], v[4]], [v[1], v[3], v[5]]]
        elif name == "translate":
            t[:2, 2] = [v[0], v[1] if len(v) > 1 else 0.0]
        elif name == "scale":
            t[0, 0], t[1, 1] = v[0], v[1] if len(v) > 1 else v[0]
        m = m @ t
    return m


def _room_type(detail: str) -> int:
    word = detail.split()[0].lower() if detail else "undefined"
    return TYPE_NAMES.index(word) if word in TYPE_NAMES else TYPE_NAMES.index("undefined")


def _rasterise(elements, shape):
    import cv2

    mask = np.zeros(shape, np.uint8)
    room_types = np.zeros(shape, np.uint8)
    rooms = np.zeros(shape, np.int32)
    fmap = FloorMap(shape[1], shape[0])
    spaces = [(d, p) for e, d, p in elements if e == "Space"]
    for i, (detail, pts) in enumerate(spaces):
        poly = [np.round(pts).astype(np.int32)]
        cv2.fillPoly(room_types, poly, _room_type(detail))
        cv2.fillPoly(rooms, poly, i + 1)
        cx, cy = pts.mean(0)
        fmap.add_node({"id": f"room:{i}", "kind": "room", "x": float(cx), "y": float(cy), "name": None,
                       "type": TYPE_NAMES[_room_type(detail)], "polygon": pts.round(2).tolist()})
    for value, kind in ((WALL, "Wall"), (WINDOW, "Window"), (DOOR, "Door")):
        for e, _, pts in elements:
            if e == kind:
                cv2.fillPoly(mask, [np.round(pts).astype(np.int32)], value)
    rooms[mask > 0] = 0
    _add_openings(fmap, mask, rooms, room_types)
    return mask, room_types, rooms, fmap


def _add_openings(fmap, mask, rooms, room_types) -> None:
    """Door and window nodes, with the spaces each touches (found on the rasterised labels)."""
    from ..graph.doors import add_door_node, find_doors

    outside = (room_types == 0) & (mask == 0)
    for d in find_doors(mask == DOOR, mask == WINDOW, rooms, outside):
        if d.kind == "stray":
            continue
        add_door_node(fmap, d, lambda r: f"room:{r - 1}")
