"""Networks, losses, weights and ONNX: small inputs and tiny configs keep these fast."""

import numpy as np
import pytest

torch = pytest.importorskip("torch")

from floortopo.errors import ConfigError, UnknownComponentError, WeightsError  # noqa: E402
from floortopo.segment import create_segmenter  # noqa: E402
from floortopo.segment.neural import MODELS, count_parameters, create_model  # noqa: E402
from floortopo.segment.neural import weights as wio  # noqa: E402
from floortopo.segment.neural.losses import recall_loss, recall_weights, supervised_loss  # noqa: E402

TINY = {"cefrn": dict(base=4, depth=3), "unetpp": dict(base=4, depth=3), "unet3p": dict(base=4, cat=4),
        "dfpr": {}, "deeplabv3p": dict(layers=(1, 1, 1, 1)), "unet": dict(base=4, depth=3)}


@pytest.mark.parametrize("name", sorted(MODELS))
def test_forward_shapes(name):
    model = create_model(name, **TINY[name]).eval()
    for h, w in ((32, 48), (64, 64)):
        with torch.inference_mode():
            out = model(torch.rand(2, 3, h, w))
        assert out.shape == (2, 3, h, w)
        assert torch.allclose(out.exp().sum(1), torch.ones(2, h, w), atol=1e-4)  # log-probabilities


def test_parameter_counts_at_paper_configuration():
    from floortopo.segment.neural.cefrn import CEFRN

    assert count_parameters(CEFRN()) / 1e6 == pytest.approx(4.40, rel=0.03)
    # Table II rows with MRB land within 3 %; see benchmarks/results/parameters.md for all rows
    assert count_parameters(CEFRN(tdds=False, mrb=True, pam=False)) / 1e6 == pytest.approx(4.00, rel=0.03)
    assert count_parameters(CEFRN(tdds=True, mrb=True, pam=False)) / 1e6 == pytest.approx(4.25, rel=0.03)


@pytest.mark.parametrize("name, paper", [("unet3p", 26.99), ("deeplabv3p", 45.83), ("dfpr", 28.91)])
def test_baseline_counts_near_the_paper(name, paper):
    assert count_parameters(create_model(name)) / 1e6 == pytest.approx(paper, rel=0.03)


def test_unknown_model():
    with pytest.raises(UnknownComponentError, match="cefrn"):
        create_model("cefrm")


def test_pam_starts_as_identity_and_bounds_tokens():
    from floortopo.segment.neural.blocks import PAM

    pam = PAM(16, max_tokens=64)
    x = torch.rand(1, 16, 40, 40)  # 1600 positions > 64: attended on a pooled 8x8 map
    assert torch.equal(pam(x), x)  # gamma = 0
    pam.gamma.data.fill_(1.0)
    assert pam(x).shape == x.shape and not torch.equal(pam(x), x)


def test_recall_weights_hand_worked():
    target = torch.tensor([[[0, 0, 0, 0], [1, 1, 2, 2]]])
    pred = torch.tensor([[[0, 0, 0, 1], [1, 0, 0, 0]]])
    # class 0: 1 of 4 missed; class 1: 1 of 2 missed; class 2: 2 of 2 missed
    assert recall_weights(pred, target, 3).tolist() == pytest.approx([0.25, 0.5, 1.0])
    logp = torch.log(torch.full((1, 3, 2, 4), 1 / 3))
    # uniform predictions: argmax is class 0, so only classes 1 and 2 are weighted (fully)
    expected = (2 * 1.0 + 2 * 1.0) * np.log(3) / 8
    assert recall_loss(logp, target).item() == pytest.approx(expected, rel=1e-5)


def test_few_steps_overfit_a_tiny_set():
    torch.manual_seed(0)
    model = create_model("cefrn", base=4, depth=3, dropout=0.0)
    x = torch.rand(2, 3, 32, 32)
    y = torch.zeros(2, 32, 32, dtype=torch.long)
    y[:, 8:12, :] = 1
    y[:, 20:24, 10:20] = 2
    x[:, :, 8:12, :] = 0.0
    opt = torch.optim.Adam(model.parameters(), lr=1e-2)
    losses = []
    for _ in range(40):
        loss = supervised_loss(model, model(x), y, kind="ce")
        opt.zero_grad()
        loss.backward()
        opt.step()
        losses.append(loss.item())
    assert losses[-1] < 0.5 * losses[0]


