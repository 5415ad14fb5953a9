"""The sfrida Python module (docs/python.md) and the plug-in options of the
CLI, run under Debian's python3-pytest from ctest (python_module_test).

Environment (set by ctest): PYTHONPATH (the module), SFRIDA_EXE (the
program), SFRIDA_SOURCE_DIR, SFRIDA_TORCH_MODELS (the tiny TorchScript models
tests/planner/torch_guidance/make_models.py scripted at build time; empty
when built without libtorch).
"""
import json
import os
import pathlib
import subprocess

import numpy as np
import pytest

import sfrida

SRC = pathlib.Path(os.environ["SFRIDA_SOURCE_DIR"])
EXE = os.environ["SFRIDA_EXE"]
MODELS = os.environ.get("SFRIDA_TORCH_MODELS", "")
TARGET = str(SRC / "assets" / "targets" / "sunset.png")
SMALL = dict(strokes=24, iters=6, width=64, seed=3, threads=2)
needs_torch = pytest.mark.skipif(not sfrida.with_torch, reason="built without libtorch (-DSFRIDA_WITH_TORCH=OFF)")


def cli(*args):
    return subprocess.run([EXE, *map(str, args)], capture_output=True, text=True)


def test_plan_is_the_cli_plan_byte_for_byte(tmp_path):
    r = cli("plan", "--target", TARGET, "--strokes", 24, "--iters", 6, "--width", 64, "--seed", 3,
            "--threads", 2, "--out", tmp_path / "cli", "--quiet")
    assert r.returncode == 0, r.stderr
    out = sfrida.plan(target=TARGET, **SMALL)
    out["plan"].save(str(tmp_path / "py.json"))
    assert (tmp_path / "py.json").read_bytes() == (tmp_path / "cli" / "plan.json").read_bytes()
    assert len(out["plan"]) == 24
    assert out["loss"][-1] < out["loss"][0]


def test_plan_load_save_round_trip(tmp_path):
    p = sfrida.plan(target=TARGET, **SMALL)["plan"]
    p.save(str(tmp_path / "a.json"))
    q = sfrida.Plan.load(str(tmp_path / "a.json"))
    assert q == p
    assert sfrida.Plan.from_json(p.to_json()) == p
    s = q.strokes[0]
    assert set(s) >= {"x", "y", "angle", "length", "bend", "z", "color"}


def test_render_matches_the_cli_render(tmp_path):
    p = sfrida.plan(target=TARGET, **SMALL)["plan"]
    p.save(str(tmp_path / "plan.json"))
    img = sfrida.render(p, width=96)
    assert img.dtype == np.float32 and img.ndim == 3 and img.shape[1] == 96 and img.shape[2] == 3
    assert 0.0 <= img.min() and img.max() <= 1.0
    assert img.min() < 0.9  # strokes were painted over the white canvas
    r = cli("render", "--plan", tmp_path / "plan.json", "--out", tmp_path / "r.png", "--width", 96)
    assert r.returncode == 0, r.stderr
    # The PNG is the same image rounded to 8 bits.
    png = sfrida.read_image(str(tmp_path / "r.png"))
    assert png.shape == img.shape
    assert np.array_equal(np.round(png * 255.0), np.round(img.astype(np.float64) * 255.0))
    sfrida.write_png(str(tmp_path / "again.png"), img)
    assert (tmp_path / "again.png").read_bytes() == (tmp_path / "r.png").read_bytes()


def test_arrays_in_and_out():
    rng = np.random.default_rng(4)
    u8 = rng.integers(0, 256, size=(40, 50, 3), dtype=np.uint8)
    a = sfrida.encode_image(u8)
    b = sfrida.encode_image(u8.astype(np.float64) / 255.0)
    c = sfrida.encode_image((u8.astype(np.float32) / 255.0))
    assert a == b
    assert np.allclose(a, c, atol=1e-6)
    emo = sfrida.encode_emotion(u8)
    assert len(emo) == 9 and abs(sum(emo.values()) - 1.0) < 1e-9
    # A rendered painting (float32) as the target of a new plan.
    painted = sfrida.render(sfrida.plan(target=TARGET, **SMALL)["plan"], width=64)
    out = sfrida.plan(target=painted, **SMALL)
    assert out["planned"].shape == painted.shape


def test_plan_from_a_uint8_array_equals_plan_from_its_png(tmp_path):
    # An 8-bit array goes through the same PNG reader: the strokes are the same.
    painted = sfrida.render(sfrida.plan(target=TARGET, **SMALL)["plan"], width=64)
    u8 = np.round(painted * 255.0).astype(np.uint8)
    a = sfrida.plan(target=u8, **SMALL)
    b = sfrida.plan(target=u8.astype(np.float64) / 255.0, **SMALL)
    assert a["plan"].strokes == b["plan"].strokes
    assert np.array_equal(a["planned"], b["planned"])


