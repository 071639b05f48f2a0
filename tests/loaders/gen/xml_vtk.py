"""Writes the VTK XML fixtures of tests/loaders/fixtures/xml/ with VTK's own writers.

    pip install vtk meshio   # vtk 9.7.2, meshio 5.3.5 when written
    python3 tests/loaders/gen/xml_vtk.py

For every structured kind (ImageData .vti, StructuredGrid .vts, RectilinearGrid .vtr) it
writes one small dataset in each encoding the XML writers have, and VTK's own conversion of
it to an unstructured grid (vtkAppendFilter -> .vtu), which the tests compare against. Then:
pieces in one file and parallel files (.pvti/.pvts/.pvtr/.pvtu, with ghost cells), a
multiblock (.vtm, nested), a time series (.pvd: VTK has no writer for it, so this script
writes its few lines; the steps are VTK-written .vtu files), polyhedra in VTK 9.4+'s form
(VTK's writer) and in the older faces/faceoffsets form (meshio's writer), blanked cells,
and VTK's conversion of the real multicomb_0.vts of ../shared/data/formats.
"""
import math
import os
import sys

import vtk
from vtk.util import numpy_support as ns  # noqa: F401  (vtk's numpy bridge, used by meshio too)

OUT = os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', 'fixtures', 'xml')
SHARED = os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', '..', '..', '..', 'shared', 'data', 'formats')

# Encodings: (name, configure(writer)).
ENCODINGS = [
    ('ascii', lambda w: w.SetDataModeToAscii()),
    ('binary', lambda w: (w.SetDataModeToBinary(), w.SetCompressorTypeToNone())),
    ('binary_zlib', lambda w: (w.SetDataModeToBinary(), w.SetCompressorTypeToZLib())),
    ('binary_zlib_uint64', lambda w: (w.SetDataModeToBinary(), w.SetCompressorTypeToZLib(), w.SetHeaderTypeToUInt64())),
    ('appended_raw', lambda w: (w.SetDataModeToAppended(), w.EncodeAppendedDataOff(), w.SetCompressorTypeToNone())),
    ('appended_raw_zlib', lambda w: (w.SetDataModeToAppended(), w.EncodeAppendedDataOff(), w.SetCompressorTypeToZLib())),
    ('appended_base64_uint64', lambda w: (w.SetDataModeToAppended(), w.EncodeAppendedDataOn(), w.SetCompressorTypeToNone(), w.SetHeaderTypeToUInt64())),
    ('bigendian_appended_raw_zlib', lambda w: (w.SetDataModeToAppended(), w.EncodeAppendedDataOff(), w.SetCompressorTypeToZLib(), w.SetByteOrderToBigEndian())),
    ('bigendian_binary_uint64', lambda w: (w.SetDataModeToBinary(), w.SetCompressorTypeToNone(), w.SetByteOrderToBigEndian(), w.SetHeaderTypeToUInt64())),
]

WRITERS = {
    'vti': vtk.vtkXMLImageDataWriter,
    'vts': vtk.vtkXMLStructuredGridWriter,
    'vtr': vtk.vtkXMLRectilinearGridWriter,
    'vtu': vtk.vtkXMLUnstructuredGridWriter,
}


def path(name):
    return os.path.join(OUT, name)


def write(data, name, configure=None, writer=None):
    w = (writer or WRITERS[name.rsplit('.', 1)[1]])()
    w.SetInputData(data)
    w.SetFileName(path(name))
    (configure or ENCODINGS[0][1])(w)
    if not w.Write():
        sys.exit(f'writing {name} failed')


def to_vtu(data, name):
    """VTK's own conversion of a dataset to an unstructured grid, written as ascii .vtu."""
    f = vtk.vtkAppendFilter()
    f.SetOutputPointsPrecision(vtk.vtkAlgorithm.DOUBLE_PRECISION)  # the image's points as computed
    f.AddInputData(data)
    f.Update()
    write(f.GetOutput(), name)


