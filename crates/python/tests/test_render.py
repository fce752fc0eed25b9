"""tetcloud.render against the command line's EXR, bit for bit; scenes as files and dicts;
errors; Jupyter display."""

import pathlib

import numpy as np
import pytest

import tetcloud
from conftest import DATA, EXAMPLES, run_cli

OpenEXR = pytest.importorskip("OpenEXR")

# The paper's figure 1a scene, smaller (so the test is quick), as a file and as a dict.
SCENE_TOML = """
[camera]
eye = [1.0, -5.6, 3.6]
target = [0.0, 0.0, 0.0]
up = [0.0, 0.0, 1.0]
fov_y = 30.0
width = 160
height = 120

[cloud]
density_scale = 3.0
mode = "mixture"
[[cloud.band]]
range = [0.1, 0.5]
color = [0.55, 0.12, 0.06]
color_hi = [1.0, 0.45, 0.12]
density = [0.0, 0.6]
[[cloud.band]]
range = [0.5, 1.01]
color = [1.0, 0.45, 0.12]
color_hi = [1.0, 0.9, 0.6]
density = [0.6, 1.6]

[background]
checker = 8
"""

SCENE_DICT = {
    "camera": {
        "eye": [1.0, -5.6, 3.6],
        "target": [0, 0, 0],
        "up": np.array([0.0, 0.0, 1.0]),
        "fov_y": 30,
        "width": 160,
        "height": 120,
    },
    "cloud": {
        "density_scale": 3.0,
        "mode": "mixture",
        "band": [
            {"range": [0.1, 0.5], "color": [0.55, 0.12, 0.06], "color_hi": [1.0, 0.45, 0.12], "density": [0.0, 0.6]},
            {"range": (0.5, 1.01), "color": [1.0, 0.45, 0.12], "color_hi": [1.0, 0.9, 0.6], "density": [0.6, 1.6]},
        ],
    },
    "background": {"checker": 8},
}


def read_exr(path):
    """The RGBA pixels of an EXR file as float32 (height, width, 4)."""
    with OpenEXR.File(str(path)) as f:
        channels = f.channels()
        if "RGBA" in channels:
            return np.asarray(channels["RGBA"].pixels, dtype=np.float32)
        return np.stack([np.asarray(channels[c].pixels, dtype=np.float32) for c in "RGBA"], axis=-1)


@pytest.fixture
def scene_file(tmp_path):
    p = tmp_path / "scene.toml"
    p.write_text(SCENE_TOML)
    return p


def cli_render(cli, tmp_path, data, *extra):
    exr, png = tmp_path / "cli.exr", tmp_path / "cli.png"
    # The package draws no annotations (legend, axes) on its PNGs.
    run_cli(cli, "render", data, "--exr", exr, "-o", png, "--no-annotations", *extra)
    return read_exr(exr), png.read_bytes()


def test_same_pixels_as_the_cli_exr(cli, tmp_path, scene_file):
    data = DATA / "torus.csv"
    expected, png = cli_render(cli, tmp_path, data, "--scene", scene_file)
    ds = tetcloud.load(data)
    img = tetcloud.render(ds.points, ds.values, scene=scene_file)
    assert img.shape == (120, 160, 4) and img.dtype == np.float32
    assert expected.shape == img.shape
    assert np.array_equal(img.view(np.uint32), expected.view(np.uint32)), "not bit for bit"
    assert img[..., 3].max() > 0.5
    # The dict gives the same scene; the dataset and a triangulation give the same mesh.
    assert np.array_equal(tetcloud.render(ds, scene=SCENE_DICT), img)
    assert np.array_equal(tetcloud.render(tetcloud.delaunay(ds.points), ds.values, scene=scene_file), img)
    # The PNG is the CLI's, byte for byte (over the scene's checkerboard).
    out = tmp_path / "py.png"
    tetcloud.to_png(img, out)
    assert out.read_bytes() == png
    assert img._repr_png_() == png


def test_default_scene_matches_the_cli_on_a_lattice_csv(cli, tmp_path):
    """No scene file: the camera frames the data, the transfer function comes from the
    values (mapping and volume-weighted quantiles as the CLI chooses them). The CLI is told
    to triangulate the lattice CSV's rows (`--delaunay`, as the package does) and to leave
    the annotations' framing strip out (the package draws none)."""
    data = DATA / "torus_lattice.csv"
    expected, _ = cli_render(cli, tmp_path, data, "--delaunay")
    ds = tetcloud.load(data, detect_lattice=False)
    assert ds.kind == "points"
    img = tetcloud.render(ds)
    assert np.array_equal(img.view(np.uint32), expected.view(np.uint32))


def test_overrides_and_samples(cloud):
    pts, f = cloud
    tri = tetcloud.delaunay(pts)
    img = tetcloud.render(tri, f, width=40, height=30)
    assert img.shape == (30, 40, 4)
    fine = tetcloud.render(tri, f, width=40, height=30, samples=3)
    assert fine.shape == (30, 40, 4)
    assert not np.array_equal(fine, img)
    assert abs(float(fine[..., 3].mean()) - float(img[..., 3].mean())) < 0.05
    same = tetcloud.render(tri, f, width=40, height=30, threads=1)
    assert np.array_equal(same, img)


