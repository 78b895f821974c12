import subprocess
import sys

import numpy as np
import pytest

from floortopo.classes import WALL, to_paper_classes
from floortopo.errors import ConfigError, UnknownComponentError
from floortopo.metrics import confusion, scores
from floortopo.segment import create_segmenter, list_segmenters
from floortopo.segment.check import check_segmenter
from floortopo.synth import generate_plan


def test_registry_and_errors():
    names = [s["name"] for s in list_segmenters()]
    assert "classical" in names
    with pytest.raises(UnknownComponentError, match="did you mean 'classical'"):
        create_segmenter("clasical")
    with pytest.raises(ConfigError, match="valid: max_gap"):
        create_segmenter("classical", max_gapp=3)


def test_the_listing_names_each_segmenters_own_parameters():
    """The listing is metadata kept apart from the classes (so it imports no torch): it must name
    the parameters each class takes."""
    from floortopo.segment import segmenter_class

    for entry in list_segmenters():
        assert entry["params"] == segmenter_class(entry["name"]).param_names(), entry["name"]


def test_listing_imports_no_torch():
    code = "import sys, floortopo.segment as s; s.list_segmenters(); print('torch' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"


def test_classical_conforms():
    check_segmenter(create_segmenter("classical"))


@pytest.mark.parametrize("style, seed", [("hospital", 31), ("residential", 32)])
def test_classical_segments_synthetic_plans(style, seed):
    seg = create_segmenter("classical")
    cm = np.zeros((3, 3), np.int64)
    for i in range(2):
        plan = generate_plan(style, seed=seed, index=i)
        cm += confusion(to_paper_classes(seg.segment(plan.image)), to_paper_classes(plan.mask))
    s = scores(cm)
    assert s["iou"][1] > 0.8, s["iou"]
    assert s["iou"][2] > 0.5, s["iou"]


def test_classical_handles_skew():
    """A scanned plan a little off straight: the segmenter deskews before bridging wall gaps."""
    import cv2

    seg = create_segmenter("classical")
    plan = generate_plan("hospital", seed=33)
    h, w = plan.mask.shape
    m = cv2.getRotationMatrix2D((w / 2, h / 2), 1.2, 1.0)
    rotated = cv2.warpAffine(plan.image, m, (w, h), borderValue=(255, 255, 255))
    truth = cv2.warpAffine(plan.mask, m, (w, h), flags=cv2.INTER_NEAREST)
    straight = scores(confusion(to_paper_classes(seg.segment(plan.image)), to_paper_classes(plan.mask)))
    skewed = scores(confusion(to_paper_classes(seg.segment(rotated)), to_paper_classes(truth)))
    assert skewed["iou"][1] > 0.75 and skewed["iou"][2] > straight["iou"][2] - 0.15, (straight, skewed)



def test_classical_measures_outline_walls_of_a_skewed_plan_on_the_rotated_image():
    """A plan drawn 1.3 degrees off straight with 12-px outline walls (two 1-px lines): rotating its
    ink by nearest pixels breaks the lines, which once made the walls measure 8 px and lose their
    fill (wall IoU 0.59, door IoU 0.42)."""
    plan = generate_plan("hospital", seed=9400, index=1)
    s = scores(confusion(to_paper_classes(create_segmenter("classical").segment(plan.image)),
                         to_paper_classes(plan.mask)))
    assert s["iou"][1] > 0.85 and s["iou"][2] > 0.7, s["iou"]


def test_plugins_register_by_entry_point(monkeypatch):
    import importlib.metadata as md

    from floortopo.segment.base import Segmenter

    class Dark(Segmenter):
        name = "dark"

        def __init__(self, *, level: int = 128):
            self.level = level

        def _segment(self, rgb):
            return (rgb.mean(axis=2) < self.level).astype(np.uint8)

    sys.modules["fake_plugin"] = type(sys)("fake_plugin")
    sys.modules["fake_plugin"].Dark = Dark
    ep = md.EntryPoint(name="dark", value="fake_plugin:Dark", group="floortopo.segmenters")
    monkeypatch.setattr(md, "entry_points", lambda group=None: [ep] if group == "floortopo.segmenters" else [])
    assert "dark" in [s["name"] for s in list_segmenters()]
    seg = create_segmenter("dark", level=100)
    check_segmenter(seg)