def test_safetensors_round_trip_and_segmenter(tmp_path):
    model = create_model("cefrn", base=4, depth=3).eval()
    wio.save(model, tmp_path, name="cefrn")
    back, config = wio.load(tmp_path)
    x = torch.rand(1, 3, 32, 32)
    with torch.inference_mode():
        assert torch.allclose(model(x), back(x))
    assert config["args"]["base"] == 4
    seg = create_segmenter("cefrn", weights=str(tmp_path), runtime="torch", tile=48, overlap=16)
    out = seg.segment(np.full((70, 90, 3), 255, np.uint8))
    assert out.shape == (70, 90) and out.dtype == np.uint8


def test_onnx_matches_torch(tmp_path):
    pytest.importorskip("onnxruntime")
    model = create_model("cefrn", base=4, depth=3).eval()
    wio.save(model, tmp_path, name="cefrn")
    rgb = np.random.default_rng(0).integers(0, 255, (64, 80, 3), dtype=np.uint8)
    a = create_segmenter("cefrn", weights=str(tmp_path), runtime="torch").predict_probs(rgb)
    b = create_segmenter("cefrn", weights=str(tmp_path), runtime="onnx").predict_probs(rgb)
    np.testing.assert_allclose(a, b, atol=1e-4)


def test_missing_and_corrupt_weights(tmp_path):
    with pytest.raises(WeightsError, match="lacks config.json"):
        wio.load(tmp_path)
    model = create_model("cefrn", base=4, depth=3)
    wio.save(model, tmp_path, name="cefrn")
    (tmp_path / "model.safetensors").write_bytes(b"garbage")
    with pytest.raises(WeightsError, match="cannot read weights"):
        wio.load(tmp_path)
    wio.save(create_model("unetpp", base=4, depth=3), tmp_path / "other", name="unetpp")
    (tmp_path / "other" / "config.json").write_text('{"model": "cefrn", "args": {"base": 4, "depth": 3}}')
    with pytest.raises(WeightsError, match="does not fit"):
        wio.load(tmp_path / "other")
    with pytest.raises(WeightsError, match="no trained weights"):
        create_segmenter("unet3p").segment(np.zeros((20, 20, 3), np.uint8))


def test_train_checkpoints_and_resumes(tmp_path):
    from floortopo.segment.neural.train import train

    args = dict(model_name="cefrn", data="synth:hospital:2", out=tmp_path, recipe="cpu", val_every=2,
                model_args=dict(base=4, depth=2, pam=False), progress=False, log=lambda *_: None)
    train(steps=2, **args)
    assert {"model.safetensors", "config.json", "optimizer.pt", "state.json", "log.csv", "log.png"} <= \
        {p.name for p in tmp_path.iterdir()}
    train(steps=4, resume=True, **args)
    rows = (tmp_path / "log.csv").read_text().strip().splitlines()
    assert [r.split(",")[0] for r in rows[1:]] == ["1", "2", "3", "4"]
    model, config = wio.load(tmp_path)
    assert config["step"] == 4 and config["input_mode"] == "native"


def test_warm_restart_starts_a_new_cosine_cycle_that_a_later_resume_keeps(tmp_path):
    from floortopo.segment.neural.train import train

    args = dict(model_name="cefrn", data="synth:hospital:2", out=tmp_path, recipe="cpu", val_every=1,
                model_args=dict(base=4, depth=2, pam=False), progress=False, log=lambda *_: None)
    train(steps=2, **args)
    train(steps=6, resume=True, restart=True, lr=4e-4, max_minutes=0, **args)  # stops after one step
    train(steps=6, resume=True, **args)
    lrs = [float(r.split(",")[2]) for r in (tmp_path / "log.csv").read_text().strip().splitlines()[1:]]
    assert lrs[2] == pytest.approx(4e-4)  # the new cycle begins at its peak at step 3 ...
    # ... and the resumed run follows it down: cosine from 4e-4 to 1e-5 over steps 3-6
    expected = [1e-5 + 0.5 * (4e-4 - 1e-5) * (1 + np.cos(np.pi * t / 4)) for t in range(4)]
    assert lrs[2:] == pytest.approx(expected, rel=1e-2)
    with pytest.raises(ConfigError, match="more than the checkpoint's 6, got 6"):
        train(steps=6, resume=True, **args)
    with pytest.raises(ConfigError, match="pass resume"):
        train(steps=8, restart=True, **args)


