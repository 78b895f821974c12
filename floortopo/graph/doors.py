"""Stage 3: door regions and the spaces they join, by seeding from each door's boundary."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..raster import Parts, label_parts


@dataclass
class DoorRegion:
    centre: tuple  # (x, y)
    width: float  # px, the long side of the region
    rooms: tuple  # room labels it joins (two for a door, one for an exterior opening)
    kind: str  # "door", "opening", or "stray" (joins nothing: its pixels belong to its one room)
    type: str | None = None  # for openings: "window", "entrance" or "passage" (between two parts of a split space)
    pixels: tuple = ()  # (y0, x0, bool crop) of the region, so a stage can fill it in
    across: bool = False  # a door found through the wall it lies against (see find_doors)


def add_door_node(fmap, door: DoorRegion, room_id, *, opening_type: str | None = None) -> str:
    """Add ``door`` (not a stray) to ``fmap`` as its next ``door:N`` or ``opening:N`` node;
    ``room_id`` maps its room labels to node ids, ``opening_type`` overrides an opening's type.
    Returns the node's id."""
    nid = f"{door.kind}:{len(fmap.nodes_of(door.kind))}"
    node = {"id": nid, "kind": door.kind, "x": round(float(door.centre[0]), 2), "y": round(float(door.centre[1]), 2),
            "width": round(float(door.width), 1), "rooms": [room_id(r) for r in door.rooms]}
    if door.kind == "opening":
        node["type"] = opening_type or door.type
    fmap.add_node(node)
    return nid


#: a door mark on a wall's swing side is a bump at least this deep for its width; a network's smear
#: along a wall's face is thinner
BUMP_DEPTH = 0.3


def find_doors(door, window, rooms: np.ndarray, outside: np.ndarray, *,
               ring: int = 2, min_contact: int = 2, wall: np.ndarray | None = None,
               reach: int = 0) -> list[DoorRegion]:
    """Each opening region's boundary pixels look up the room labels next to it.

    ``door`` and ``window`` are (H, W) bool masks, or their :class:`~floortopo.raster.Parts` when
    they are labelled already (as :func:`~floortopo.graph.masks.denoise` returns them).

    A region touching two rooms is a door between the two with most contact; one touching a
    room and the outside is an exterior opening (window if segmented as one, else entrance).
    A region with one room on every side is returned as ``kind="stray"`` (the caller gives its
    pixels to that room); regions touching none are dropped. Given the ``wall`` mask and a
    ``reach`` (px), such a region pressed against a wall is first looked through it: a door drawn
    as a swing on an unbroken wall line is marked by a network on its swing side, so it touches
    one room and the wall, and the room it opens into lies across that wall (see
    :func:`_across_wall`).
    """
    import cv2

    out = []
    kernel = cv2.getStructuringElement(cv2.MORPH_CROSS, (3, 3))
    for mask, is_window in ((door, False), (window, True)):
        parts = mask if isinstance(mask, Parts) else label_parts(mask)
        labels, stats, cents = parts.labels, parts.stats, parts.centroids
        for i in range(1, parts.count + 1):
            x, y, w, h, _ = stats[i]
            pad = ring + 1
            y0, x0 = max(0, y - pad), max(0, x - pad)
            region = labels[y0:y + h + pad, x0:x + w + pad] == i
            grown = cv2.dilate(region.astype(np.uint8), kernel, iterations=ring) > 0
            edge = grown & ~region
            touched = rooms[y0:y + h + pad, x0:x + w + pad][edge]
            counts = np.bincount(touched)
            ids = np.flatnonzero(counts[1:]) + 1  # the rooms touched, ascending, and their contact
            counts = counts[ids]
            ids = ids[counts >= min_contact][np.argsort(-counts[counts >= min_contact])]
            outdoors = outside[y0:y + h + pad, x0:x + w + pad][edge].sum() >= min_contact
            pts = np.argwhere(region)[:, ::-1].astype(np.float32)
            (_, _), (a, b), _ = cv2.minAreaRect(pts) if len(pts) >= 3 else ((0, 0), (w, h), 0)
            centre = (float(cents[i][0]), float(cents[i][1]))
            width = float(max(a, b, 1.0))
            pixels = (y0, x0, region)
            if len(ids) >= 2:
                out.append(DoorRegion(centre, width, (int(ids[0]), int(ids[1])), "door", None, pixels))
                # an L- or T-shaped region at a corridor junction touches three spaces: keep each link
                counts = np.sort(counts[counts >= min_contact])[::-1]
                for extra, n in zip(ids[2:], counts[2:]):
                    if n >= 0.3 * counts[1]:
                        out.append(DoorRegion(centre, width, (int(ids[0]), int(extra)), "door", None, pixels))
            elif len(ids) == 1 and outdoors:
                kind = "window" if is_window else "entrance"
                out.append(DoorRegion(centre, width, (int(ids[0]),), "opening", kind, pixels))
            elif len(ids) == 1:  # the same space on every side: a band that does not divide anything
                bump = reach > 0 and wall is not None and min(a, b) >= BUMP_DEPTH * width
                other = _across_wall(labels, i, (x, y, w, h), wall, rooms, int(ids[0]), reach,
                                     max(min_contact, 0.4 * width)) if bump else None
                if other is None:
                    out.append(DoorRegion(centre, width, (int(ids[0]),), "stray", None, pixels))
                else:
                    out.append(DoorRegion(centre, width, (int(ids[0]), other), "door", None, pixels, across=True))
    return out


def _across_wall(labels: np.ndarray, index: int, box: tuple, wall: np.ndarray, rooms: np.ndarray, own: int,
                 reach: int, min_contact: float) -> int | None:
    """The room that door region ``index`` of ``labels`` (in ``box``, room ``own`` round it) reaches
    through the wall it lies against, within ``reach`` px of wall, touching at least ``min_contact``
    px of it; None when there is none (a blot inside a room, or a wall thicker than ``reach``)."""
    import cv2

    x, y, w, h = box
    pad = reach + 2
    y0, x0 = max(0, y - pad), max(0, x - pad)
    sl = (slice(y0, y + h + pad), slice(x0, x + w + pad))
    region = labels[sl] == index
    passable = (wall[sl] | region).astype(np.uint8)
    through = region.astype(np.uint8)
    kernel = cv2.getStructuringElement(cv2.MORPH_CROSS, (3, 3))
    for _ in range(reach):  # grown through wall pixels only
        through = cv2.dilate(through, kernel) & passable
    edge = (cv2.dilate(through, kernel) > 0) & (through == 0)
    counts = np.bincount(rooms[sl][edge], minlength=own + 1)
    counts[0] = counts[own] = 0
    best = int(np.argmax(counts))
    return best if counts[best] >= min_contact else None