def _crossing_plan():
    """Two 32-px corridors crossing in a walled building (8-px walls), a bare door near the
    crossing's corner and one further along; returns (image, door boxes, crossing mouth boxes)."""
    img = np.full((400, 400, 3), 255, np.uint8)
    ink = np.zeros((400, 400), bool)
    ink[20:28, 20:380] = ink[372:380, 20:380] = ink[20:380, 20:28] = ink[20:380, 372:380] = True
    for a in (180, 220):
        ink[a:a + 8, 20:380] = True  # the horizontal corridor's walls
        ink[20:380, a:a + 8] = True  # the vertical corridor's walls
    ink[180:228, 188:220] = ink[188:220, 180:228] = False  # the crossing: four open mouths
    doors = [(slice(180, 188), slice(60, 92)),  # further along the horizontal corridor's top wall
             (slice(140, 172), slice(180, 188))]  # in the vertical corridor's wall, by the corner
    for box in doors:
        ink[box] = False
    img[ink] = 0
    mouths = [(slice(180, 188), slice(190, 218)), (slice(220, 228), slice(190, 218)),
              (slice(190, 218), slice(180, 188)), (slice(190, 218), slice(220, 228))]
    return img, doors, mouths


def test_classical_leaves_a_four_way_crossing_open_and_finds_doors_beside_it():
    img, doors, mouths = _crossing_plan()
    out = create_segmenter("classical").segment(img)
    for box in mouths:
        assert not (out[box] == 2).any(), f"a crossing's mouth at {box} was closed as a door"
    for box in doors:
        assert (out[box] == 2).mean() > 0.8, f"the door at {box} was missed"


def _double_door_plan():
    """A corridor (8-px walls) with two narrow spaces above it of the same 64-px width: a room
    entered through a double door as wide as the room (leaves and arcs drawn in it), and a side
    corridor with an open mouth. Returns (image, door box, mouth box)."""
    import cv2

    img = np.full((300, 420, 3), 255, np.uint8)
    ink = np.zeros((300, 420), np.uint8)
    ink[20:28, 20:400] = ink[272:280, 20:400] = ink[20:280, 20:28] = ink[20:280, 392:400] = 1
    ink[172:180, 20:400] = ink[220:228, 20:400] = 1  # the corridor's walls
    for x in (142, 214, 292, 364):
        ink[20:180, x:x + 8] = 1  # the two spaces' side walls
    door, mouth = (slice(172, 180), slice(150, 214)), (slice(172, 180), slice(300, 364))
    ink[door] = ink[mouth] = 0
    ink[140:172, 151:153] = ink[140:172, 211:213] = 1  # the leaves, half the width long
    cv2.ellipse(ink, (152, 172), (30, 32), 0, 270, 360, 1, 1)
    cv2.ellipse(ink, (212, 172), (30, 32), 0, 180, 270, 1, 1)
    img[ink > 0] = 0
    return img, door, mouth


def test_classical_finds_a_double_door_as_wide_as_its_room_and_leaves_a_corridor_mouth_open():
    img, door, mouth = _double_door_plan()
    out = create_segmenter("classical").segment(img)
    assert (out[door] == 2).mean() > 0.8, "the double door was missed"
    assert not (out[mouth] == 2).any(), "the side corridor's mouth was closed as a door"


def _frame(*, bottom: int) -> np.ndarray:
    """300x400 ink: a building's 4-px outer walls from (20, 20) to (380, ``bottom``)."""
    ink = np.zeros((300, 400), np.uint8)
    ink[20:24, 20:380] = ink[bottom - 4:bottom, 20:380] = ink[20:bottom, 20:24] = ink[20:bottom, 376:380] = 1
    return ink


def _drawn(ink: np.ndarray) -> np.ndarray:
    """The RGB plan: ``ink`` black on white."""
    img = np.full((*ink.shape, 3), 255, np.uint8)
    img[ink > 0] = 0
    return img


def _corner_door_plan():
    """Two rooms (4-px walls) beside an outer wall. The left room's door is at the corner where
    its side wall meets the outer wall: the leaf, drawn as thick as a wall, lies open along the outer
    wall and hides the short jamb. Further right a wall stops short of the outer wall with nothing
    drawn beside the gap (a passage). Returns (image, door box, passage box)."""
    import cv2

    ink = _frame(bottom=254)
    ink[20:211, 150:154] = ink[241:250, 150:154] = 1  # the side wall, a 30-px door gap, a 9-px jamb
    ink[241:248, 154:184] = 1  # the open leaf, 7 px thick, along the outer wall
    cv2.ellipse(ink, (153, 240), (30, 30), 0, 270, 360, 1, 1)  # its swing arc from the gap's top
    ink[20:212, 270:274] = 1  # a wall stopping 38 px short of the outer wall
    return _drawn(ink), (slice(213, 239), slice(150, 154)), (slice(214, 248), slice(270, 274))


def _double_door_at_corners_plan():
    """A room (4-px walls) entered from a corridor below through a 68-px double door in its side wall,
    whose two leaves, as thick as a wall, lie open along the walls at both ends of the gap (the lower
    one on the corridor's wall). Returns (image, door box, box between the leaves)."""
    import cv2

    ink = _frame(bottom=280)
    ink[20:150, 150:154] = 1  # the side wall, down to the gap
    ink[224:228, 20:380] = 1  # the corridor's wall
    ink[146:152, 118:150] = ink[218:226, 118:150] = 1  # the open leaves
    cv2.ellipse(ink, (152, 150), (34, 34), 0, 90, 180, 1, 1)
    cv2.ellipse(ink, (152, 218), (34, 34), 0, 180, 270, 1, 1)
    return _drawn(ink), (slice(152, 216), slice(150, 154)), (slice(156, 212), slice(120, 146))