@pytest.mark.parametrize("capability, asked, trained", [("AVX2", None, "fp32"), ("AVX2", "bf16", "bf16"),
                                                       ("AVX512", None, "bf16")])
def test_the_cpu_recipe_trains_in_bf16_only_where_the_cpu_has_avx512(tmp_path, monkeypatch, capability, asked,
                                                                     trained):
    """bf16 autocast is ten times slower than fp32 on an AVX2 CPU: a recipe's bf16 falls back to fp32
    there and says so, unless asked for; the weights record what was used."""
    import torch

    from floortopo.segment.neural.train import train

    monkeypatch.setattr(torch.backends.cpu, "get_cpu_capability", lambda: capability)
    said = []
    train(model_name="unet", data="synth:hospital:2", out=tmp_path, recipe="cpu", steps=1, precision=asked,
          model_args=dict(base=4, depth=2), progress=False, log=said.append)
    assert wio.read_config(tmp_path)["recipe_args"]["precision"] == trained
    assert any("training in fp32" in m for m in said) == (asked is None and trained == "fp32")


def test_a_warm_start_takes_other_weights_and_goes_on_from_their_step(tmp_path):
    """init_from: the weights of another folder (as the shipped ones), a new cosine cycle from their
    step, their log carried on; a folder of another model or beside resume is refused up front."""
    from floortopo.segment.neural.train import train

    args = dict(model_name="unet", data="synth:hospital:2", recipe="cpu", val_every=1,
                model_args=dict(base=4, depth=2), progress=False, log=lambda *_: None)
    first = train(steps=2, out=tmp_path / "first", **args)
    warm = train(steps=5, out=tmp_path / "warm", init_from=first, lr=4e-4, **args)
    rows = [r.split(",") for r in (warm / "log.csv").read_text().strip().splitlines()[1:]]
    assert [r[0] for r in rows] == ["1", "2", "3", "4", "5"]
    assert float(rows[2][2]) == pytest.approx(4e-4)  # the new cycle's peak at step 3
    assert wio.read_config(warm)["step"] == 5
    start, _ = wio.load(first)
    model, _ = wio.load(warm)
    assert any(not np.allclose(a.detach(), b.detach()) for a, b in zip(start.parameters(), model.parameters()))
    (first / "log.csv").unlink()  # weights with no log: out's log starts afresh, whatever out held
    (tmp_path / "again").mkdir()
    (tmp_path / "again" / "log.csv").write_text("step,loss\n9,0.5\n")  # another run's
    again = train(steps=4, out=tmp_path / "again", init_from=first, **args)
    assert [r.split(",")[0] for r in (again / "log.csv").read_text().strip().splitlines()[1:]] == ["3", "4"]
    with pytest.raises(ConfigError, match="holds 'unet'"):
        train(steps=5, out=tmp_path / "x", init_from=first, **{**args, "model_name": "cefrn"})
    with pytest.raises(ConfigError, match="pass one of them"):
        train(steps=5, out=tmp_path / "x", init_from=first, resume=True, **args)
    assert not (tmp_path / "x").exists()


def test_segment_many_equals_one_by_one(tmp_path):
    wio.save(create_model("cefrn", base=4, depth=3).eval(), tmp_path, name="cefrn")
    seg = create_segmenter("cefrn", weights=str(tmp_path), runtime="torch", tile=48, overlap=16)
    rng = np.random.default_rng(1)
    plans = [rng.integers(0, 255, shape, dtype=np.uint8) for shape in ((70, 90, 3), (40, 33, 3), (96, 50, 3))]
    many = seg.segment_many(plans, batch=3)
    for plan, out in zip(plans, many):
        np.testing.assert_array_equal(out, seg.segment(plan))
    with pytest.raises(ConfigError, match="batch"):
        seg.segment_many(plans, batch=0)


def test_flips_average_the_mirrored_plans_predictions(tmp_path):
    wio.save(create_model("cefrn", base=4, depth=3).eval(), tmp_path, name="cefrn")
    plan = np.random.default_rng(2).integers(0, 255, (48, 64, 3), dtype=np.uint8)  # one unpadded tile
    plain = create_segmenter("cefrn", weights=str(tmp_path), runtime="torch")
    mirrored = [(lambda a: a), (lambda a: a[:, ::-1]), (lambda a: a[::-1]), (lambda a: a[::-1, ::-1])]
    expected = np.mean([f(plain.predict_probs(np.ascontiguousarray(f(plan))).transpose(1, 2, 0))
                        for f in mirrored], axis=0).transpose(2, 0, 1)
    four = create_segmenter("cefrn", weights=str(tmp_path), runtime="torch", flips=4)
    np.testing.assert_allclose(four.predict_probs(plan), expected, atol=1e-5)
    assert not np.allclose(plain.predict_probs(plan), expected, atol=1e-3)  # the flips do change the answer
    with pytest.raises(ConfigError, match="'flips'.*Got 3"):
        create_segmenter("cefrn", weights=str(tmp_path), flips=3).segment(plan)


