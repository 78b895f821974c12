"""``Pipeline.from_config(cfg).run(img)``: segmentation, OCR and the graph stages in one object."""

from __future__ import annotations

import json
import time
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np

from .config import PipelineConfig, load_config
from .errors import ConfigError, InvalidImageError
from .mapschema import FloorMap
from .ocr.base import merge_texts

MIN_SIDE = 16  # px; smaller images cannot hold a plan


@dataclass
class MapResult:
    """What one run produced: the map, the class map, the OCR texts and per-stage timings."""

    map: FloorMap
    segmentation: np.ndarray  # (H, W) uint8 classes
    texts: list
    image: np.ndarray  # (H, W, 3) uint8 RGB, as read
    rooms: np.ndarray  # (H, W) int32 region labels
    timings: dict = field(default_factory=dict)

    @property
    def warnings(self) -> list[dict]:
        """``[{"code", "message"}]``: what the map says of its own plausibility (see
        :func:`~floortopo.graph.plausibility.map_warnings`); empty for a map that holds together."""
        return list(self.map.meta.get("warnings", []))

    @property
    def graph(self):
        """The map as a ``networkx.Graph``."""
        return self.map.to_networkx()

    def to_json(self) -> str:
        return self.map.to_json()

    def save(self, path) -> None:
        """Write by extension: ``.json`` (floortopo.map/1), ``.graphml`` or ``.geojson`` (pixel coordinates)."""
        from .exports import to_geojson, to_graphml
        from .imageio import write_atomic

        path = Path(path)
        writers = {".json": lambda: self.to_json(), ".graphml": lambda: to_graphml(self.map),
                   ".geojson": lambda: json.dumps(to_geojson(self.map), indent=1)}
        suffix = path.suffix.lower()
        if suffix not in writers:
            raise ConfigError(f"cannot save a map as {suffix or 'a file without extension'!r}; use one of "
                              f"{', '.join(writers)}")
        write_atomic(path, writers[suffix]().encode("utf-8"))

    def overlay(self) -> np.ndarray:
        from .render import overlay

        return overlay(self.image, self.map, rooms=self.rooms)

    def save_overlay(self, path) -> None:
        from .imageio import save_png

        save_png(path, self.overlay())