@pytest.mark.parametrize("plan", [_corner_door_plan, _double_door_at_corners_plan],
                         ids=["door-at-a-corner", "double-door-leaves-open-along-the-walls"])
def test_classical_finds_doors_whose_open_leaves_hide_a_jamb_and_closes_nothing_else(plan):
    img, door, empty = plan()
    out = create_segmenter("classical").segment(img)
    assert (out[door] == 2).any(axis=1).mean() > 0.9, "the door was missed"
    assert not (out[empty] == 2).any(), "a space with no door drawn across it was closed as a door"


def _wide_doorways_plan():
    """Three rooms (4-px walls) over a hall: a 110-px doorway with its leaf and swing arc drawn,
    wider than the widest plain gap classical bridges (80 px here), and a plain gap as wide with
    nothing beside it. Returns (image, door box, plain gap box)."""
    import cv2

    ink = np.zeros((400, 600), np.uint8)
    ink[20:24, 20:580] = ink[376:380, 20:580] = ink[20:380, 20:24] = ink[20:380, 576:580] = 1
    ink[200:204, 20:580] = 1  # the rooms' wall onto the hall
    ink[20:200, 300:304] = 1
    door, plain = (slice(200, 204), slice(100, 210)), (slice(200, 204), slice(380, 490))
    ink[door] = ink[plain] = 0
    ink[92:200, 100:102] = 1  # the leaf, open into the room, hinged at the gap's left end
    cv2.ellipse(ink, (100, 201), (110, 110), 0, 270, 360, 1, 1)  # its swing
    return _drawn(ink), door, plain


def test_classical_bridges_a_doorway_wider_than_a_plain_gap_where_its_swing_is_drawn():
    img, door, plain = _wide_doorways_plan()
    out = create_segmenter("classical").segment(img)
    assert (out[door] == 2).any(axis=0).mean() > 0.9, "the wide door with its swing drawn was missed"
    assert not (out[plain] == 2).any(), "a gap as wide with no swing drawn beside it was closed as a door"


def _corridor_rooms(t: int, *, top: int) -> np.ndarray:
    """A 300x420 wall mask, every wall ``t`` px thick: outer walls, a corridor whose walls start at
    rows ``top`` and 170, and room dividers every 100 px on both sides of it."""
    wall = np.zeros((300, 420), bool)
    wall[20:20 + t, 20:400] = wall[280 - t:280, 20:400] = wall[20:280, 20:20 + t] = wall[20:280, 400 - t:400] = True
    wall[top:top + t, 20:400] = wall[170:170 + t, 20:400] = True  # the corridor's walls
    for x in (120, 220, 320):
        wall[20:top + t, x:x + t] = wall[170:280, x:x + t] = True
    return wall


def _sliding_door_plan(colour=(200, 110, 140)):
    """Rooms along a corridor with 4-px walls of ``colour`` (pink by default); each room's door is a
    sliding door drawn as two dark 3-px leaves in the line of the wall, offset across it by 3 px,
    each 55 % of the 36-px opening. Returns (image, door boxes)."""
    img = np.full((300, 420, 3), 250, np.uint8)
    wall = _corridor_rooms(4, top=130)
    img[wall] = colour
    doors = [(slice(130, 134), slice(x, x + 36)) for x in (50, 150, 250)]
    for box in doors:
        img[box] = 250
        x0 = box[1].start
        img[129:132, x0:x0 + 20] = img[132:135, x0 + 16:x0 + 36] = 30  # the two leaves, offset across
    return img, doors


@pytest.mark.parametrize("colour", [(200, 110, 140), (30, 30, 30)], ids=["coloured", "drawn-like-the-leaves"])
def test_classical_finds_sliding_doors_drawn_in_the_line_of_thin_walls(colour):
    """Leaves darker than a coloured wall stand out by their shade; leaves as dark as the wall only
    by their shape (two even runs at different depths, thicker where they overlap)."""
    img, doors = _sliding_door_plan(colour)
    out = create_segmenter("classical").segment(img)
    for box in doors:
        assert (out[box] == 2).mean() > 0.6, f"the sliding door at {box} was missed"
    assert (out[130:134, 100:120] == 1).all(), "the wall between two doors is not a door"


