"""Plans written by ``floortopo synth``: ``<id>.png``, ``<id>_mask.png`` and ``<id>.json``."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..errors import DatasetError
from ..imageio import load_image, load_mask
from ..mapschema import read_map
from .sample import PlanDataset, Sample

TYPE_NAMES = ("background", "room", "corridor")


class SyntheticPlans(PlanDataset):
    """A folder of synthetic plans; room instances come from rasterising the truth polygons."""

    name = "synthetic"

    def __init__(self, root):
        self.root = Path(root)
        if not self.root.is_dir():
            raise DatasetError(f"synthetic plan folder not found: {self.root}")
        self.ids = sorted(p.stem for p in self.root.glob("*.json"))
        if not self.ids:
            raise DatasetError(f"no plan JSON files in {self.root}")

    def __getitem__(self, index: int) -> Sample:
        import cv2

        sid = self.ids[index]
        image = load_image(self.root / f"{sid}.png")
        mask = load_mask(self.root / f"{sid}_mask.png")
        if mask.shape != image.shape[:2]:
            raise DatasetError(f"{sid}: mask size {mask.shape[::-1]} differs from the image's {image.shape[1::-1]}")
        fmap = read_map(self.root / f"{sid}.json")
        rooms = np.zeros(mask.shape, np.int32)
        room_types = np.zeros(mask.shape, np.uint8)
        spaces = fmap.nodes_of("corridor") + fmap.nodes_of("room")  # rooms drawn last: they fill corridor holes
        for label, node in enumerate(spaces, start=1):
            cv2.fillPoly(rooms, _points(node["polygon"]), label, cv2.LINE_8, 4)
            cv2.fillPoly(room_types, _points(node["polygon"]), TYPE_NAMES.index(node["kind"]), cv2.LINE_8, 4)
        rooms[mask > 0] = 0
        room_types[mask > 0] = 0
        ids = tuple(n["id"] for n in spaces)
        return Sample(sid, image, mask, room_types, rooms, TYPE_NAMES, fmap, self.name, ids)


def _points(polygon) -> np.ndarray:
    return np.round(np.array(polygon, float) * 16).astype(np.int32)[None]
