"""Stage 5: corridor intersections from the corridor's skeleton (junctions, corners, dead ends)."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np


@dataclass
class SkeletonGraph:
    """Nodes are (x, y) points; edges are (a, b, length_px, polyline [[x, y], ...])."""

    nodes: list = field(default_factory=list)
    edges: list = field(default_factory=list)
    width: float = 0.0  # corridor width the graph was pruned with

    def degree(self, i: int) -> int:
        return sum((a == i) + (b == i) for a, b, _, _ in self.edges)


def corridor_width(mask: np.ndarray) -> float:
    """Typical width of a corridor region (twice the median distance-transform ridge), in px."""
    from .corridors import region_shape

    return region_shape(mask, width_quantile=0.5).width


def corridor_graph(mask: np.ndarray, *, width: float | None = None, corner_angle: float = 40.0,
                   wide_ratio: float = 1.9) -> SkeletonGraph:
    """Skeletonise a corridor region and reduce it to a graph of intersections.

    Spurs shorter than the corridor's width where they branch off are pruned (the forks a skeleton
    grows into corners; a main corridor is often wider than its side corridors, so the local width
    counts, from the region's typical width up to ``wide_ratio`` times it). Chains through space
    wider than ``wide_ratio`` widths and less than twice as long as that are cut (a room the
    corridor leaked into through a missed door), keeping the longest connected part. Chains are
    split where they turn by more than ``corner_angle`` degrees between a width before and a width
    after (so the skeleton's bend into a doorway's pocket is no corner), and nodes closer than the
    local width are merged.

    Parameters
    ----------
    mask : (H, W) ndarray of bool — one corridor region
    width : float, optional — corridor width in px; measured when not given
    """
    import cv2
    from skimage.morphology import skeletonize

    from ..raster import framed

    mask = np.asarray(mask, bool)
    if not mask.any():
        return SkeletonGraph()
    ys, xs = np.nonzero(mask)
    crop = mask[ys.min():ys.max() + 1, xs.min():xs.max() + 1]
    w = float(width) if width else corridor_width(crop)
    # a one-pixel frame of background, so the distance transform always has a wall to measure to
    crop = framed(crop)
    y0, x0 = ys.min() - 1, xs.min() - 1
    # wide corridors (large scans) are traced at a scale where they are ~16 px wide: the skeleton's
    # cost grows with pixels, its answer is only needed to a fraction of the width
    f = max(1, int(w // 16))
    if f > 1:
        crop = cv2.resize(crop.astype(np.uint8), (crop.shape[1] // f, crop.shape[0] // f),
                          interpolation=cv2.INTER_AREA) > 0
    skel = skeletonize(crop)
    nodes, edges = _trace(skel)
    graph = SkeletonGraph(nodes, edges, w / f)
    dist = cv2.distanceTransform(framed(crop.astype(np.uint8)), cv2.DIST_L2, 5)[1:-1, 1:-1]
    width_at = _width_at(dist, w / f, wide_ratio)
    _prune(graph, width_at)
    if _drop_wide(graph, dist, w / f, max_ratio=wide_ratio):
        _prune(graph, width_at)
    _split_corners(graph, corner_angle, w / f)
    _merge_close(graph, width_at)
    _join_straight(graph, corner_angle, w / f)
    graph.width = w
    graph.nodes = [(x * f + x0, y * f + y0) for x, y in graph.nodes]
    graph.edges = [(a, b, length * f, (np.asarray(poly, float) * f + [x0, y0]).tolist())
                   for a, b, length, poly in graph.edges]
    return graph


def _neighbours(skel: np.ndarray) -> np.ndarray:
    import cv2

    k = np.ones((3, 3), np.float32)
    k[1, 1] = 0
    return cv2.filter2D(skel.astype(np.float32), -1, k, borderType=cv2.BORDER_CONSTANT).astype(np.int32) * skel


def _trace(skel: np.ndarray):
    """Node clusters (pixels with other than two neighbours) and the pixel chains between them."""
    import cv2

    deg = _neighbours(skel)
    node_px = skel & (deg != 2)
    n_nodes, node_lab, _, cents = cv2.connectedComponentsWithStats(node_px.astype(np.uint8), connectivity=8)
    nodes = [(float(cx), float(cy)) for cx, cy in cents[1:]]
    chain_px = skel & (deg == 2)
    n_chain, chain_lab = cv2.connectedComponents(chain_px.astype(np.uint8), connectivity=8)
    h, w = skel.shape
    edges = []
    ys, xs = np.nonzero(chain_lab)
    order = np.argsort(chain_lab[ys, xs], kind="stable")
    ys, xs = ys[order], xs[order]
    bounds = np.searchsorted(chain_lab[ys, xs], np.arange(1, n_chain + 1))
    for c in range(1, n_chain):
        pts = np.stack([ys[bounds[c - 1]:bounds[c]], xs[bounds[c - 1]:bounds[c]]], axis=1)
        ends = _chain_ends(pts, node_lab, h, w)
        path = _order(pts)
        if len(ends) == 0:  # a closed ring with no junction: anchor it on one of its pixels
            nodes.append((float(path[0][1]), float(path[0][0])))
            k = len(nodes) - 1
            edges.append((k, k, _polyline_length(path[:, ::-1]), path[:, ::-1].tolist()))
            continue
        a = ends[0] - 1
        b = ends[-1] - 1 if len(ends) > 1 else a
        if len(ends) > 1:  # orient the path from node a to node b
            if np.hypot(*(np.array(nodes[a])[::-1] - path[0])) > np.hypot(*(np.array(nodes[a])[::-1] - path[-1])):
                path = path[::-1]
        poly = [list(nodes[a])] + path[:, ::-1].tolist() + [list(nodes[b])]
        edges.append((a, b, _polyline_length(poly), poly))
    # node clusters touching each other directly, with no chain between
    grown = cv2.dilate(node_lab.astype(np.float32), np.ones((3, 3), np.uint8)).astype(np.int32)
    rim = (grown != node_lab) & (node_lab > 0)
    for a, b in np.unique(np.stack([node_lab[rim], grown[rim]], axis=1), axis=0).tolist():
        if 0 < a < b:
            i, j = a - 1, b - 1
            edges.append((i, j, float(np.hypot(*np.subtract(nodes[i], nodes[j]))), [list(nodes[i]), list(nodes[j])]))
    return nodes, edges


def _chain_ends(pts: np.ndarray, node_lab: np.ndarray, h: int, w: int) -> list[int]:
    """Node labels 8-adjacent to a chain's pixels, in the order the pixels (then their neighbours) meet them."""
    offsets = np.array([(dy, dx) for dy in (-1, 0, 1) for dx in (-1, 0, 1)])
    near = pts[:, None, :] + offsets[None]  # (pixel, neighbour, yx), pixel-major as a scan would go
    near = near.reshape(-1, 2)
    ok = (near[:, 0] >= 0) & (near[:, 0] < h) & (near[:, 1] >= 0) & (near[:, 1] < w)
    found = node_lab[near[ok, 0], near[ok, 1]]
    found = found[found > 0]
    labels, first = np.unique(found, return_index=True)
    return [int(v) for v in labels[np.argsort(first)]]