def add_arrays(ds, npts, ncells):
    """temp: point scalar (Float32); vel: point vector (Float64); mat: cell scalar (Int32); T6: point tensor."""
    temp = vtk.vtkFloatArray()
    temp.SetName('temp')
    vel = vtk.vtkDoubleArray()
    vel.SetName('vel')
    vel.SetNumberOfComponents(3)
    t6 = vtk.vtkFloatArray()
    t6.SetName('stress')
    t6.SetNumberOfComponents(6)
    for i in range(npts):
        x, y, z = ds.GetPoint(i)
        temp.InsertNextValue(math.sin(x) + 2 * y - 0.5 * z * z)
        vel.InsertNextTuple3(y, -x, 0.25 * i)
        t6.InsertNextTuple6(x, y, z, x * y, y * z, x * z)
    mat = vtk.vtkIntArray()
    mat.SetName('mat')
    for c in range(ncells):
        mat.InsertNextValue(c % 5 + 1)
    ds.GetPointData().AddArray(temp)
    ds.GetPointData().AddArray(vel)
    ds.GetPointData().AddArray(t6)
    ds.GetCellData().AddArray(mat)


def image():
    im = vtk.vtkImageData()
    im.SetDimensions(5, 4, 3)
    im.SetOrigin(0.5, -1.0, 2.0)
    im.SetSpacing(0.5, 0.25, 1.0)
    add_arrays(im, im.GetNumberOfPoints(), im.GetNumberOfCells())
    return im


def image_rotated():
    """An image with a Direction matrix (a rotation about z) and an extent not starting at 0."""
    im = vtk.vtkImageData()
    im.SetExtent(2, 5, -1, 1, 0, 2)
    im.SetOrigin(1.0, 0.0, -1.0)
    im.SetSpacing(0.5, 0.75, 0.5)
    c, s = math.cos(0.5), math.sin(0.5)
    im.SetDirectionMatrix(c, -s, 0, s, c, 0, 0, 0, 1)
    add_arrays(im, im.GetNumberOfPoints(), im.GetNumberOfCells())
    return im


def structured():
    sg = vtk.vtkStructuredGrid()
    nx, ny, nz = 4, 3, 3
    sg.SetDimensions(nx, ny, nz)
    pts = vtk.vtkPoints()
    for k in range(nz):
        for j in range(ny):
            for i in range(nx):
                r = 1.0 + 0.5 * i
                a = 0.4 * j
                pts.InsertNextPoint(r * math.cos(a), r * math.sin(a), 0.7 * k + 0.1 * i * j)
    sg.SetPoints(pts)
    add_arrays(sg, sg.GetNumberOfPoints(), sg.GetNumberOfCells())
    return sg


def rectilinear():
    rg = vtk.vtkRectilinearGrid()
    xs, ys, zs = [0.0, 0.5, 1.5, 3.0], [-1.0, 0.0, 0.25], [2.0, 2.5, 4.0, 4.25]
    rg.SetDimensions(len(xs), len(ys), len(zs))
    for setter, vals in ((rg.SetXCoordinates, xs), (rg.SetYCoordinates, ys), (rg.SetZCoordinates, zs)):
        a = vtk.vtkDoubleArray()
        for v in vals:
            a.InsertNextValue(v)
        setter(a)
    add_arrays(rg, rg.GetNumberOfPoints(), rg.GetNumberOfCells())
    return rg


def wavelet(extent=(0, 6, 0, 5, 0, 4)):
    """VTK's wavelet source: streams by extent, so writers can split it into pieces."""
    src = vtk.vtkRTAnalyticSource()
    src.SetWholeExtent(*extent)
    return src


