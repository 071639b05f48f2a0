"""Writes the legacy VTK fixtures of tests/loaders/fixtures/legacy/ with VTK's own writers.

    python3 -m venv /tmp/vtkenv && /tmp/vtkenv/bin/pip install vtk   # 9.7.2 was used
    /tmp/vtkenv/bin/python tests/loaders/gen/legacy_vtk.py

Every structured fixture (STRUCTURED_POINTS, RECTILINEAR_GRID, STRUCTURED_GRID; ASCII and
BINARY) comes with VTK's own conversion of it to an unstructured grid (vtkAppendFilter,
written as a legacy UNSTRUCTURED_GRID), so that the tests can check that both load and render
the same. Polyhedron files are written in the 4.2 form and in the 5.1 form (what
vtkUnstructuredGridWriter 9.x writes: the face stream inside CONNECTIVITY), and VTK's reader
reads each back into <name>.faces.json (the faces of every polyhedron as VTK sees them), the
reference the loader's `polyhedra` is tested against.
"""
import json
import math
import os

import vtk
from vtk.util.numpy_support import vtk_to_numpy

OUT = os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', 'fixtures', 'legacy')


def write(data, name, binary, version=None):
    """Writes `data` with the legacy writer of its type; version 42 or None (5.1)."""
    w = vtk.vtkDataSetWriter()
    w.SetInputData(data)
    w.SetFileName(os.path.join(OUT, name))
    if binary:
        w.SetFileTypeToBinary()
    if version is not None:
        w.SetFileVersion(version)
    assert w.Write() == 1, name


def to_unstructured(data):
    f = vtk.vtkAppendFilter()
    f.AddInputData(data)
    f.Update()
    return f.GetOutput()


def named(cls, name, ncomp=1):
    a = cls()
    a.SetName(name)
    a.SetNumberOfComponents(ncomp)
    return a


def add_point_arrays(data, f):
    """A scalar, a vector, a 9-component tensor, a normal and a 2-component field array, from f(x, y, z)."""
    n = data.GetNumberOfPoints()
    s = named(vtk.vtkFloatArray, 'temperature')
    v = named(vtk.vtkDoubleArray, 'velocity', 3)
    t = named(vtk.vtkFloatArray, 'stress', 9)
    nrm = named(vtk.vtkFloatArray, 'normal', 3)
    two = named(vtk.vtkFloatArray, 'pair', 2)
    for i in range(n):
        x, y, z = data.GetPoint(i)
        s.InsertNextValue(f(x, y, z))
        v.InsertNextTuple3(y - z, 2 * x + 0.5, x * y * z - 1)
        t.InsertNextTuple([x, y, z, y, 2 * x, 1, z, 1, x + y + z])
        r = math.sqrt(x * x + y * y + z * z) or 1.0
        nrm.InsertNextTuple3(x / r, y / r, z / r)
        two.InsertNextTuple2(x - y, z * 0.25)
    pd = data.GetPointData()
    pd.SetScalars(s)
    pd.SetVectors(v)
    pd.SetTensors(t)
    pd.SetNormals(nrm)
    pd.AddArray(two)


def add_cell_arrays(data):
    n = data.GetNumberOfCells()
    c = named(vtk.vtkIntArray, 'material')
    cv = named(vtk.vtkFloatArray, 'flux', 3)
    for i in range(n):
        c.InsertNextValue(1 + i % 3)
        cv.InsertNextTuple3(i, -i * 0.5, 2.0)
    strain = named(vtk.vtkFloatArray, 'strain', 6)  # a symmetric tensor: the writer's TENSORS6
    for i in range(n):
        strain.InsertNextTuple([i, 1, 2, 0.5 * i, -1, 3])
    data.GetCellData().SetScalars(c)
    data.GetCellData().SetVectors(cv)
    data.GetCellData().SetTensors(strain)


def field(x, y, z):
    return math.sin(1.3 * x) + y * y - 0.7 * z


def image():
    im = vtk.vtkImageData()
    im.SetDimensions(5, 4, 3)
    im.SetOrigin(-1.0, 0.5, 2.0)
    im.SetSpacing(0.5, 0.75, 1.25)
    add_point_arrays(im, field)
    add_cell_arrays(im)
    return im


def rectilinear():
    rg = vtk.vtkRectilinearGrid()
    coords = ([0.0, 0.3, 1.0, 1.1, 2.5], [-1.0, 0.0, 0.25, 2.0], [0.0, 0.5, 3.0])
    rg.SetDimensions(*[len(c) for c in coords])
    arrs = []
    for c in coords:
        a = vtk.vtkFloatArray()  # vtkAppendFilter's points are float: the same values on both sides
        for v in c:
            a.InsertNextValue(v)
        arrs.append(a)
    rg.SetXCoordinates(arrs[0])
    rg.SetYCoordinates(arrs[1])
    rg.SetZCoordinates(arrs[2])
    add_point_arrays(rg, field)
    add_cell_arrays(rg)
    return rg