# the walk's order of preference among a pixel's neighbours: the four sides first, then the corners
_STEPS = ((-1, 0), (1, 0), (0, -1), (0, 1), (-1, -1), (-1, 1), (1, -1), (1, 1))


def _order(pts: np.ndarray) -> np.ndarray:
    """Walk a chain of 8-connected pixels from one end to the other: (N, 2) float rows of (y, x)."""
    local = np.zeros(tuple(np.ptp(pts, axis=0) + 3), np.int32)
    at = pts - pts.min(axis=0) + 1
    local[at[:, 0], at[:, 1]] = np.arange(1, len(pts) + 1)
    near = np.stack([local[at[:, 0] + dy, at[:, 1] + dx] for dy, dx in _STEPS], axis=1)  # index + 1, 0: none
    # start at an end: the pixel with the fewest chain neighbours (then the first in scan order)
    first = int(np.lexsort((pts[:, 1], pts[:, 0], (near > 0).sum(axis=1)))[0])
    seen = [True] + [False] * len(pts)
    seen[first + 1] = True
    path, near = [first], near.tolist()
    while True:
        nxt = next((j for j in near[path[-1]] if not seen[j]), None)
        if nxt is None:
            break
        seen[nxt] = True
        path.append(nxt - 1)
    return pts[path].astype(float)


def _polyline_length(poly) -> float:
    arr = np.asarray(poly, float)
    return float(np.hypot(*np.diff(arr, axis=0).T).sum()) if len(arr) > 1 else 0.0


