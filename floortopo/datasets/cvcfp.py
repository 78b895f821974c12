"""CVC-FP (Heras et al. 2015): scanned plans ``<id>.png`` labelled by ``<id>_gt_<k>.svg`` polygons.

A CVC-FP ``Door`` polygon is the door's swing sector, not the opening in the wall; our door class is
the wall gap, so each door becomes the gap between the wall (and window) polygons beside its sector:
the wall lines closed along rows and along columns over the sector's size, kept where they touch
the sector. Rooms are the ``Room`` polygons less walls and openings. A ``Separation`` (a boundary
between two rooms with no wall: a kitchen open to the living room) is an opening, the paper's
class for a way through that is not a door: the two rooms stay two rooms, joined (door class in the
mask, as the networks learn openings; an opening of type "passage" in the truth map, as maps make
them, so Table III's doors are the doors the plan draws).

Splits are by drawing style (the id's family: ``Ia``, ``IIb``, ``image0``, ...), so a validation set
is a style the training set did not see; ``split="all"`` takes every plan listed in ``plans.txt``.
"""

from __future__ import annotations

import re
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np

from ..classes import DOOR, WALL, WINDOW
from ..errors import DatasetError, check_choice
from ..imageio import load_image
from .sample import PlanDataset, Sample

TYPE_NAMES = ("background", "room")
#: families kept for validation when ``split="val"`` (the rest are ``split="train"``)
VALIDATION_FAMILIES = ("IIb", "Ic")
#: a door's gap is at most this many wall thicknesses deep, unless its jambs are as deep
MAX_GAP_DEPTH = 2.5


def style_family(plan_id: str) -> str:
    """The drawing-style family of a CVC-FP id: its prefix before the first ``_`` (``IIa``, ``Ib``),
    ``image0`` for the large scans, ``p`` for ``p1``..``p4``, ``digits`` for the numbered plans."""
    if plan_id.isdigit():
        return "digits"
    if "_" in plan_id:
        return plan_id.split("_", 1)[0]
    return re.sub(r"\d+$", "", plan_id) or plan_id


class CVCFP(PlanDataset):
    """The CVC-FP plans under ``root`` listed in ``plans.txt``.

    Parameters
    ----------
    root : path
        Folder with ``plans.txt``, the images and their ``_gt_`` SVGs.
    split : {"all", "train", "val"}
        ``val`` holds the families in :data:`VALIDATION_FAMILIES`, ``train`` the others.
    with_maps : bool
        Derive each plan's truth map (rooms and doors; seconds on the large scans). Training needs
        only the masks.
    """

    name = "cvc-fp"

    def __init__(self, root, *, split: str = "all", with_maps: bool = True):
        check_choice("CVCFP", "split", split, ("all", "train", "val"))
        self.root = Path(root)
        self.with_maps = with_maps
        listing = self.root / "plans.txt"
        if not listing.is_file():
            raise DatasetError(f"CVC-FP plan list not found: {listing}")
        ids = [line.strip() for line in listing.read_text().splitlines() if line.strip()]
        if split != "all":
            ids = [i for i in ids if (style_family(i) in VALIDATION_FAMILIES) == (split == "val")]
        self.ids = ids

    def _files(self, sid: str) -> tuple[Path, Path]:
        images = [p for p in (self.root / f"{sid}.png", self.root / f"{sid}.jpg") if p.is_file()]
        labels = sorted(self.root.glob(f"{sid}_gt_*.svg"))
        if not images or not labels:
            raise DatasetError(f"CVC-FP plan {sid!r}: image or _gt_ SVG missing under {self.root}")
        return images[0], labels[0]

    def __getitem__(self, index: int) -> Sample:
        from .truth import truth_map_from_labels

        sid = self.ids[index]
        image_path, svg = self._files(sid)
        image = load_image(image_path)
        mask, rooms, passages = rasterise(parse_polygons(svg), image.shape[:2])
        room_types = (rooms > 0).astype(np.uint8)
        sample = Sample(sid, image, mask, room_types, rooms, TYPE_NAMES, None, self.name)
        if not self.with_maps:
            return sample
        fmap = truth_map_from_labels(sample, passages=passages)
        return Sample(sid, image, mask, room_types, rooms, TYPE_NAMES, fmap, self.name)


def parse_polygons(path: Path) -> list[tuple[str, np.ndarray]]:
    """``(class, (N, 2) float points)`` of every ``<polygon>`` in a CVC-FP SVG."""
    try:
        root = ET.parse(path).getroot()
    except (ET.ParseError, OSError) as exc:
        raise DatasetError(f"{path}: not a readable SVG ({exc})") from None
    out = []
    for elem in root.iter():
        if not elem.tag.endswith("polygon"):
            continue
        try:
            pts = np.array([[float(v) for v in p.split(",")] for p in elem.get("points", "").split()], float)
        except ValueError:
            raise DatasetError(f"{path}: polygon {elem.get('id')!r} has unreadable points") from None
        if len(pts) >= 3:
            out.append((elem.get("class", ""), pts))
    return out