def test_flips_default_to_the_weights_own(tmp_path):
    """Weights whose config.json names ``flips`` run that many mirrored copies unless told otherwise,
    and ``map_flips`` as many for maps; a value there that is not a choice is a weights error."""
    model = create_model("cefrn", base=4, depth=3).eval()
    plan = np.random.default_rng(3).integers(0, 255, (48, 64, 3), dtype=np.uint8)
    wio.save(model, tmp_path / "two", name="cefrn", extra={"flips": 2})
    default = create_segmenter("cefrn", weights=str(tmp_path / "two"), runtime="torch")
    explicit = create_segmenter("cefrn", weights=str(tmp_path / "two"), runtime="torch", flips=2)
    np.testing.assert_allclose(default.predict_probs(plan), explicit.predict_probs(plan), atol=1e-6)
    one = create_segmenter("cefrn", weights=str(tmp_path / "two"), runtime="torch", flips=1)
    assert not np.allclose(default.predict_probs(plan), one.predict_probs(plan), atol=1e-3)
    wio.save(model, tmp_path / "maps-plain", name="cefrn", extra={"flips": 2, "map_flips": 1})
    maps_plain = create_segmenter("cefrn", weights=str(tmp_path / "maps-plain"), runtime="torch")
    np.testing.assert_array_equal(maps_plain.map_classes(plan), one.map_classes(plan))  # maps: map_flips
    np.testing.assert_array_equal(maps_plain.segment(plan), explicit.segment(plan))  # pixels: flips
    wio.save(model, tmp_path / "bad", name="cefrn", extra={"flips": 3})
    with pytest.raises(WeightsError, match="'flips' as 3"):
        create_segmenter("cefrn", weights=str(tmp_path / "bad"), runtime="torch").segment(plan)


def test_door_focused_crops_hold_a_door():
    from floortopo.segment.neural.train import _crop_corner

    mask = np.zeros((300, 400), np.uint8)
    mask[250:254, 370:380] = 2
    rng = np.random.default_rng(0)
    for _ in range(50):
        y, x = _crop_corner(rng, mask, 64, door_focus=1.0)
        assert (mask[y:y + 64, x:x + 64] == 2).any()
        assert 0 <= y <= 300 - 64 and 0 <= x <= 400 - 64


def test_scaled_crops_keep_classes_and_size():
    from dataclasses import replace

    from floortopo.segment.neural.train import RECIPES, _sample

    rng = np.random.default_rng(0)
    image = np.full((120, 90, 3), 255, np.uint8)
    mask = np.zeros((120, 90), np.uint8)
    mask[:, 40:46] = 1
    mask[50:60, 40:46] = 2
    image[mask > 0] = 0
    rec = replace(RECIPES["cpu"], crop=64, scale=(0.5, 2.0), door_focus=0.0)
    widths = set()
    for _ in range(20):
        img, m, _ = _sample(rng, image, mask, None, rec)
        assert img.shape == (64, 64, 3) and m.shape == (64, 64) and set(np.unique(m)) <= {0, 1, 2}
        assert ((img.mean(2) < 128) == (m > 0)).mean() > 0.95  # the image and its truth stay aligned
        widths.add(int((m > 0).sum(axis=1).max()))
    assert len(widths) > 3  # the wall's width varies with the scale


def test_resize512_share_cuts_crops_from_the_whole_plan_at_512():
    from dataclasses import replace

    from floortopo.segment.neural.train import RECIPES, _sample

    image = np.full((1024, 1024, 3), 255, np.uint8)
    mask = np.zeros((1024, 1024), np.uint8)
    mask[:, 500:516] = 1  # a 16-px wall: 8 px once the plan is 512x512
    image[mask > 0] = 0
    widths = {}
    for share in (0.0, 0.5, 1.0):
        rng = np.random.default_rng(0)
        rec = replace(RECIPES["cpu"], crop=256, scale=(1.0, 1.0), door_focus=0.0, resize512_share=share)
        crops = [_sample(rng, image, mask, None, rec)[1] for _ in range(40)]
        # the wall's thickness, whichever way the crop was turned (crops at the wall's edge hold less)
        widths[share] = {int(min((m > 0).sum(0).max(), (m > 0).sum(1).max())) for m in crops if m.any()}
    assert max(widths[0.0]) == 16 and max(widths[1.0]) == 8 and {8, 16} <= widths[0.5]


