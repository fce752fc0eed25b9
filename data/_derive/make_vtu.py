"""Writes the .vtu files in data/ from the shipped legacy VTK files with VTK's own XML writer.

Run with VTK 9.7.2 (the `vtk` wheel from PyPI) from the project root:

    python3 data/_derive/make_vtu.py data

The output is deterministic: a rerun reproduces the committed bytes (sha256 in data/README.md).
"""
import sys, vtk

def read(path):
    r = vtk.vtkUnstructuredGridReader()
    r.SetFileName(path)
    r.ReadAllScalarsOn(); r.ReadAllFieldsOn()
    r.Update()
    return r.GetOutput()

def write(grid, path, mode, encode=True, compress=True, header=32):
    w = vtk.vtkXMLUnstructuredGridWriter()
    w.SetInputData(grid)
    w.SetFileName(path)
    {"appended": w.SetDataModeToAppended, "binary": w.SetDataModeToBinary, "ascii": w.SetDataModeToAscii}[mode]()
    w.SetEncodeAppendedData(encode)
    if not compress:
        w.SetCompressorTypeToNone()
    w.SetHeaderType(header)
    assert w.Write() == 1

data = sys.argv[1]
post = read(f"{data}/post-tets/post.vtk")
post.GetFieldData().Initialize()   # the top-level Properties array: not point data
write(post, f"{data}/post-tets/post_default.vtu", "appended")
write(post, f"{data}/post-tets/post_raw_zlib64.vtu", "appended", encode=False, header=64)

disk = read(f"{data}/disk-out-ref/disk_out_ref_hex.vtk")
p2c = vtk.vtkPointDataToCellData()
p2c.SetInputData(disk)
p2c.Update()
cells = p2c.GetOutput()
cells.GetPointData().Initialize()
for name in ["Pres", "AsH3", "GaMe3", "CH4", "H2", "V"]:
    cells.GetCellData().RemoveArray(name)
write(cells, f"{data}/disk-out-ref/disk_out_ref_temp_cells.vtu", "appended", encode=False, compress=True, header=64)

# The first 100 tetrahedra of post.vtk (points renumbered in order of first use), uncompressed,
# in the three other array layouts.
ids = vtk.vtkIdList()
for c in range(100):
    ids.InsertNextId(c)
ex = vtk.vtkExtractCells()
ex.SetInputData(post)
ex.SetCellList(ids)
ex.Update()
part = ex.GetOutput()
part.GetPointData().RemoveArray("vtkOriginalPointIds")
part.GetCellData().RemoveArray("vtkOriginalCellIds")
write(part, f"{data}/post-tets/post100_binary.vtu", "binary", compress=False)
write(part, f"{data}/post-tets/post100_ascii.vtu", "ascii", compress=False)
write(part, f"{data}/post-tets/post100_base64.vtu", "appended", encode=True, compress=False, header=64)