def pieces_and_parallel():
    # The whole wavelet, for comparison.
    src = wavelet()
    src.Update()
    write(src.GetOutput(), 'wavelet.vti', ENCODINGS[2][1])
    # Three Pieces in one .vti (the writer splits the extent).
    w = vtk.vtkXMLImageDataWriter()
    w.SetInputConnection(src.GetOutputPort())
    w.SetNumberOfPieces(3)
    w.SetFileName(path('wavelet_3pieces.vti'))
    w.SetDataModeToAscii()
    w.Write()
    # Parallel image, structured and rectilinear grids: three piece files each.
    conv = {
        'pvti': (vtk.vtkXMLPImageDataWriter, src.GetOutputPort()),
    }
    sg = vtk.vtkImageDataToPointSet()  # image -> vtkStructuredGrid, piece-aware
    sg.SetInputConnection(src.GetOutputPort())
    conv['pvts'] = (vtk.vtkXMLPStructuredGridWriter, sg.GetOutputPort())
    rg = vtk.vtkImageDataToRectilinearGrid() if hasattr(vtk, 'vtkImageDataToRectilinearGrid') else None
    if rg is not None:
        rg.SetInputConnection(src.GetOutputPort())
        conv['pvtr'] = (vtk.vtkXMLPRectilinearGridWriter, rg.GetOutputPort())
    tets = vtk.vtkDataSetTriangleFilter()
    tets.SetInputConnection(src.GetOutputPort())
    conv['pvtu'] = (vtk.vtkXMLPUnstructuredGridWriter, tets.GetOutputPort())
    for ext, (cls, port) in conv.items():
        w = cls()
        w.SetInputConnection(port)
        w.SetNumberOfPieces(3)
        w.SetStartPiece(0)
        w.SetEndPiece(2)
        w.SetFileName(path(f'wavelet.{ext}'))
        ENCODINGS[5][1](w)
        w.Write()
    # The whole structured grid and tetrahedra, for comparison, from fresh pipelines (the
    # writers above left their pipelines' outputs at the last piece).
    whole = wavelet()  # held: the pipeline does not keep its source alive
    sg = vtk.vtkImageDataToPointSet()
    sg.SetInputConnection(whole.GetOutputPort())
    sg.Update()
    write(sg.GetOutput(), 'wavelet.vts', ENCODINGS[2][1])
    src = wavelet()
    tets = vtk.vtkDataSetTriangleFilter()
    tets.SetInputConnection(src.GetOutputPort())
    if rg is None:
        # No piece-aware image-to-rectilinear filter: two VTK-written .vtr pieces (VOIs of one
        # rectilinear grid, sharing the x = 3 layer) and the .pvtr naming them, written here.
        rect = vtk.vtkRectilinearGrid()
        src.Update()
        dims = src.GetOutput().GetDimensions()
        rect.SetDimensions(*dims)
        for setter, n in ((rect.SetXCoordinates, dims[0]), (rect.SetYCoordinates, dims[1]), (rect.SetZCoordinates, dims[2])):
            a = vtk.vtkDoubleArray()
            for v in range(n):
                a.InsertNextValue(v * v * 0.25 + v)
            setter(a)
        rect.GetPointData().AddArray(src.GetOutput().GetPointData().GetArray('RTData'))
        write(rect, 'wavelet.vtr', ENCODINGS[2][1])
        exts = [(0, 3, 0, 5, 0, 4), (3, 6, 0, 5, 0, 4)]
        for i, e in enumerate(exts):
            voi = vtk.vtkExtractRectilinearGrid()
            voi.SetInputData(rect)
            voi.SetVOI(*e)
            voi.Update()
            write(voi.GetOutput(), f'wavelet_{i}.vtr', ENCODINGS[5][1])
        with open(path('wavelet.pvtr'), 'w') as f:
            f.write('<?xml version="1.0"?>\n<VTKFile type="PRectilinearGrid" version="0.1" byte_order="LittleEndian">\n')
            f.write(f'  <PRectilinearGrid WholeExtent="0 {dims[0] - 1} 0 {dims[1] - 1} 0 {dims[2] - 1}" GhostLevel="0">\n')
            f.write('    <PPointData><PDataArray type="Float32" Name="RTData"/></PPointData>\n')
            f.write('    <PCoordinates><PDataArray type="Float64"/><PDataArray type="Float64"/><PDataArray type="Float64"/></PCoordinates>\n')
            for i, e in enumerate(exts):
                f.write(f'    <Piece Extent="{" ".join(map(str, e))}" Source="wavelet_{i}.vtr"/>\n')
            f.write('  </PRectilinearGrid>\n</VTKFile>\n')
    else:
        rg.Update()
        write(rg.GetOutput(), 'wavelet.vtr', ENCODINGS[2][1])
    tets.Update()
    write(tets.GetOutput(), 'wavelet_tets.vtu', ENCODINGS[2][1])
    # Parallel unstructured pieces with one ghost level: duplicate cells marked in vtkGhostType.
    w = vtk.vtkXMLPUnstructuredGridWriter()
    w.SetInputConnection(tets.GetOutputPort())
    w.SetNumberOfPieces(2)
    w.SetStartPiece(0)
    w.SetEndPiece(1)
    w.SetGhostLevel(1)
    w.SetFileName(path('wavelet_ghost.pvtu'))
    ENCODINGS[2][1](w)
    w.Write()