def test_recall_plus_ce_punishes_door_spill_that_recall_alone_ignores():
    import torch

    from floortopo.segment.neural.losses import LOSSES

    target = torch.zeros(1, 8, 8, dtype=torch.long)
    target[0, :, 3] = 2  # a door column
    logits = torch.full((1, 3, 8, 8), -4.0)
    logits[0, 2] = 4.0  # everything called door: the door is fully recalled, the background is not
    logits[0, 0, :, :2] = 4.0  # two background columns found
    logp = torch.log_softmax(logits, 1)
    recall, both = LOSSES["recall"](logp, target), LOSSES["recall+ce"](logp, target)
    assert both > recall + LOSSES["ce"](logp, target) - 1e-6


def test_skeleton_recall_costs_a_break_across_a_wall_more_than_the_same_pixels_off_its_edge():
    import torch

    from floortopo.segment.neural.losses import LOSSES, skeleton_recall

    target = torch.zeros(1, 40, 60, dtype=torch.long)
    target[0, 18:22, 5:55] = 1  # a wall 4 px thick, 50 long
    right = torch.nn.functional.one_hot(target, 3).permute(0, 3, 1, 2).float()

    def scored(wrong):  # the wall's pixels in ``wrong`` called background
        probs = right.clone()
        probs[0, 1][wrong], probs[0, 0][wrong] = 0.0, 1.0
        return torch.log(probs.clamp(1e-6, 1.0))

    broken = torch.zeros(40, 60, dtype=torch.bool)
    broken[18:22, 28:30] = True  # 8 px: a 2-px break right across the wall
    shaved = torch.zeros(40, 60, dtype=torch.bool)
    shaved[21, 10:18] = True  # the same 8 px off the wall's edge: the rooms stay apart
    assert skeleton_recall(scored(shaved), target).item() == pytest.approx(0.0, abs=1e-4)
    assert skeleton_recall(scored(broken), target).item() > 0.03
    assert LOSSES["ce"](scored(broken), target).item() == pytest.approx(LOSSES["ce"](scored(shaved), target).item())
    assert LOSSES["recall+ce+skeleton"](scored(broken), target) > LOSSES["recall+ce+skeleton"](scored(shaved), target)


def test_train_rejects_an_unknown_loss(tmp_path):
    from floortopo.segment.neural.train import train

    with pytest.raises(ConfigError, match="loss must be one of"):
        train(model_name="unet", data="synth:hospital:1", out=tmp_path, loss="dice", progress=False)


def test_calibrated_bias_undoes_a_door_prior(tmp_path, monkeypatch):
    import json

    from floortopo.segment.neural import train as tr
    from floortopo.segment.neural.segmenter import NeuralSegmenter

    rng = np.random.default_rng(0)
    masks = [rng.integers(0, 3, (20, 30)).astype(np.uint8) for _ in range(3)]
    images = [np.full((20, 30, 3), 255, np.uint8) for _ in masks]

    def door_loving(self, rgbs, batch, flips):  # right class + 3, but door + 4 everywhere: all argmaxes say door
        logits = [3.0 * np.eye(3)[m].transpose(2, 0, 1) + np.array([0, 0, 4.0])[:, None, None] for m in masks]
        return [np.exp(z) / np.exp(z).sum(0) for z in logits]

    monkeypatch.setattr(tr, "validation_slice", lambda data: (images, masks))
    monkeypatch.setattr(NeuralSegmenter, "_predict_all", door_loving)
    wio.save(create_model("cefrn", base=4, depth=3).eval(), tmp_path, name="cefrn")
    seg = create_segmenter("cefrn", weights=str(tmp_path))
    assert (seg.segment(images[0]) == 2).all()
    bias = tr.calibrate_bias(tmp_path, "r3d:unused")
    assert bias[2] < -1 and json.loads((tmp_path / "config.json").read_text())["class_bias"] == bias
    np.testing.assert_array_equal(create_segmenter("cefrn", weights=str(tmp_path)).segment(images[0]), masks[0])


