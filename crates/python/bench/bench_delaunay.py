"""tetcloud.delaunay against scipy.spatial.Delaunay (Qhull) and pyvista's delaunay_3d (VTK),
on the same uniform random points, in one run.

    python crates/python/bench/bench_delaunay.py            # 100k and 1M points
    python crates/python/bench/bench_delaunay.py 100000     # chosen sizes

Prints, per size: tetcloud's wall time through Python (best of --repeat), the Rust
triangulation call inside it (``Triangulation.timings["triangulate"]``, same run) and the
Python overhead (wall / Rust − 1); scipy's time and the ratio scipy / tetcloud; pyvista's
delaunay_3d on the smallest size when pyvista is installed, with how many input points its
mesh keeps. The machine may be shared and noisy: compare ratios from one run.
"""

import argparse
import time

import numpy as np

import tetcloud


def best(f, repeat):
    times, out = [], None
    for _ in range(repeat):
        t = time.perf_counter()
        out = f()
        times.append(time.perf_counter() - t)
    return min(times), out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("sizes", nargs="*", type=int, default=[100_000, 1_000_000])
    ap.add_argument("--repeat", type=int, default=3, help="runs of tetcloud per size (best taken)")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--no-scipy", action="store_true")
    ap.add_argument("--no-pyvista", action="store_true")
    args = ap.parse_args()
    try:
        from scipy.spatial import Delaunay
    except ImportError:
        Delaunay = None
    try:
        import pyvista
    except ImportError:
        pyvista = None

    print(f"{'points':>9} {'tetcloud s':>11} {'rust s':>9} {'py overhead':>12} {'tets':>9} {'scipy s':>9} {'scipy/tc':>9}")
    for n in args.sizes:
        pts = np.random.default_rng(args.seed).random((n, 3))
        runs = []
        for _ in range(args.repeat):
            t = time.perf_counter()
            tri = tetcloud.delaunay(pts)
            wall = time.perf_counter() - t
            runs.append((wall, tri.timings["triangulate"], tri.nsimplex))
            del tri
        wall, rust, ntets = min(runs)
        overhead = wall / rust - 1.0
        line = f"{n:>9} {wall:>11.3f} {rust:>9.3f} {overhead:>11.1%} {ntets:>9}"
        if Delaunay is not None and not args.no_scipy:
            s, d = best(lambda: Delaunay(pts), 1)
            line += f" {s:>9.3f} {s / wall:>8.1f}x"
            if d.nsimplex != ntets:
                line += f"  (scipy: {d.nsimplex} tets)"
            del d
        print(line, flush=True)

    if pyvista is not None and not args.no_pyvista:
        n = min(args.sizes)
        pts = np.random.default_rng(args.seed).random((n, 3))
        cloud = pyvista.PolyData(pts)
        s, grid = best(lambda: cloud.delaunay_3d(), 1)
        wall, tri = best(lambda: tetcloud.delaunay(pts), args.repeat)
        used = len(np.unique(grid.cell_connectivity))
        print(
            f"pyvista delaunay_3d, {n} points: {s:.3f} s, {grid.n_cells} tets using {used} of {n} points; "
            f"tetcloud {wall:.3f} s ({tri.nsimplex} tets, all {tri.num_vertices} points); pyvista/tetcloud {s / wall:.1f}x"
        )


if __name__ == "__main__":
    main()
