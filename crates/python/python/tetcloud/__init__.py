"""tetcloud: exact volume rendering of scattered 3D data.

Scattered samples ``(x, y, z, value)`` are tetrahedralized (exact 3D Delaunay), ordered for
the viewpoint, and rendered as a glowing, semi-transparent density cloud with shaded contour
surfaces, the emission-absorption integral evaluated analytically along every pixel's ray
(Max, Hanrahan & Crawfis, 1990).

    >>> import numpy as np, tetcloud
    >>> pts = np.random.default_rng(0).random((2000, 3))
    >>> f = np.exp(-8 * ((pts - 0.5) ** 2).sum(axis=1))
    >>> tri = tetcloud.delaunay(pts)            # like scipy.spatial.Delaunay
    >>> img = tetcloud.render(tri, f, width=256, height=256)
    >>> img.shape, img.dtype
    ((256, 256, 4), dtype('float32'))
    >>> tetcloud.to_png(img, "cloud.png")      # doctest: +SKIP

Functions: :func:`delaunay`, :func:`load`, :func:`render`, :func:`to_png`,
:func:`contour`. Classes: :class:`Triangulation`, :class:`Dataset`, :class:`Image`.
Errors carry the command line's messages: ``ValueError`` for bad input, ``OSError`` (for
example ``FileNotFoundError``) for files. Notices the command line prints as warnings
(merged duplicates, skipped rows) are :class:`TetcloudWarning` warnings.
"""

from __future__ import annotations

import os
from typing import NamedTuple, Optional, Sequence, Union

import numpy as np

from ._tetcloud import (
    Dataset,
    Frame,
    TetcloudWarning,
    Triangulation,
    delaunay,
    load,
)
from . import _tetcloud

__all__ = [
    "Dataset",
    "Frame",
    "Image",
    "Surface",
    "TetcloudWarning",
    "Triangulation",
    "contour",
    "delaunay",
    "load",
    "render",
    "to_png",
]

__version__ = "0.1.0"

PathLike = Union[str, "os.PathLike[str]"]


class Image(np.ndarray):
    """A rendered frame: a read-only float32 array of shape (height, width, 4).

    Linear, premultiplied RGBA of the cloud and surfaces alone (no background): the pixels
    ``tetcloud render --exr`` writes, with alpha ``1 - mean(T)`` over the three channels.
    It is an ordinary ``numpy.ndarray`` (``np.asarray(img)`` is free); Jupyter shows it as a
    picture (``_repr_png_``: composited over the scene's background, as the PNG the command
    line writes). ``frame`` keeps the renderer's full-precision image (per-channel
    transmittance included); arrays derived from an Image (slices, arithmetic) drop it.
    """

    frame: Optional[Frame]

    def __new__(cls, frame: Frame) -> "Image":
        arr = frame.rgba().view(cls)
        arr.frame = frame
        return arr

    def __array_finalize__(self, obj: object) -> None:
        # A view, slice or result of arithmetic is no longer the frame's exact image.
        self.frame = None

    def _repr_png_(self) -> bytes:
        if self.frame is not None:
            return self.frame.png_bytes()
        return _tetcloud.encode_png(_rgba_array(self))

    def __reduce__(self):
        return (np.asarray, (np.array(self, copy=True),))


def _rgba_array(image: object) -> np.ndarray:
    arr = np.ascontiguousarray(np.asarray(image), dtype=np.float32)
    if arr.ndim != 3 or arr.shape[2] != 4:
        raise ValueError(
            f"image: expected an array of shape (height, width, 4), found shape {arr.shape}"
        )
    return arr


