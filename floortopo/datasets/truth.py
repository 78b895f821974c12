"""Truth maps for datasets that only have label images (R3D): rooms and doors from the labels."""

from __future__ import annotations

import numpy as np

from ..classes import DOOR
from ..mapschema import FloorMap


def truth_map_from_labels(sample) -> FloorMap:
    """Rooms are the sample's room instances; doors are opening regions touching two of them.

    Openings touching one room and the outside are exterior openings (R3D does not tell windows
    from entrances, so they are typed "window"). Intersections are not derivable and are absent.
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
        if d.kind != "stray":  # an opening that touches one room only joins nothing
            add_door_node(fmap, d, ids.__getitem__, opening_type="window")
    return fmap
