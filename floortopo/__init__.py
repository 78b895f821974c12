"""floortopo: floor plan segmentation and topological semantic maps for indoor navigation.

The package imports nothing heavy at import time; stages import numpy, OpenCV or torch when used.
"""

from .errors import (ConfigError, DatasetError, FloortopoError, InvalidImageError, MissingDependencyError,
                     SchemaError, UnknownComponentError, WeightsError)
from .mapschema import FloorMap, read_map, write_map

__version__ = "0.1.0"

__all__ = ["FloorMap", "read_map", "write_map", "FloortopoError", "ConfigError", "DatasetError",
           "InvalidImageError", "MissingDependencyError", "SchemaError", "UnknownComponentError", "WeightsError"]