def curvilinear(dims=(5, 4, 3)):
    """A sheared, bent block: no cell is axis-aligned."""
    sg = vtk.vtkStructuredGrid()
    sg.SetDimensions(*dims)
    pts = vtk.vtkPoints()
    for k in range(dims[2]):
        for j in range(dims[1]):
            for i in range(dims[0]):
                r = 1.0 + 0.4 * i
                a = 0.35 * j
                pts.InsertNextPoint(r * math.cos(a), r * math.sin(a), 0.6 * k + 0.1 * i)
    sg.SetPoints(pts)
    add_point_arrays(sg, field)
    add_cell_arrays(sg)
    return sg


def blanked():
    """A structured grid with two blanked cells and one blanked point (vtkGhostType)."""
    sg = curvilinear((4, 4, 3))
    sg.BlankCell(0)
    sg.BlankCell(7)
    sg.BlankPoint(sg.GetNumberOfPoints() - 1)
    assert sg.GetCellGhostArray() is not None and sg.GetPointGhostArray() is not None
    return sg


def flat():
    """An image one layer thick in z: quads only, no 3D cell."""
    im = vtk.vtkImageData()
    im.SetDimensions(4, 3, 1)
    add_point_arrays(im, field)
    return im


def colors():
    """uint8 RGB point scalars: the writer's COLOR_SCALARS (floats in [0, 1] in ASCII, bytes in binary)."""
    im = vtk.vtkImageData()
    im.SetDimensions(3, 3, 2)
    c = named(vtk.vtkUnsignedCharArray, 'rgb', 3)
    for i in range(im.GetNumberOfPoints()):
        c.InsertNextTuple3(i * 13 % 256, 255 - i * 7, 100 + i)
    im.GetPointData().SetScalars(c)
    # Float scalars with 3 components: the writer's "SCALARS uvw float 3".
    uvw = named(vtk.vtkFloatArray, 'uvw', 3)
    for i in range(im.GetNumberOfCells()):
        uvw.InsertNextTuple3(i + 0.5, -i, 2 * i)
    im.GetCellData().SetScalars(uvw)
    return im


def polyhedra():
    """A 2 x 2 x 1 block of cube polyhedra, a prism-shaped polyhedron on top, and a tetra."""
    pts = vtk.vtkPoints()
    for k in range(3):
        for j in range(3):
            for i in range(3):
                pts.InsertNextPoint(i, j, k * 0.8)
    apex = pts.InsertNextPoint(1.0, 1.0, 2.4)
    ug = vtk.vtkUnstructuredGrid()
    ug.SetPoints(pts)

    def pid(i, j, k):
        return i + 3 * (j + 3 * k)

    def cube(i, j, k):
        c = [pid(i, j, k), pid(i + 1, j, k), pid(i + 1, j + 1, k), pid(i, j + 1, k),
             pid(i, j, k + 1), pid(i + 1, j, k + 1), pid(i + 1, j + 1, k + 1), pid(i, j + 1, k + 1)]
        return [[c[0], c[3], c[2], c[1]], [c[4], c[5], c[6], c[7]], [c[0], c[1], c[5], c[4]],
                [c[1], c[2], c[6], c[5]], [c[2], c[3], c[7], c[6]], [c[3], c[0], c[4], c[7]]]

    def add_poly(faces):
        stream = vtk.vtkIdList()
        stream.InsertNextId(len(faces))
        for f in faces:
            stream.InsertNextId(len(f))
            for v in f:
                stream.InsertNextId(v)
        ug.InsertNextCell(vtk.VTK_POLYHEDRON, stream)

    for j in range(2):
        for i in range(2):
            add_poly(cube(i, j, 0))
    # A pyramid-like polyhedron over the top of cube (0,0): 4 triangles and the square base.
    b = [pid(0, 0, 1), pid(1, 0, 1), pid(1, 1, 1), pid(0, 1, 1)]
    add_poly([[b[0], b[3], b[2], b[1]]] + [[b[q], b[(q + 1) % 4], apex] for q in range(4)])
    ug.InsertNextCell(vtk.VTK_TETRA, 4, [pid(1, 1, 1), pid(2, 1, 1), pid(1, 2, 1), apex])
    s = named(vtk.vtkFloatArray, 'height')
    for i in range(ug.GetNumberOfPoints()):
        x, y, z = ug.GetPoint(i)
        s.InsertNextValue(z + 0.1 * x)
    ug.GetPointData().SetScalars(s)
    return ug