def test_progress_callback_and_guidance():
    seen = []
    out = sfrida.plan(audio=str(SRC / "assets" / "sounds" / "thunder.wav"), emotion="sadness",
                      progress=lambda done, total, loss: seen.append((done, total)), **SMALL)
    assert seen[-1] == (6, 6) and len(seen) == 6
    enc = sfrida.encode_audio(str(SRC / "assets" / "sounds" / "thunder.wav"))
    assert len(enc["axes"]) == len(enc["embedding"]) == 9


def test_bad_input_raises_input_error(tmp_path):
    with pytest.raises(sfrida.InputError, match="missing.json"):
        sfrida.Plan.load(str(tmp_path / "missing.json"))
    assert issubclass(sfrida.InputError, ValueError)
    with pytest.raises(sfrida.InputError, match="--strokes"):
        sfrida.plan(target=TARGET, strokes=0)
    with pytest.raises(sfrida.InputError, match="H x W x 3"):
        sfrida.encode_image(np.zeros((4, 4), dtype=np.uint8))
    with pytest.raises(sfrida.InputError, match=r"\[0, 1\]"):
        sfrida.encode_image(np.full((4, 4, 3), 2.0))
    with pytest.raises(sfrida.InputError, match="--no-such-option"):
        sfrida.plan(target=TARGET, no_such_option=1)
    (tmp_path / "bad.json").write_text("{not json")
    with pytest.raises(sfrida.InputError, match="bad.json"):
        sfrida.Plan.load(str(tmp_path / "bad.json"))
    assert issubclass(sfrida.RuntimeFailure, RuntimeError)


@needs_torch
def test_torch_encoders_from_python():
    enc = sfrida.encode_audio(str(SRC / "assets" / "sounds" / "thunder.wav"), model=f"{MODELS}/audio_encoder.pt")
    assert enc["encoder"] == "tiny-audio" and len(enc["embedding"]) == 8
    img = np.full((32, 32, 3), 0.5)
    assert len(sfrida.encode_image(img, model=f"{MODELS}/image_encoder.pt")) == 8
    assert len(sfrida.encode_emotion(img, model=f"{MODELS}/emotion.pt")) == 9
    with pytest.raises(sfrida.InputError, match="nan_output.pt: output: not finite"):
        sfrida.encode_image(img, model=f"{MODELS}/nan_output.pt")


@needs_torch
def test_cli_plans_with_plugins_byte_identical_run_to_run(tmp_path):
    args = ["plan", "--image-encoder", f"{MODELS}/image_encoder.pt", "--text-embedding", f"{MODELS}/text_embedding.json",
            "--audio", SRC / "assets" / "sounds" / "thunder.wav", "--audio-encoder", f"{MODELS}/audio_encoder.pt",
            "--emotion", "awe", "--emotion-model", f"{MODELS}/emotion.pt",
            "--strokes", 24, "--iters", 6, "--width", 64, "--quiet"]
    # The same command line twice (report.json records argv, which names the
    # output folder), the first run moved aside.
    for run in ("a", "b"):
        r = cli(*args, "--out", tmp_path / "run")
        assert r.returncode == 0, r.stderr
        (tmp_path / "run").rename(tmp_path / run)
    for f in ("plan.json", "planned.png", "report.json", "config.toml"):
        assert (tmp_path / "a" / f).read_bytes() == (tmp_path / "b" / f).read_bytes(), f
    report = (tmp_path / "a" / "report.json").read_text()
    assert '"text_embedding"' in report and '"audio"' in report and '"emotion"' in report


@needs_torch
@pytest.mark.parametrize("option,stem,message", [
    ("--image-encoder", "corrupt", "corrupt.pt: not a loadable TorchScript model"),
    ("--image-encoder", "missing_field", "missing_field.json: output_dim: missing required field"),
    ("--image-encoder", "wrong_output", "wrong_output.pt: output: shape [1, 7]"),
    ("--image-encoder", "wrong_input", "wrong_input.pt: input: the model does not take"),
    ("--image-encoder", "nan_output", "nan_output.pt: output: not finite"),
    ("--image-encoder", "does_not_exist", "does_not_exist.pt: model file not found"),
    ("--emotion-model", "emotion_not_9", "emotion_not_9.json: output_dim = 8"),
])
def test_cli_bad_models_exit_2(tmp_path, option, stem, message):
    extra = ["--emotion", "awe"] if option == "--emotion-model" else ["--text-embedding", f"{MODELS}/text_embedding.json"]
    r = cli("plan", option, f"{MODELS}/{stem}.pt", *extra, "--strokes", 8, "--iters", 2, "--width", 64,
            "--out", tmp_path / "out", "--quiet")
    assert r.returncode == 2, r.stderr
    assert message in r.stderr
    assert not (tmp_path / "out").exists()  # nothing written