def multiblock():
    mb = vtk.vtkMultiBlockDataSet()
    inner = vtk.vtkMultiBlockDataSet()
    im = image()
    sg = structured()
    rg = rectilinear()
    mb.SetBlock(0, im)
    mb.GetMetaData(0).Set(vtk.vtkCompositeDataSet.NAME(), 'image')
    inner.SetBlock(0, sg)
    inner.GetMetaData(0).Set(vtk.vtkCompositeDataSet.NAME(), 'curved')
    inner.SetBlock(1, rg)
    inner.GetMetaData(1).Set(vtk.vtkCompositeDataSet.NAME(), 'rect')
    mb.SetBlock(1, inner)
    mb.GetMetaData(1).Set(vtk.vtkCompositeDataSet.NAME(), 'inner')
    w = vtk.vtkXMLMultiBlockDataWriter()
    w.SetInputData(mb)
    w.SetFileName(path('blocks.vtm'))
    w.SetDataModeToAscii()
    w.Write()
    for ds, name in ((im, 'blocks_ref_image.vtu'), (sg, 'blocks_ref_curved.vtu'), (rg, 'blocks_ref_rect.vtu')):
        to_vtu(ds, name)


def time_series():
    """Three steps of one tetrahedral mesh with a changing 'temp'; the .pvd lists them out of order."""
    os.makedirs(path('series'), exist_ok=True)
    src = wavelet((0, 3, 0, 3, 0, 3))
    tets = vtk.vtkDataSetTriangleFilter()
    tets.SetInputConnection(src.GetOutputPort())
    tets.Update()
    steps = [(0.0, 'series/step_0.vtu'), (0.5, 'series/step_1.vtu'), (1.25, 'series/step_2.vtu')]
    for k, (t, name) in enumerate(steps):
        ug = vtk.vtkUnstructuredGrid()
        ug.DeepCopy(tets.GetOutput())
        a = vtk.vtkFloatArray()
        a.SetName('temp')
        for i in range(ug.GetNumberOfPoints()):
            a.InsertNextValue(10 * k + i * 0.5)
        ug.GetPointData().AddArray(a)
        write(ug, name, ENCODINGS[1][1])
    with open(path('series.pvd'), 'w') as f:
        f.write('<?xml version="1.0"?>\n<VTKFile type="Collection" version="0.1">\n  <Collection>\n')
        for t, name in (steps[1], steps[0], steps[2]):
            f.write(f'    <DataSet timestep="{t}" part="0" file="{name}"/>\n')
        f.write('  </Collection>\n</VTKFile>\n')


def hex_faces(o):
    return [[o + 0, o + 3, o + 2, o + 1], [o + 4, o + 5, o + 6, o + 7], [o + 0, o + 1, o + 5, o + 4],
            [o + 1, o + 2, o + 6, o + 5], [o + 2, o + 3, o + 7, o + 6], [o + 3, o + 0, o + 4, o + 7]]


