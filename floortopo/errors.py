"""One exception hierarchy, so callers can catch precisely and the CLI can exit with code 2."""

from __future__ import annotations

import difflib


class FloortopoError(Exception):
    """Base class of every error floortopo raises on purpose."""


class ConfigError(FloortopoError, ValueError):
    """A configuration value or key is not valid."""


class UnknownComponentError(ConfigError):
    """A segmenter, OCR backend, style or preset name is not registered."""

    def __init__(self, kind: str, name: str, valid):
        valid = sorted(valid)
        close = difflib.get_close_matches(str(name), valid, n=1)
        hint = f" did you mean {close[0]!r}?" if close else ""
        super().__init__(f"unknown {kind} {name!r}; valid: {', '.join(valid)}.{hint}")
        self.name = name
        self.valid = valid


class MissingDependencyError(FloortopoError, ImportError):
    """An optional dependency is not installed."""

    def __init__(self, package: str, purpose: str, install: str | None = None):
        install = install or f"pip install {package}"
        super().__init__(f"{purpose} needs {package}, which is not installed; run: {install}")


class InvalidImageError(FloortopoError, ValueError):
    """An image file or array cannot be used as a floor plan."""


class SchemaError(FloortopoError, ValueError):
    """A map document does not follow the floortopo.map/1 schema."""


class DatasetError(FloortopoError, FileNotFoundError):
    """A dataset folder, split file or sample is missing or broken."""


class WeightsError(FloortopoError):
    """A weights file is missing, corrupt or does not fit the model."""


def check_choice(owner: str, param: str, value, choices) -> None:
    """Raise ConfigError in scikit-learn's template when ``value`` is not in ``choices``."""
    if value not in choices:
        raise ConfigError(
            f"The {param!r} parameter of {owner} must be one of {sorted(choices)}. Got {value!r} instead."
        )
