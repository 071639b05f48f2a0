#!/usr/bin/env python3
"""
Writes the Gmsh fixtures of tests/loaders/gmsh*.test.ts into tests/loaders/fixtures/gmsh/,
with the gmsh Python API (pip install gmsh vtk; gmsh 4.15.2 and vtk 9.7.2 were used):

- node_orders.json: for each 3D Gmsh element type zsweep reads (linear, second order, and
  the complete third- and fourth-order tetrahedra and third-order hexahedra; gmsh 4.15.2 gives
  no reference element for third-order prisms), the VTK cell type and the
  permutation vtk[i] = gmsh[perm[i]], derived here from both programs' own reference
  elements (gmsh.model.mesh.getElementProperties, vtkCell.GetParametricCoords): each node is
  matched by its weights on the cell's corners, so the table in web/loaders/gmsh.ts is checked
  against gmsh and VTK, not against itself.
- one small mesh of each kind (tet, hex, prism, pyr: a hex layer under a free volume, where
  gmsh makes pyramids), each in order 1, order 2 and order 2 incomplete (serendipity), each
  written as MSH 2.2 and 4.1, ASCII and binary: <kind>_o<order>[i]_<version>_<ascii|bin>.msh;
  the tet mesh in orders 3 and 4 and the hex mesh in order 3 (VTK's Lagrange cells; "f" only);
  and the pyramid mesh of order 1 in 2 partitions (pyr_o1_part2_*: $PartitionedEntities).
  Every file has the views below appended (gmsh.view.write), in the same encoding:
  NodeData "f" = 1 + 2x - 3y + 0.5z at time 0 and 2f at time 0.5 (two time steps),
  NodeData "v" = (x, y, z), ElementData "tag/2" = element tag / 2 on the volume elements,
  and on the tets ElementNodeData "T" (9 components) = (x, y, z, 1, 2, 3, 4, 5, 6 + x) at each element's nodes.

Run from the repository root: python3 tests/loaders/gen/gmsh_fixtures.py
"""
import json
import os

import gmsh
import vtk

OUT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "fixtures", "gmsh")

# Gmsh type -> VTK cell class (the VTK cell zsweep emits for it).
VTK_OF = {
    4: vtk.vtkTetra, 5: vtk.vtkHexahedron, 6: vtk.vtkWedge, 7: vtk.vtkPyramid,
    11: vtk.vtkQuadraticTetra, 12: vtk.vtkTriQuadraticHexahedron, 13: vtk.vtkBiQuadraticQuadraticWedge,
    14: vtk.vtkQuadraticPyramid,  # no 14-node pyramid in VTK: its base-centre node is left out
    17: vtk.vtkQuadraticHexahedron, 18: vtk.vtkQuadraticWedge, 19: vtk.vtkQuadraticPyramid,
}
SHAPE = {4: "tet", 11: "tet", 5: "hex", 12: "hex", 17: "hex", 6: "prism", 13: "prism", 18: "prism",
         7: "pyr", 14: "pyr", 19: "pyr"}


def gmsh_weights(shape, x, y, z):
    """Weights on the corners of a point of Gmsh's reference element."""
    if shape == "tet":
        return [1 - x - y - z, x, y, z]
    if shape == "hex":  # [-1, 1]^3, corners in VTK's order
        u, v, w = (x + 1) / 2, (y + 1) / 2, (z + 1) / 2
        return [(1-u)*(1-v)*(1-w), u*(1-v)*(1-w), u*v*(1-w), (1-u)*v*(1-w),
                (1-u)*(1-v)*w, u*(1-v)*w, u*v*w, (1-u)*v*w]
    if shape == "prism":  # triangle (u, v) times w in [-1, 1]
        w = (z + 1) / 2
        return [(1-x-y)*(1-w), x*(1-w), y*(1-w), (1-x-y)*w, x*w, y*w]
    # pyramid: base [-1, 1]^2 at z = 0, apex (0, 0, 1)
    if abs(1 - z) < 1e-12:
        return [0, 0, 0, 0, 1]
    u, v = (x / (1 - z) + 1) / 2, (y / (1 - z) + 1) / 2
    return [(1-z)*(1-u)*(1-v), (1-z)*u*(1-v), (1-z)*u*v, (1-z)*(1-u)*v, z]