def test_classical_finds_sliding_doors_drawn_dark_in_thick_outline_walls():
    """8-px walls drawn as two grey lines round a light grey fill, sliding doors as two dark 4-px
    leaves inside the wall's band, which the wall mask keeps as wall (door cover 0 before): the
    leaves, far darker than the wall, are door."""
    import cv2

    wall = _corridor_rooms(8, top=126)
    doors = [(slice(126, 134), slice(x, x + 36)) for x in (50, 150, 250)]
    for box in doors:
        wall[box] = False
    img = np.full(wall.shape + (3,), 250, np.uint8)
    img[wall] = 200
    img[wall & ~cv2.erode(wall.astype(np.uint8), np.ones((3, 3), np.uint8)).astype(bool)] = 110
    for box in doors:
        x0 = box[1].start
        img[127:131, x0:x0 + 20] = img[129:133, x0 + 16:x0 + 36] = 30
    out = create_segmenter("classical").segment(img)
    for box in doors:
        assert (out[box] == 2).mean() > 0.6, f"the sliding door at {box} was missed"
    assert (out[126:134, 100:120] == 1).mean() > 0.9, "the wall between two doors is not a door"


def _faint_plan():
    """Rooms along a corridor drawn with 4-px outline walls (1-px grey edges), blurred and noisy like
    a faint scan: no pixel of the walls' long runs is as dark as clear ink. Returns (image, wall
    truth, door boxes)."""
    import cv2

    wall = np.zeros((360, 480), bool)
    for y0, y1, x0, x1 in ((20, 24, 20, 460), (336, 340, 20, 460), (20, 340, 20, 24), (20, 340, 456, 460),
                           (160, 164, 20, 460), (200, 204, 20, 460)):  # outer walls, the corridor's walls
        wall[y0:y1, x0:x1] = True
    for x in (120, 220, 320):  # room dividers
        wall[20:164, x:x + 4] = wall[200:340, x:x + 4] = True
    doors = [(slice(y, y + 4), slice(x, x + 36)) for x in (50, 150, 250, 350) for y in (160, 200)]
    for box in doors:
        wall[box] = False
    edge = wall & ~cv2.erode(wall.astype(np.uint8), np.ones((3, 3), np.uint8)).astype(bool)
    img = np.full(wall.shape + (3,), 245.0, np.float32)
    img[edge] = 80
    img = cv2.GaussianBlur(img, (0, 0), 1.0) + np.random.default_rng(0).normal(0, 3, img.shape)
    return np.clip(img, 0, 255).round().astype(np.uint8), wall, doors


def test_classical_finds_faint_blurred_outline_walls_and_their_doors():
    img, wall, doors = _faint_plan()
    out = create_segmenter("classical").segment(img)
    iou = ((out == 1) & wall).sum() / ((out == 1) | wall).sum()
    assert iou > 0.85, iou
    for box in doors:
        assert (out[box] == 2).mean() > 0.6, f"the door at {box} was missed"


def fixed_segmenter(name: str, mask: np.ndarray):
    """A segmenter called ``name`` that reads ``mask`` from any plan."""
    from floortopo.segment.base import Segmenter

    class Fixed(Segmenter):
        def _segment(self, rgb):
            return mask.copy()

    seg = Fixed()
    seg.name = name
    return seg


def with_pockets(plan, count: int) -> np.ndarray:
    """The plan's truth mask with a closed pocket astride the lower wall of each of its ``count``
    largest rooms (hatching read as rooms: spaces no door reaches)."""
    mask = plan.mask.copy()
    for room in sorted(plan.map.nodes_of("room"), key=lambda r: -r["area_px"])[:count]:
        x, y = int(room["x"]), int(max(py for _, py in room["polygon"]))
        mask[y - 35:y + 35, x - 35:x + 35] = WALL
        mask[y - 27:y + 27, x - 27:x + 27] = 0
    return mask


def test_auto_keeps_the_map_that_holds_together():
    """Of a segmenter that sees nothing and one that sees the plan, auto keeps the second's class
    map, whichever comes first; of two equally good ones, the first."""
    from floortopo.segment.auto import AutoSegmenter
    from floortopo.synth import generate_plan

    plan = generate_plan("hospital", seed=4700, index=0)
    blind, oracle = fixed_segmenter("blind", np.zeros_like(plan.mask)), fixed_segmenter("oracle", plan.mask)
    for order in ((blind, oracle), (oracle, blind)):
        auto = AutoSegmenter(candidates=order, pixels=None)
        assert np.array_equal(auto.map_classes(plan.image), plan.mask) and auto.last_choice == "oracle"
        assert np.array_equal(auto.segment(plan.image), plan.mask)  # pixels=None: the kept map's pixels
    auto = AutoSegmenter(candidates=(oracle, fixed_segmenter("twin", plan.mask)), pixels=None)
    auto.map_classes(plan.image)
    assert auto.last_choice == "oracle"
    with pytest.raises(ConfigError, match="candidates"):
        AutoSegmenter(candidates=("auto",), pixels=None).map_classes(plan.image)
    with pytest.raises(ConfigError, match="margin"):
        AutoSegmenter(candidates=(oracle,), margin=-1, pixels=None).map_classes(plan.image)