def render(
    mesh_or_points: object,
    values: object = None,
    scene: Union[dict, PathLike, None] = None,
    *,
    width: Optional[int] = None,
    height: Optional[int] = None,
    samples: Optional[int] = None,
    fast: bool = False,
    threads: Optional[int] = None,
) -> Image:
    """Render a scalar field as a density cloud with contour surfaces.

    ``mesh_or_points``: a :class:`Triangulation`, a :class:`Dataset` (from :func:`load`;
    ``values`` then default to its values) or an (n, 3) array of points, triangulated as
    ``tetcloud render`` does. ``values``: one per point (per input row of the triangulation),
    any real dtype.

    ``scene``: ``None`` (the camera frames the data, the transfer function is built from the
    value distribution), the path of a scene file (TOML, the command line's format), or a dict
    with the same structure, e.g.
    ``{"camera": {"eye": [3, 2, 2.5], "fov_y": 30}, "cloud": {"band": [{"range": [0.2, 0.6],
    "color": [1, 0.5, 0.2], "density": [0, 1]}]}, "contour": [{"value": 0.6,
    "color": [0.9, 0.9, 1], "glass": 0.3}], "light": [{"direction": [-1, -1, -2]}]}``.
    Unknown keys and bad values raise ``ValueError`` naming the key. ``width``, ``height``
    and ``samples`` (N x N rays per pixel, 1 to 16) override the scene's ``[camera]``;
    ``fast`` is the paper's approximate mode; ``threads`` the worker count (default: every
    core; the image is the same at any count).

    Returns an :class:`Image`: float32 (height, width, 4), linear premultiplied RGBA, bit for
    bit the pixels of ``tetcloud render INPUT --scene S --exr out.exr`` for the same points,
    values and scene. The GIL is released while it runs; Ctrl-C interrupts it.
    """
    frame = _tetcloud.render_frame(
        mesh_or_points,
        values,
        scene,
        width=width,
        height=height,
        samples=samples,
        fast=fast,
        threads=threads,
    )
    return Image(frame)


def to_png(
    image: object, path: PathLike, background: Optional[Sequence[float]] = None
) -> None:
    """Write a rendered image as an sRGB PNG file.

    An :class:`Image` straight from :func:`render` is written exactly as ``tetcloud render
    -o`` writes it: composited over the scene's background (colour or checkerboard) with
    per-channel transmittance. Any other (height, width, 4) premultiplied linear RGBA array
    is composited as ``rgb + (1 - alpha) * background`` over ``background`` (linear RGB,
    default black). A given ``background`` applies to an Image too. The file is written
    atomically (no partial file on failure); ``OSError`` names it when it cannot be written.
    """
    frame = getattr(image, "frame", None)
    if frame is not None and background is None:
        frame.write_png(os.fspath(path))
        return
    data = _tetcloud.encode_png(_rgba_array(image), background)
    _tetcloud.write_png(os.fspath(path), data)


class Surface(NamedTuple):
    """An isosurface: ``vertices`` (m, 3) float64, ``triangles`` (k, 3) int32 rows of
    ``vertices`` (counter-clockwise seen from the side of increasing values), ``normals``
    (m, 3) float64 unit vectors towards increasing values."""

    vertices: np.ndarray
    triangles: np.ndarray
    normals: np.ndarray


def contour(
    mesh_or_points: object,
    values: object = None,
    levels: Union[float, Sequence[float]] = (),
    *,
    method: str = "least_squares",
    ties: str = "collapse",
) -> Surface:
    """Extract isosurfaces by marching tetrahedra, as ``tetcloud contour`` does.

    ``mesh_or_points`` and ``values`` as for :func:`render`; ``levels``: one isovalue or a
    sequence. Vertices are welded along shared mesh edges, so a closed level set inside the
    hull comes out as a closed 2-manifold. ``method``: the vertex gradient estimator for the
    normals ("least_squares", "average", "volume_weighted"); ``ties``: "collapse" (merge
    crossings at vertices whose value equals the level) or "keep".

    Returns a :class:`Surface` ``(vertices, triangles, normals)``.
    """
    vertices, triangles, normals, _levels = _tetcloud.contour_arrays(
        mesh_or_points, values, levels, method=method, ties=ties
    )
    return Surface(vertices, triangles, normals)