@needs_torch
def test_cli_embedding_of_the_wrong_size_exit_2(tmp_path):
    r = cli("plan", "--text-embedding", f"{MODELS}/text_embedding.json", "--strokes", 8, "--iters", 2,
            "--width", 64, "--out", tmp_path / "out", "--quiet")
    assert r.returncode == 2
    assert "text_embedding.json: vector: has 8 entries; the image encoder gives 9" in r.stderr


def plugin_plan(tmp_path, name, *extra):
    r = cli("plan", "--image-encoder", f"{MODELS}/image_encoder.pt", *extra,
            "--strokes", 24, "--iters", 6, "--width", 64, "--quiet", "--out", tmp_path / name)
    assert r.returncode == 0, r.stderr
    return tmp_path / name


@needs_torch
def test_cli_augs_byte_identical_run_to_run_and_drawn_from_the_seed(tmp_path):
    text = ["--text-embedding", f"{MODELS}/text_embedding.json"]
    a = plugin_plan(tmp_path, "run", *text, "--augs", 3)
    a = a.rename(tmp_path / "a")
    b = plugin_plan(tmp_path, "run", *text, "--augs", 3)
    for f in ("plan.json", "planned.png", "report.json", "config.toml"):
        assert (a / f).read_bytes() == (b / f).read_bytes(), f
    # The views change the plan, and another seed draws other views.
    plain = plugin_plan(tmp_path, "plain", *text)
    assert (plain / "plan.json").read_bytes() != (a / "plan.json").read_bytes()
    assert "\naugs=3\n" in (a / "config.toml").read_text()
    # From Python the same plan, byte for byte.
    out = sfrida.plan(image_encoder=f"{MODELS}/image_encoder.pt", text_embedding=f"{MODELS}/text_embedding.json",
                      augs=3, strokes=24, iters=6, width=64)
    out["plan"].save(str(tmp_path / "py.json"))
    assert (tmp_path / "py.json").read_bytes() == (a / "plan.json").read_bytes()
    # Another --seed: other initial strokes and other views (torch_plugins_test varies the views' seed alone).
    other = plugin_plan(tmp_path, "seed1", *text, "--augs", 3, "--seed", 1)
    assert (other / "plan.json").read_bytes() != (a / "plan.json").read_bytes()


@needs_torch
@pytest.mark.parametrize("value,with_encoder,message", [
    ("-1", True, "--augs = -1: must be in [0, 64]"),
    ("65", True, "--augs = 65: must be in [0, 64]"),
    ("abc", True, "--augs"),
    ("2.5", True, "--augs"),
    ("3", False, "--augs: augments the input of the plug-in image encoder: needs --image-encoder"),
])
def test_cli_bad_augs_exit_2(tmp_path, value, with_encoder, message):
    encoder = ["--image-encoder", f"{MODELS}/image_encoder.pt", "--text-embedding", f"{MODELS}/text_embedding.json"]
    r = cli("plan", *(encoder if with_encoder else ["--emotion", "awe"]), "--augs", value,
            "--strokes", 8, "--iters", 2, "--width", 64, "--out", tmp_path / "out", "--quiet")
    assert r.returncode == 2, r.stderr
    assert message in r.stderr
    assert not (tmp_path / "out").exists()


@needs_torch
def test_cli_bad_model_for_augs_exit_2(tmp_path):
    r = cli("plan", "--image-encoder", f"{MODELS}/batch_of_one.pt", "--text-embedding", f"{MODELS}/text_embedding.json",
            "--augs", 4, "--strokes", 8, "--iters", 2, "--width", 64, "--out", tmp_path / "out", "--quiet")
    assert r.returncode == 2, r.stderr
    assert "batch_of_one.pt: output: shape [1, 8] for a batch of 4 --augs views" in r.stderr
    assert not (tmp_path / "out").exists()


def objective_terms(run):
    report = json.loads((run / "report.json").read_text())
    return [o["term"] for o in report["objective"]], report["loss"]


