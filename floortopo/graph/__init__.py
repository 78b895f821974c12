"""Graph stages, each a plain function on arrays: denoise → rooms → doors → corridors →
intersections → edges → names. :func:`floortopo.graph.topology.build_map` composes them; the part no
text changes (:func:`floortopo.graph.topology.read_spaces`) can be read once and shared between builds."""

from .corridors import is_corridor, region_shape
from .doors import find_doors
from .masks import denoise, wall_thickness
from .rooms import exterior_mask, label_rooms
from .semantic import name_of, room_texts, text_role
from .skeleton import corridor_graph

__all__ = ["denoise", "wall_thickness", "label_rooms", "exterior_mask", "find_doors", "is_corridor",
           "region_shape", "corridor_graph", "room_texts", "name_of", "text_role"]