def polyhedra():
    """Two cubes as polyhedra sharing a face, next to a tetrahedron; 9.4+ form by VTK, old form by meshio."""
    pts = [(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0), (0, 0, 1), (1, 0, 1), (1, 1, 1), (0, 1, 1),
           (2, 0, 0), (2, 1, 0), (2, 0, 1), (2, 1, 1), (0, 0, 2)]
    cube2 = [1, 8, 9, 2, 5, 10, 11, 6]
    cube2_faces = [[1, 2, 9, 8], [5, 10, 11, 6], [1, 8, 10, 5], [8, 9, 11, 10], [9, 2, 6, 11], [2, 1, 5, 6]]
    ug = vtk.vtkUnstructuredGrid()
    p = vtk.vtkPoints()
    for x in pts:
        p.InsertNextPoint(x)
    ug.SetPoints(p)
    for cell, faces in ((list(range(8)), hex_faces(0)), (cube2, cube2_faces)):
        stream = vtk.vtkIdList()
        stream.InsertNextId(len(faces))
        for f in faces:
            stream.InsertNextId(len(f))
            for i in f:
                stream.InsertNextId(i)
        ug.InsertNextCell(42, stream)
    ug.InsertNextCell(10, 4, [4, 5, 7, 12])
    t = vtk.vtkFloatArray()
    t.SetName('temp')
    for i in range(len(pts)):
        t.InsertNextValue(float(i))
    ug.GetPointData().AddArray(t)
    write(ug, 'poly_vtk94.vtu', ENCODINGS[0][1])
    write(ug, 'poly_vtk94_appended_zlib.vtu', ENCODINGS[5][1])
    # The same cells as hexahedra, for comparison.
    hx = vtk.vtkUnstructuredGrid()
    hx.SetPoints(p)
    hx.InsertNextCell(12, 8, list(range(8)))
    hx.InsertNextCell(12, 8, cube2)
    hx.InsertNextCell(10, 4, [4, 5, 7, 12])
    hx.GetPointData().AddArray(t)
    write(hx, 'poly_as_hex.vtu', ENCODINGS[0][1])
    try:
        import meshio
        import numpy as np
    except ImportError:
        print('meshio missing: poly_legacy.vtu not written')
        return
    # meshio writes polyhedra only on their own: the two cubes, against the same as hexahedra.
    mesh = meshio.Mesh(np.array(pts, dtype=float),
                       [('polyhedron8', [[np.array(f) for f in hex_faces(0)], [np.array(f) for f in cube2_faces]])],
                       point_data={'temp': np.arange(len(pts), dtype=np.float32)})
    meshio.write(path('poly_legacy.vtu'), mesh, binary=False)
    hx2 = vtk.vtkUnstructuredGrid()
    hx2.SetPoints(p)
    hx2.InsertNextCell(12, 8, list(range(8)))
    hx2.InsertNextCell(12, 8, cube2)
    hx2.GetPointData().AddArray(t)
    write(hx2, 'poly_legacy_as_hex.vtu', ENCODINGS[0][1])


def blanked():
    """An image with two blanked cells (vtkGhostType HIDDENCELL) and one hidden point."""
    im = image()
    im.BlankCell(3)
    im.BlankCell(10)
    im.BlankPoint(59)  # the last point: hides the one cell that uses it
    write(im, 'blanked.vti', ENCODINGS[2][1])


def multicomb():
    r = vtk.vtkXMLStructuredGridReader()
    r.SetFileName(os.path.join(SHARED, 'multicomb_0.vts'))
    r.Update()
    to_vtu(r.GetOutput(), 'multicomb_0_ref.vtu')


def main():
    os.makedirs(OUT, exist_ok=True)
    datasets = {'vti': image(), 'vts': structured(), 'vtr': rectilinear()}
    for ext, ds in datasets.items():
        for enc, configure in ENCODINGS:
            write(ds, f'{ext[2]}_{enc}.{ext}', configure)
        to_vtu(ds, f'{ext[2]}_ref.vtu')
    rot = image_rotated()
    write(rot, 'i_rotated.vti', ENCODINGS[1][1])
    to_vtu(rot, 'i_rotated_ref.vtu')
    pieces_and_parallel()
    multiblock()
    time_series()
    polyhedra()
    blanked()
    multicomb()
    print('vtk', vtk.vtkVersion.GetVTKVersion())


main()