def rasterise(polygons, shape) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(class mask, room instance labels, the (H, W) bool mask of the ``Separation`` openings) from
    CVC-FP polygons on an image of ``shape`` (a Separation is door class in the mask, a passage in a
    truth map: no door is drawn there)."""
    import cv2

    mask = np.zeros(shape, np.uint8)
    rooms = np.zeros(shape, np.int32)
    doors, separations = [], []
    for cls, pts in polygons:
        p = [np.round(pts).astype(np.int32)]
        if cls == "Wall":
            cv2.fillPoly(mask, p, WALL)
        elif cls == "Window":
            cv2.fillPoly(mask, p, WINDOW)
        elif cls == "Door":
            doors.append(pts)
        elif cls == "Separation":
            separations.append(p)
        elif cls == "Room":
            cv2.fillPoly(rooms, p, int(rooms.max()) + 1)
    from ..raster import ridge_width

    passages = np.zeros(shape, bool)
    for p in separations:  # where no wall is drawn
        sep = np.zeros(shape, np.uint8)
        cv2.fillPoly(sep, p, 1)
        passages |= (sep > 0) & (mask == 0)
    mask[passages] = DOOR
    thickness = ridge_width(mask == WALL) or 1.0
    for sector in doors:
        gap = door_gap(mask > 0, sector, thickness=thickness)
        mask[gap] = DOOR
    rooms[mask > 0] = 0
    return mask, grow_rooms(rooms, mask == 0, reach=1.5 * thickness), passages


def grow_rooms(rooms: np.ndarray, free: np.ndarray, *, reach: float) -> np.ndarray:
    """Room labels spread over the free pixels up to ``reach`` px from them (CVC-FP's room polygons
    often stop a few pixels short of the walls, so doors would touch no room)."""
    import cv2

    dist, nearest = cv2.distanceTransformWithLabels((rooms == 0).astype(np.uint8), cv2.DIST_L2, 5,
                                                    labelType=cv2.DIST_LABEL_PIXEL)
    # DIST_LABEL_PIXEL numbers the room pixels 1..n in scan order: look up each one's room
    lookup = np.concatenate([[0], rooms[rooms > 0]])
    out = rooms.copy()
    grow = free & (rooms == 0) & (dist <= reach)
    out[grow] = lookup[nearest[grow]]
    return out


def door_gap(barrier: np.ndarray, sector: np.ndarray, *, thickness: float) -> np.ndarray:
    """(H, W) bool: the opening in ``barrier`` (walls and windows) that a door's swing ``sector``
    stands in — the barrier closed along rows and along columns over the sector's size, in a window
    around the sector, kept in the pieces that touch the sector and are at most
    :data:`MAX_GAP_DEPTH` times the plan's wall ``thickness`` deep across the wall line (deeper
    pieces are a small room between two walls, closed over), or deeper where a jamb is a wall end as
    deep as the piece: a garden door in an exterior wall three times as thick as the plan's
    partitions. A small room's ends are the sides of long walls. Where closing finds no piece, the
    gap is read off the sector's edge (:func:`gap_along_sector_edge`)."""
    import cv2

    max_depth = MAX_GAP_DEPTH * thickness
    h, w = barrier.shape
    x0, y0 = np.floor(sector.min(0)).astype(int)
    x1, y1 = np.ceil(sector.max(0)).astype(int)
    size = int(max(x1 - x0, y1 - y0))
    pad = size + 4
    ax0, ay0, ax1, ay1 = max(0, x0 - pad), max(0, y0 - pad), min(w, x1 + pad), min(h, y1 + pad)
    out = np.zeros((h, w), bool)
    if ax1 <= ax0 or ay1 <= ay0:
        return out
    crop = barrier[ay0:ay1, ax0:ax1].astype(np.uint8)
    near = np.zeros_like(crop)
    cv2.fillPoly(near, [np.round(sector - [ax0, ay0]).astype(np.int32)], 1)
    near = cv2.dilate(near, np.ones((5, 5), np.uint8))
    length = int(1.3 * size) | 1
    best = None
    for axis, kernel in ((0, np.ones((1, length), np.uint8)), (1, np.ones((length, 1), np.uint8))):
        closed = cv2.morphologyEx(crop, cv2.MORPH_CLOSE, kernel) & (1 - crop)
        n, labels, stats, _ = cv2.connectedComponentsWithStats(closed, connectivity=4)
        # the pieces as if closed along rows: across columns, read the crop and its stats transposed
        rows, row_stats = (crop, stats) if axis == 0 else (crop.T, stats[:, [1, 0, 3, 2, 4]])
        depth = row_stats[:, cv2.CC_STAT_HEIGHT]
        touching = [k for k in np.unique(labels[(near > 0) & (labels > 0)])
                    if depth[k] <= max_depth or _ends_in_jamb(rows, row_stats[k])]
        piece = np.isin(labels, touching) & (labels > 0)
        # of the two directions, the gap is the one with more of its band beside the sector
        score = int((piece & (near > 0)).sum())
        if touching and (best is None or score > best[0]):
            best = (score, piece)
    if best is not None:
        out[ay0:ay1, ax0:ax1] = best[1]
    else:  # no closed piece: one jamb is the side of a wall, or missing
        out = gap_along_sector_edge(barrier, sector, thickness=thickness)
    return out


