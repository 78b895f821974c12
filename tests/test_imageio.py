import numpy as np
import pytest
from PIL import Image

from floortopo import InvalidImageError
from floortopo.imageio import load_image, save_png


@pytest.mark.parametrize("mode", ["RGB", "L", "RGBA", "P", "I;16", "1", "LA", "CMYK"])
def test_every_common_mode_becomes_rgb(tmp_path, mode):
    rgb = np.zeros((20, 30, 3), np.uint8)
    rgb[5:15, 10:20] = 255
    img = Image.fromarray(rgb).convert(mode if mode != "I;16" else "L")
    if mode == "I;16":
        img = Image.fromarray((np.asarray(img).astype(np.uint16) * 257))
    path = tmp_path / ("x.tif" if mode in ("CMYK", "I;16") else "x.png")
    img.save(path)
    out = load_image(path)
    assert out.shape == (20, 30, 3) and out.dtype == np.uint8
    assert out[10, 15].min() > 200 and out[0, 0].max() < 60


def test_transparent_paper_is_white():
    rgba = np.zeros((4, 4, 4), np.uint8)
    assert (load_image(rgba) == 255).all()


def _drawing_on_transparent(colour) -> np.ndarray:
    rgba = np.zeros((60, 80, 4), np.uint8)
    rgba[10:50, 10:12] = rgba[10:12, 10:70] = (*colour, 255)  # two wall lines
    return rgba


def test_light_lines_on_transparent_paper_come_out_dark_on_white(tmp_path):
    """A CAD export in a light layer colour (cyan, as MLSTRUCT-FP's plans) on transparent paper: put on
    white its lines would be as light as 70 % grey; read as its negative they are dark on white."""
    Image.fromarray(_drawing_on_transparent((0, 255, 255))).save(tmp_path / "cyan.png")
    out = load_image(tmp_path / "cyan.png")
    lum = out.astype(float) @ [0.299, 0.587, 0.114]
    assert lum[30, 10] < 90 and lum[10, 40] < 90 and (out[30:40, 30:60] == 255).all()


def test_dark_lines_and_filled_drawings_on_transparent_paper_go_on_white():
    dark = load_image(_drawing_on_transparent((0, 0, 0)))
    assert (dark[30, 10] == 0).all() and (dark[30:40, 30:60] == 255).all()
    filled = np.zeros((60, 80, 4), np.uint8)
    filled[5:55, 5:75] = (250, 250, 250, 255)  # white rooms over most of the sheet, black walls
    filled[5:55, 40:42] = (0, 0, 0, 255)
    out = load_image(filled)
    assert (out[0, 0] == 255).all() and (out[30, 40] == 0).all() and (out[30, 20] == 250).all()


def test_arrays_and_pil_accepted():
    assert load_image(np.ones((3, 4), bool)).shape == (3, 4, 3)
    assert load_image(np.full((3, 4, 3), 0.5)).max() == 128
    assert load_image(Image.new("L", (5, 2))).shape == (2, 5, 3)


@pytest.mark.parametrize("arr", [np.zeros((2, 3, 5), np.uint8), np.zeros((0, 3), np.uint8),
                                 np.zeros((2, 2, 2, 2), np.uint8), np.zeros((3, 3), np.complex64)])
def test_bad_arrays(arr):
    with pytest.raises(InvalidImageError):
        load_image(arr)


