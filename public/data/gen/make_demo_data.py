#!/usr/bin/env python3
"""The demo's generated datasets (public/data) and the browser tests' collection fixtures
(tests/browser/fixtures), written by VTK's own XML writers and by Gmsh.

    python3 -m venv /tmp/vv && /tmp/vv/bin/pip install vtk gmsh   # vtk 9.7.2, gmsh 4.15.2 used
    /tmp/vv/bin/python public/data/gen/make_demo_data.py

Outputs (each small, so the demo can be served from the repository):
  public/data/series/pulse.pvd + pulse_0..4.vtu  time series: a Gaussian pulse moving through a hexahedral block
  public/data/quadratic_sphere.vtu               quadratic tetrahedra (VTK 24) of a ball, scalar cos(3x) cos(3y) cos(3z)
  public/data/torus.msh                          Gmsh MSH 4.1 ASCII tetrahedra of a torus with a $NodeData field
  tests/browser/fixtures/pieces/block.pvtu + block_0.vtu, block_1.vtu    a .pvtu of two pieces (64 voxels)
  tests/browser/fixtures/pieces/blocks.vtm + blocks/*.vtu                 a .vtm of two blocks in a sub-folder
"""
import math
import os

import gmsh
import vtk
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
PUBLIC = os.path.dirname(HERE)
REPO = os.path.dirname(os.path.dirname(PUBLIC))
FIXTURES = os.path.join(REPO, 'tests', 'browser', 'fixtures', 'pieces')


def hex_block(n, lo=-1.0, hi=1.0):
    """An n x n x n block of hexahedra (VTK_HEXAHEDRON) as a vtkUnstructuredGrid."""
    image = vtk.vtkImageData()
    image.SetDimensions(n + 1, n + 1, n + 1)
    step = (hi - lo) / n
    image.SetOrigin(lo, lo, lo)
    image.SetSpacing(step, step, step)
    grid = vtk.vtkUnstructuredGrid()
    points = vtk.vtkPoints()
    points.SetDataTypeToFloat()
    for i in range(image.GetNumberOfPoints()):
        points.InsertNextPoint(image.GetPoint(i))
    grid.SetPoints(points)
    m = n + 1
    idx = lambda i, j, k: i + m * (j + m * k)
    for k in range(n):
        for j in range(n):
            for i in range(n):
                ids = [idx(i, j, k), idx(i + 1, j, k), idx(i + 1, j + 1, k), idx(i, j + 1, k),
                       idx(i, j, k + 1), idx(i + 1, j, k + 1), idx(i + 1, j + 1, k + 1), idx(i, j + 1, k + 1)]
                grid.InsertNextCell(vtk.VTK_HEXAHEDRON, 8, ids)
    return grid


def point_array(grid, name, f):
    arr = vtk.vtkFloatArray()
    arr.SetName(name)
    for i in range(grid.GetNumberOfPoints()):
        arr.InsertNextValue(f(*grid.GetPoint(i)))
    grid.GetPointData().AddArray(arr)
    return arr


def write_vtu(grid, path):
    w = vtk.vtkXMLUnstructuredGridWriter()
    w.SetFileName(path)
    w.SetInputData(grid)
    w.SetDataModeToAppended()
    w.SetCompressorTypeToZLib()
    if not w.Write():
        raise SystemExit(f'cannot write {path}')


def time_series():
    folder = os.path.join(PUBLIC, 'series')
    os.makedirs(folder, exist_ok=True)
    times = [0.0, 0.25, 0.5, 0.75, 1.0]
    entries = []
    for step, t in enumerate(times):
        grid = hex_block(10)
        cx = -0.6 + 1.2 * t
        point_array(grid, 'pulse', lambda x, y, z: math.exp(-((x - cx) ** 2 + y * y + z * z) / 0.18))
        name = f'pulse_{step}.vtu'
        write_vtu(grid, os.path.join(folder, name))
        entries.append(f'    <DataSet timestep="{t:g}" group="" part="0" file="{name}"/>')
    # VTK's Collection format (what ParaView's and vtkPVDReader read), as ParaView writes it.
    with open(os.path.join(folder, 'pulse.pvd'), 'w') as f:
        f.write('<?xml version="1.0"?>\n<VTKFile type="Collection" version="0.1" byte_order="LittleEndian">\n'
                '  <Collection>\n' + '\n'.join(entries) + '\n  </Collection>\n</VTKFile>\n')


