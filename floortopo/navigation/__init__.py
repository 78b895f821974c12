"""Routes and spoken-style directions on a map: ``route(map, "Reception", "Radiology")``.

Places are node ids, room names or numbers (case, spaces and punctuation ignored; a clear "did you
mean" error when a name is unknown or ambiguous), or ``nearest:wc`` / ``nearest:lift`` /
``nearest:stairs`` / ``nearest:exit`` for the goal. Lengths are metres when the map has a scale
(``FloorMap.scale``, or ``m_per_px=``), pixels otherwise; every route says which.
"""

from .places import NoRouteError, PlaceError, find_place
from .route import Route, Step, route, routing_graph

__all__ = ["route", "Route", "Step", "routing_graph", "find_place", "PlaceError", "NoRouteError"]
