# SPDX-License-Identifier: MIT
# osgTrilinear - trilinear deformations for OpenSceneGraph.
"""Writes a Blender mesh's Lattice modifier as an osgTrilinear DeformationGrid in .osgt.

Run inside Blender (3.x and 4.x):

    blender -b scene.blend -P scripts/blender-lattice-export.py -- --object Mesh --out mesh.osgt

The file holds, in the mesh object's own space (the space of its vertices):

    osg::MatrixTransform          lattice object's space -> mesh space
      osgTrilinear::DeformationGrid   the lattice: domain = its undeformed box, control points
                                      its deformed points, interpolation, border rule CLAMPED
                                      (Blender interpolates the displacements with the neighbour
                                      indices clamped at the faces), strength = the modifier's
        osg::MatrixTransform      mesh space -> lattice object's space
          osg::Geode / Geometry   the mesh, its vertices in Blender's order, triangulated

so that osgviewer shows it and osgTrilinear's bake gives Blender's evaluated vertices for every
vertex inside the lattice, its faces included (beyond the lattice Blender keeps the border's
displacement constant while the grid continues its boundary cell: the nodekit's outside-the-
lattice modes are not built yet). With --vertices FILE it also writes Blender's evaluated mesh
vertices (one "x y z" line each, mesh space), for comparisons.

Refused, with a message and exit status 1: a mesh without exactly one Lattice modifier or with
other modifiers or shape keys (the lattice's input must be the mesh's vertices), a modifier
without a lattice object, a vertex group (per-vertex weights are not implemented), an
interpolation that differs between the axes (per-axis interpolation is not implemented), the
Cardinal interpolation (not one of the nodekit's), a lattice with a point count below 1.
"""
import sys

import bpy

INTERPOLATIONS = {"KEY_LINEAR": None, "KEY_CATMULL_ROM": "CATMULL_ROM", "KEY_BSPLINE": "CUBIC_BSPLINE"}


class Refused(Exception):
    pass


def number(x):
    return repr(float(x))


def osg_rows(m):
    """A Blender matrix (column vectors, v' = M v) as OSG's four rows (row vectors, v' = v M)."""
    return [" ".join(number(m[r][c]) for r in range(4)) for c in range(4)]


def lattice_of(obj, depsgraph):
    mods = [m for m in obj.modifiers if m.type == "LATTICE"]
    if len(mods) != 1:
        raise Refused("object '%s' has %d Lattice modifiers, expected one" % (obj.name, len(mods)))
    mod = mods[0]
    others = [m.name for m in obj.modifiers if m != mod]
    if others:
        raise Refused("object '%s' has other modifiers (%s): only a mesh whose one modifier is the "
                      "Lattice is exported (the lattice's input must be the mesh's own vertices)"
                      % (obj.name, ", ".join(others)))
    if obj.data.shape_keys:
        raise Refused("mesh '%s' has shape keys: the lattice's input would not be its vertices"
                      % obj.name)
    if mod.object is None or mod.object.type != "LATTICE":
        raise Refused("the Lattice modifier of '%s' has no lattice object" % obj.name)
    if mod.vertex_group:
        raise Refused("the Lattice modifier of '%s' uses the vertex group '%s': per-vertex weights "
                      "are not implemented in osgTrilinear yet (issue 32, point 4)"
                      % (obj.name, mod.vertex_group))
    lat_obj = mod.object.evaluated_get(depsgraph)
    lat = lat_obj.data
    kinds = (lat.interpolation_type_u, lat.interpolation_type_v, lat.interpolation_type_w)
    counts = (lat.points_u, lat.points_v, lat.points_w)
    # An axis of one point has no interpolation (Blender weighs its one point by 1).
    used = set(k for k, n in zip(kinds, counts) if n > 1)
    if len(used) > 1:
        raise Refused("lattice '%s' interpolates its axes differently (%s): per-axis "
                      "interpolation is not implemented in osgTrilinear yet (issue 32, point 3)"
                      % (lat_obj.name, ", ".join(kinds)))
    kind = used.pop() if used else "KEY_LINEAR"
    if kind not in INTERPOLATIONS:
        raise Refused("lattice '%s' uses the interpolation %s, which osgTrilinear does not have "
                      "(it has KEY_LINEAR, KEY_CATMULL_ROM and KEY_BSPLINE)" % (lat_obj.name, kind))
    if min(counts) < 1:
        raise Refused("lattice '%s' has no points" % lat_obj.name)
    return mod, lat_obj, lat, INTERPOLATIONS[kind], counts


def grid_of(lat, counts):
    """The domain, resolution and control points of the DeformationGrid of a lattice (in the
    lattice object's space). An axis of one point becomes one cell of extent 1 around it, both
    layers with that point's displacement (Blender's constant along such an axis)."""
    nu, nv, nw = counts
    pts = lat.points

    def at(i, j, k):
        return pts[i + nu * (j + nv * k)]

    lo, hi = [0.0] * 3, [0.0] * 3
    res = [0] * 3
    for a, n in enumerate(counts):
        first = at(0, 0, 0).co[a]
        last = at(n - 1 if a == 0 else 0, n - 1 if a == 1 else 0, n - 1 if a == 2 else 0).co[a]
        if n > 1:
            lo[a], hi[a], res[a] = first, last, n - 1
        else:
            lo[a], hi[a], res[a] = first - 0.5, first + 0.5, 1
    control = []
    for k in range(res[2] + 1):
        for j in range(res[1] + 1):
            for i in range(res[0] + 1):
                idx = (min(i, nu - 1), min(j, nv - 1), min(k, nw - 1))
                p = at(*idx)
                # The lattice point of the grid (i, j, k) plus Blender's displacement there.
                x = [lo[a] + (hi[a] - lo[a]) * (i, j, k)[a] / res[a] for a in range(3)]
                d = [p.co_deform[a] - p.co[a] for a in range(3)]
                control.append([x[a] + d[a] for a in range(3)])
    return lo, hi, res, control


