"""Truth maps for datasets that only have label images (R3D): rooms and doors from the labels."""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from ..classes import DOOR
from ..mapschema import FloorMap


def truth_map_from_labels(sample, *, passages: np.ndarray | None = None) -> FloorMap:
    """Rooms are the sample's room instances; doors are opening regions touching two of them.

    Openings touching one room and the outside are exterior openings (R3D does not tell windows
    from entrances, so they are typed "window"). ``passages``, an (H, W) bool mask where the labels
    draw a boundary between two rooms and the plan no wall (CVC-FP's ``Separation``), makes the
    opening regions mostly inside it openings of type "passage", as maps make them, not doors.
    Intersections are not derivable and are absent.
    """
    from ..graph.doors import add_door_node, find_doors
    from ..graph.rooms import describe_region

    h, w = sample.mask.shape
    fmap = FloorMap(w, h)
    ids = {}
    for label in np.unique(sample.rooms):
        if label == 0:
            continue
        r = describe_region(sample.rooms, int(label))
        if r.area < 50:
            continue
        ids[int(label)] = f"room:{len(ids)}"
        node = {"id": ids[int(label)], "kind": "room", "x": r.centre[0], "y": r.centre[1], "name": None,
                "polygon": r.polygon, "area_px": r.area}
        types = sample.room_types[sample.rooms == label]
        if types.size:
            node["type"] = sample.type_names[int(np.bincount(types).argmax())]
        fmap.add_node(node)
    rooms = np.where(np.isin(sample.rooms, list(ids)), sample.rooms, 0)
    outside = (sample.room_types == 0) & (sample.mask == 0)
    no_windows = np.zeros_like(outside)
    for d in find_doors(sample.mask == DOOR, no_windows, rooms, outside):
        if d.kind == "stray":  # an opening that touches one room only joins nothing
            continue
        if d.kind == "door" and passages is not None and _mostly_inside(d, passages):
            add_door_node(fmap, replace(d, kind="opening", type="passage"), ids.__getitem__)
        else:
            add_door_node(fmap, d, ids.__getitem__, opening_type="window")
    return fmap


def _mostly_inside(door, mask: np.ndarray) -> bool:
    """Whether most of ``door``'s pixels lie in ``mask``."""
    y0, x0, crop = door.pixels
    return bool(mask[y0:y0 + crop.shape[0], x0:x0 + crop.shape[1]][crop].mean() > 0.5)