def test_train_rejects_unknown_precision_and_a_share_outside_0_1(tmp_path):
    from floortopo.segment.neural.train import train

    with pytest.raises(ConfigError, match="precision must be fp32 or bf16"):
        train(model_name="cefrn", data="synth:hospital:1", out=tmp_path, precision="fp16", progress=False)
    with pytest.raises(ConfigError, match=r"resize512_share must be in \[0, 1\], got 1.5"):
        train(model_name="cefrn", data="synth:hospital:1", out=tmp_path, resize512_share=1.5, progress=False)


@pytest.mark.parametrize("name", ["cefrn", "unetpp"])
def test_shipped_weights_are_listed_and_load_offline(name):
    from floortopo.segment import list_segmenters

    listed = {s["name"]: s for s in list_segmenters()}
    assert listed[name]["weights"], f"no {name} weights under floortopo/weights/"
    model, config = wio.load(listed[name]["weights"])
    assert config["model"] == name and config["recipe"] and config["step"] > 0  # says how it was made
    out = create_segmenter(name, runtime="torch").segment(np.full((40, 50, 3), 255, np.uint8))
    assert out.shape == (40, 50) and (out == 0).all()  # blank paper is background


def test_shipped_cefrn_finds_r3d_walls(data_dir):
    from floortopo.classes import to_paper_classes
    from floortopo.datasets import R3D
    from floortopo.metrics import confusion, scores

    sample = R3D(data_dir / "r3d", split="test")[0]
    pred = to_paper_classes(create_segmenter("cefrn").segment(sample.image))
    assert scores(confusion(pred, sample.paper_mask))["iou"][1] > 0.7
    grey = (sample.image * 0.35).astype(np.uint8)  # the same plan on dark grey paper, as some R3D plans are
    pred = to_paper_classes(create_segmenter("cefrn").segment(grey))
    assert scores(confusion(pred, sample.paper_mask))["iou"][1] > 0.7


def test_training_data_sources_keep_their_own_validation_and_weights():
    from floortopo.segment.neural.train import load_training_data

    data = load_training_data("synth:varied-hairline+faint:4@3,synth:hospital:2")
    (name_a, w_a, train_a, val_a), (name_b, w_b, train_b, val_b) = data.sources
    assert (w_a, w_b) == (3.0, 1.0) and len(train_a) == 3 and len(val_a) == 1 and len(val_b) == 1
    assert set(train_a + val_a).isdisjoint(train_b + val_b)
    rng = np.random.default_rng(0)
    picks = data.pick(rng, 400)
    assert set(picks) <= set(train_a + train_b)  # never a validation plan
    share_a = np.isin(picks, train_a).mean()
    assert 0.65 < share_a < 0.85  # weight 3 of 4
    for mask in data.masks:
        assert set(np.unique(mask)) <= {0, 1, 2}  # the paper's classes: windows are openings


def test_training_data_rejects_bad_specs():
    from floortopo.segment.neural.train import load_training_data

    with pytest.raises(ConfigError, match="weight"):
        load_training_data("synth:hospital:2@heavy")
    with pytest.raises(ConfigError, match="STYLE"):
        load_training_data("synth:hospital-hairline:2")
    with pytest.raises(ConfigError, match="r3d:PATH"):
        load_training_data("pictures:here")


def test_segmenter_works_at_its_max_side_and_answers_at_full_size(tmp_path):
    """A network trained at a working resolution sees large plans brought down to it; the class map
    comes back at the plan's own size."""
    model = create_model("unet", base=4, depth=3).eval()
    wio.save(model, tmp_path, name="unet", extra={"max_side": 64})
    seg = create_segmenter("unet", weights=str(tmp_path), runtime="torch")
    seen = []
    real = seg._predict_all
    seg._predict_all = lambda rgbs, batch, flips: seen.extend(r.shape for r in rgbs) or real(rgbs, batch, flips=flips)
    out = seg.segment(np.full((100, 200, 3), 255, np.uint8))
    assert out.shape == (100, 200) and seen == [(32, 64, 3)]


