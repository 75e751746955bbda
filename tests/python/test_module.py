"""The Python module against the command line it wraps: the same images bit for bit, the same
errors, and Ctrl-C that stops a render (run by ctest with PYTHONPATH at the module and
PIVOL_BINARY naming the pivol executable; the working folder is the source tree)."""
import os
import signal
import subprocess
import threading
import time

import numpy as np
import pytest

import pivol

PIVOL = os.environ["PIVOL_BINARY"]
SMALL = {"film/width": 16, "film/height": 12}


def cli_render(tmp_path, *args):
    out = tmp_path / "cli.exr"
    subprocess.run([PIVOL, "render", "scenes/milk_sphere.json", "--width", "16", "--height", "12", "--no-png",
                    "-q", "-o", str(out), *args], check=True, capture_output=True)
    return pivol.read_exr(str(out))


def test_render_equals_the_command_lines_image_bit_for_bit(tmp_path):
    cli = cli_render(tmp_path, "--spp", "3", "--integrator", "volpath")
    image = pivol.render(pivol.Scene("scenes/milk_sphere.json", SMALL, integrator="volpath"), spp=3)
    assert image.rgb.shape == (12, 16, 3) and image.rgb.dtype == np.float32
    assert np.array_equal(image.rgb, cli.rgb)
    assert np.array_equal(image.variance, cli.variance)
    assert image.metadata["pivol:sceneHash"] == cli.metadata["pivol:sceneHash"]
    assert image.metadata["samplesPerPixel"] == 3
    assert image.rgb.mean() > 0


def test_written_exr_is_the_command_lines_file(tmp_path):
    cli = cli_render(tmp_path, "--spp", "2")
    image = pivol.render(pivol.Scene("scenes/milk_sphere.json", SMALL), spp=2)
    path = str(tmp_path / "module.exr")
    pivol.write_exr(image, path)
    again = pivol.read_exr(path)
    assert np.array_equal(again.rgb, cli.rgb)
    assert again.metadata["pivol:integrator"] == "direct"
    metrics = subprocess.run([PIVOL, "diff", path, str(tmp_path / "cli.exr"), "--json"], check=True,
                             capture_output=True, text=True).stdout
    assert '"mse": 0' in metrics


def test_adaptive_sampling_follows_the_scenes_threshold(tmp_path):
    # The black background stops at 16 samples, so the least and the most a pixel took differ,
    # and the image is the command line's.
    cli = cli_render(tmp_path, "--spp", "64", "--integrator", "volpath", "--noise-threshold", "0.2")
    scene = pivol.Scene("scenes/milk_sphere.json", {**SMALL, "film/noise_threshold": 0.2}, integrator="volpath")
    image = pivol.render(scene, spp=64)
    assert np.array_equal(image.rgb, cli.rgb)
    assert image.metadata["samplesPerPixel"] == 16
    assert image.metadata["pivol:maxSamplesPerPixel"] == 64
    with pytest.raises(ValueError, match="noise_threshold"):
        pivol.render(scene, samples="0:4")


def test_parts_merge_into_the_whole(tmp_path):
    scene = pivol.Scene("scenes/milk_sphere.json", SMALL)
    parts = []
    for i, samples in enumerate(["0:2", "2:4"]):
        part = pivol.render(scene, samples=samples)
        parts.append(str(tmp_path / f"part{i}.exr"))
        pivol.write_exr(part, parts[-1])
    merged = str(tmp_path / "merged.exr")
    subprocess.run([PIVOL, "merge", *parts, "-o", merged], check=True, capture_output=True)
    whole = pivol.render(scene, spp=4)
    assert np.array_equal(pivol.read_exr(merged).rgb, whole.rgb)


def test_a_scene_from_a_dict_with_overrides():
    scene = {
        "version": 1,
        "camera": {"eye": [0, 0, 4], "look_at": [0, 0, 0], "fov_y": 30},
        "film": {"width": 8, "height": 8, "spp": 4, "output": "unused.exr"},
        "media": [{"name": "m", "type": "homogeneous", "albedo": 1.0, "sigma_t": 2.0}],
        "shapes": [{"type": "sphere", "radius": 1.0, "interior": "m"}],
        "lights": [{"type": "environment", "radiance": 1.0}],
        "integrator": {"type": "volpath"},
    }
    # A white furnace: albedo 1 under a uniform sky of radiance 1 renders 1 everywhere.
    image = pivol.render(pivol.Scene(scene, ["film/spp=64"]))
    assert image.metadata["samplesPerPixel"] == 64
    assert abs(image.rgb.mean() - 1.0) < 0.01