def triangles_of(mesh):
    mesh.calc_loop_triangles()
    return [tuple(t.vertices) for t in mesh.loop_triangles]


def write_osgt(path, obj, mod, lat_obj, lat, kind, counts):
    lo, hi, res, control = grid_of(lat, counts)
    # Blender: lattice space = inverse(lattice world) * mesh world (mesh space -> lattice space).
    to_lattice = lat_obj.matrix_world.inverted() @ obj.matrix_world
    to_mesh = to_lattice.inverted()
    mesh = obj.data  # the original vertices (the modifier's input)
    verts = [v.co for v in mesh.vertices]
    tris = triangles_of(mesh)
    resolution = "%d%s %d %d" % (res[0], (":" + kind) if kind else "", res[1], res[2])
    out = []
    ids = [0]

    def w(text):
        # Every object of an OSG text file opens with its UniqueID.
        for line in text.split("\n"):
            if line.rstrip().endswith("{") and "::" in line:
                ids[0] += 1
                indent = len(line) - len(line.lstrip()) + 2
                line = line + "\n" + " " * indent + "UniqueID %d " % ids[0]
            out.append(line + "\n")
        out[-1] = out[-1][:-1]
    w("#Ascii Scene \n#Version 161 \n#Generator osgTrilinear blender-lattice-export.py \n\n")
    w("osg::MatrixTransform {\n  Name \"%s\" \n  Children 1 {\n" % obj.name)
    w("    osgTrilinear::DeformationGrid {\n      Name \"%s\" \n      Children 1 {\n" % lat_obj.name)
    w("        osg::MatrixTransform {\n          Children 1 {\n")
    w("            osg::Geode {\n              Drawables 1 {\n                osg::Geometry {\n")
    # Vertex buffer objects, as geometry made in code has them (no display lists).
    w("                  UseDisplayList FALSE \n                  UseVertexBufferObjects TRUE \n")
    w("                  PrimitiveSetList 1 {\n                    osg::DrawElementsUInt {\n")
    w("                      Mode TRIANGLES \n                      vector %d {\n" % (3 * len(tris)))
    for t in tris:
        w("                        %d %d %d \n" % t)
    w("                      }\n                    }\n                  }\n")
    w("                  VertexArray TRUE {\n                    osg::Vec3Array {\n")
    w("                      Binding BIND_PER_VERTEX \n                      vector %d {\n" % len(verts))
    for v in verts:
        w("                        %s %s %s \n" % (number(v[0]), number(v[1]), number(v[2])))
    w("                      }\n                    }\n                  }\n")
    w("                }\n              }\n            }\n          }\n          Matrix {\n")
    for row in osg_rows(to_lattice):
        w("            %s \n" % row)
    w("          }\n        }\n      }\n")
    w("      Domain %s \n" % " ".join(number(x) for x in lo + hi))
    w("      Resolution %s \n" % resolution)
    w("      ControlPoints %d {\n" % len(control))
    for p in control:
        w("        %s \n" % " ".join(number(x) for x in p))
    w("      }\n")
    if mod.strength != 1.0:
        w("      Strength %s \n" % number(min(max(mod.strength, 0.0), 1.0)))
    if kind:
        w("      BorderRule CLAMPED \n")
    w("    }\n  }\n  Matrix {\n")
    for row in osg_rows(to_mesh):
        w("    %s \n" % row)
    w("  }\n}\n")
    with open(path, "w") as f:
        f.write("".join(out))
    if not 0.0 <= mod.strength <= 1.0:
        print("blender-lattice-export: the modifier's strength %g was clamped to [0, 1]" % mod.strength)


def write_vertices(path, obj, depsgraph):
    evaluated = obj.evaluated_get(depsgraph)
    mesh = evaluated.to_mesh()
    with open(path, "w") as f:
        for v in mesh.vertices:
            f.write("%s %s %s\n" % (number(v.co[0]), number(v.co[1]), number(v.co[2])))
    evaluated.to_mesh_clear()


def export(object_name, out, vertices=None):
    """Exports the mesh object's lattice; raises Refused with the reason."""
    obj = bpy.data.objects.get(object_name)
    if obj is None or obj.type != "MESH":
        raise Refused("no mesh object '%s'" % object_name)
    depsgraph = bpy.context.evaluated_depsgraph_get()
    mod, lat_obj, lat, kind, counts = lattice_of(obj, depsgraph)
    write_osgt(out, obj, mod, lat_obj, lat, kind, counts)
    if vertices:
        write_vertices(vertices, obj, depsgraph)


def main(argv):
    args = argv[argv.index("--") + 1:] if "--" in argv else []
    options = {"--object": None, "--out": None, "--vertices": None}
    i = 0
    while i < len(args):
        if args[i] in options and i + 1 < len(args):
            options[args[i]] = args[i + 1]
            i += 2
        else:
            print("blender-lattice-export: unknown argument '%s'; usage: blender -b scene.blend -P "
                  "blender-lattice-export.py -- --object NAME --out FILE.osgt [--vertices FILE]"
                  % args[i])
            return 1
    if not options["--object"] or not options["--out"]:
        print("blender-lattice-export: --object NAME and --out FILE.osgt are needed")
        return 1
    try:
        export(options["--object"], options["--out"], options["--vertices"])
    except Refused as why:
        print("blender-lattice-export: refused: %s" % why)
        return 1
    print("blender-lattice-export: wrote %s" % options["--out"])
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