def test_segmenter_brings_small_plans_up_to_its_map_min_side(tmp_path):
    """For maps, a plan smaller than the network's working resolution (most of R3D is 600 px a side) is
    brought up to ``map_min_side`` before the network; the class map comes back at the plan's own size.
    Pixels (``segment``) are read at the plan's own size."""
    model = create_model("unet", base=4, depth=3).eval()
    wio.save(model, tmp_path, name="unet", extra={"map_min_side": 128, "max_side": 512})
    seg = create_segmenter("unet", weights=str(tmp_path), runtime="torch")
    seen = []
    real = seg._predict_all
    seg._predict_all = lambda rgbs, batch, flips: seen.extend(r.shape for r in rgbs) or real(rgbs, batch, flips=flips)
    small = seg.map_classes(np.full((50, 100, 3), 255, np.uint8))
    large = seg.map_classes(np.full((150, 300, 3), 255, np.uint8))
    pixels = seg.segment(np.full((50, 100, 3), 255, np.uint8))
    assert small.shape == pixels.shape == (50, 100) and large.shape == (150, 300)
    assert seen == [(64, 128, 3), (150, 300, 3), (50, 100, 3)]


def test_map_max_side_brings_large_plans_down_for_maps_only(tmp_path):
    """``map_max_side`` brings a plan larger than it down for maps, not for pixels; plans within it are
    read as without it, and the map key says so (auto makes such a map once)."""
    model = create_model("unet", base=4, depth=3).eval()
    wio.save(model, tmp_path, name="unet", extra={"max_side": 512})
    plain = create_segmenter("unet", weights=str(tmp_path), runtime="torch")
    coarse = create_segmenter("unet", weights=str(tmp_path), runtime="torch", map_max_side=128)
    seen = []
    real = coarse._predict_all
    coarse._predict_all = lambda rgbs, batch, flips: seen.extend(r.shape for r in rgbs) or real(rgbs, batch, flips=flips)
    large, small = np.full((150, 300, 3), 255, np.uint8), np.full((50, 100, 3), 255, np.uint8)
    assert coarse.map_classes(large).shape == (150, 300) and coarse.segment(large).shape == (150, 300)
    assert seen == [(64, 128, 3), (150, 300, 3)]
    assert coarse.map_key(small) == plain.map_key(small) and coarse.map_key(large) != plain.map_key(large)
    with pytest.raises(ConfigError, match="map_max_side"):
        create_segmenter("unet", weights=str(tmp_path), map_max_side=0).map_classes(small)


def test_map_darken_ink_reads_a_faint_plan_darkened_for_maps_only(tmp_path):
    """``map_darken_ink``: a plan drawn in light grey reaches the network with its ink dark for maps
    (not for pixels), and its map key differs from plain unet's; a black-ink plan's is the same (auto
    makes its map once). ``map_bolder`` makes the darkened plan's strokes bolder, and only that one's."""
    from floortopo.imageio import level_paper
    from floortopo.synth import generate_plan

    model = create_model("unet", base=4, depth=3).eval()
    wio.save(model, tmp_path, name="unet", extra={"max_side": 2048})
    plain = create_segmenter("unet", weights=str(tmp_path), runtime="torch")
    darkening = create_segmenter("unet", weights=str(tmp_path), runtime="torch", map_darken_ink=True)
    seen = []
    real = darkening._predict_all
    darkening._predict_all = lambda rgbs, batch, flips: (seen.extend(float(r.min()) for r in rgbs)
                                                         or real(rgbs, batch, flips=flips))
    black = level_paper(generate_plan("residential", seed=3).image)
    faint = (255 - (255 - black.astype(np.float32)) * 0.3).astype(np.uint8)
    darkening.map_classes(faint), darkening.segment(faint)
    assert seen[0] < 60 < 150 < seen[1]  # the map's input darkened, the pixels' as drawn
    assert darkening.map_key(black) == plain.map_key(black) and darkening.map_key(faint) != plain.map_key(faint)
    with pytest.raises(ConfigError, match="map_darken_ink"):
        create_segmenter("unet", weights=str(tmp_path), map_darken_ink="yes").map_classes(black)
    # map_bolder: the darkened plan's strokes a pixel wider each side; a plan not darkened is left alone
    bolder = create_segmenter("unet", weights=str(tmp_path), runtime="torch", map_darken_ink=True, map_bolder=True)
    dark_share = [float((img.mean(2) < 128).mean()) for img in (darkening._darkened(faint), bolder._darkened(faint))]
    assert dark_share[1] > 1.5 * dark_share[0]
    assert np.array_equal(bolder._darkened(black), darkening._darkened(black))
    assert bolder.map_key(black) == plain.map_key(black) and bolder.map_key(faint) != darkening.map_key(faint)
    with pytest.raises(ConfigError, match="map_bolder"):
        create_segmenter("unet", weights=str(tmp_path), map_bolder=1).map_classes(black)