def read_back(path):
    """The dataset as VTK's reader reads it, every attribute as an array."""
    r = vtk.vtkDataSetReader()
    r.SetFileName(path)
    r.ReadAllScalarsOn()
    r.ReadAllVectorsOn()
    r.ReadAllTensorsOn()
    r.ReadAllNormalsOn()
    r.ReadAllColorScalarsOn()
    r.ReadAllFieldsOn()
    r.Update()
    return r.GetOutput()


def faces_as_read(name):
    """The faces of each polyhedron cell as VTK's reader sees them: {cell: [[ids...], ...]}."""
    ug = read_back(os.path.join(OUT, name))
    out = {}
    for c in range(ug.GetNumberOfCells()):
        if ug.GetCellType(c) != vtk.VTK_POLYHEDRON:
            continue
        cell = ug.GetCell(c)
        out[str(c)] = [[cell.GetFace(f).GetPointId(q) for q in range(cell.GetFace(f).GetNumberOfPoints())]
                       for f in range(cell.GetNumberOfFaces())]
    return out


REAL = ['texThres.vtk', 'VectorAnimation__vecAnim1.vtk', 'Cells__HexagonalPrism.vtk', 'Cells__Line.vtk',
        'Cells__Pyramid.vtk', 'Cells__TriangleStrip.vtk', 'Cells__Wedge.vtk', 'Quadratic__CylinderLinear.vtk']


def real_reference(folder):
    """What VTK's reader sees in the project's real legacy files (../shared/data/formats)."""
    out = {}
    for name in REAL:
        d = read_back(os.path.join(folder, name))
        types = {}
        for c in range(d.GetNumberOfCells()):
            t = str(d.GetCellType(c))
            types[t] = types.get(t, 0) + 1
        arrays = []
        for assoc, fd in (('point', d.GetPointData()), ('cell', d.GetCellData())):
            for a in range(fd.GetNumberOfArrays()):
                arr = fd.GetArray(a)
                v = vtk_to_numpy(arr).reshape(-1)
                arrays.append({'name': arr.GetName(), 'association': assoc, 'components': arr.GetNumberOfComponents(),
                               'first': [float(x) for x in v[:8]], 'min': float(v.min()), 'max': float(v.max())})
        out[name] = {'dataset': d.GetClassName(), 'points': d.GetNumberOfPoints(), 'cellTypes': types,
                     'bounds': list(d.GetBounds()), 'arrays': arrays}
    return out


def main():
    os.makedirs(OUT, exist_ok=True)
    structured = {'image': image(), 'rectilinear': rectilinear(), 'curvilinear': curvilinear(), 'blanked': blanked()}
    for name, data in structured.items():
        ug = to_unstructured(data)
        for binary in (False, True):
            enc = 'binary' if binary else 'ascii'
            write(data, f'{name}_{enc}.vtk', binary)
            write(ug, f'{name}_{enc}_ug.vtk', binary)
    write(image(), 'image_ascii_4.2.vtk', False, 42)
    write(curvilinear(), 'curvilinear_binary_4.2.vtk', True, 42)
    write(flat(), 'flat_ascii.vtk', False)
    write(colors(), 'colors_ascii.vtk', False)
    write(colors(), 'colors_binary.vtk', True)
    poly = polyhedra()
    for name, binary, version in [('poly_ascii_4.2.vtk', False, 42), ('poly_binary_4.2.vtk', True, 42),
                                  ('poly_ascii_5.1.vtk', False, None), ('poly_binary_5.1.vtk', True, None)]:
        write(poly, name, binary, version)
        with open(os.path.join(OUT, name.replace('.vtk', '.faces.json')), 'w') as f:
            json.dump(faces_as_read(name), f)
    # The arrays as VTK's reader reads them back, for the tests' reference values.
    ref = {}
    for name in ['image_ascii.vtk', 'curvilinear_binary.vtk']:
        d = read_back(os.path.join(OUT, name))
        arrays = {}
        for assoc, fd in (('point', d.GetPointData()), ('cell', d.GetCellData())):
            for a in range(fd.GetNumberOfArrays()):
                arr = fd.GetArray(a)
                arrays[f'{assoc}:{arr.GetName()}'] = {
                    'components': arr.GetNumberOfComponents(),
                    'values': [float(x) for x in vtk_to_numpy(arr).reshape(-1)],
                }
        ref[name] = arrays
    with open(os.path.join(OUT, 'arrays.json'), 'w') as f:
        json.dump(ref, f)
    real = os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', '..', '..', '..', 'shared', 'data', 'formats')
    with open(os.path.join(OUT, 'real.json'), 'w') as f:
        json.dump(real_reference(real), f, indent=1)


if __name__ == '__main__':
    main()
