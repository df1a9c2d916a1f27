"""Blender side of tests/blender.rs's style test: a 10x10 grid plane facing a camera straight
above it, painted by the PAINTERLY engine with the Stroke ID pass, once for each case (its
argument): `material` (the material's panel sets density 0), `object` (the object's panel sets
density 1 over it), `half` (a colour attribute painted 0 over the left half, x < 0, as the
density map), `brush` (as `object`, the object's panel naming the splatter brush), `split` (the
left half's faces in the density-0 material, the right half's in a second material without a
style: one object, two parts), `texture` (as `half`, from a density texture in UV space
instead), `flow` (as `object`, with a flow texture along the plane's v). Writes
OUT/styles-CASE.exr.

blender -b --factory-startup --addons painterly_render --python styles.py -- OUT CASE"""
import sys

import bpy

out, case = sys.argv[sys.argv.index("--") + 1:][:2]
for o in list(bpy.data.objects):
    bpy.data.objects.remove(o)
bpy.ops.mesh.primitive_grid_add(x_subdivisions=11, y_subdivisions=11, size=2.0)
plane = bpy.context.active_object
material = bpy.data.materials.new("Paint")
plane.data.materials.append(material)
bpy.ops.object.camera_add(location=(0.0, 0.0, 3.2), rotation=(0.0, 0.0, 0.0))
scene = bpy.context.scene
scene.camera = bpy.context.active_object
scene.render.engine = "PAINTERLY"
scene.painterly.stroke_pass = True
r = scene.render
r.resolution_x, r.resolution_y, r.resolution_percentage = 240, 240, 100
r.image_settings.file_format = "OPEN_EXR_MULTILAYER"
r.filepath = f"{out}/styles-{case}"

material.painterly_style.use_density = True
material.painterly_style.density = 0.0
if case in ("object", "half", "brush", "texture", "flow"):
    plane.painterly_style.use_density = True
    plane.painterly_style.density = 1.0
if case == "brush":
    plane.painterly_style.brush_kind = "splatter"
if case == "split":
    plane.data.materials.append(bpy.data.materials.new("Plain"))
    for poly in plane.data.polygons:
        poly.material_index = 1 if poly.center.x > 0 else 0
if case == "half":
    attr = plane.data.color_attributes.new("Col", "FLOAT_COLOR", "POINT")
    for v, c in zip(plane.data.vertices, attr.data):
        c.color = (0.0 if v.co.x <= 1e-6 else 1.0, 0.0, 0.0, 1.0)
    plane.painterly_style.density_attribute = "Col"
if case == "texture":
    image = bpy.data.images.new("Density", 64, 1)
    image.colorspace_settings.name = "Non-Color"
    image.pixels.foreach_set([c for x in range(64) for c in ((0.0, 0.0, 0.0, 1.0) if x < 32 else (1.0, 1.0, 1.0, 1.0))])
    plane.painterly_style.density_texture = image
if case == "flow":
    image = bpy.data.images.new("Flow", 4, 4)
    image.colorspace_settings.name = "Non-Color"
    image.pixels.foreach_set([128 / 255, 1.0, 0.0, 1.0] * 16)
    plane.painterly_style.flow_texture = image
bpy.ops.render.render(write_still=True)
