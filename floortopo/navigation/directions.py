"""Egocentric directions from a route's geometry: turns from the path's angles, doors by side.

Decision points are the route's nodes where one changes space or way: the door out of the start
room, corridor intersections, the door into the goal. Doors merely walked past (the next door down
a corridor) are not steps; they are counted on the leg they lie beside, on the side the walking
direction puts them."""

from __future__ import annotations

import numpy as np

from .places import label

STRAIGHT = 30.0  # degrees either side of straight on
BACK = 150.0  # degrees beyond which one turns round
ORDINALS = ("first", "second", "third", "fourth", "fifth", "sixth", "seventh", "eighth", "ninth", "tenth")


def turn_of(heading_in, heading_out) -> str:
    """``left``, ``right``, ``straight`` or ``back`` for the turn between two headings, in image
    coordinates (y down: a clockwise turn is to the right)."""
    angle = signed_angle(heading_in, heading_out)
    if abs(angle) <= STRAIGHT:
        return "straight"
    if abs(angle) >= BACK:
        return "back"
    return "right" if angle > 0 else "left"


def signed_angle(u, v) -> float:
    """Degrees from heading ``u`` to heading ``v``, positive clockwise on the image."""
    u, v = np.asarray(u, float), np.asarray(v, float)
    return float(np.degrees(np.arctan2(u[0] * v[1] - u[1] * v[0], u[0] * v[0] + u[1] * v[1])))


def decision_points(fmap, path) -> list[int]:
    """Indices into ``path`` of the nodes directions stop at: the ends, every room, intersection and
    opening, and every door the route goes through (one whose neighbour on the path is a room)."""
    kinds = {n["id"]: n["kind"] for n in fmap.nodes}
    keep = []
    for i, nid in enumerate(path):
        kind = kinds[nid]
        ends = i in (0, len(path) - 1)
        entered = kind == "door" and any(0 <= j < len(path) and kinds[path[j]] == "room" for j in (i - 1, i + 1))
        if ends or kind in ("room", "intersection", "opening") or entered:
            keep.append(i)
    return keep


def directions(fmap, route, graph) -> list:
    """The route's :class:`~floortopo.navigation.route.Step` list: one step at each decision point."""
    from .route import Step

    pos = graph.graph["pos"]
    path = route.path
    nodes = {n["id"]: n for n in fmap.nodes}
    keep = decision_points(fmap, path)
    points = [nodes[path[i]] for i in keep]
    legs = [_leg_length(graph, path[a:b + 1]) for a, b in zip(keep, keep[1:])]
    width = _corridor_width(fmap)
    passed = [_passed_doors(fmap, graph, path, keep, k, width) for k in range(len(legs))]
    steps = [Step(points[0]["id"], "none", route.in_unit(legs[0]), _start_text(points[0], points[min(1, len(points) - 1)]))]
    for k in range(1, len(points) - 1):
        here = pos[points[k]["id"]]
        turn = turn_of(np.subtract(here, pos[points[k - 1]["id"]]), np.subtract(pos[points[k + 1]["id"]], here))
        text = _step_text(points[k - 1], points[k], points[k + 1], turn, _say_distance(route, legs[k]),
                          _say_passing(passed[k]), passed[k - 1])
        steps.append(Step(points[k]["id"], turn, route.in_unit(legs[k]), text))
    steps.append(Step(points[-1]["id"], "none", 0.0, f"You have arrived at {label(points[-1])}."))
    return steps


def _leg_length(graph, nodes) -> float:
    return float(sum(graph[a][b]["weight"] for a, b in zip(nodes, nodes[1:])))


def _corridor_width(fmap) -> float:
    widths = [float(n.get("corridor_width") or n.get("tol") or 0) for n in fmap.nodes_of("intersection")]
    widths = [w for w in widths if w > 0]
    return float(np.median(widths)) if widths else 60.0


def _start_text(node, after) -> str:
    if node["kind"] == "room":
        return f"Leave {label(node)} through the opening." if _is_passage(after) else f"Leave {label(node)} by its door."
    return f"Start at {label(node)}."


