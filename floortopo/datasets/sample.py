"""The one sample type every loader yields."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..classes import to_paper_classes


@dataclass(frozen=True)
class Sample:
    """One plan with its truth.

    Attributes
    ----------
    id : str
    image : (H, W, 3) ndarray of uint8, RGB
    mask : (H, W) ndarray of uint8 — 0 background, 1 wall, 2 door/opening, 3 window (where kept apart)
    room_types : (H, W) ndarray of uint8 — index into ``type_names`` (0 = not a room)
    rooms : (H, W) ndarray of int32 — room instance labels, 0 = no room
    type_names : tuple of str
    map : FloorMap or None — the truth map where the source has one
    source : str — the loader's name
    space_ids : tuple of str — map node id of each room label (label k is ``space_ids[k - 1]``), where known
    """

    id: str
    image: np.ndarray
    mask: np.ndarray
    room_types: np.ndarray
    rooms: np.ndarray
    type_names: tuple
    map: object = None
    source: str = ""
    space_ids: tuple = ()

    @property
    def paper_mask(self) -> np.ndarray:
        """The mask in the paper's three classes (windows counted as openings)."""
        return to_paper_classes(self.mask)


class PlanDataset:
    """Base of the loaders: a sequence of plans, one :class:`Sample` per index, over ``self.ids``."""

    ids: list

    def __len__(self) -> int:
        return len(self.ids)

    def __iter__(self):
        return (self[i] for i in range(len(self)))

    def __getitem__(self, index: int) -> Sample:
        raise NotImplementedError


def room_instances(room_types: np.ndarray, mask: np.ndarray) -> np.ndarray:
    """4-connected regions of room pixels (type > 0) that are neither wall nor opening."""
    import cv2

    free = ((room_types > 0) & (mask == 0)).astype(np.uint8)
    _, labels = cv2.connectedComponents(free, connectivity=4, ltype=cv2.CV_32S)
    return labels
