"""Scoring a predicted map against a truth map: the paper's Table III, plus names and adjacency.

Matching is one-to-one and greedy by distance:
- a predicted room matches the truth room whose polygon contains its (x, y);
- a door matches the nearest unmatched truth door within max(width, 12) px;
- an intersection matches the nearest unmatched truth intersection within its ``tol`` (the corridor
  width; 40 px where the truth gives none).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .mapschema import FloorMap

DEFAULT_TOL = 40.0


@dataclass
class Counts:
    truth: int = 0
    tp: int = 0
    fp: int = 0

    def add(self, other: "Counts") -> None:
        self.truth += other.truth
        self.tp += other.tp
        self.fp += other.fp


@dataclass
class TopologyScore:
    rooms: Counts = field(default_factory=Counts)
    doors: Counts = field(default_factory=Counts)
    intersections: Counts = field(default_factory=Counts)
    names_correct: int = 0
    names_total: int = 0  # matched truth rooms that have a name
    adjacency_correct: int = 0
    adjacency_total: int = 0  # matched doors

    def add(self, other: "TopologyScore") -> None:
        for k in ("rooms", "doors", "intersections"):
            getattr(self, k).add(getattr(other, k))
        self.names_correct += other.names_correct
        self.names_total += other.names_total
        self.adjacency_correct += other.adjacency_correct
        self.adjacency_total += other.adjacency_total

    def as_dict(self) -> dict:
        out = {}
        for k in ("rooms", "doors", "intersections"):
            c = getattr(self, k)
            out[k] = {"truth": c.truth, "tp": c.tp, "fp": c.fp}
        out["names"] = {"correct": self.names_correct, "total": self.names_total}
        out["adjacency"] = {"correct": self.adjacency_correct, "total": self.adjacency_total}
        return out

    @classmethod
    def from_dict(cls, d: dict) -> "TopologyScore":
        """Inverse of :meth:`as_dict`."""
        return cls(*(Counts(**d[k]) for k in ("rooms", "doors", "intersections")),
                   d["names"]["correct"], d["names"]["total"], d["adjacency"]["correct"], d["adjacency"]["total"])

    def percentages(self) -> dict:
        """TP % per node kind, FP % for intersections, names and adjacency (None where undefined)."""
        out = {k: _percent(getattr(self, k).tp, getattr(self, k).truth) for k in ("rooms", "doors", "intersections")}
        out["intersection_fp"] = _percent(self.intersections.fp, self.intersections.truth)
        out["names"] = _percent(self.names_correct, self.names_total)
        out["adjacency"] = _percent(self.adjacency_correct, self.adjacency_total)
        return out

    def table(self) -> str:
        """Rows as the paper's Table III (TP/truth and FP/truth), plus names and adjacency."""
        lines = ["| nodes | TP | FP | TP % | FP % |", "|---|---|---|---|---|"]
        for k in ("rooms", "doors", "intersections"):
            c = getattr(self, k)
            lines.append(f"| {k} | {c.tp}/{c.truth} | {c.fp}/{c.truth} | {_pct(c.tp, c.truth)} | {_pct(c.fp, c.truth)} |")
        lines.append(f"| names | {self.names_correct}/{self.names_total} | | {_pct(self.names_correct, self.names_total)} | |")
        lines.append(f"| adjacency | {self.adjacency_correct}/{self.adjacency_total} | | "
                     f"{_pct(self.adjacency_correct, self.adjacency_total)} | |")
        return "\n".join(lines)


def _percent(a: int, b: int) -> float | None:
    return 100 * a / b if b else None


def _pct(a: int, b: int) -> str:
    p = _percent(a, b)
    return "-" if p is None else f"{p:.1f}"


def match_nodes(pred: FloorMap, truth: FloorMap) -> dict:
    """``{predicted node id: truth node id}`` for the rooms and doors that match (the matching
    :func:`score_maps` counts)."""
    p_rooms, t_rooms = pred.nodes_of("room"), truth.nodes_of("room")
    p_doors, t_doors = pred.nodes_of("door"), truth.nodes_of("door")
    rooms = _match_rooms(p_rooms, t_rooms)
    doors = _match_points(p_doors, t_doors, lambda t: max(float(t.get("width", 0) or 0), 12.0))
    return {**{p_rooms[i]["id"]: t_rooms[j]["id"] for i, j in rooms.items()},
            **{p_doors[i]["id"]: t_doors[j]["id"] for i, j in doors.items()}}


def _match_rooms(p_rooms: list, t_rooms: list) -> dict:
    from shapely.geometry import Point, Polygon

    polys = [Polygon(r["polygon"]).buffer(0) if len(r.get("polygon", [])) >= 3 else None for r in t_rooms]
    pairs = []
    for i, p in enumerate(p_rooms):
        pt = Point(p["x"], p["y"])
        for j, (t, poly) in enumerate(zip(t_rooms, polys)):
            if poly is not None and poly.contains(pt):
                pairs.append((float(np.hypot(p["x"] - t["x"], p["y"] - t["y"])), i, j))
    return _greedy(pairs)


def corridors_as_rooms(fmap: FloorMap) -> FloorMap:
    """``fmap`` with its corridors relabelled rooms, in place: for truth that has no corridors (R3D,
    CVC-FP label every enclosed space a room), so a corridor found is scored as the room it is there."""
    for node in fmap.nodes:
        if node["kind"] == "corridor":
            node["kind"] = "room"
    return fmap