def gmsh_ball(order, size):
    gmsh.initialize()
    gmsh.option.setNumber('General.Terminal', 0)
    gmsh.model.add('ball')
    gmsh.model.occ.addSphere(0, 0, 0, 1)
    gmsh.model.occ.synchronize()
    gmsh.option.setNumber('Mesh.MeshSizeMax', size)
    gmsh.model.mesh.generate(3)
    gmsh.model.mesh.setOrder(order)


# Gmsh's 10-node tetrahedron lists edges 01 12 20 30 32 31; VTK's 01 12 20 03 13 23.
GMSH_TET10_TO_VTK = [0, 1, 2, 3, 4, 5, 6, 7, 9, 8]


def quadratic_ball():
    gmsh_ball(2, 0.35)
    tags, coords, _ = gmsh.model.mesh.getNodes()
    index = {int(t): i for i, t in enumerate(tags)}
    etypes, _, enodes = gmsh.model.mesh.getElements(3)
    grid = vtk.vtkUnstructuredGrid()
    points = vtk.vtkPoints()
    for i in range(len(tags)):
        points.InsertNextPoint(coords[3 * i], coords[3 * i + 1], coords[3 * i + 2])
    grid.SetPoints(points)
    for et, nodes in zip(etypes, enodes):
        if et != 11:  # 10-node tetrahedron
            raise SystemExit(f'unexpected Gmsh element type {et}')
        for c in range(len(nodes) // 10):
            g = [index[int(n)] for n in nodes[10 * c:10 * c + 10]]
            grid.InsertNextCell(vtk.VTK_QUADRATIC_TETRA, 10, [g[j] for j in GMSH_TET10_TO_VTK])
    gmsh.finalize()
    point_array(grid, 'wave', lambda x, y, z: math.cos(3 * x) * math.cos(3 * y) * math.cos(3 * z))
    # Every cell must have positive volume in VTK's order (a wrong permutation would not).
    for c in range(grid.GetNumberOfCells()):
        p = [np.array(grid.GetPoint(grid.GetCell(c).GetPointId(j))) for j in range(4)]
        if np.dot(np.cross(p[1] - p[0], p[2] - p[0]), p[3] - p[0]) <= 0:
            raise SystemExit(f'cell {c} is inverted')
    write_vtu(grid, os.path.join(PUBLIC, 'quadratic_sphere.vtu'))
    return grid.GetNumberOfCells(), grid.GetNumberOfPoints()


def torus_msh():
    gmsh.initialize()
    gmsh.option.setNumber('General.Terminal', 0)
    gmsh.model.add('torus')
    gmsh.model.occ.addTorus(0, 0, 0, 1.0, 0.4)
    gmsh.model.occ.synchronize()
    vol = gmsh.model.getEntities(3)
    gmsh.model.addPhysicalGroup(3, [v[1] for v in vol], 1, 'ring')
    gmsh.option.setNumber('Mesh.MeshSizeMax', 0.22)
    gmsh.model.mesh.generate(3)
    tags, coords, _ = gmsh.model.mesh.getNodes()
    xyz = np.asarray(coords).reshape(-1, 3)
    # The angle around the ring times the distance from the tube's core: a spiral pattern.
    angle = np.arctan2(xyz[:, 1], xyz[:, 0])
    core = np.hypot(np.hypot(xyz[:, 0], xyz[:, 1]) - 1.0, xyz[:, 2])
    values = (np.sin(3 * angle) * 0.5 + 0.5) * (1 - core / 0.4)
    view = gmsh.view.add('swirl')
    gmsh.view.addHomogeneousModelData(view, 0, 'torus', 'NodeData', tags, values.tolist(), 0.0, 1)
    gmsh.option.setNumber('Mesh.MshFileVersion', 4.1)
    gmsh.option.setNumber('Mesh.Binary', 0)
    path = os.path.join(PUBLIC, 'torus.msh')
    gmsh.write(path)
    gmsh.option.setNumber('PostProcessing.SaveMesh', 0)
    gmsh.view.write(view, path, True)  # appends the $NodeData section
    torus_scene(xyz, values)
    ntets = sum(len(n) // 4 for t, n in zip(*gmsh.model.mesh.getElements(3)[::2]) if t == 4)
    gmsh.finalize()
    return ntets, len(tags)


SCENES = os.path.join(PUBLIC, '..', 'scenes')


def bounds_range(grid, name):
    return list(grid.GetBounds()), list(grid.GetPointData().GetArray(name).GetRange())


def read_xml(path):
    r = vtk.vtkXMLGenericDataObjectReader()
    r.SetFileName(path)
    r.Update()
    return r.GetOutput()


def write_scene(scene_id, bounds, value_range, direction=(1.0, -1.4, 0.9), depth=12.0):
    """A scene's camera (perspective 30 degrees, looking at the box centre from `direction`,
    the bounding sphere a little cropped: boxes are smaller than their sphere) and TF (Cool to Warm, opacity rising with the
    value, optical depth `depth` across the diagonal at the top) in the contract's JSON."""
    import json
    lo, hi = value_range
    c = [(bounds[0] + bounds[1]) / 2, (bounds[2] + bounds[3]) / 2, (bounds[4] + bounds[5]) / 2]
    diag = math.dist(bounds[0::2], bounds[1::2])
    d = np.asarray(direction) / np.linalg.norm(direction)
    dist = 0.85 * (diag / 2) / math.sin(math.radians(15))
    camera = {'eye': [round(c[i] + d[i] * dist, 6) for i in range(3)], 'target': [round(v, 6) for v in c],
              'up': [0, 0, 1], 'projection': 'perspective', 'fovy': 30}
    ramp = [(0.0, (0.231373, 0.298039, 0.752941), 0.0), (0.5, (0.865, 0.865, 0.865), 0.3), (1.0, (0.705882, 0.0156863, 0.14902), 1.0)]
    tf = {'points': [[round(lo + x * (hi - lo), 6), *rgb, tau] for x, rgb, tau in ramp], 'scale': round(depth / diag, 6)}
    for suffix, value in (('camera', camera), ('tf', tf)):
        with open(os.path.join(SCENES, f'{scene_id}.{suffix}.json'), 'w') as f:
            json.dump(value, f, indent=2)
            f.write('\n')


def scenes():
    write_scene('multicomb', *bounds_range(read_xml(os.path.join(PUBLIC, 'multicomb_0.vts')), 'Density'), direction=(1.0, -1.4, 0.9))
    write_scene('quadratic_sphere', *bounds_range(read_xml(os.path.join(PUBLIC, 'quadratic_sphere.vtu')), 'wave'))
    # The series' TF spans every step's range, so that steps compare.
    grids = [read_xml(os.path.join(PUBLIC, 'series', f'pulse_{i}.vtu')) for i in range(5)]
    ranges = [g.GetPointData().GetArray('pulse').GetRange() for g in grids]
    write_scene('pulse', list(grids[0].GetBounds()), [min(r[0] for r in ranges), max(r[1] for r in ranges)])


def torus_scene(xyz, values):
    b = [xyz[:, 0].min(), xyz[:, 0].max(), xyz[:, 1].min(), xyz[:, 1].max(), xyz[:, 2].min(), xyz[:, 2].max()]
    write_scene('torus', [float(v) for v in b], [float(values.min()), float(values.max())], direction=(0.6, -1.0, 1.4))


def pieces():
    os.makedirs(os.path.join(FIXTURES, 'blocks'), exist_ok=True)
    # Pieces as VTK's parallel writer makes them: it asks the pipeline for each piece, and the
    # wavelet source answers with half of its extent (4x4x4 voxels in all, 'RTData').
    source = vtk.vtkRTAnalyticSource()
    source.SetWholeExtent(0, 4, 0, 4, 0, 4)
    to_grid = vtk.vtkAppendFilter()
    to_grid.SetInputConnection(source.GetOutputPort())
    w = vtk.vtkXMLPUnstructuredGridWriter()
    w.SetFileName(os.path.join(FIXTURES, 'block.pvtu'))
    w.SetInputConnection(to_grid.GetOutputPort())
    w.SetNumberOfPieces(2)
    w.SetStartPiece(0)
    w.SetEndPiece(1)
    w.SetDataModeToAscii()
    if not w.Write():
        raise SystemExit('cannot write block.pvtu')
    mb = vtk.vtkMultiBlockDataSet()
    for b, shift in enumerate((0.0, 2.5)):
        g = hex_block(3, -1 + shift, 1 + shift)
        point_array(g, 'r', lambda x, y, z: math.sqrt(x * x + y * y + z * z))
        mb.SetBlock(b, g)
    m = vtk.vtkXMLMultiBlockDataWriter()
    m.SetFileName(os.path.join(FIXTURES, 'blocks.vtm'))
    m.SetInputData(mb)
    m.SetDataModeToAscii()
    if not m.Write():
        raise SystemExit('cannot write blocks.vtm')


if __name__ == '__main__':
    time_series()
    print('quadratic ball: %d cells, %d points' % quadratic_ball())
    print('torus: %d tetrahedra, %d nodes' % torus_msh())
    scenes()
    pieces()
