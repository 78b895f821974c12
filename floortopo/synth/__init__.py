"""Synthetic floor plans with exact truth: ``generate_plan`` and ``write_plans``."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..errors import ConfigError, UnknownComponentError
from ..mapschema import FloorMap

STYLES = ("hospital", "residential")


@dataclass(frozen=True)
class Plan:
    id: str
    image: np.ndarray  # (H, W, 3) uint8 RGB
    mask: np.ndarray  # (H, W) uint8: 0 background, 1 wall, 2 door, 3 window
    map: FloorMap  # the truth


MAX_ATTEMPTS = 20


def plan_rng(style: str, seed: int, index: int, attempt: int = 0) -> np.random.Generator:
    return np.random.default_rng(np.random.SeedSequence([int(seed), int(index), STYLES.index(style), attempt]))


def generate_plan(style: str, seed: int, index: int = 0) -> Plan:
    """One plan; the same (style, seed, index) gives the same plan, byte for byte.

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


def _write_one(args) -> str:
    from ..imageio import encode_png, write_atomic

    style, seed, index, out = args
    plan = generate_plan(style, seed, index)
    out = Path(out)
    write_atomic(out / f"{plan.id}.png", encode_png(plan.image))
    write_atomic(out / f"{plan.id}_mask.png", encode_png(plan.mask))
    write_atomic(out / f"{plan.id}.json", plan.map.to_json().encode("utf-8"))
    return plan.id


def write_plans(out, *, style: str, n: int, seed: int, workers: int = 1) -> list[str]:
    """Write ``n`` plans (image, class mask PNG, truth JSON) into ``out``; returns their ids."""
    if style not in STYLES:
        raise UnknownComponentError("plan style", style, STYLES)
    if not isinstance(n, int) or n < 1:
        raise ConfigError(f"n must be a positive integer, got {n!r}")
    jobs = [(style, seed, i, str(out)) for i in range(n)]
    if workers > 1 and n > 1:
        from concurrent.futures import ProcessPoolExecutor

        with ProcessPoolExecutor(max_workers=workers) as pool:
            return list(pool.map(_write_one, jobs, chunksize=max(1, n // (4 * workers))))
    return [_write_one(j) for j in jobs]
