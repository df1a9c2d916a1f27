"""Blender side of tests/blender.rs's Vector pass test: a sphere moving across the view and
turning, a flat-shaded cube twisted more each frame by a Simple Deform modifier (a deforming mesh), and
the camera panning, rendered at frame 2 with the Vector and IndexOB passes by Cycles
(OUT/vector-cycles_0002.exr) and by the PAINTERLY engine (OUT/vector-painterly_0002.exr).

blender -b --factory-startup --addons painterly_render --python vector.py -- OUT"""
import math
import os
import sys

import bpy

out = sys.argv[sys.argv.index("--") + 1]
for o in list(bpy.data.objects):
    bpy.data.objects.remove(o)
scene = bpy.context.scene
bpy.ops.mesh.primitive_uv_sphere_add(segments=64, ring_count=32, radius=0.8, location=(-1.0, 0.0, 0.0))
sphere = bpy.context.active_object
sphere.pass_index = 1
bpy.ops.object.shade_smooth()
for frame, (x, turn) in ((1, (-1.12, 0.0)), (2, (-1.0, 4.0)), (3, (-0.88, 8.0))):
    sphere.location.x = x
    sphere.rotation_euler = (0.0, 0.0, math.radians(turn))
    sphere.keyframe_insert("location", frame=frame)
    sphere.keyframe_insert("rotation_euler", frame=frame)
bpy.ops.mesh.primitive_cube_add(size=1.2, location=(1.1, 0.0, 0.0))
cube = bpy.context.active_object
cube.pass_index = 2
# Enough vertices for the twist to bend its faces.
bpy.ops.object.mode_set(mode="EDIT")
bpy.ops.mesh.subdivide(number_cuts=12)
bpy.ops.object.mode_set(mode="OBJECT")
# Flat-shaded: its coplanar faces stop being coplanar as it twists, and it keeps its vertices.
twist = cube.modifiers.new("Twist", "SIMPLE_DEFORM")
twist.deform_method = "TWIST"
twist.deform_axis = "Z"
for frame, angle in ((1, 10.0), (2, 16.0), (3, 22.0)):
    twist.angle = math.radians(angle)
    twist.keyframe_insert("angle", frame=frame)
bpy.ops.object.camera_add(location=(0.0, -6.0, 1.5), rotation=(math.radians(77), 0.0, 0.0))
camera = bpy.context.active_object
scene.camera = camera
for frame, x in ((1, -0.06), (2, 0.0), (3, 0.06)):
    camera.location.x = x
    camera.keyframe_insert("location", frame=frame)
bpy.ops.object.light_add(type="SUN", rotation=(0.6, 0.2, 0.0))
# Linear interpolation: the motion either side of frame 2 is the same size.
for o in (sphere, cube, camera):
    for fc in o.animation_data.action.fcurves:
        for k in fc.keyframe_points:
            k.interpolation = "LINEAR"
r = scene.render
r.resolution_x, r.resolution_y, r.resolution_percentage = 320, 200, 100
r.use_motion_blur = False
r.image_settings.file_format = "OPEN_EXR_MULTILAYER"
layer = scene.view_layers[0]
layer.use_pass_vector = True
layer.use_pass_object_index = True
scene.frame_set(2)
for engine in ("CYCLES", "PAINTERLY"):
    r.engine = engine
    if engine == "CYCLES":
        scene.cycles.device = "CPU"
        scene.cycles.samples = 4
        scene.cycles.use_denoising = False
        scene.cycles.filter_width = 0.01
    r.filepath = os.path.join(out, f"vector-{engine.lower()}_####")
    scene.frame_start = scene.frame_end = 2
    bpy.ops.render.render(animation=True)