def test_auto_hands_the_spaces_it_read_of_the_kept_map_to_the_pipeline_once():
    """Auto reads each candidate map's spaces to choose; the kept map's serve the pipeline's builds
    (the same map as read afresh), once, and only for that very class map under default options."""
    from floortopo.graph.topology import GraphOptions, read_spaces
    from floortopo.pipeline import Pipeline
    from floortopo.segment.auto import AutoSegmenter

    plan = generate_plan("hospital", seed=4700, index=0)
    blind, oracle = fixed_segmenter("blind", np.zeros_like(plan.mask)), fixed_segmenter("oracle", plan.mask)
    auto = AutoSegmenter(candidates=(blind, oracle), pixels=None)
    classes = auto.map_classes(plan.image)
    spaces = auto.chosen_spaces(classes, GraphOptions())
    fresh = read_spaces(classes)
    assert np.array_equal(spaces.labels, fresh.labels) and len(spaces.doors) == len(fresh.doors) > 10
    assert auto.chosen_spaces(classes, GraphOptions()) is None  # handed over once
    changed = classes.copy()
    ys, xs = np.nonzero(changed == WALL)
    changed[ys[0], xs[0]] = 0
    for other, options in ((changed, GraphOptions()), (classes, GraphOptions(close_fraction=0.5))):
        auto.map_classes(plan.image)
        assert auto.chosen_spaces(other, options) is None
    maps, denoised = [], []
    for segmenter in (oracle, auto):
        pipe = Pipeline.from_config(segmenter="classical", ocr="none")
        pipe.segmenter = segmenter
        result = pipe.run(plan.image)
        maps.append(result.map.to_json())
        denoised.append(result.timings["denoise"])
    assert maps[0] == maps[1]
    assert denoised[0] > 0 and denoised[1] == 0  # auto's spaces: read while choosing, not again


def test_auto_makes_a_map_that_two_candidates_share_once_and_names_configured_candidates():
    """Candidates whose map keys agree on a plan share one map (made once); a ``(name, params)``
    candidate is built with those parameters and named after them; a malformed one is an error."""
    from floortopo.segment.auto import AutoSegmenter

    plan = generate_plan("hospital", seed=4700, index=0)
    calls = []
    first, second = fixed_segmenter("first", plan.mask), fixed_segmenter("second", plan.mask)
    for seg in (first, second):
        seg.map_key = lambda rgb: "same"
        seg._map_segment = lambda rgb, seg=seg: calls.append(seg.name) or plan.mask.copy()
    auto = AutoSegmenter(candidates=(first, second), pixels=None)
    assert np.array_equal(auto.map_classes(plan.image), plan.mask) and calls == ["first"]
    assert auto.last_choice == "first"
    built = AutoSegmenter(candidates=("classical", ("unet", {"map_max_side": 900})), pixels="unet(map_max_side=900)")
    (_, classical), (label, unet) = built._built()
    assert classical.name == "classical" and label == "unet(map_max_side=900)" and unet.map_max_side == 900
    for bad in (("unet", 900), ("auto",), (("unet", {}, 1),), ()):
        with pytest.raises(ConfigError, match="candidates"):
            AutoSegmenter(candidates=bad, pixels=None).map_classes(plan.image)


