"""Synthetic floor plans with exact truth: ``generate_plan`` and ``write_plans``."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..errors import ConfigError, UnknownComponentError
from ..mapschema import FloorMap

#: plan styles: the two presets keep a fixed look; "varied" draws a hospital or residential layout
#: in a look sampled attribute by attribute (:mod:`floortopo.synth.styles`)
STYLES = ("hospital", "residential", "varied")


@dataclass(frozen=True)
class Plan:
    id: str
    image: np.ndarray  # (H, W, 3) uint8 RGB
    mask: np.ndarray  # (H, W) uint8: 0 background, 1 wall, 2 door, 3 window
    map: FloorMap  # the truth


MAX_ATTEMPTS = 20
#: px; varied plans label openings in thinner walls (hairlines) this deep, so a door is a patch a
#: network can see and the graph stages can seed from, not a one-pixel line
MIN_DOOR_DEPTH = 6.0


def plan_rng(style: str, seed: int, index: int, attempt: int = 0) -> np.random.Generator:
    return np.random.default_rng(np.random.SeedSequence([int(seed), int(index), STYLES.index(style), attempt]))


def generate_plan(style: str, seed: int, index: int = 0, *, family: str | None = None, look=None) -> Plan:
    """One plan; the same (style, seed, index, family) gives the same plan, byte for byte.

    ``family`` (``varied`` only) fixes how walls are drawn: one of
    :data:`floortopo.synth.styles.WALL_FAMILIES`; by default it is sampled too. ``look`` (``varied``
    only) replaces the sampled :class:`~floortopo.synth.styles.DrawStyle` altogether.

    Examples
    --------
    >>> plan = generate_plan("hospital", seed=1)
    >>> plan.image.shape[:2] == plan.mask.shape
    True
    """
    from .effects import degrade
    from .hospital import hospital_layout
    from .render import draw
    from .residential import residential_layout
    from .truth import truth_map

    if style not in STYLES:
        raise UnknownComponentError("plan style", style, STYLES)
    if not isinstance(seed, (int, np.integer)) or seed < 0:
        raise ConfigError(f"seed must be a non-negative integer, got {seed!r}")
    if (family is not None or look is not None) and style != "varied":
        raise ConfigError(f"family and look apply to the 'varied' style only, got style {style!r}")
    if style == "varied":
        return _varied_plan(seed, index, family, look)
    make = hospital_layout if style == "hospital" else residential_layout
    for attempt in range(MAX_ATTEMPTS):  # rare layouts leave a room with no wall long enough for a door
        rng = plan_rng(style, seed, index, attempt)
        layout = make(rng)
        if layout.all_reachable():
            break
    else:
        raise RuntimeError(f"no connected {style} layout for seed {seed}, index {index}")
    drawing = draw(layout, rng)
    image, mask, labels, matrix = degrade(drawing, rng)
    fmap = truth_map(layout, drawing, labels, matrix)
    return Plan(f"{style}_{seed}_{index:04d}", image, mask, fmap)


def _varied_plan(seed: int, index: int, family: str | None, given=None) -> Plan:
    """A hospital or residential layout, some with a corner cut away, at a sampled scale, drawn in a
    sampled :class:`~floortopo.synth.styles.DrawStyle`."""
    from .hospital import hospital_layout
    from .residential import residential_layout
    from .styles import cut_corner, draw_styled, sample_style, scale_layout, scan
    from .truth import truth_map

    for attempt in range(MAX_ATTEMPTS):
        rng = plan_rng("varied", seed, index, attempt)
        look = sample_style(rng, family=family)
        look = given if given is not None else look
        make = hospital_layout if rng.random() < 0.6 else residential_layout
        # laid out at the presets' scale with the wall it will have once scaled
        layout = make(rng, wall=look.wall / look.scale)
        if layout.all_reachable():
            break
    else:
        raise RuntimeError(f"no connected varied layout for seed {seed}, index {index}")
    if rng.random() < 0.35:
        cut_corner(rng, layout)
    if look.exterior is not None:
        layout.exterior = look.exterior / look.scale
    scale_layout(layout, look.scale)
    layout.min_door_depth = MIN_DOOR_DEPTH
    drawing = draw_styled(layout, rng, look)
    image, mask, labels, matrix = scan(drawing.image, drawing.mask, drawing.labels, look, rng)
    fmap = truth_map(layout, drawing, labels, matrix)
    fmap.meta["style"] = {"family": look.family, "wall": look.wall, "exterior": look.exterior,
                          "scale": round(look.scale, 4), "px_per_m": round(drawing.px_per_m, 2)}
    return Plan(f"varied-{look.family}_{seed}_{index:04d}", image, mask, fmap)


def _write_one(args) -> str:
    from ..imageio import encode_png, write_atomic

    style, seed, index, out, family = args
    plan = generate_plan(style, seed, index, family=family)
    out = Path(out)
    write_atomic(out / f"{plan.id}.png", encode_png(plan.image))
    write_atomic(out / f"{plan.id}_mask.png", encode_png(plan.mask))
    write_atomic(out / f"{plan.id}.json", plan.map.to_json().encode("utf-8"))
    return plan.id


def write_plans(out, *, style: str, n: int, seed: int, workers: int = 1, family: str | None = None) -> list[str]:
    """Write ``n`` plans (image, class mask PNG, truth JSON) into ``out``; returns their ids.
    ``family`` fixes the wall family of ``varied`` plans (see :func:`generate_plan`)."""
    from .styles import WALL_FAMILIES

    if style not in STYLES:
        raise UnknownComponentError("plan style", style, STYLES)
    if family is not None and style != "varied":
        raise ConfigError(f"family applies to the 'varied' style only, got style {style!r}")
    if family is not None and family not in WALL_FAMILIES:
        raise UnknownComponentError("wall family", family, WALL_FAMILIES)
    if not isinstance(n, int) or n < 1:
        raise ConfigError(f"n must be a positive integer, got {n!r}")
    jobs = [(style, seed, i, str(out), family) for i in range(n)]
    if workers > 1 and n > 1:
        from concurrent.futures import ProcessPoolExecutor

        with ProcessPoolExecutor(max_workers=workers) as pool:
            return list(pool.map(_write_one, jobs, chunksize=max(1, n // (4 * workers))))
    return [_write_one(j) for j in jobs]
