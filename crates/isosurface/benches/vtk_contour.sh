#!/usr/bin/env bash
# Times `tetcloud contour` against VTK's vtkContourFilter on the same ~1M-tet Delaunay mesh:
# 160k seeded uniform points in [-1, 1]^3, the distance to a point near the centre, level 0.5.
# The mesh is tetcloud's (`tetcloud mesh` writes it as .vtu for VTK; `tetcloud contour` builds
# the same one, its Delaunay being deterministic). Prints both times and the ratio (VTK time /
# tetcloud time: above 1 means tetcloud is faster).
#
# usage: crates/isosurface/benches/vtk_contour.sh [N_POINTS]   (from the project root)
#   TETCLOUD_BENCH_CACHE  cache folder (default ~/.cache/tetcloud-bench), holding venv-vtk/ (the
#                         `vtk` pip wheel, shared with ../shared/bench/render.sh; created here
#                         if missing) and contour/ (points, mesh, surface)
#
# Two tetcloud times: the `extract:` line of `tetcloud contour --timings` (vertex gradients,
# extraction, normals; loading and tetrahedralization excluded; one cold run per process), best
# of 3 processes; and, timed like VTK, the best of 5 runs in one process after a warm-up on the
# same .vtu (the isosurface crate's `extract_timing` example). VTK: best of 5 runs of the filter
# in one process after a warm-up (reading the .vtu excluded). The ratio uses the second.
set -euo pipefail
export LC_ALL=C
here=$(cd "$(dirname "$0")" && pwd)
cache=${TETCLOUD_BENCH_CACHE:-$HOME/.cache/tetcloud-bench}
n=${1:-160000}
work=$cache/contour
mkdir -p "$work"
venv=$cache/venv-vtk
if [ ! -x "$venv/bin/python" ] || ! "$venv/bin/python" -c "import vtk" 2>/dev/null; then
  python3 -m venv "$venv"
  "$venv/bin/pip" install -q vtk
fi
cargo build --release --quiet
cargo build --release --quiet -p tetcloud-isosurface --example extract_timing
bin=target/release/tetcloud
python3 "$here/vtk_contour.py" points "$work" "$n"
"$bin" mesh "$work/points.csv" -o "$work/mesh.vtu" 2>/dev/null

best=
for _ in 1 2 3; do
  t=$("$bin" contour "$work/points.csv" --level 0.5 -o "$work/surface.ply" --timings 2>"$work/contour.log" |
      sed -nE 's/^extract: ([0-9.]+) s$/\1/p')
  if [ -z "$best" ] || awk "BEGIN{exit !($t < $best)}"; then best=$t; fi
done
tail -1 "$work/contour.log"
echo "tetcloud contour (cold, extract: line): $best s"
warm=$(target/release/examples/extract_timing "$work/mesh.vtu" 5 | tee "$work/warm.log" |
       sed -nE 's/^extract \(default estimator\): ([0-9.]+) ms$/\1/p')
echo "tetcloud extract in-process (best of 5, warm): $(awk -v m="$warm" 'BEGIN{printf "%.6f", m/1000}') s"
"$venv/bin/python" "$here/vtk_contour.py" time "$work/mesh.vtu" 0.5 5 | tee "$work/vtk.log"
vtk_t=$(sed -nE 's/^vtkContourFilter: ([0-9.]+) s.*/\1/p' "$work/vtk.log")
lg_t=$(sed -nE 's/^vtkContour3DLinearGrid: ([0-9.]+) s.*/\1/p' "$work/vtk.log")
awk -v a="$vtk_t" -v b="$lg_t" -v t="$(awk -v m="$warm" 'BEGIN{print m/1000}')" \
  'BEGIN{printf "ratio vtkContourFilter / tetcloud: %.2f\nratio vtkContour3DLinearGrid / tetcloud: %.2f\n", a/t, b/t}'
