#!/usr/bin/env python3
"""
Writes the fixtures of tests/loaders/cells*.test.ts into tests/loaders/fixtures/cells/, with
VTK's own classes (pip install vtk; vtk 9.7.2 was used):

- node_orders.json: for each higher-order cell type (and Lagrange order; and the 15-node
  Lagrange tetra and 21-node Lagrange wedge, keys 71_n15 and 73_n21) zsweep subdivides,
  VTK's parametric coordinates of its nodes in VTK's order (vtkCell.GetParametricCoords), so
  the node orders in web/loaders/celltypes.ts are checked against VTK, not against itself.
- ho_<type>[_o<order>].vtu: a small block of cells of that type made by vtkCellTypeSource
  (neighbours share their nodes), mapped by the affine map A below (det > 0), with point data
  "f" = 1 + 2x - 3y + 0.5z (a linear field: every point of the subdivision must carry f at its
  position) and "q" = a pseudo-random value per node. 31, 32 and 33, which vtkCellTypeSource
  does not make, are cut from the Lagrange wedge of order 2 and the triquadratic hexahedron
  (their nodes are the first ones of those).
- ho_<type>.expect.json, for the types whose subdivision makes points (25, 26, 27, 33): at
  the parametric centres of the faces without a node (and the body centre), VTK's own
  interpolation of each cell (vtkCell.EvaluateLocation for the position,
  InterpolateFunctions for q): the points zsweep derives must be these.
- prisms_15.vtu / prisms_16.vtu: conforming blocks of pentagonal prisms (house-shaped
  pentagons, pointing up and down in turn: 5 x 3 layers) and of hexagonal prisms (a 3 x 3
  honeycomb, 3 layers), with point data "f"; prisms_<t>_hand.vtu: the same meshes decomposed
  by hand as docs/contract-choices.md says (a centroid point per cell, the mean of its
  points, appended after the file points in cell order; each face fanned to it, a quad face
  as a pyramid, a triangle as a tetra, a larger polygon as triangles fanned from its
  smallest id; every cell turned so its volume is positive); polyhedra_42.vtu: the hexagonal
  prisms written as VTK polyhedra (faces), some faces listed in reverse.

Run from the repository root: python3 tests/loaders/gen/cells_fixtures.py
"""
import json
import math
import os
import random

import vtk

OUT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "fixtures", "cells")

A = [[1.0, 0.2, 0.1], [0.1, 0.9, -0.15], [0.05, 0.3, 1.1]]
T = [0.5, -1.0, 2.0]


def f_lin(x, y, z):
    return 1 + 2 * x - 3 * y + 0.5 * z


def affine(p):
    return [sum(A[r][c] * p[c] for c in range(3)) + T[r] for r in range(3)]


def parametric(cls, n):
    c = cls()
    c.GetPointIds().SetNumberOfIds(n)
    c.GetPoints().SetNumberOfPoints(n)
    if hasattr(c, "SetUniformOrderFromNumPoints"):
        c.SetUniformOrderFromNumPoints(n)
    c.Initialize()
    p = c.GetParametricCoords()
    return [[round(p[3 * i + j], 12) for j in range(3)] for i in range(n)]


