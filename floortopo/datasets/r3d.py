"""R3D (Rent3D plans with DeepFloorplan's labels), read by the paper's split files."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..classes import DOOR, WALL
from ..errors import DatasetError, check_choice
from ..imageio import load_image
from .sample import PlanDataset, Sample, room_instances

#: R3D room-type colours, in type-index order (index 0 is background / outside)
ROOM_COLOURS = {
    "background": [(0, 0, 0)],
    "closet": [(192, 192, 224)],
    "bathroom": [(192, 255, 255)],
    "living": [(224, 255, 192)],
    "bedroom": [(255, 224, 128)],
    "hall": [(255, 160, 96)],
    "balcony": [(255, 224, 224)],
    "other": [(224, 224, 224), (224, 224, 128)],
}
TYPE_NAMES = tuple(ROOM_COLOURS)


class R3D(PlanDataset):
    """The R3D benchmark under ``root`` (``train.txt``/``test.txt`` and ``train/``, ``test/``).

    Examples
    --------
    >>> ds = R3D("../shared/data/r3d", split="test")  # doctest: +SKIP
    >>> len(ds), ds[0].mask.shape == ds[0].image.shape[:2]  # doctest: +SKIP
    (53, True)
    """

    name = "r3d"

    def __init__(self, root, *, split: str = "train"):
        check_choice("R3D", "split", split, ("train", "test"))
        self.root = Path(root)
        self.split = split
        split_file = self.root / f"{split}.txt"
        if not self.root.is_dir():
            raise DatasetError(f"R3D folder not found: {self.root}")
        if not split_file.is_file():
            raise DatasetError(f"R3D split file not found: {split_file}")
        self.ids = [line.strip() for line in split_file.read_text().splitlines() if line.strip()]
        missing = [i for i in self.ids if not (self.root / split / f"{i}.jpg").is_file()]
        if missing:
            raise DatasetError(
                f"{split_file} names {len(missing)} plans absent from {self.root / split}, e.g. {missing[0]}.jpg"
            )

    def __getitem__(self, index: int) -> Sample:
        sid = self.ids[index]
        folder = self.root / self.split
        image = load_image(folder / f"{sid}.jpg")
        wall = _binary(folder / f"{sid}_wall.png", image.shape)
        opening = _binary(folder / f"{sid}_close.png", image.shape)
        mask = np.zeros(image.shape[:2], np.uint8)
        mask[wall] = WALL
        mask[opening] = DOOR  # where wall and opening overlap, opening wins
        room_types = snap_room_colours(load_image(folder / f"{sid}_rooms.png"))
        return Sample(sid, image, mask, room_types, room_instances(room_types, mask), TYPE_NAMES, None, self.name)


def _binary(path: Path, shape) -> np.ndarray:
    if not path.is_file():
        raise DatasetError(f"R3D label file missing: {path}")
    arr = load_image(path)[:, :, 0]
    if arr.shape != shape[:2]:
        raise DatasetError(f"{path}: label size {arr.shape[::-1]} differs from the image's {shape[1::-1]}")
    return arr > 127


def snap_room_colours(rgb: np.ndarray) -> np.ndarray:
    """(H, W, 3) room-type colours → (H, W) uint8 type index, snapping each pixel to the nearest colour."""
    palette, index = [], []
    for i, colours in enumerate(ROOM_COLOURS.values()):
        for c in colours:
            palette.append(c)
            index.append(i)
    palette = np.array(palette, np.int32)
    dist = ((rgb[:, :, None, :].astype(np.int32) - palette[None, None]) ** 2).sum(-1)
    return np.array(index, np.uint8)[dist.argmin(-1)]
