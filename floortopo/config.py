"""Pipeline configuration: frozen dataclasses from a dict, a TOML/JSON file or a preset name.

Unknown keys are errors that list the valid ones, so a typo never passes silently::

    segmenter = "auto"
    ocr = "rapidocr"

    [segmenter_params]
    max_gap = 90

    [graph]
    min_doors = 3
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field, fields, replace
from pathlib import Path

from .errors import ConfigError, UnknownComponentError
from .graph.topology import GraphOptions

PRESETS = {
    "default": {},
    "no-ocr": {"ocr": "none"},
    "fast": {"ocr": "none", "graph": {"corner_angle": 45.0}},
}


@dataclass(frozen=True)
class PipelineConfig:
    # classical and unet both run; the map that holds together best is kept (segment/auto.py)
    segmenter: str = "auto"
    segmenter_params: dict = field(default_factory=dict)
    ocr: str = "rapidocr"
    ocr_params: dict = field(default_factory=dict)
    ocr_reread: bool = True  # read rooms left without a name once more, enlarged 2x (small labels)
    graph: GraphOptions = field(default_factory=GraphOptions)
    scale: float | None = None  # metres per pixel, when known; else read off printed room sizes or dimension lines

    def with_overrides(self, **changes) -> "PipelineConfig":
        if changes.get("scale") is not None:
            changes["scale"] = check_scale(changes["scale"])
        return replace(self, **{k: v for k, v in changes.items() if v is not None})


def load_config(source=None) -> PipelineConfig:
    """A :class:`PipelineConfig` from None (defaults), a dict, a preset name or a .toml/.json path."""
    if source is None:
        return PipelineConfig()
    if isinstance(source, PipelineConfig):
        return source
    if isinstance(source, dict):
        return _from_dict(source, "config")
    if isinstance(source, (str, Path)):
        text = str(source)
        if text in PRESETS:
            return _from_dict(PRESETS[text], f"preset {text!r}")
        path = Path(source)
        if path.suffix.lower() in (".toml", ".json"):
            return _from_dict(_read(path), str(path))
        raise UnknownComponentError("preset", text, PRESETS)
    raise ConfigError(f"expected a config dict, preset name or .toml/.json path, got {type(source).__name__}")


def check_scale(value, what: str = "scale") -> float:
    """A scale in metres per pixel: a positive finite number."""
    import math

    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value) or value <= 0:
        raise ConfigError(f"{what} must be metres per pixel, a number > 0, got {value!r}")
    return float(value)


def _read(path: Path) -> dict:
    if not path.is_file():
        raise ConfigError(f"{path}: no such config file")
    try:
        if path.suffix.lower() == ".toml":
            import tomllib

            return tomllib.loads(path.read_text(encoding="utf-8"))
        return json.loads(path.read_text(encoding="utf-8"))
    except (ValueError, UnicodeDecodeError) as exc:  # tomllib.TOMLDecodeError and JSONDecodeError are ValueErrors
        raise ConfigError(f"{path}: cannot parse ({exc})") from None


def _from_dict(doc: dict, where: str) -> PipelineConfig:
    if not isinstance(doc, dict):
        raise ConfigError(f"{where}: expected a table of settings, got {type(doc).__name__}")
    top = {f.name for f in fields(PipelineConfig)}
    _reject_unknown(doc, top, where)
    kwargs = dict(doc)
    for key in ("segmenter", "ocr"):
        if key in kwargs and not isinstance(kwargs[key], str):
            raise ConfigError(f"{where}: {key!r} must be a name (string), got {kwargs[key]!r}")
    if "ocr_reread" in kwargs and not isinstance(kwargs["ocr_reread"], bool):
        raise ConfigError(f"{where}: 'ocr_reread' must be true or false, got {kwargs['ocr_reread']!r}")
    if "scale" in kwargs:
        kwargs["scale"] = check_scale(kwargs["scale"], f"{where}: 'scale'")
    for key in ("segmenter_params", "ocr_params"):
        if key in kwargs and not isinstance(kwargs[key], dict):
            raise ConfigError(f"{where}: {key!r} must be a table, got {kwargs[key]!r}")
    if "graph" in kwargs:
        kwargs["graph"] = _graph_options(kwargs["graph"], f"{where} [graph]")
    return PipelineConfig(**kwargs)


def _graph_options(doc, where: str) -> GraphOptions:
    if not isinstance(doc, dict):
        raise ConfigError(f"{where}: expected a table, got {doc!r}")
    valid = {f.name: f for f in fields(GraphOptions)}
    _reject_unknown(doc, set(valid), where)
    defaults = GraphOptions()
    for key, value in doc.items():
        want = type(getattr(defaults, key))
        ok = isinstance(value, want) or (want is float and isinstance(value, int))
        if not ok or isinstance(value, bool) != (want is bool):
            raise ConfigError(f"{where}: {key!r} must be {want.__name__}, got {value!r}")
    return GraphOptions(**{k: (float(v) if isinstance(getattr(defaults, k), float) else v) for k, v in doc.items()})


def _reject_unknown(doc: dict, valid: set, where: str) -> None:
    unknown = sorted(set(doc) - valid)
    if unknown:
        raise ConfigError(f"{where}: unknown key {unknown[0]!r}; valid keys: {', '.join(sorted(valid))}")