def test_contours_lights_and_clips_render():
    """An opaque sphere f = |p - c| = 0.3 inside a cloud: every pixel whose ray passes well
    inside the sphere is opaque; a clip plane through the centre removes half of it."""
    rng = np.random.default_rng(11)
    pts = rng.random((6000, 3))
    f = np.linalg.norm(pts - 0.5, axis=1)
    scene = {
        "camera": {"eye": [0.5, -3.0, 0.5], "target": [0.5, 0.5, 0.5], "up": [0, 0, 1], "fov_y": 25, "width": 64, "height": 64},
        "cloud": {"band": [{"range": [0.0, 0.9], "color": [0.2, 0.4, 1.0], "density": [0.5, 0.5]}]},
        "contour": [{"value": 0.3, "color": [1.0, 0.8, 0.6], "opacity": 1.0}],
        "light": [{"direction": [-1, 1, -1]}],
    }
    img = tetcloud.render(pts, f, scene=scene)
    assert img[26, 32, 3] == 1.0 and img[38, 32, 3] == 1.0
    clipped = dict(scene, clip=[{"point": [0.5, 0.5, 0.5], "normal": [0, 0, 1]}])
    half = tetcloud.render(pts, f, scene=clipped)
    assert half[26, 32, 3] == 1.0 and half[38, 32, 3] < 1.0


@pytest.mark.parametrize(
    "scene, error, message",
    [
        ({"camera": {"eyes": [1, 2, 3]}}, ValueError, "unknown field `eyes`"),
        ({"camera": {"width": 10.5}}, ValueError, "in the scene dict"),
        ({"contour": [{"value": 0.5, "color": [1, 1, 1], "opacity": 2}]}, ValueError, r"contour\[0\].opacity: expected a number in \[0, 1\], found 2.0"),
        ({"cloud": {"band": [{"range": [1, 0], "color": [1, 1, 1], "density": [0, 1]}]}}, ValueError, r"cloud.band\[0\].range: expected \[lo, hi\] with lo < hi"),
        ({"camera": {"samples": 40}}, ValueError, "camera.samples: expected an integer from 1 to 16"),
        ({"camera": {"eye": [0, 0, object()]}}, ValueError, r"scene.camera.eye\[2\]: expected a dict, list, number"),
        ("/nonexistent/scene.toml", FileNotFoundError, "cannot read scene file /nonexistent/scene.toml"),
        (42, ValueError, "scene: expected a dict or the path of a scene file"),
    ],
)
def test_bad_scenes_raise_with_the_cli_message(cloud, scene, error, message):
    pts, f = cloud
    with pytest.raises(error, match=message):
        tetcloud.render(pts, f, scene=scene, width=8, height=8)


def test_bad_scene_file_names_the_file_and_key(cloud, tmp_path):
    pts, f = cloud
    p = tmp_path / "bad.toml"
    p.write_text("[camera]\neye = [1, 2, 3]\nfov = 30\n")
    with pytest.raises(ValueError, match=r"(?s)in scene file .*bad.toml: TOML parse error at line 3, column 1.*unknown field `fov`"):
        tetcloud.render(pts, f, scene=p)


def test_bad_values_and_sizes(cloud):
    pts, f = cloud
    with pytest.raises(ValueError, match="1999 values given for 2000 points"):
        tetcloud.render(pts, f[:-1])
    with pytest.raises(TypeError, match="values are needed"):
        tetcloud.render(pts)
    with pytest.raises(ValueError, match="camera.width, camera.height: expected 1 to 65536"):
        tetcloud.render(pts, f, width=0)
    bad = f.copy()
    bad[3] = np.nan
    with pytest.raises(ValueError, match=r"values: the value of row 3 is not finite \(NaN\)"):
        tetcloud.render(pts, bad, width=8, height=8)


def test_image_is_the_frame_without_copies(cloud):
    pts, f = cloud
    img = tetcloud.render(pts, f, width=32, height=16)
    assert isinstance(img, np.ndarray) and isinstance(img, tetcloud.Image)
    assert not img.flags.writeable and img.flags.c_contiguous
    # A view of the frame's array, which owns the renderer's memory.
    assert type(img.base.base).__name__ == "PySliceContainer"
    assert img.frame is not None and img.frame.width == 32
    assert img[:4].frame is None and (img * 1).frame is None
    png = img._repr_png_()
    assert png.startswith(b"\x89PNG")
    assert tetcloud.Image.__name__ == "Image"


def test_to_png_of_a_plain_array(tmp_path):
    rgba = np.zeros((4, 6, 4), np.float32)
    rgba[1, 2] = [0.25, 0.5, 0.0, 0.5]
    p = tmp_path / "a.png"
    tetcloud.to_png(rgba, p, background=[1.0, 1.0, 1.0])
    assert p.read_bytes().startswith(b"\x89PNG")
    with pytest.raises(ValueError, match=r"shape \(height, width, 4\)"):
        tetcloud.to_png(np.zeros((4, 4)), p)
    with pytest.raises(OSError, match="/nonexistent/dir/x.png"):
        tetcloud.to_png(rgba, "/nonexistent/dir/x.png")
