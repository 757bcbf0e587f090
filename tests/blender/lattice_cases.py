# SPDX-License-Identifier: MIT
# osgTrilinear - trilinear deformations for OpenSceneGraph.
"""The Blender side of the BlenderLattice test (run by tests/blender/run.sh):

    blender -b --factory-startup -P tests/blender/lattice_cases.py -- EXPORT_SCRIPT OUT_DIR

Builds random Lattice modifiers (2 to 8 points per axis, one case with an axis of one point,
each interpolation Blender and the nodekit share, strengths 1 and below, random transforms of the
lattice and of the mesh) on meshes whose vertices lie in the lattice, its faces, edges and
corners included; exports each with scripts/blender-lattice-export.py as OUT_DIR/caseN.osgt and
Blender's evaluated vertices as OUT_DIR/caseN.vertices. Then checks the refusals (a vertex group,
interpolations that differ per axis, Cardinal) and exits 1 if one is not refused.
"""
import math
import os
import random
import runpy
import sys

import bpy
from mathutils import Euler, Matrix, Vector

args = sys.argv[sys.argv.index("--") + 1:]
exporter = runpy.run_path(args[0], run_name="blender_lattice_export")
out_dir = args[1]
os.makedirs(out_dir, exist_ok=True)
rng = random.Random(32)


def reset():
    bpy.ops.wm.read_factory_settings(use_empty=True)


def random_matrix(scale_range):
    loc = Vector([rng.uniform(-3.0, 3.0) for _ in range(3)])
    rot = Euler([rng.uniform(-math.pi, math.pi) for _ in range(3)])
    scale = [rng.uniform(*scale_range) for _ in range(3)]
    return Matrix.LocRotScale(loc, rot, Vector(scale))


def box_surface(m, half):
    """The surface of the box [-half, half]^3 in lattice space as quads, m x m per face."""
    verts, faces = [], []
    for axis in range(3):
        for side in (-half, half):
            base = len(verts)
            for j in range(m + 1):
                for i in range(m + 1):
                    p = [0.0, 0.0, 0.0]
                    p[axis] = side
                    p[(axis + 1) % 3] = -half + 2.0 * half * i / m
                    p[(axis + 2) % 3] = -half + 2.0 * half * j / m
                    verts.append(p)
            for j in range(m):
                for i in range(m):
                    a = base + j * (m + 1) + i
                    faces.append((a, a + 1, a + m + 2, a + m + 1))
    return verts, faces


def make_case(name, counts, kinds, strength, group=False):
    reset()
    scene = bpy.context.scene
    lat = bpy.data.lattices.new(name + "-lattice")
    lat.points_u, lat.points_v, lat.points_w = counts
    lat.interpolation_type_u, lat.interpolation_type_v, lat.interpolation_type_w = kinds
    lat_obj = bpy.data.objects.new(name + "-lattice", lat)
    scene.collection.objects.link(lat_obj)
    lat_obj.matrix_world = random_matrix((0.5, 3.0))
    for p in lat.points:
        spacing = 1.0 / max(1, max(counts) - 1)
        p.co_deform = p.co + Vector([rng.uniform(-0.6, 0.6) * spacing for _ in range(3)])
    # The mesh: the lattice's whole box (faces, edges, corners) and an inner box, given in the
    # lattice's space and stored in the mesh object's own space.
    mesh_world = random_matrix((0.5, 2.0))
    to_mesh = mesh_world.inverted() @ lat_obj.matrix_world
    v1, f1 = box_surface(8, 0.5)
    v2, f2 = box_surface(5, 0.3)
    verts = [to_mesh @ Vector(v) for v in v1 + v2]
    faces = f1 + [tuple(i + len(v1) for i in f) for f in f2]
    mesh = bpy.data.meshes.new(name)
    mesh.from_pydata([tuple(v) for v in verts], [], faces)
    mesh.update()
    obj = bpy.data.objects.new(name, mesh)
    scene.collection.objects.link(obj)
    obj.matrix_world = mesh_world
    mod = obj.modifiers.new("Lattice", "LATTICE")
    mod.object = lat_obj
    mod.strength = strength
    if group:
        g = obj.vertex_groups.new(name="weights")
        g.add(list(range(10)), 0.5, "REPLACE")
        mod.vertex_group = "weights"
    bpy.context.view_layer.update()
    return obj


KINDS = ["KEY_LINEAR", "KEY_CATMULL_ROM", "KEY_BSPLINE"]
cases = []
for kind in KINDS:
    for n in range(4):
        counts = tuple(rng.randint(2, 8) for _ in range(3))
        cases.append((counts, kind, 1.0 if n % 2 == 0 else rng.uniform(0.2, 0.9)))
cases.append(((1, 4, 3), "KEY_BSPLINE", 1.0))
cases.append(((5, 2, 1), "KEY_CATMULL_ROM", 0.7))

listing = []
for c, (counts, kind, strength) in enumerate(cases):
    name = "case%d" % c
    make_case(name, counts, (kind, kind, kind), strength)
    exporter["export"](name, os.path.join(out_dir, name + ".osgt"),
                       os.path.join(out_dir, name + ".vertices"))
    listing.append("%s %s %d %d %d %g" % (name, kind, counts[0], counts[1], counts[2], strength))
with open(os.path.join(out_dir, "cases.txt"), "w") as f:
    f.write("\n".join(listing) + "\n")

failed = False
for label, kinds, group in (("vertex group", ("KEY_BSPLINE",) * 3, True),
                            ("per-axis interpolation", ("KEY_BSPLINE", "KEY_LINEAR", "KEY_BSPLINE"), False),
                            ("cardinal", ("KEY_CARDINAL",) * 3, False)):
    make_case("refused", (3, 3, 3), kinds, 1.0, group)
    try:
        exporter["export"]("refused", os.path.join(out_dir, "refused.osgt"))
        print("lattice_cases: the %s case was not refused" % label)
        failed = True
    except exporter["Refused"] as why:
        print("lattice_cases: %s refused: %s" % (label, why))
print("lattice_cases: %d cases exported into %s" % (len(cases), out_dir))
sys.exit(1 if failed else 0)