def _step_text(before, node, after, turn, distance: str, passing: str, passed_before: dict) -> str:
    """What to do at a decision point between two others; ``passed_before``: the doors beside the leg
    that led here (to say which door a room's is)."""
    how = {"left": "turn left", "right": "turn right", "straight": "go straight on", "back": "turn round"}[turn]
    where = {"left": "on your left", "right": "on your right", "straight": "ahead", "back": "behind you"}[turn]
    if node["kind"] == "door" and before["kind"] == "room" and after["kind"] == "room":
        text = f"go through the door into {label(after)}."
    elif node["kind"] == "door" and before["kind"] == "room":
        text = f"out of the door, {how} into the corridor and walk {distance}{passing}."
    elif node["kind"] == "door" and after["kind"] == "room":
        text = _which_door(after, turn, passed_before)
    elif node["kind"] == "door":
        text = f"go through the door, {how} and walk {distance}{passing}."
    elif _is_passage(node) and after["kind"] == "room":
        text = f"go through the opening into {label(after)}."
    elif _is_passage(node):
        text = f"go through the opening, {how} and walk {distance}{passing}."
    elif node["kind"] == "room":
        way = "opening" if _is_passage(after) else "door"
        text = f"cross {label(node)} to the {way} {where}."
    elif node["kind"] == "intersection" and int(node.get("degree", 3)) < 3 and turn == "straight":
        text = f"keep going straight on for {distance}{passing}."
    elif node["kind"] == "intersection":
        place = "at the junction" if int(node.get("degree", 3)) >= 3 else "where the corridor bends"
        text = f"{place}, {how} and walk {distance}{passing}."
    else:
        text = f"at {label(node)}, {how} and walk {distance}{passing}."
    return text[0].upper() + text[1:]


def _is_passage(node) -> bool:
    """An open way between two spaces (an opening of type passage), where no door is drawn."""
    return node["kind"] == "opening" and node.get("type") == "passage"


def _which_door(room, turn: str, passed: dict) -> str:
    """A room's door reached down a corridor: which door it is, counting the doors on its side."""
    if turn not in ("left", "right"):
        return f"{label(room)} is the door ahead of you; go through it."
    k = len(passed.get(turn, [])) + 1
    nth = ORDINALS[k - 1] if k <= len(ORDINALS) else f"{k}th"
    return f"{label(room)} is the {nth} door on your {turn}; go through it."


def _say_distance(route, px: float) -> str:
    if route.m_per_px:
        m = max(1, int(round(px * route.m_per_px)))
        return f"{m} metre{'s' if m != 1 else ''}"
    return f"{int(round(px))} pixels"


def _say_passing(passed: dict) -> str:
    parts = []
    for side in ("left", "right"):
        doors = passed.get(side, [])
        if not doors:
            continue
        n = len(doors)
        named = [d for d in doors if d]
        text = f"{n} door{'s' if n != 1 else ''} on your {side}"
        if named:
            # "including" when some doors have no name, so a listener does not count names as doors
            lead = ", " if len(named) == n else ", including "
            text += lead + (named[0] if len(named) == 1 else ", ".join(named[:-1]) + " and " + named[-1]) + ","
        parts.append(text)
    return (", passing " + " and ".join(parts)).rstrip(",") if parts else ""


def _passed_doors(fmap, graph, path, keep, k, width) -> dict:
    """``{"left": [names], "right": [...]}`` of the doors beside the leg from decision point ``k`` to
    ``k + 1`` (a name, or "" for an unnamed room's door), nearest first. Only legs in a corridor
    pass doors: from a door or intersection to a door or intersection."""
    pos = graph.graph["pos"]
    nodes = {n["id"]: n for n in fmap.nodes}
    a, b = path[keep[k]], path[keep[k + 1]]
    if nodes[a]["kind"] == "room" or nodes[b]["kind"] == "room":
        return {}
    p, q = np.asarray(pos[a]), np.asarray(pos[b])
    d = q - p
    length = float(np.hypot(*d))
    if length < 1:
        return {}
    u = d / length
    on_path = set(path[keep[k]:keep[k + 1] + 1]) - {a, b}
    out = {"left": [], "right": []}
    found = []
    for door in fmap.nodes_of("door"):
        if door["id"] in (a, b) or (door["id"] in set(path) and door["id"] not in on_path):
            continue
        rel = np.array([door["x"], door["y"]]) - p
        t = float(rel @ u)
        off = float(u[0] * rel[1] - u[1] * rel[0])  # > 0: clockwise of the heading, on the right
        # the leg may run along one wall (door to door): the band reaches across the whole corridor
        if 4 < t < length - 4 and abs(off) <= 1.2 * width + 8:
            other = [nodes[r] for r in door.get("rooms", ()) if nodes.get(r, {}).get("kind") == "room"]
            name = label(other[0]) if other and (other[0].get("name") or other[0].get("number")) else ""
            found.append((t, "right" if off > 0 else "left", name))
    for _, side, name in sorted(found):
        out[side].append(name)
    return out