def test_auto_keeps_two_candidates_maps_together_where_each_mends_the_other():
    """One candidate misses the partitions between the rooms off one corridor (thin walls a network
    misses), the other every door (doorways left as floor): each merges rooms, their union is the
    truth, and auto keeps it, pixels and map; unions of unknown candidates are an error."""
    from floortopo.evaluate import score_maps
    from floortopo.graph.topology import build_map
    from floortopo.segment.auto import AutoSegmenter, union_classes

    plan = generate_plan("hospital", seed=4700, index=0)
    no_doors = plan.mask.copy()
    no_doors[no_doors == 2] = 0
    thin_missed = plan.mask.copy()
    thin_missed[:, : plan.mask.shape[1] // 2][thin_missed[:, : plan.mask.shape[1] // 2] == WALL] = 0
    thin_missed[:12], thin_missed[-12:], thin_missed[:, :12] = plan.mask[:12], plan.mask[-12:], plan.mask[:, :12]
    assert np.array_equal(union_classes(thin_missed, no_doors), plan.mask)
    truth_rooms = len(plan.map.nodes_of("room"))
    for alone in (no_doors, thin_missed):
        assert score_maps(build_map(alone).map, plan.map).rooms.tp < truth_rooms - 2
    a, b = fixed_segmenter("a", thin_missed), fixed_segmenter("b", no_doors)
    auto = AutoSegmenter(candidates=(a, b), pixels=None, unions=(("a", "b"),))
    assert np.array_equal(auto.map_classes(plan.image), plan.mask) and auto.last_choice == "a + b"
    assert np.array_equal(auto.segment(plan.image), plan.mask)
    alone = AutoSegmenter(candidates=(a, b), pixels=None)  # UNIONS names neither
    assert not np.array_equal(alone.map_classes(plan.image), plan.mask) and alone.last_choice in ("a", "b")
    with pytest.raises(ConfigError, match="unions"):
        AutoSegmenter(candidates=(a, b), pixels=None, unions=(("a", "c"),)).map_classes(plan.image)


def test_auto_returns_the_pixels_candidates_pixels_whichever_map_it_keeps():
    """``segment`` gives the ``pixels`` candidate's class map even where another candidate's map is
    kept (the network's pixels beat classical's on every tuning set); a name that is not a candidate
    is an error that lists them."""
    from floortopo.segment.auto import AutoSegmenter
    from floortopo.synth import generate_plan

    plan = generate_plan("hospital", seed=4700, index=0)
    blind, oracle = fixed_segmenter("blind", np.zeros_like(plan.mask)), fixed_segmenter("oracle", plan.mask)
    auto = AutoSegmenter(candidates=(oracle, blind), pixels="blind")
    assert np.array_equal(auto.map_classes(plan.image), plan.mask) and auto.last_choice == "oracle"
    assert not auto.segment(plan.image).any() and auto.last_choice == "blind"
    assert AutoSegmenter().pixels == "unet"
    with pytest.raises(ConfigError, match=r"pixels.*\['oracle', 'blind'\].*'unet'"):
        AutoSegmenter(candidates=(oracle, blind)).segment(plan.image)


def test_auto_counts_spaces_no_door_reaches_against_a_map():
    """A segmenter that reads the plan but also walls off six closed pockets (hatching read as rooms)
    loses to one that reads the plan alone, even when it comes first (and so wins ties). The pockets
    sit astride a room's wall: one inside a single room is furniture, which the graph stage drops."""
    from floortopo.graph.topology import build_map
    from floortopo.segment.auto import AutoSegmenter
    from floortopo.synth import generate_plan

    plan = generate_plan("hospital", seed=4700, index=0)
    pocketed_mask = with_pockets(plan, 6)
    spaces = lambda m: len(m.nodes_of("room")) + len(m.nodes_of("corridor"))  # noqa: E731
    assert spaces(build_map(pocketed_mask).map) == spaces(build_map(plan.mask).map) + 6
    pocketed, oracle = fixed_segmenter("pocketed", pocketed_mask), fixed_segmenter("oracle", plan.mask)
    auto = AutoSegmenter(candidates=(pocketed, oracle), pixels=None)
    auto.map_classes(plan.image)
    assert auto.last_choice == "oracle"
    unweighted = AutoSegmenter(candidates=(pocketed, oracle), isolated_weight=0, pixels=None)
    unweighted.map_classes(plan.image)
    assert unweighted.last_choice == "pocketed"  # the same joined spaces: the earlier one is kept
    with pytest.raises(ConfigError, match="isolated_weight"):
        AutoSegmenter(candidates=(oracle,), isolated_weight=-1, pixels=None).map_classes(plan.image)


def test_auto_counts_rooms_lumped_into_one_space_against_a_map():
    """A segmenter that misses a wing's walls (its rooms lumped into one big space, every space
    still joined) loses to one that reads every wall but also walls off a dozen pockets no door
    reaches, even when it comes first: on the counts of spaces alone it would win (CVC-FP 3.png,
    Cleveland Union Terminal)."""
    from floortopo.graph.plausibility import map_features
    from floortopo.graph.topology import build_map
    from floortopo.segment.auto import AutoSegmenter
    from floortopo.synth import generate_plan

    plan = generate_plan("hospital", seed=4700, index=0)
    pocketed_mask, lumped_mask = with_pockets(plan, 12), plan.mask.copy()
    ys, xs = np.nonzero(plan.mask)
    wing = np.zeros(plan.mask.shape, bool)  # the lower left quarter, inside the outer wall
    wing[(ys.min() + ys.max()) // 2:ys.max() - 20, xs.min() + 20:(xs.min() + xs.max()) // 2] = True
    lumped_mask[wing] = 0
    pocketed, lumped = map_features(build_map(pocketed_mask)), map_features(build_map(lumped_mask))
    assert pocketed["joined"] > lumped["joined"] > pocketed["joined"] - 0.5 * (pocketed["spaces"] - pocketed["joined"])
    assert lumped["largest"] > 3 * pocketed["largest"]
    order = (fixed_segmenter("lumped", lumped_mask), fixed_segmenter("pocketed", pocketed_mask))
    auto = AutoSegmenter(candidates=order, pixels=None)
    auto.map_classes(plan.image)
    assert auto.last_choice == "pocketed"
    by_counts = AutoSegmenter(candidates=order, lumped_weight=0, pixels=None)
    by_counts.map_classes(plan.image)
    assert by_counts.last_choice == "lumped"
    with pytest.raises(ConfigError, match="lumped_weight"):
        AutoSegmenter(candidates=order, lumped_weight=-1, pixels=None).map_classes(plan.image)


def test_classical_reads_hairline_walls_beside_heavier_strokes():
    """A plan of two-pixel walls whose door marks and text are drawn 3-5 px heavy: the stroke width
    measured is the heavy strokes', and an opening at that width would take every wall."""
    import cv2

    from floortopo.evaluate import score_maps
    from floortopo.graph.topology import build_map
    from floortopo.segment.classical import ClassicalSegmenter, hairline_walls, ink_mask, measure_wall_thickness

    img = np.full((300, 400, 3), 255, np.uint8)
    for x in (20, 140, 260, 380):
        cv2.rectangle(img, (x, 20), (x + 1, 280), (0, 0, 0), -1)
    for y in (20, 150, 280):
        cv2.rectangle(img, (20, y), (380, y + 1), (0, 0, 0), -1)
    for x, y in ((60, 150), (180, 150), (300, 150)):  # door marks, and heavy labels
        cv2.rectangle(img, (x, y - 2), (x + 40, y + 2), (0, 0, 0), -1)
    for x, y in ((40, 90), (160, 90), (280, 90), (40, 220), (160, 220), (280, 220)):
        cv2.putText(img, "Room", (x, y), cv2.FONT_HERSHEY_SIMPLEX, 1.0, (0, 0, 0), 3)
    ink = ink_mask(img)
    assert measure_wall_thickness(ink) > 2 and hairline_walls(ink, measure_wall_thickness(ink))
    walls = ClassicalSegmenter().segment(img) == 1
    near = lambda ys, xs: walls[ys, xs].any(axis=0).all()  # noqa: E731 -- within a pixel of the line
    assert near(slice(19, 23), slice(60, 120)) and near(slice(279, 283), slice(200, 240))
    assert walls[200, 139:143].any()
    filled = np.full((300, 400, 3), 255, np.uint8)
    cv2.rectangle(filled, (20, 20), (380, 280), (0, 0, 0), 8)
    assert not hairline_walls(ink_mask(filled), measure_wall_thickness(ink_mask(filled)))
    # a varied-style hairline plan of the tuning seed: 0 of its 12 rooms before this rule; 8 when it
    # came, 7 as drawn with the libraries of 2026-12-18 (Pillow 13, OpenCV 5.1, Shapely 2.2: the plan's
    # pixels differ by library version; its exterior walls' gaps are what classical misses)
    plan = generate_plan("varied", seed=5000, index=2, family="hairline")
    score = score_maps(build_map(ClassicalSegmenter().segment(plan.image)).map, plan.map)
    assert score.rooms.truth == 12 and score.rooms.tp >= 7 and score.rooms.fp <= 4


def test_auto_prefers_the_map_without_doors_to_spare():
    """Two maps of one plan with the same spaces, all joined: the one with a door to spare for every
    space (a network that marks doors twice, or into pockets) loses to the one with a door per
    space, though it comes first; without the excess weight the first would stay."""
    from floortopo.graph.plausibility import map_features
    from floortopo.graph.topology import build_map
    from floortopo.segment.auto import kept_candidate
    from floortopo.synth import generate_plan

    plan = generate_plan("hospital", seed=4700, index=0)
    truth = map_features(build_map(plan.mask))
    assert truth["doors"] <= truth["spaces"] and truth["joined"] == truth["spaces"]
    spare = {**truth, "doors": truth["doors"] + truth["spaces"]}
    weights = dict(isolated_weight=0.5, lumped_weight=1.0, margin=0.1)
    assert kept_candidate([spare, truth], **weights, excess_weight=1.0) == 1
    assert kept_candidate([spare, truth], **weights, excess_weight=0.0) == 0


def test_auto_keeps_a_map_whose_rooms_no_door_joins_over_an_empty_one():
    """A segmenter that reads every wall but no door (each room on its own: joined 1 of about 20
    spaces, a score below zero) still beats one that sees nothing, which comes first (faint tuning
    plans of seed 5300: classical's empty map once beat unet's map of 11 rooms)."""
    from floortopo.graph.plausibility import map_features
    from floortopo.graph.topology import build_map
    from floortopo.segment.auto import AutoSegmenter, kept_candidate
    from floortopo.synth import generate_plan

    plan = generate_plan("hospital", seed=4700, index=0)
    doorless_mask = np.where(plan.mask == 2, WALL, plan.mask).astype(np.uint8)
    doorless = map_features(build_map(doorless_mask))
    assert doorless["spaces"] > 10 and doorless["joined"] == 1
    blind = map_features(build_map(np.zeros_like(plan.mask)))
    assert kept_candidate([blind, doorless], isolated_weight=0.5, lumped_weight=1.0, excess_weight=1.0, margin=0.1) == 1
    assert kept_candidate([blind, blind], isolated_weight=0.5, lumped_weight=1.0, excess_weight=1.0, margin=0.1) == 0
    auto = AutoSegmenter(candidates=(fixed_segmenter("blind", np.zeros_like(plan.mask)),
                                     fixed_segmenter("doorless", doorless_mask)), pixels=None)
    auto.map_classes(plan.image)
    assert auto.last_choice == "doorless"


def test_auto_maps_faint_hairlines_on_room_fills_by_reading_them_darkened_and_bolder():
    """A faint synthetic tuning plan: 1 px light grey walls (about 185 of 255) on pastel room fills.
    No candidate read its walls as drawn (0 of 11 rooms); darkened against the paper alone its fills
    went dark too (6 rooms). Read against the fill each line lies on, darkened and a pixel bolder each
    side, unet maps it, and auto keeps that map."""
    from floortopo.evaluate import score_maps
    from floortopo.pipeline import Pipeline

    plan = generate_plan("varied", seed=5000, index=9, family="faint")
    pipe = Pipeline.from_config(ocr="none")
    score = score_maps(pipe.run(plan.image).map, plan.map)
    assert pipe.segmenter.last_choice == "unet(map_darken_ink=True, map_bolder=True)"
    assert score.rooms.truth == 11 and score.rooms.tp >= 10 and score.rooms.fp <= 1, score
    assert score.doors.tp >= 9, score


@pytest.mark.parametrize("family,index", [("filled", 1), ("outline", 3), ("grey", 0), ("hairline", 3)])
def test_swing_arcs_on_unbroken_walls_become_doors_and_nothing_else_does(family, index):
    """A map whose walls run on through the doors drawn as an arc on an unbroken wall line (the truth
    mask, those doors made wall, as a network that misses them would give) gets such a door back where
    the arc is, and no door pixel anywhere else (not at the arcs of doors marked in their gaps)."""
    import cv2

    from floortopo.imageio import light_paper
    from floortopo.segment.swing_doors import mark_swing_doors

    plan = generate_plan("varied", seed=6000, index=index, family=family)
    online = [d for d in plan.map.nodes_of("door") if d.get("symbol") == "online"]
    missing, hidden = plan.mask.copy(), np.zeros(plan.mask.shape, bool)
    for d in online:
        x, y, r = int(d["x"]), int(d["y"]), int(d["width"] * 0.7) + 2
        part = missing[y - r:y + r, x - r:x + r]
        hidden[y - r:y + r, x - r:x + r] |= part == 2
        part[part == 2] = 1
    new = (mark_swing_doors(missing, light_paper(plan.image)) == 2) & (missing != 2)
    back = [d for d in online if new[int(d["y"]) - 3:int(d["y"]) + 4, int(d["x"]) - 3:int(d["x"]) + 4].any()]
    assert online and back
    near_hidden = cv2.dilate(hidden.astype(np.uint8), np.ones((9, 9), np.uint8)).astype(bool)
    assert not (new & ~near_hidden).any()


def test_swing_doors_refuse_a_plan_of_another_size_and_leave_a_map_without_arcs_as_it_is():
    from floortopo.errors import InvalidImageError
    from floortopo.segment.swing_doors import mark_swing_doors

    plan = generate_plan("varied", seed=6000, index=1, family="filled")
    with pytest.raises(InvalidImageError, match="class map"):
        mark_swing_doors(plan.mask, plan.image[:-1])
    with pytest.raises(InvalidImageError, match="class map"):
        mark_swing_doors(plan.mask.tolist(), plan.image)
    blank = np.full_like(plan.image, 255)  # no ink: no arc to find
    assert mark_swing_doors(plan.mask, blank) is plan.mask


@pytest.mark.parametrize("family,index", [("grey", 1), ("filled", 7)])
def test_swing_arcs_become_doors_on_a_map_with_no_door_marked_at_all(family, index):
    """A network that marks no door at all (the truth mask, every door made wall) leaves nothing to size
    doors by: arcs up to a tenth of the plan's side count then, and the doors drawn on the wall line
    come back, each mark at one of the plan's doors (arcs of doors drawn in gaps, made wall here, too)."""
    import cv2

    from floortopo.imageio import light_paper
    from floortopo.segment.swing_doors import mark_swing_doors

    plan = generate_plan("varied", seed=6000, index=index, family=family)
    no_doors = np.where(plan.mask == 2, 1, plan.mask).astype(np.uint8)
    new = mark_swing_doors(no_doors, light_paper(plan.image)) == 2
    doors = plan.map.nodes_of("door")
    online = [d for d in doors if d.get("symbol") == "online"]
    back = [d for d in online if new[int(d["y"]) - 4:int(d["y"]) + 5, int(d["x"]) - 4:int(d["x"]) + 5].any()]
    assert online and len(back) >= len(online) / 2
    count, _, _, centres = cv2.connectedComponentsWithStats(new.astype(np.uint8))
    assert all(any(abs(cx - d["x"]) < d["width"] and abs(cy - d["y"]) < d["width"] for d in doors)
               for cx, cy in centres[1:count])
