import numpy as np
import pytest
from PIL import Image, ImageDraw, ImageFont

from floortopo.errors import MissingDependencyError, UnknownComponentError
from floortopo.ocr import TextBox, create_ocr, ocr_names
from floortopo.ocr.base import OcrBackend
from floortopo.ocr.tesseract import parse_tsv
from floortopo.synth.render import FONT_DIR


def rendered(text, size=(420, 120), at=(20, 40)):
    img = Image.new("RGB", size, "white")
    ImageDraw.Draw(img).text(at, text, fill="black", font=ImageFont.truetype(str(FONT_DIR / "DejaVuSans.ttf"), 26))
    return np.asarray(img)


def test_registry():
    assert {"rapidocr", "tesseract", "none"} <= set(ocr_names())
    with pytest.raises(UnknownComponentError, match="did you mean 'rapidocr'"):
        create_ocr("rapidoc")
    assert create_ocr("none").read(rendered("Radiology")) == []


def test_rapidocr_reads_offline():
    boxes = create_ocr("rapidocr").read(rendered("Radiology 2504A"))
    assert [b.text for b in boxes] == ["Radiology 2504A"]
    x, y = boxes[0].centre
    assert 60 < x < 260 and 40 < y < 80


class Recorder(OcrBackend):
    """Finds one word at the middle of every tile it is shown."""

    def __init__(self, **kw):
        super().__init__(**kw)
        self.tiles = []

    def _read(self, rgb):
        self.tiles.append(rgb.shape)
        h, w = rgb.shape[:2]
        return [TextBox("word", ((w / 2 - 5, h / 2 - 5), (w / 2 + 5, h / 2 - 5), (w / 2 + 5, h / 2 + 5),
                                 (w / 2 - 5, h / 2 + 5)), 0.9)]


def test_large_plans_are_read_in_tiles_with_offsets():
    r = Recorder(tile=100, overlap=20)
    boxes = r.read(np.full((150, 250, 3), 255, np.uint8))
    assert len(r.tiles) == 6 and all(max(t[:2]) <= 100 for t in r.tiles)
    assert len(set(r.tiles)) == 1  # one size, spread evenly: no thin leftover strip for the detector to stretch
    th, tw = r.tiles[0][:2]
    centres = sorted(b.centre for b in boxes)
    assert centres[0] == (tw / 2, th / 2) and max(c[0] for c in centres) == 250 - tw / 2


def test_duplicates_from_overlapping_tiles_are_dropped():
    from floortopo.ocr.base import _drop_duplicates

    a = TextBox("Ward 3", ((100, 100), (160, 100), (160, 114), (100, 114)), 0.95)
    b = TextBox("Ward", ((101, 100), (140, 100), (140, 114), (101, 114)), 0.80)  # the same, cut by a tile edge
    c = TextBox("Lift", ((300, 100), (330, 100), (330, 114), (300, 114)), 0.90)
    assert _drop_duplicates([b, a, c]) == [a, c]


class WordReader(OcrBackend):
    """Reads the black bar on a tile as "SEJOUR" where the tile shows all of it, else as the
    letters it shows of it, each read surer than the whole word (as RapidOCR reads "UR")."""

    def _read(self, rgb):
        ys, xs = np.nonzero(rgb[:, :, 0] < 128)
        if not len(xs):
            return []
        x0, x1, y0, y1 = xs.min(), xs.max() + 1, ys.min(), ys.max() + 1
        whole = 0 < x0 and x1 < rgb.shape[1]
        shown = "SEJOUR" if whole else ("SEJOUR"[-max(1, round(6 * (x1 - x0) / 120)):] if x0 == 0 else
                                        "SEJOUR"[:max(1, round(6 * (x1 - x0) / 120))])
        return [TextBox(shown, ((x0, y0), (x1, y0), (x1, y1), (x0, y1)), 0.9 if whole else 0.99)]


def test_a_word_a_tile_edge_cuts_yields_to_the_whole_word_from_the_next_tile():
    """Tiles 0-130 and 110-240 (overlap 20): the word (118-232) is whole only in the second; the
    first cuts it at 130 ("S"). Text also whole in both tiles is kept once."""
    plan = np.full((60, 240, 3), 255, np.uint8)
    plan[20:40, 118:232] = 0
    reader = WordReader(tile=130, overlap=20)
    assert [b.text for b in reader.read(plan)] == ["SEJOUR"]
    from floortopo.ocr.base import _at_edge

    assert _at_edge((0, 5, 30, 25), 130, 60, (True, False, False, False))  # at an inner left edge
    assert not _at_edge((0, 5, 30, 25), 130, 60, (False, False, True, False))  # at the plan's own edge


def test_tesseract_missing_binary_says_how_to_install():
    with pytest.raises(MissingDependencyError, match="apt-get install tesseract-ocr"):
        create_ocr("tesseract", binary="no-such-tesseract-binary").read(rendered("x"))


def test_tesseract_tsv_lines():
    tsv = ("level\tpage_num\tblock_num\tpar_num\tline_num\tword_num\tleft\ttop\twidth\theight\tconf\ttext\n"
           "5\t1\t1\t1\t1\t1\t10\t20\t30\t10\t96\tNurse\n5\t1\t1\t1\t1\t2\t45\t20\t40\t10\t90\tStation\n"
           "5\t1\t2\t1\t1\t1\t10\t60\t30\t10\t-1\t \n")
    (b,) = parse_tsv(tsv)
    assert b.text == "Nurse Station" and b.bounds == (10, 20, 85, 30) and b.score == pytest.approx(0.93)


def test_regions_are_read_on_one_sheet_no_side_of_which_the_detector_would_stretch():
    """Re-read regions go on one sheet whose sides are both min_sheet or more (RapidOCR's detector
    scales a shorter side up, and a long thin sheet costs several times a square one)."""
    r = Recorder()  # the default tile (1600) holds a sheet in one piece
    r.read_regions(np.full((400, 600, 3), 255, np.uint8), [(10, 10, 110, 60), (200, 100, 260, 140)])
    assert len(r.tiles) == 1 and min(r.tiles[0][:2]) >= r.min_sheet
    assert r.read_regions(np.full((400, 600, 3), 255, np.uint8), [(0, 0, 4, 4)]) == []  # too small to read