def gap_along_sector_edge(barrier: np.ndarray, sector: np.ndarray, *, thickness: float) -> np.ndarray:
    """(H, W) bool: the opening along the straight edge of a door's swing ``sector`` that lies on
    its wall — for openings that closing cannot find: a door between the sides of two walls (a
    recess's mouth), or beside a jamb the labels do not draw.

    The hinge is the vertex between the sector's two longest edges (both leaves; the rest is arc).
    Of the two, the wall's edge has barrier beyond its ends (its jambs) and little in the strip it
    spans. The strip lies on the side of the edge where the jambs run on, as deep as they do, at
    most ``thickness`` (the plan's walls).
    """
    pts = np.asarray(sector, float)
    if len(pts) < 3:
        return np.zeros(barrier.shape, bool)
    lengths = np.linalg.norm(np.roll(pts, -1, 0) - pts, axis=1)  # edge k runs from vertex k to k + 1
    hinge = int(np.argmax(lengths + np.roll(lengths, 1)))
    found = [_edge_gap(barrier, pts[hinge], end, thickness) for end in (pts[(hinge + 1) % len(pts)], pts[hinge - 1])]
    found = [f for f in found if f is not None]
    return max(found, key=lambda f: f[0])[1] if found else np.zeros(barrier.shape, bool)


def _edge_gap(barrier, hinge, end, thickness):
    """(score, gap) for the opening along the sector edge ``hinge``-``end``, or None where the edge
    has no jamb or runs along a wall (the open leaf against it)."""
    import cv2

    span = float(np.linalg.norm(end - hinge))
    if span < 2:
        return None
    u = (end - hinge) / span
    jambs = (hinge - 3 * u, end + 3 * u)
    best = None
    for normal in (np.array([-u[1], u[0]]), np.array([u[1], -u[0]])):
        runs = [r for r in (_run(barrier, j, normal, int(np.ceil(thickness))) for j in jambs) if r > 0]
        if runs and (best is None or (len(runs), min(runs)) > best[:2]):
            best = (len(runs), min(runs), normal)
    if best is None:
        return None
    jambs_found, depth, normal = best
    quad = np.round([hinge, end, end + depth * normal, hinge + depth * normal]).astype(np.int32)
    h, w = barrier.shape
    (x0, y0), (x1, y1) = np.clip(quad.min(0), 0, None), np.minimum(quad.max(0) + 1, (w, h))
    if x1 <= x0 or y1 <= y0:
        return None
    local = np.zeros((y1 - y0, x1 - x0), np.uint8)
    cv2.fillPoly(local, [quad - (x0, y0)], 1)
    inside = barrier[y0:y1, x0:x1][local > 0].mean() if local.any() else 1.0
    if inside > 0.5:
        return None
    gap = np.zeros((h, w), bool)
    gap[y0:y1, x0:x1] = (local > 0) & ~barrier[y0:y1, x0:x1]
    return jambs_found - inside, gap


def _run(barrier, start, direction, limit) -> int:
    """How far barrier runs from ``start`` (beginning within 2 px of it) along ``direction``, at most
    ``limit`` px; 0 where none begins there."""
    h, w = barrier.shape
    steps = np.arange(-2, limit + 1)
    xs = np.round(start[0] + steps * direction[0]).astype(int)
    ys = np.round(start[1] + steps * direction[1]).astype(int)
    ok = (xs >= 0) & (xs < w) & (ys >= 0) & (ys < h)
    on = np.zeros(len(steps), bool)
    on[ok] = barrier[ys[ok], xs[ok]]
    if not on[:5].any():
        return 0
    first = int(np.argmax(on[:5]))
    stop = int(np.argmin(on[first:])) if not on[first:].all() else len(on) - first
    return min(limit, max(1, first + stop - 2))


def _ends_in_jamb(barrier: np.ndarray, stat) -> bool:
    """Whether a gap piece closed along rows (``stat``: x, y, width, height, area) ends, at either
    side, in a wall end as deep as the piece: barrier across its rows that runs on along them at
    least the piece's depth (a small room closed over ends at the sides of walls thinner than it)."""
    x, y, w, h, _ = (int(v) for v in stat)
    rows = barrier[y:y + h] > 0
    for side in (rows[:, max(0, x - h):x][:, ::-1], rows[:, x + w:x + w + h]):
        if side.shape[1] < h:
            continue
        runs = np.where(side.all(axis=1), h, np.argmin(side, axis=1))  # barrier run from the end, per row
        if np.median(runs) >= h:
            return True
    return False