def test_segmenters_of_the_same_weights_share_one_loaded_network(tmp_path):
    """A segmenter told to share another's network (auto's candidates) runs on that one's model and
    makes the maps it would make on its own; other weights are not shared."""
    model = create_model("unet", base=4, depth=3).eval()
    wio.save(model, tmp_path / "a", name="unet", extra={"max_side": 512})
    wio.save(create_model("unet", base=4, depth=3).eval(), tmp_path / "b", name="unet", extra={"max_side": 512})
    first = create_segmenter("unet", weights=str(tmp_path / "a"), runtime="torch")
    alone = create_segmenter("unet", weights=str(tmp_path / "a"), runtime="torch", map_max_side=64)
    coarse = create_segmenter("unet", weights=str(tmp_path / "a"), runtime="torch", map_max_side=64)
    other = create_segmenter("unet", weights=str(tmp_path / "b"), runtime="torch")
    assert coarse.share_network(first) and not other.share_network(first)
    assert coarse._load()[0] is first._load()[0] and other._load()[0] is not first._load()[0]
    from floortopo.synth import generate_plan

    plan = generate_plan("hospital", seed=3, index=0).image[:200, :300]
    assert np.array_equal(coarse.map_classes(plan), alone.map_classes(plan))


def test_turned_crops_keep_the_mask_on_the_drawing():
    """A crop turned by a random angle turns its truth with it: wall pixels stay on dark ink."""
    from dataclasses import replace

    from floortopo.classes import to_paper_classes
    from floortopo.segment.neural.train import RECIPES, _sample
    from floortopo.synth import generate_plan

    plan = generate_plan("hospital", seed=11, index=0)
    rec = replace(RECIPES["cpu"], rotate_share=1.0, scale=(1.0, 1.0))
    rng = np.random.default_rng(3)
    for _ in range(6):
        image, mask, _ = _sample(rng, plan.image, to_paper_classes(plan.mask), None, rec)
        assert image.shape == (256, 256, 3) and mask.shape == (256, 256)
        lum = image.mean(axis=2)
        if (mask == 1).sum() > 200:
            assert lum[mask == 1].mean() < lum[mask == 0].mean() - 60


def test_maps_are_built_on_the_map_bias_decision(tmp_path, monkeypatch):
    """``segment`` decides with ``class_bias``, ``map_classes`` with ``map_bias``."""
    from floortopo.segment.neural.segmenter import log_probs

    wio.save(create_model("cefrn", base=4, depth=3).eval(), tmp_path, name="cefrn",
             extra={"class_bias": [0.0, 0.0, 0.0], "map_bias": [0.0, 3.0, 0.0]})
    seg = create_segmenter("cefrn", weights=str(tmp_path), runtime="torch")
    plan = np.random.default_rng(3).integers(0, 255, (48, 64, 3), dtype=np.uint8)
    probs = np.zeros((3, 48, 64), np.float32)
    probs[:, :, :32] = np.array([0.5, 0.3, 0.2])[:, None, None]  # background; wall with the bias
    probs[:, :, 32:] = np.array([0.08, 0.02, 0.9])[:, None, None]  # door either way
    monkeypatch.setattr(type(seg), "_predict_all", lambda self, rgbs, batch, flips: [probs])
    wall_favoured = (log_probs(probs) + np.array([0, 3.0, 0], np.float32)[:, None, None]).argmax(0)
    np.testing.assert_array_equal(seg.map_classes(plan), wall_favoured)
    assert (wall_favoured[:, :32] == 1).all() and (wall_favoured[:, 32:] == 2).all()
    np.testing.assert_array_equal(seg.segment(plan), probs.argmax(0))


def test_class_argmax_is_numpys_argmax_in_one_byte_a_pixel():
    """Ties go to the first class, as numpy's; the answer is uint8 (a 65 MP sheet's int64 argmax is 0.5 GB)."""
    from floortopo.segment.neural.segmenter import _class_argmax

    scores = np.random.default_rng(3).random((3, 60, 40)).astype(np.float32)
    scores[1, :10] = scores[0, :10]  # wall ties background
    scores[2, 5:15] = scores[1, 5:15]  # door ties wall
    got = _class_argmax(scores)
    assert got.dtype == np.uint8 and np.array_equal(got, scores.argmax(0))