def _width_at(dist: np.ndarray, width: float, cap: float):
    """(x, y) -> the corridor's width there: twice the distance to its walls, kept between the
    region's typical ``width`` and ``cap`` times it (beyond that it is a room leaked into)."""
    h, w = dist.shape

    def at(point) -> float:
        x, y = int(np.clip(round(point[0]), 0, w - 1)), int(np.clip(round(point[1]), 0, h - 1))
        return float(np.clip(2 * dist[y, x], width, cap * width))
    return at


def _prune(g: SkeletonGraph, width_at) -> None:
    """Drop spurs shorter than the corridor's width at the junction they leave, then join chains
    through degree-2 nodes."""
    changed = True
    while changed:
        changed = False
        for k, (a, b, length, _) in enumerate(g.edges):
            if a == b:
                continue
            da, db = g.degree(a), g.degree(b)
            junction = a if db == 1 else b
            if length >= width_at(g.nodes[junction]):
                continue
            if (da == 1 and db >= 3) or (db == 1 and da >= 3):
                del g.edges[k]
                changed = True
                break
        if not changed:
            changed = _join_degree_two(g)
    _drop_unused_nodes(g)


def _drop_wide(g: SkeletonGraph, dist: np.ndarray, width: float, *, max_ratio: float) -> bool:
    """Cut chains whose median local width (``dist``: distance to the walls) exceeds ``max_ratio``
    widths, unless they are at least twice as long as that; keep the longest component."""
    import networkx as nx

    h, w = dist.shape

    def chain_width(poly):  # the median width along a chain
        pts = np.clip(np.round(np.asarray(poly)).astype(int), 0, [w - 1, h - 1])
        return 2 * float(np.median(dist[pts[:, 1], pts[:, 0]]))

    # a wide chain at least twice as long as it is wide is a main corridor or a hall; the skeleton of
    # a room leaked into runs about as long as the room is wide
    kept = [e for e in g.edges if chain_width(e[3]) <= max_ratio * width or e[2] >= 2 * chain_width(e[3])]
    if not kept:
        return False
    net = nx.MultiGraph()
    for k, (a, b, length, _) in enumerate(kept):
        net.add_edge(a, b, key=k, length=length)
    best = max(nx.connected_components(net), key=lambda c: net.subgraph(c).size(weight="length"))
    new_edges = [e for e in kept if e[0] in best]
    changed = len(new_edges) != len(g.edges)
    g.edges = new_edges
    return changed


def _join_degree_two(g: SkeletonGraph, keep=None) -> bool:
    """Join the two chains through the first degree-2 node that ``keep(back, ahead)`` does not keep
    (``back`` runs from the node back along one chain, ``ahead`` on along the other); whether one was."""
    for i in range(len(g.nodes)):
        touching = [k for k, e in enumerate(g.edges) if i in e[:2] and e[0] != e[1]]
        if len(touching) == 2 and g.degree(i) == 2:
            (a1, b1, l1, p1), (a2, b2, l2, p2) = g.edges[touching[0]], g.edges[touching[1]]
            p1 = p1 if b1 == i else p1[::-1]
            p2 = p2 if a2 == i else p2[::-1]
            if keep is not None and keep(p1[::-1], p2):
                continue
            start = a1 if b1 == i else b1
            end = b2 if a2 == i else a2
            for k in sorted(touching, reverse=True):
                del g.edges[k]
            g.edges.append((start, end, l1 + l2, p1 + p2[1:]))
            return True
    return False


def _join_straight(g: SkeletonGraph, angle: float, width: float) -> None:
    """Remove degree-2 nodes where the chain runs on straight (a corner merged away into a doorway's
    pocket, say): it turns by less than ``angle`` between a width before the node and a width after."""
    def turns(back, ahead) -> bool:
        return _turn(back, ahead, width) > angle

    while _join_degree_two(g, keep=turns):
        pass
    _drop_unused_nodes(g)


def _turn(back, ahead, width: float) -> float:
    """Degrees a chain turns at a point, between where it is ``width`` px before it (along ``back``,
    which runs backward from the point) and ``width`` px after it (along ``ahead``); 180 where a
    side is too short to tell, so the point stays."""
    v1 = np.subtract(back[0], _point_along(back, width))
    v2 = np.subtract(_point_along(ahead, width), ahead[0])
    n1, n2 = np.linalg.norm(v1), np.linalg.norm(v2)
    if min(n1, n2) < 1:
        return 180.0
    return float(np.degrees(np.arccos(np.clip(np.dot(v1, v2) / (n1 * n2), -1, 1))))