def vtk_weights(shape, r, s, t):
    """Weights on the corners of a point of VTK's parametric cell."""
    if shape == "tet":
        return [1 - r - s - t, r, s, t]
    if shape == "hex":
        return [(1-r)*(1-s)*(1-t), r*(1-s)*(1-t), r*s*(1-t), (1-r)*s*(1-t),
                (1-r)*(1-s)*t, r*(1-s)*t, r*s*t, (1-r)*s*t]
    if shape == "prism":
        return [(1-r-s)*(1-t), r*(1-t), s*(1-t), (1-r-s)*t, r*t, s*t]
    # VTK's pyramids are collapsed hexahedra: the apex is the whole top face
    return [(1-t)*(1-r)*(1-s), (1-t)*r*(1-s), (1-t)*r*s, (1-t)*(1-r)*s, t]


def lagrange(cls, n, order=None):
    """A VTK Lagrange cell of n points (order given for hexahedra and wedges)."""
    def make():
        cell = cls()
        cell.GetPointIds().SetNumberOfIds(n)
        cell.GetPoints().SetNumberOfPoints(n)
        for i in range(n):
            cell.GetPointIds().SetId(i, i)
        if order:
            cell.SetOrder(order, order, order)
        cell.Initialize()
        return cell
    return make


# Complete higher orders: VTK's Lagrange cells.
VTK_OF.update({
    29: lagrange(vtk.vtkLagrangeTetra, 20), 30: lagrange(vtk.vtkLagrangeTetra, 35),
    92: lagrange(vtk.vtkLagrangeHexahedron, 64, 3),
})
SHAPE.update({29: "tet", 30: "tet", 92: "hex"})


def node_orders():
    orders = {}
    for g, cls in VTK_OF.items():
        shape = SHAPE[g]
        _, _, _, n, local, _ = gmsh.model.mesh.getElementProperties(g)
        gw = [gmsh_weights(shape, *local[3*i:3*i+3]) for i in range(n)]
        cell = cls()
        p = cell.GetParametricCoords()
        perm = []
        for k in range(cell.GetNumberOfPoints()):
            vw = vtk_weights(shape, *p[3*k:3*k+3])
            match = [i for i in range(n) if max(abs(a - b) for a, b in zip(gw[i], vw)) < 1e-9]
            assert len(match) == 1, (g, k, match)
            perm.append(match[0])
        orders[g] = {"vtk": cell.GetCellType(), "perm": perm, "parametric": [round(c, 12) for c in p]}
    return orders


def field_f(x, y, z):
    return 1 + 2 * x - 3 * y + 0.5 * z


def build(kind):
    gmsh.model.add(kind)
    size = 1.0 if kind == "tet" else 0.7
    gmsh.option.setNumber("Mesh.MeshSizeMin", size)
    gmsh.option.setNumber("Mesh.MeshSizeMax", size)
    geo = gmsh.model.geo
    if kind == "tet":
        gmsh.model.occ.addBox(0, 0, 0, 1, 1, 1)
        gmsh.model.occ.synchronize()
    else:
        p = [geo.addPoint(0, 0, 0), geo.addPoint(1, 0, 0), geo.addPoint(1, 1, 0), geo.addPoint(0, 1, 0)]
        lines = [geo.addLine(p[i], p[(i + 1) % 4]) for i in range(4)]
        s = geo.addPlaneSurface([geo.addCurveLoop(lines)])
        quads = kind in ("hex", "pyr")
        if quads:
            for l in lines:
                geo.mesh.setTransfiniteCurve(l, 3)
            geo.mesh.setTransfiniteSurface(s)
            geo.mesh.setRecombine(2, s)
        ext = geo.extrude([(2, s)], 0, 0, 0.5, numElements=[2], recombine=True)
        if kind == "pyr":
            top = ext[0]
            geo.extrude([top], 0, 0, 0.6)  # no layers: tets, pyramids on the quads
        geo.synchronize()
    vols = [t for _, t in gmsh.model.getEntities(3)]
    gmsh.model.addPhysicalGroup(3, vols[:1], 7, "first volume")
    if len(vols) > 1:
        gmsh.model.addPhysicalGroup(3, vols[1:], 8, "second volume")
    surf = gmsh.model.getEntities(2)[0][1]
    gmsh.model.addPhysicalGroup(2, [surf], 3, "a face")


