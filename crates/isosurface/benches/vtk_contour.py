#!/usr/bin/env python3
"""Times VTK's vtkContourFilter (and vtkContour3DLinearGrid) on a .vtu written by `tetcloud mesh`.

usage: vtk_contour.py points MESH_DIR N        write MESH_DIR/points.csv: N seeded uniform points in
                                               [-1, 1]^3, value = distance to (0.0131, -0.0207, 0.0073)
       vtk_contour.py time MESH.vtu LEVEL RUNS time one isovalue, best of RUNS, after a warm-up

`time` prints one line per filter: `<name>: <seconds> s, <triangles> triangles, <points> points`.
Each run marks the filter modified and calls Update(), so reading the file is not timed.
vtkContourFilter runs with its defaults (points merged; its normals are computed only for image
data, so none here). vtkContour3DLinearGrid, which VTK 9 can delegate unstructured grids of
linear cells to, runs with computed normals (it always merges points since 9.7): the closest
match to `tetcloud contour`, which welds vertices and interpolates gradient normals.
"""
import random
import sys
import time


def points(out_dir, n):
    rng = random.Random(1990)
    c = (0.0131, -0.0207, 0.0073)
    with open(f"{out_dir}/points.csv", "w") as f:
        f.write("x,y,z,value\n")
        for _ in range(n):
            p = [rng.uniform(-1.0, 1.0) for _ in range(3)]
            d = sum((p[k] - c[k]) ** 2 for k in range(3)) ** 0.5
            f.write(f"{p[0]!r},{p[1]!r},{p[2]!r},{d!r}\n")


def timed(name, filt, runs):
    filt.Update()  # warm-up
    best = float("inf")
    for _ in range(runs):
        filt.Modified()
        t = time.perf_counter()
        filt.Update()
        best = min(best, time.perf_counter() - t)
    out = filt.GetOutput()
    print(f"{name}: {best:.6f} s, {out.GetNumberOfCells()} triangles, "
          f"{out.GetNumberOfPoints()} points")


def time_filters(path, level, runs):
    import vtk
    reader = vtk.vtkXMLUnstructuredGridReader()
    reader.SetFileName(path)
    reader.Update()
    grid = reader.GetOutput()
    name = grid.GetPointData().GetArrayName(0)
    grid.GetPointData().SetActiveScalars(name)
    print(f"vtk {vtk.vtkVersion.GetVTKVersion()}: {grid.GetNumberOfCells()} cells, "
          f"{grid.GetNumberOfPoints()} points, scalar {name}")

    cf = vtk.vtkContourFilter()
    cf.SetInputData(grid)
    cf.SetValue(0, level)
    timed("vtkContourFilter", cf, runs)

    lg = vtk.vtkContour3DLinearGrid()
    lg.SetInputData(grid)
    lg.SetValue(0, level)
    lg.SetComputeNormals(True)
    lg.SetInputArrayToProcess(0, 0, 0, vtk.vtkDataObject.FIELD_ASSOCIATION_POINTS, name)
    timed("vtkContour3DLinearGrid", lg, runs)


if __name__ == "__main__":
    if sys.argv[1] == "points":
        points(sys.argv[2], int(sys.argv[3]))
    elif sys.argv[1] == "time":
        time_filters(sys.argv[2], float(sys.argv[3]), int(sys.argv[4]))
    else:
        raise SystemExit(__doc__)
