"""Blender side of tests/blender.rs's routes test: one plane of two materials, `Fine` on its
left half (its panel: brush size 1, width 0.5) and `Broad` on its right (brush size 3, no angle
variance), the object's panel over both (opacity 0.8), painted by the PAINTERLY engine with the
Stroke ID pass (OUT/routes-blender.exr). Then the same geometry and camera through painterly's
Python API with those styles written out in the file form, as a scene file or glTF extras
carry them (OUT/routes-python.f32: the Stroke ID pass, top row first as an EXR reader gives it, raw
float32),
and once more with the broad material's brush size 2 instead (OUT/routes-control.f32).

blender -b --factory-startup --addons painterly_render --python routes.py -- OUT"""
import sys

import bpy
import numpy as np

out = sys.argv[sys.argv.index("--") + 1:][0]
for o in list(bpy.data.objects):
    bpy.data.objects.remove(o)
bpy.ops.mesh.primitive_grid_add(x_subdivisions=11, y_subdivisions=11, size=2.0)
plane = bpy.context.active_object
fine, broad = bpy.data.materials.new("Fine"), bpy.data.materials.new("Broad")
plane.data.materials.append(fine)
plane.data.materials.append(broad)
for poly in plane.data.polygons:
    poly.material_index = 1 if poly.center.x > 0 else 0
bpy.ops.object.camera_add(location=(0.0, 0.0, 3.2), rotation=(0.0, 0.0, 0.0))
scene = bpy.context.scene
scene.camera = bpy.context.active_object
scene.render.engine = "PAINTERLY"
scene.painterly.stroke_pass = True
r = scene.render
r.resolution_x, r.resolution_y, r.resolution_percentage = 240, 240, 100
r.image_settings.file_format = "OPEN_EXR_MULTILAYER"
r.filepath = f"{out}/routes-blender"

fine.painterly_style.use_brush_size = True
fine.painterly_style.brush_size = 1.0
fine.painterly_style.use_brush_width = True
fine.painterly_style.brush_width = 0.5
broad.painterly_style.use_brush_size = True
broad.painterly_style.brush_size = 3.0
broad.painterly_style.use_angle_variance = True
broad.painterly_style.angle_variance = 0.0
plane.painterly_style.use_opacity = True
plane.painterly_style.opacity = 0.8
bpy.ops.render.render(write_still=True)

# The Python route: the engine's geometry and camera, the styles in the file form.
from painterly_render import engine
from painterly_render import scene as bscene

FINE = {"brush.size": 1.0, "brush.width": 0.5, "brush.opacity": 0.8}
BROAD = {"brush.size": 3.0, "strokes.angle_variance": 0.0, "brush.opacity": 0.8}
depsgraph = bpy.context.evaluated_depsgraph_get()
placed, arrays = bscene.mesh_objects(depsgraph)
assert [p.name for p in placed] == ["Grid", "Grid"], [p.name for p in placed]
view, projection, _ = bscene.camera_matrices(depsgraph, depsgraph.scene_eval.camera, 240, 240)
rend = engine.renderer()
meshes = {key: rend.mesh(name=key, **a) for key, a in arrays.items()}
settings = scene.painterly


def stroke_ids(styles, name):
    result = rend.render_objects(
        [(meshes[p.key], p.matrix, None, st, p.name) for p, st in zip(placed, styles)],
        view=[list(row) for row in view],
        projection=[list(row) for row in projection],
        width=240,
        height=240,
        effects=settings.effects(),
        aov=["stroke"],
        **settings.params(),
    )
    result["aov"]["stroke.id"].astype("<f4").tofile(f"{out}/routes-{name}.f32")


# The parts come in material slot order: Fine's, then Broad's.
stroke_ids([FINE, BROAD], "python")
stroke_ids([FINE, dict(BROAD, **{"brush.size": 2.0})], "control")