def _point_along(poly, distance: float):
    """The point of ``poly`` ``distance`` px along it from its start (its end if it is shorter)."""
    pts = np.asarray(poly, float)
    along = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(pts, axis=0).T))])
    return pts[min(len(pts) - 1, int(np.searchsorted(along, distance)))]


def _drop_unused_nodes(g: SkeletonGraph) -> None:
    used = sorted({n for e in g.edges for n in e[:2]})
    if not used and g.nodes:  # a short blob: keep its centre as the one node
        cx, cy = np.mean(g.nodes, axis=0)
        g.nodes = [(float(cx), float(cy))]
        return
    remap = {old: new for new, old in enumerate(used)}
    g.nodes = [g.nodes[i] for i in used]
    g.edges = [(remap[a], remap[b], l, p) for a, b, l, p in g.edges]


def _split_corners(g: SkeletonGraph, angle: float, width: float) -> None:
    """Insert a corner node where a chain turns sharply: at Douglas-Peucker vertices where the
    chain's direction a width before and a width after differ by more than ``angle``."""
    import cv2

    new_edges = []
    for a, b, length, poly in g.edges:
        pts = np.asarray(poly, np.float32)
        if len(pts) < 3:
            new_edges.append((a, b, length, poly))
            continue
        simple = cv2.approxPolyDP(pts.reshape(-1, 1, 2), max(2.0, 0.25 * width), False)[:, 0, :]
        if np.allclose(pts[0], pts[-1]) and not np.allclose(simple[-1], pts[-1]):
            simple = np.vstack([simple, pts[-1:]])  # a ring: OpenCV drops the repeated end point
        cuts = []
        for k in range(1, len(simple) - 1):
            cut = int(np.argmin(np.hypot(*(pts - simple[k]).T)))
            # a doorway's pocket in the corridor's side bends the skeleton for less than a width
            if _turn(pts[cut::-1], pts[cut:], width) > angle:
                cuts.append(cut)
        if not cuts:
            new_edges.append((a, b, length, poly))
            continue
        prev_node, prev_cut = a, 0
        for cut in cuts:
            g.nodes.append((float(pts[cut][0]), float(pts[cut][1])))
            k = len(g.nodes) - 1
            piece = poly[prev_cut:cut + 1]
            new_edges.append((prev_node, k, _polyline_length(piece), piece))
            prev_node, prev_cut = k, cut
        piece = poly[prev_cut:]
        new_edges.append((prev_node, b, _polyline_length(piece), piece))
    g.edges = new_edges


def _merge_close(g: SkeletonGraph, width_at) -> None:
    """Merge nodes joined by an edge shorter than the local width, or closer than it (the wider of
    the two nodes' widths)."""
    while True:
        pair = None
        widths = [width_at(n) for n in g.nodes]
        for k, (a, b, length, _) in enumerate(g.edges):
            if a != b and length < max(widths[a], widths[b]) * 0.9:
                pair = (a, b)
                break
        if pair is None:
            for i in range(len(g.nodes)):
                for j in range(i + 1, len(g.nodes)):
                    if np.hypot(*np.subtract(g.nodes[i], g.nodes[j])) < max(widths[i], widths[j]) * 0.9:
                        pair = (i, j)
                        break
                if pair:
                    break
        if pair is None:
            break
        a, b = pair
        local = max(widths[a], widths[b])
        da, db = g.degree(a), g.degree(b)
        # a junction keeps its place; otherwise meet in the middle
        keep = g.nodes[a] if da > db else g.nodes[b] if db > da else tuple(np.mean([g.nodes[a], g.nodes[b]], axis=0))
        g.nodes[a] = (float(keep[0]), float(keep[1]))
        edges = []
        for x, y, length, poly in g.edges:
            x, y = (a if x == b else x), (a if y == b else y)
            if x == y and length < local * 2:
                continue  # the merged edge itself, or a tiny loop
            edges.append((x, y, length, poly))
        g.edges = edges
        g.nodes[b] = None
        used = [i for i, n in enumerate(g.nodes) if n is not None]
        remap = {old: new for new, old in enumerate(used)}
        g.nodes = [g.nodes[i] for i in used]
        g.edges = [(remap[x], remap[y], l, p) for x, y, l, p in g.edges]
    _dedupe_edges(g)


def _dedupe_edges(g: SkeletonGraph) -> None:
    seen, kept = set(), []
    for a, b, length, poly in sorted(g.edges, key=lambda e: e[2]):
        key = (min(a, b), max(a, b))
        if key in seen or a == b:
            continue
        seen.add(key)
        kept.append((a, b, length, poly))
    g.edges = kept