@needs_torch
def test_cli_style_through_the_image_encoder(tmp_path):
    style = SRC / "assets" / "targets" / "landscape.png"
    both, loss = objective_terms(plugin_plan(tmp_path, "both", "--style", style))
    assert both == ["style", "style_embedding"]
    assert loss["final"]["terms"]["style_embedding"] < loss["initial"]["terms"]["style_embedding"]
    only, _ = objective_terms(plugin_plan(tmp_path, "only", "--style", style, "--w-style", 0))
    assert only == ["style_embedding"]
    analytic, _ = objective_terms(plugin_plan(tmp_path, "analytic", "--style", style, "--w-style-embedding", 0,
                                              "--text-embedding", f"{MODELS}/text_embedding.json"))
    assert analytic == ["text_embedding", "style"]
    r = cli("plan", "--image-encoder", f"{MODELS}/image_encoder.pt", "--style", style, "--w-style", 0,
            "--w-style-embedding", 0, "--out", tmp_path / "zero", "--quiet")
    assert r.returncode == 2 and "weights of the guidance inputs given are all zero" in r.stderr
    r = cli("plan", "--image-encoder", f"{MODELS}/image_encoder.pt", "--style", style, "--w-style-embedding", -1,
            "--out", tmp_path / "neg", "--quiet")
    assert r.returncode == 2 and "--w-style-embedding = -1: must be in" in r.stderr


BRUSH = str(SRC / "models" / "brushes" / "round_8mm.json")


def two_stroke_plan(tmp_path):
    r = cli("plan", "--target", TARGET, "--strokes", 2, "--iters", 2, "--width", 64, "--seed", 5,
            "--out", tmp_path / "planned", "--quiet")
    assert r.returncode == 0, r.stderr
    return tmp_path / "planned" / "plan.json"


def without_provenance(report):
    report = dict(report)
    report.pop("provenance", None)
    return report


def test_twin_execute_is_the_cli_execution_byte_for_byte(tmp_path):
    plan_file = two_stroke_plan(tmp_path)
    r = cli("execute", "--plan", plan_file, "--out", tmp_path / "cli", "--no-video", "--quiet")
    assert r.returncode == 0, r.stderr
    # The plan file's path: report.json names the same input as the CLI's.
    canvas, report = sfrida.Twin(robot="xarm7").execute(str(plan_file), out=str(tmp_path / "py"))
    for f in ("canvas.png", "painted.png", "joints.csv", "scene.xml"):
        assert (tmp_path / "py" / f).read_bytes() == (tmp_path / "cli" / f).read_bytes(), f
    import json
    cli_report = json.loads((tmp_path / "cli" / "report.json").read_text())
    assert without_provenance(report) == without_provenance(cli_report)
    assert len(report["strokes"]) == 2
    assert report["strokes"][0]["contact_steps"] > 0
    # The canvas comes back as the run's canvas.png, as floats.
    assert canvas.dtype == np.float32 and canvas.shape[2] == 3
    assert np.array_equal(canvas, sfrida.read_image(str(tmp_path / "cli" / "canvas.png")))
    assert canvas.min() < 0.8  # paint on the white canvas
    # A Plan object and no out folder: the same canvas, the temporary run folder removed.
    again, report2 = sfrida.Twin().execute(sfrida.Plan.load(str(plan_file)))
    assert np.array_equal(again, canvas)
    assert report2["strokes"] == report["strokes"]
    assert not pathlib.Path(report2["inputs"]["plan"]).exists()


def test_twin_and_calibrate_bad_input_raise_input_error(tmp_path):
    plan = sfrida.Plan.load(str(two_stroke_plan(tmp_path)))
    with pytest.raises(sfrida.InputError, match="xarm9"):
        sfrida.Twin(robot="xarm9").execute(plan)
    with pytest.raises(sfrida.InputError, match="missing_brush.json"):
        sfrida.Twin(brush=str(tmp_path / "missing_brush.json")).execute(plan)
    with pytest.raises(sfrida.InputError, match="--no-such-option"):
        sfrida.Twin().execute(plan, no_such_option=3)
    with pytest.raises(sfrida.InputError, match="missing_brush.json"):
        sfrida.calibrate(brush=str(tmp_path / "missing_brush.json"), out=str(tmp_path / "cal"))
    with pytest.raises(sfrida.InputError, match="--heldout"):
        sfrida.calibrate(brush=BRUSH, out=str(tmp_path / "cal"), heldout=2.0)
    assert not (tmp_path / "cal").exists()  # nothing written on bad input


def test_calibrate_from_python_fits_the_stroke_model(tmp_path):
    # A 2 x 2 x 2 grid (8 strokes, 2 held out): seconds, not the default's 48 strokes.
    report = sfrida.calibrate(brush=BRUSH, out=str(tmp_path / "cal"), grid_size="2x2x2", seed=1)
    assert (tmp_path / "cal" / "brush_model.json").exists()
    assert report["strokes"] == 8
    held = report["heldout"]
    # The fit beats the default model on strokes it did not see: measured
    # 0.552 -> 0.769 with seed 1 (0.773, 0.797 with seeds 2, 3); bounded with margin.
    assert held["mean_soft_iou_after"] > held["mean_soft_iou_before"] + 0.1, held
    assert held["mean_soft_iou_after"] > 0.70, held