def score_maps(pred: FloorMap, truth: FloorMap) -> TopologyScore:
    """Table III counts for one plan."""
    score = TopologyScore()
    t_rooms = truth.nodes_of("room")
    p_rooms = pred.nodes_of("room")
    room_match = _match_rooms(p_rooms, t_rooms)
    score.rooms = Counts(len(t_rooms), len(room_match), len(p_rooms) - len(room_match))
    for i, j in room_match.items():
        truth_name = t_rooms[j].get("name")
        if truth_name:
            score.names_total += 1
            score.names_correct += _norm(p_rooms[i].get("name")) == _norm(truth_name)
    door_match = _match_points(pred.nodes_of("door"), truth.nodes_of("door"),
                               lambda t: max(float(t.get("width", 0) or 0), 12.0))
    score.doors = Counts(len(truth.nodes_of("door")), len(door_match), len(pred.nodes_of("door")) - len(door_match))
    space_map = {p_rooms[i]["id"]: t_rooms[j]["id"] for i, j in room_match.items()}
    p_doors, t_doors = pred.nodes_of("door"), truth.nodes_of("door")
    for i, j in door_match.items():
        score.adjacency_total += 1
        got = sorted(_space_key(r, pred, space_map) for r in p_doors[i]["rooms"])
        want = sorted(_space_key(r, truth, None) for r in t_doors[j]["rooms"])
        score.adjacency_correct += got == want
    inter = _match_points(pred.nodes_of("intersection"), truth.nodes_of("intersection"),
                          lambda t: float(t.get("tol", DEFAULT_TOL)))
    n_t, n_p = len(truth.nodes_of("intersection")), len(pred.nodes_of("intersection"))
    score.intersections = Counts(n_t, len(inter), n_p - len(inter))
    return score


def _space_key(node_id: str, fmap: FloorMap, space_map: dict | None) -> str | None:
    kind = fmap.node(node_id)["kind"]
    if kind == "corridor":
        return "corridor"
    if space_map is None:
        return node_id
    return space_map.get(node_id, f"unmatched:{node_id}")


def _match_points(pred: list, truth: list, radius) -> dict:
    pairs = []
    for i, p in enumerate(pred):
        for j, t in enumerate(truth):
            d = float(np.hypot(p["x"] - t["x"], p["y"] - t["y"]))
            if d <= radius(t):
                pairs.append((d, i, j))
    return _greedy(pairs)


def _greedy(pairs) -> dict:
    """One-to-one matching, nearest pairs first: {pred index: truth index}."""
    used_p, used_t, out = set(), set(), {}
    for _, i, j in sorted(pairs):
        if i not in used_p and j not in used_t:
            out[i] = j
            used_p.add(i)
            used_t.add(j)
    return out


def _norm(name) -> str:
    return "".join(str(name).lower().split()) if name else ""


@dataclass
class RegionScore:
    """Rooms matched by overlap: a predicted region and a truth room match one-to-one when their
    intersection over union is at least ``min_iou`` (CVC-FP's and the room-segmentation literature's
    protocol)."""

    truth: int = 0
    predicted: int = 0
    matched: int = 0

    def add(self, other: "RegionScore") -> None:
        self.truth += other.truth
        self.predicted += other.predicted
        self.matched += other.matched

    @property
    def recall(self) -> float | None:
        return self.matched / self.truth if self.truth else None

    @property
    def precision(self) -> float | None:
        return self.matched / self.predicted if self.predicted else None


def region_overlaps(pred: np.ndarray, truth: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(predicted label, truth label, pixels shared) for every pair of labelled regions (label > 0)
    of two label images of one shape that overlap."""
    both = (pred > 0) & (truth > 0)
    span = int(truth.max()) + 1
    keys, inter = np.unique(pred[both].astype(np.int64) * span + truth[both], return_counts=True)
    return keys // span, keys % span, inter


def score_regions(pred: np.ndarray, truth: np.ndarray, *, min_iou: float = 0.5, min_area: int = 50) -> RegionScore:
    """Match the labelled regions of ``pred`` (a map's room labels, 0 none) against the truth room
    labels ``truth`` (same shape) by IoU; regions under ``min_area`` px do not count on either side.
    With ``min_iou`` above 0.5 each region can overlap at most one other that far, so the matching
    is one-to-one without a search."""
    from .errors import ConfigError

    pred, truth = np.asarray(pred), np.asarray(truth)
    if pred.shape != truth.shape:
        raise ConfigError(f"predicted labels {pred.shape} and truth labels {truth.shape} differ in shape")
    if not 0.5 <= min_iou <= 1:
        raise ConfigError(f"min_iou must be in [0.5, 1] for a one-to-one matching, got {min_iou!r}")
    p_area = np.bincount(pred.ravel())
    t_area = np.bincount(truth.ravel())
    p_ok = np.flatnonzero(p_area >= min_area)
    t_ok = np.flatnonzero(t_area >= min_area)
    p_ok, t_ok = p_ok[p_ok > 0], t_ok[t_ok > 0]
    matched = 0
    for p, t, n in zip(*region_overlaps(pred, truth)):
        if p_area[p] >= min_area and t_area[t] >= min_area and n / (p_area[p] + t_area[t] - n) >= min_iou:
            matched += 1
    return RegionScore(len(t_ok), len(p_ok), matched)