def test_scene_errors_carry_the_command_lines_message():
    with pytest.raises(pivol.SceneError) as error:
        pivol.Scene("scenes/milk_sphere.json", {"media/0/g": 1.5})
    assert "scenes/milk_sphere.json" in str(error.value) and "/media/0/g" in str(error.value)
    with pytest.raises(ValueError):  # SceneError is a ValueError
        pivol.Scene("scenes/no_such_scene.json")


def test_progressive_render_reports_each_pass():
    seen = []
    image = pivol.render(pivol.Scene("scenes/milk_sphere.json", SMALL), time_budget=0.5,
                         progress=lambda p: seen.append(p["spp"]))
    assert seen == sorted(seen) and seen[-1] == image.metadata["samplesPerPixel"]
    assert len(seen) >= 2


def test_ctrl_c_raises_keyboard_interrupt_within_a_second():
    scene = pivol.Scene("scenes/milk_sphere.json", {"film/width": 64, "film/height": 48}, integrator="volpath")
    threading.Timer(1.0, os.kill, (os.getpid(), signal.SIGINT)).start()
    start = time.monotonic()
    with pytest.raises(KeyboardInterrupt):
        pivol.render(scene, spp=1 << 24)
    assert time.monotonic() - start < 1.0 + 1.0
    # The module is usable again afterwards.
    assert pivol.render(scene, spp=1).rgb.shape == (48, 64, 3)


def test_diff_gives_the_metrics_of_pivol_diff():
    scene = pivol.Scene("scenes/milk_sphere.json", SMALL, integrator="volpath")
    a, b = pivol.render(scene, spp=2), pivol.render(scene, spp=2, seed=7)
    same = pivol.diff(a, a)
    assert same["mse"] == 0 and same["rel_mse"] == 0
    other = pivol.diff(a, b)
    expected = np.mean((a.rgb.astype(np.float64) - b.rgb) ** 2)
    assert other["mse"] == pytest.approx(expected, rel=1e-6)
    assert set(other) >= {"rmse", "mae", "mean_bias", "speckle_fraction", "blocks_within_10_percent"}


def test_integrators_are_the_registry():
    assert {"volpath", "mc-diffusion", "direct"} <= set(pivol.integrators())


def test_denoise_is_the_command_lines(tmp_path):
    cli = tmp_path / "cli.exr"
    subprocess.run([PIVOL, "render", "scenes/milk_sphere.json", "--width", "16", "--height", "12", "--no-png", "-q",
                    "--spp", "4", "--integrator", "volpath", "--denoise", "-o", str(cli)], check=True,
                   capture_output=True)
    scene = pivol.Scene("scenes/milk_sphere.json", {**SMALL, "film/aovs": True}, integrator="volpath")
    image = pivol.render(scene, spp=4)
    denoised = pivol.denoise(image)
    assert np.array_equal(denoised.rgb, pivol.read_exr(str(tmp_path / "cli.denoised.exr")).rgb)
    assert "NFOR" in denoised.metadata["pivol:denoiser"]
    # From the file the render wrote, the same; without the buffers, a clear error.
    assert np.array_equal(pivol.denoise(str(cli)).rgb, denoised.rgb)
    with pytest.raises(ValueError, match="feature buffers"):
        pivol.denoise(pivol.render(pivol.Scene("scenes/milk_sphere.json", SMALL), spp=2))


def test_a_pbrt_scene_renders_as_its_json_twin_and_lenient_skips_what_pivol_lacks(tmp_path):
    twin = pivol.render(pivol.Scene("scenes/milk_sphere.json", SMALL, integrator="volpath"), spp=2)
    image = pivol.render(pivol.Scene("scenes/milk_sphere.pbrt", SMALL), spp=2)
    assert np.allclose(image.rgb, twin.rgb, rtol=1e-5, atol=1e-7)
    unsupported = tmp_path / "area.pbrt"
    unsupported.write_text(open("scenes/milk_sphere.pbrt").read() + 'AreaLightSource "diffuse" "rgb L" [1 1 1]\n')
    with pytest.raises(pivol.SceneError, match="no area lights"):
        pivol.Scene(str(unsupported), SMALL)
    assert pivol.Scene(str(unsupported), SMALL, lenient=True).width == 16