def add_views(kind, order):
    tags, coords, _ = gmsh.model.mesh.getNodes()
    xyz = [coords[3*i:3*i+3] for i in range(len(tags))]
    f = gmsh.view.add("f")
    gmsh.view.addModelData(f, 0, kind, "NodeData", list(tags), [[field_f(*c)] for c in xyz], time=0.0)
    gmsh.view.addModelData(f, 1, kind, "NodeData", list(tags), [[2 * field_f(*c)] for c in xyz], time=0.5)
    if order > 2:  # each view brings its interpolation matrices, large at these orders
        return [f]
    v = gmsh.view.add("v")
    gmsh.view.addModelData(v, 0, kind, "NodeData", list(tags), [list(c) for c in xyz], numComponents=3)
    etypes, etags, enodes = gmsh.model.mesh.getElements(3)
    flat = [t for ts in etags for t in ts]
    e = gmsh.view.add("tag/2")
    gmsh.view.addModelData(e, 0, kind, "ElementData", flat, [[t / 2] for t in flat])
    pos = {t: c for t, c in zip(tags, xyz)}
    en = []
    for ts, ns, et in zip(etags, enodes, etypes):
        k = len(ns) // len(ts)
        for i in range(len(ts)):
            vals = []
            for nd in ns[k*i:k*i+k]:
                x, y, z = pos[nd]
                vals += [x, y, z, 1, 2, 3, 4, 5, 6 + x]
            en.append(vals)
    if kind != "tet":
        return [f, v, e]
    T = gmsh.view.add("T")
    gmsh.view.addModelData(T, 0, kind, "ElementNodeData", flat, en, numComponents=9)
    return [f, v, e, T]


def write_all(kind, order, incomplete, partitions=0):
    name = f"{kind}_o{order}{'i' if incomplete else ''}{f'_part{partitions}' if partitions else ''}"
    gmsh.option.setNumber("Mesh.SecondOrderIncomplete", 1 if incomplete else 0)
    build(kind)
    gmsh.model.mesh.generate(3)
    if order > 1:
        gmsh.model.mesh.setOrder(order)
    if partitions:
        gmsh.model.mesh.partition(partitions)
    views = add_views(kind, order)
    for version in (2.2, 4.1):
        for binary in (0, 1):
            gmsh.option.setNumber("Mesh.MshFileVersion", version)
            gmsh.option.setNumber("Mesh.Binary", binary)
            gmsh.option.setNumber("PostProcessing.SaveMesh", 0)
            path = os.path.join(OUT, f"{name}_{version}_{'bin' if binary else 'ascii'}.msh")
            gmsh.write(path)
            for v in views:
                gmsh.view.write(v, path, append=True)
    for v in views:
        gmsh.view.remove(v)
    gmsh.model.remove()


def main():
    os.makedirs(OUT, exist_ok=True)
    gmsh.initialize()
    gmsh.option.setNumber("General.Terminal", 0)
    with open(os.path.join(OUT, "node_orders.json"), "w") as fp:
        json.dump(node_orders(), fp, indent=1)
        fp.write("\n")
    for kind in ("tet", "hex", "prism", "pyr"):
        write_all(kind, 1, False)
        write_all(kind, 2, False)
        if kind != "tet":  # a 10-node tetrahedron is complete already
            write_all(kind, 2, True)
    write_all("tet", 3, False)
    write_all("tet", 4, False)
    write_all("hex", 3, False)
    write_all("pyr", 1, False, partitions=2)
    gmsh.finalize()


if __name__ == "__main__":
    main()