def test_bad_files(tmp_path):
    (tmp_path / "text.png").write_text("hello")
    Image.new("RGB", (64, 64)).save(tmp_path / "ok.png")
    data = (tmp_path / "ok.png").read_bytes()
    (tmp_path / "cut.png").write_bytes(data[: len(data) // 2])
    (tmp_path / "empty.png").write_bytes(b"")
    for name, msg in [("absent.png", "no such"), ("text.png", "not a readable"), ("cut.png", "not a readable"),
                      ("empty.png", "not a readable")]:
        with pytest.raises(InvalidImageError, match=msg):
            load_image(tmp_path / name)


def test_decompression_bomb_refused_before_decoding(tmp_path):
    Image.new("L", (3000, 3000)).save(tmp_path / "big.png")
    with pytest.raises(InvalidImageError, match="above the limit"):
        load_image(tmp_path / "big.png", max_pixels=1_000_000)


def test_save_png_round_trip(tmp_path):
    arr = np.random.default_rng(0).integers(0, 255, (7, 9, 3), dtype=np.uint8)
    save_png(tmp_path / "a.png", arr)
    assert (load_image(tmp_path / "a.png") == arr).all()
    assert [p.name for p in tmp_path.iterdir()] == ["a.png"]


def test_level_paper_whitens_grey_paper_and_keeps_white_plans():
    from floortopo.imageio import level_paper
    from floortopo.synth import generate_plan

    plan = generate_plan("residential", seed=3).image
    assert level_paper(plan) is plan  # white paper: unchanged
    grey = (plan.astype(np.float32) * 0.3).astype(np.uint8)  # the same plan on dark grey paper
    levelled = level_paper(grey)
    assert np.median(levelled) >= 250
    ink = plan.mean(2) < 60
    assert levelled[ink].mean() < 70  # ink stays dark
    assert np.abs(levelled.astype(int) - plan).mean() < 10  # the plan comes back (its off-white paper now white)
    with pytest.raises(InvalidImageError, match=r"\(H, W, 3\) uint8"):
        level_paper(plan[..., 0])


def test_darken_ink_stretches_a_faint_drawing_and_keeps_a_black_one():
    from floortopo.imageio import darken_ink, faint_ink, level_paper
    from floortopo.synth import generate_plan

    plan = level_paper(generate_plan("hospital", seed=0).image)
    assert faint_ink(plan) is None and darken_ink(plan) is plan  # black ink: unchanged
    faint = (255 - (255 - plan.astype(np.float32)) * 0.3).astype(np.uint8)  # drawn in light grey
    ink = plan.mean(2) < 100
    assert faint[ink].mean() > 170 and faint_ink(faint) > 170
    dark = darken_ink(faint)
    assert dark[ink].mean() < 100 and np.median(dark) >= np.median(plan) - 6  # dark ink, the paper near as it was
    with pytest.raises(InvalidImageError, match=r"\(H, W, 3\) uint8"):
        darken_ink(plan[..., 0])


def test_darken_ink_reads_faint_lines_on_room_fills_against_the_fill():
    """A plan of light grey hairlines (190 of 255) on pastel room fills (217-248): the fills are no ink,
    so the darkened plan has dark lines on white, fills gone, where stretching from the paper alone
    darkened the fills with the lines."""
    from floortopo.imageio import darken_ink, faint_ink, flattened, paper_background
    from floortopo.synth import generate_plan

    plan = generate_plan("varied", seed=5000, index=9, family="faint")  # a tuning plan
    walls = plan.mask == 1
    assert plan.image[walls].mean() > 170  # drawn faint
    assert faint_ink(plan.image) > 200
    dark = darken_ink(plan.image).mean(2)
    inside = plan.mask == 0
    inside[:, : plan.image.shape[1] // 10] = False  # the margin: paper, not fill
    assert dark[walls].mean() < 110 and np.median(dark[inside]) >= 250
    with pytest.raises(InvalidImageError, match=r"\(H, W, 3\) uint8"):
        flattened(plan.image[..., 0])
    with pytest.raises(InvalidImageError, match=r"\(H, W\) uint8"):
        paper_background(plan.image)


def blueprint(rgb: np.ndarray) -> np.ndarray:
    """``rgb`` drawn as a blueprint: white strokes on dark blue paper."""
    ink = 1.0 - rgb.mean(axis=2, keepdims=True) / 255.0
    paper = np.array([20.0, 60.0, 140.0])
    return (paper * (1 - ink) + np.array([242.0, 247.0, 255.0]) * ink).clip(0, 255).astype(np.uint8)


def test_a_plan_drawn_light_on_dark_paper_is_read_as_its_negative():
    from floortopo.imageio import light_paper, light_strokes
    from floortopo.synth import generate_plan

    plan = generate_plan("residential", seed=9600, index=1).image
    assert light_strokes(plan) < 0.2 and light_paper(plan) is plan
    assert light_strokes(255 - plan) > 5 and np.array_equal(light_paper(255 - plan), plan)
    assert light_strokes(blueprint(plan)) > 5
    with pytest.raises(InvalidImageError, match="uint8 RGB"):
        light_paper(plan[:, :, 0])


def test_dark_grey_paper_with_black_ink_is_left_as_it_is(data_dir):
    """R3D draws some plans on dark grey paper (its commonest level 87 of 255), with white margins."""
    from floortopo.imageio import light_strokes

    assert light_strokes(load_image(data_dir / "r3d" / "train" / "42761030.jpg")) < 0.5