def node_orders():
    out = {}
    fixed = {24: (vtk.vtkQuadraticTetra, 10), 25: (vtk.vtkQuadraticHexahedron, 20),
             26: (vtk.vtkQuadraticWedge, 15), 27: (vtk.vtkQuadraticPyramid, 13),
             29: (vtk.vtkTriQuadraticHexahedron, 27), 31: (vtk.vtkQuadraticLinearWedge, 12),
             32: (vtk.vtkBiQuadraticQuadraticWedge, 18), 33: (vtk.vtkBiQuadraticQuadraticHexahedron, 24),
             37: (vtk.vtkTriQuadraticPyramid, 19)}
    for t, (cls, n) in fixed.items():
        out[str(t)] = parametric(cls, n)
    for o in range(1, 7):
        out[f"71_o{o}"] = parametric(vtk.vtkLagrangeTetra, (o + 1) * (o + 2) * (o + 3) // 6)
        out[f"73_o{o}"] = parametric(vtk.vtkLagrangeWedge, (o + 1) * (o + 1) * (o + 2) // 2)
    for o in range(1, 6):
        out[f"72_o{o}"] = parametric(vtk.vtkLagrangeHexahedron, (o + 1) ** 3)
    out["71_n15"] = parametric(vtk.vtkLagrangeTetra, 15)
    out["73_n21"] = parametric(vtk.vtkLagrangeWedge, 21)
    return out


def source(t, order=None, dims=(2, 2, 1)):
    s = vtk.vtkCellTypeSource()
    s.SetCellType(t)
    if order:
        s.SetCellOrder(order)
    s.SetBlocksDimensions(*dims)
    s.Update()
    return s.GetOutput()


def cut(grid, t, n):
    """The cells of grid as type t, keeping their first n nodes."""
    g = vtk.vtkUnstructuredGrid()
    g.SetPoints(grid.GetPoints())
    for c in range(grid.GetNumberOfCells()):
        ids = grid.GetCell(c).GetPointIds()
        lst = vtk.vtkIdList()
        for i in range(n):
            lst.InsertNextId(ids.GetId(i))
        g.InsertNextCell(t, lst)
    return g


def merged(grid):
    """The grid with coincident points merged: vtkCellTypeSource gives each Lagrange tetra of
    order 3 its own face nodes, so neighbours would not share their faces."""
    first = {}
    ids = []
    pts = vtk.vtkPoints()
    pts.SetDataTypeToDouble()
    for i in range(grid.GetNumberOfPoints()):
        p = grid.GetPoint(i)
        k = tuple(round(x, 9) for x in p)
        if k not in first:
            first[k] = pts.InsertNextPoint(p)
        ids.append(first[k])
    g = vtk.vtkUnstructuredGrid()
    g.SetPoints(pts)
    for c in range(grid.GetNumberOfCells()):
        cell = grid.GetCell(c)
        lst = vtk.vtkIdList()
        for i in range(cell.GetNumberOfPoints()):
            lst.InsertNextId(ids[cell.GetPointId(i)])
        g.InsertNextCell(grid.GetCellType(c), lst)
    return g


def with_fields(grid, seed):
    grid = merged(grid)
    rnd = random.Random(seed)
    pts = vtk.vtkPoints()
    pts.SetDataTypeToDouble()
    f = vtk.vtkDoubleArray()
    f.SetName("f")
    q = vtk.vtkDoubleArray()
    q.SetName("q")
    for i in range(grid.GetNumberOfPoints()):
        p = affine(grid.GetPoint(i))
        pts.InsertNextPoint(p)
        f.InsertNextValue(f_lin(*p))
        q.InsertNextValue(rnd.uniform(-1, 1))
    g = vtk.vtkUnstructuredGrid()
    g.DeepCopy(grid)
    g.SetPoints(pts)
    g.GetPointData().Initialize()
    g.GetCellData().Initialize()
    g.GetPointData().AddArray(f)
    g.GetPointData().AddArray(q)
    return g


def write(grid, name):
    w = vtk.vtkXMLUnstructuredGridWriter()
    w.SetFileName(os.path.join(OUT, name))
    w.SetInputData(grid)
    w.SetDataModeToBinary()
    w.SetCompressorTypeToZLib()
    w.Write()


# Parametric centres (VTK's parametric system) of the faces that have no node, and the body.
DERIVED_PCOORDS = {
    25: [[0, .5, .5], [1, .5, .5], [.5, 0, .5], [.5, 1, .5], [.5, .5, 0], [.5, .5, 1], [.5, .5, .5]],
    26: [[.5, 0, .5], [.5, .5, .5], [0, .5, .5]],
    27: [[.5, .5, 0]],
    33: [[.5, .5, 0], [.5, .5, 1], [.5, .5, .5]],
}


def expect_derived(grid, t):
    q = grid.GetPointData().GetArray("q")
    cells = []
    for c in range(grid.GetNumberOfCells()):
        cell = grid.GetCell(c)
        n = cell.GetNumberOfPoints()
        pts = []
        for pc in DERIVED_PCOORDS[t]:
            x = [0.0, 0.0, 0.0]
            w = [0.0] * n
            cell.EvaluateLocation(vtk.mutable(0), pc, x, w)
            cell.InterpolateFunctions(pc, w)
            s = sum(w[i] * q.GetValue(cell.GetPointId(i)) for i in range(n))
            pts.append({"pcoords": pc, "x": x, "q": s})
        cells.append(pts)
    return cells


def higher_order():
    made = []
    cases = [(24, None), (25, None), (26, None), (27, None), (29, None), (37, None),
             (71, 2), (71, 3), (71, 4), (72, 1), (72, 2), (72, 3), (73, 2), (73, 3), (73, 4)]
    for t, o in cases:
        grid = source(t, o)
        name = f"ho_{t}" + (f"_o{o}" if o else "")
        made.append((grid, t, name))
    made.append((cut(source(73, 2), 31, 12), 31, "ho_31"))
    made.append((cut(source(73, 2), 32, 18), 32, "ho_32"))
    made.append((cut(source(29), 33, 24), 33, "ho_33"))
    for k, (grid, t, name) in enumerate(made):
        g = with_fields(grid, k)
        write(g, name + ".vtu")
        if t in DERIVED_PCOORDS:
            with open(os.path.join(OUT, name + ".expect.json"), "w") as fh:
                json.dump(expect_derived(g, t), fh)


# ---- prisms and polyhedra ----

def honeycomb():
    """3 x 3 hexagons (pointy side up), 3 layers: points, and cells as (bottom, top) rings."""
    key = {}
    pts = []

    def pid(x, y, z):
        k = (round(x, 9), round(y, 9), z)
        if k not in key:
            key[k] = len(pts)
            pts.append([x, y, z * 0.8])
        return key[k]

    cells = []
    for layer in range(3):
        for row in range(3):
            for col in range(3):
                cx = col * math.sqrt(3) + (row % 2) * math.sqrt(3) / 2
                cy = row * 1.5
                ring = [(cx + math.cos(math.pi / 6 + a * math.pi / 3), cy + math.sin(math.pi / 6 + a * math.pi / 3)) for a in range(6)]
                bottom = [pid(x, y, layer) for x, y in ring]
                top = [pid(x, y, layer + 1) for x, y in ring]
                cells.append(bottom + top)
    return pts, cells


def houses():
    """Pentagons in a strip, up and down in turn (conforming), 3 layers."""
    key = {}
    pts = []

    def pid(x, y, z):
        k = (x, y, z)
        if k not in key:
            key[k] = len(pts)
            pts.append([x, y + 0.1 * x * x, z * 0.7])
        return key[k]

    cells = []
    for layer in range(3):
        for i in range(5):
            if i % 2 == 0:  # up: square with a roof
                j = i / 2
                ring = [(j, 0), (j + 1, 0), (j + 1, 1), (j + 0.5, 1.5), (j, 1)]
            else:  # down: between two roofs
                j = (i + 1) / 2
                ring = [(j, 1), (j + 0.5, 1.5), (j + 0.5, 2.5), (j - 0.5, 2.5), (j - 0.5, 1.5)]
            cells.append([pid(x, y, layer) for x, y in ring] + [pid(x, y, layer + 1) for x, y in ring])
    return pts, cells


def prism_faces(ids):
    """Faces of a prism with an n-gon (bottom ring, then top ring), in VTK's face order."""
    n = len(ids) // 2
    b, t = ids[:n], ids[n:]
    faces = [list(reversed(b)), list(t)]
    for i in range(n):
        j = (i + 1) % n
        faces.append([b[i], b[j], t[j], t[i]])
    return faces


def signed_volume(a, b, c, d):
    u = [b[i] - a[i] for i in range(3)]
    v = [c[i] - a[i] for i in range(3)]
    w = [d[i] - a[i] for i in range(3)]
    return (u[0] * (v[1] * w[2] - v[2] * w[1]) - u[1] * (v[0] * w[2] - v[2] * w[0]) + u[2] * (v[0] * w[1] - v[1] * w[0])) / 6


def decompose(pts, fvals, cells_faces):
    """The rule of docs/contract-choices.md, written out independently of web/loaders/cells.ts."""
    pts = [list(p) for p in pts]
    fvals = list(fvals)
    out = []
    for faces in cells_faces:
        ids = sorted(set(v for f in faces for v in f))
        w = 1 / len(ids)
        c = [0.0, 0.0, 0.0]
        s = 0.0
        for i in ids:
            for a in range(3):
                c[a] += w * pts[i][a]
            s += w * fvals[i]
        ci = len(pts)
        pts.append(c)
        fvals.append(s)
        for f in faces:
            if len(f) == 4:
                a, b, cc, d = f
                vol = signed_volume(pts[a], pts[b], pts[cc], pts[ci]) + signed_volume(pts[a], pts[cc], pts[d], pts[ci])
                # VTK's pyramid is positive when its base turns counterclockwise seen from the apex.
                out.append((14, [a, b, cc, d, ci] if vol > 0 else [a, d, cc, b, ci]))
                continue
            k = f.index(min(f))
            r = f[k:] + f[:k]
            for m in range(1, len(r) - 1):
                tri = [r[0], r[m], r[m + 1]]
                vol = signed_volume(pts[tri[0]], pts[tri[1]], pts[tri[2]], pts[ci])
                out.append((10, tri + [ci] if vol > 0 else [tri[0], tri[2], tri[1], ci]))
    return pts, fvals, out


def grid_of(pts, fvals, cells):
    g = vtk.vtkUnstructuredGrid()
    p = vtk.vtkPoints()
    p.SetDataTypeToDouble()
    for q in pts:
        p.InsertNextPoint(q)
    g.SetPoints(p)
    f = vtk.vtkDoubleArray()
    f.SetName("f")
    for v in fvals:
        f.InsertNextValue(v)
    g.GetPointData().AddArray(f)
    for t, ids in cells:
        lst = vtk.vtkIdList()
        for i in ids:
            lst.InsertNextId(i)
        g.InsertNextCell(t, lst)
    return g


def prisms():
    for t, (pts, cells) in {15: houses(), 16: honeycomb()}.items():
        fvals = [f_lin(*p) for p in pts]
        write(grid_of(pts, fvals, [(t, c) for c in cells]), f"prisms_{t}.vtu")
        hp, hf, hc = decompose(pts, fvals, [prism_faces(c) for c in cells])
        write(grid_of(hp, hf, hc), f"prisms_{t}_hand.vtu")
    pts, cells = honeycomb()
    fvals = [f_lin(*p) for p in pts]
    g = grid_of(pts, fvals, [])
    for k, c in enumerate(cells):
        faces = prism_faces(c)
        if k % 2:
            faces = [list(reversed(fc)) if i % 2 == 0 else fc for i, fc in enumerate(faces)]
        stream = vtk.vtkIdList()
        stream.InsertNextId(len(faces))
        for fc in faces:
            stream.InsertNextId(len(fc))
            for v in fc:
                stream.InsertNextId(v)
        g.InsertNextCell(vtk.VTK_POLYHEDRON, stream)
    write(g, "polyhedra_42.vtu")


if __name__ == "__main__":
    os.makedirs(OUT, exist_ok=True)
    with open(os.path.join(OUT, "node_orders.json"), "w") as fh:
        json.dump(node_orders(), fh)
    higher_order()
    prisms()