class Pipeline:
    """Segmenter → OCR → denoise → rooms → doors → corridors → intersections → edges → names."""

    def __init__(self, config: PipelineConfig):
        from .ocr import create_ocr
        from .segment import create_segmenter

        self.config = config
        self.segmenter = create_segmenter(config.segmenter, **config.segmenter_params)
        self.ocr = create_ocr(config.ocr, **config.ocr_params)

    @classmethod
    def from_config(cls, config=None, **overrides) -> "Pipeline":
        """``config`` is a dict, a preset name, a .toml/.json path or a PipelineConfig;
        ``overrides`` (e.g. ``segmenter="classical"``, ``ocr="none"``) replace its fields."""
        return cls(load_config(config).with_overrides(**overrides))

    def run(self, image) -> MapResult:
        """Map one plan given as a path, an ndarray or a PIL image."""
        from .graph.plausibility import map_warnings
        from .graph.semantic import naming_texts
        from .graph.stairs import mark_stairs
        from .graph.topology import build_map, read_spaces
        from .imageio import light_paper, load_image

        timings = {}
        t0 = time.perf_counter()
        rgb = load_image(image)
        if min(rgb.shape[:2]) < MIN_SIDE:
            raise InvalidImageError(f"image is {rgb.shape[1]}x{rgb.shape[0]} px; a plan needs at least "
                                    f"{MIN_SIDE} px a side")
        drawn = light_paper(rgb)  # what every stage reads; the result shows the plan as it came
        timings["load"] = time.perf_counter() - t0
        t0 = time.perf_counter()
        classes = self.segmenter.map_classes(drawn)
        timings["segment"] = time.perf_counter() - t0
        t0 = time.perf_counter()
        texts = self.ocr.read(drawn)
        timings["ocr"] = time.perf_counter() - t0
        # no text changes them: each build starts from them; auto read them already, choosing the map
        # (their time is then in "segment")
        spaces = self.segmenter.chosen_spaces(classes, self.config.graph)
        if spaces is None:
            spaces = read_spaces(classes, self.config.graph)
        else:
            spaces = replace(spaces, timings=dict.fromkeys(spaces.timings, 0.0))
        naming = _naming_texts(texts, drawn)  # a dimension's "2160" is no room number
        topo = build_map(classes, naming, self.config.graph, spaces=spaces)
        timings.update(topo.timings)
        t0 = time.perf_counter()
        more = self._reread_unnamed(drawn, topo.map) if self.config.ocr_reread else []
        merged = merge_texts(texts, more)  # small names the whole-plan pass missed, read again enlarged
        if naming_texts(merged[len(texts):]):  # (merge_texts appends) the map changes only where a name came
            naming = _naming_texts(merged, drawn)
            topo = build_map(classes, naming, self.config.graph, spaces=spaces)
        texts = merged  # figures read again count towards the scale all the same
        timings["ocr_reread"] = time.perf_counter() - t0
        mark_stairs(topo.map, drawn)  # treads drawn on the floor: stairs, named or not
        topo.map.scale = self._scale(topo.map, texts, drawn)
        warnings = map_warnings(topo)  # a map that has probably collapsed says so
        if warnings:
            topo.map.meta["warnings"] = warnings
        return MapResult(topo.map, classes, texts, rgb, topo.rooms, timings)

    def _scale(self, fmap, texts, rgb) -> dict | None:
        """The user's scale, else what the plan prints: room sizes, or where they give no sure
        scale, dimension lines that give its rooms a room's size (in centimetres where millimetres do not),
        whichever is surer (None without any)."""
        from .graph.scale import checked_scale, scale_from_dimension_lines, scale_from_room_sizes

        if self.config.scale:
            return {"m_per_px": self.config.scale, "source": "user", "confidence": 1.0}
        by_rooms = scale_from_room_sizes(fmap, texts)
        if by_rooms and by_rooms["confidence"] >= 0.5:
            return by_rooms
        by_lines = scale_from_dimension_lines(texts, rgb) if texts else None
        if by_lines and by_lines["confidence"] < 0.5:  # one or two lines, or lines that disagree
            by_lines = None
        by_lines = checked_scale(fmap, by_lines)  # figures of a unit not theirs (cm read as mm)
        found = [s for s in (by_rooms, by_lines) if s]
        return max(found, key=lambda s: s["confidence"]) if found else None

    def _reread_unnamed(self, rgb, fmap, *, limit: int = 12, budget: float = 0.25) -> list:
        """Texts of rooms left without a name, read again enlarged: the smallest rooms first (small
        labels are what the whole-plan pass misses), at most ``limit`` rooms whose boxes cover at
        most ``budget`` of the plan (read at twice the size, that is one more whole-plan pass)."""
        from .graph.semantic import text_role

        chosen, spent = [], 0.0
        unnamed = [n for n in fmap.nodes_of("room") if not n["name"] or text_role(n["name"]) == "number"]
        boxes = [(*np.asarray(n["polygon"], float).min(0), *np.asarray(n["polygon"], float).max(0)) for n in unnamed]
        for x0, y0, x1, y1 in sorted(boxes, key=lambda b: (b[2] - b[0]) * (b[3] - b[1]))[:limit]:
            spent += (x1 - x0) * (y1 - y0)
            if spent > budget * rgb.shape[0] * rgb.shape[1]:
                break
            chosen.append((x0, y0, x1, y1))
        return self.ocr.read_regions(rgb, chosen)


def _naming_texts(texts: list, rgb: np.ndarray) -> list:
    """``texts`` less those that name no room though they read like names: the figures of the plan's
    dimension lines (:func:`~floortopo.graph.scale.dimension_figures`), characters of a script
    the plan does not print in (:func:`~floortopo.graph.semantic.stray_script`) and numbers printed
    over and over (:func:`~floortopo.graph.semantic.repeated_numbers`: door and window codes)."""
    from .graph.scale import dimension_figures
    from .graph.semantic import repeated_numbers, stray_script

    dropped = {id(t) for t in dimension_figures(texts, rgb) + stray_script(texts) + repeated_numbers(texts)}
    return [t for t in texts if id(t) not in dropped]
