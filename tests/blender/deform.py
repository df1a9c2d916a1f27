"""Blender side of tests/blender.rs's deformation test: a column (a cylinder of 32 rings) seen
from the side by the PAINTERLY engine with the Stroke ID pass, over frames 1 and 2, in one of
four cases (its argument): `bend` (a Simple Deform modifier bending it 30 degrees at frame 1
and 30.5 at frame 2: the mesh deforms), `bend-flat` (the same, flat-shaded) or `turn` (bent 30 degrees throughout, the object turned
0.5 degrees about its base between the frames: a rigid motion of the same size), each writing
OUT/deform-CASE_0001.exr and _0002.exr; or `load` (200 frames at 160x160 bending 0.5 degrees
a frame, each frame's resident memory in kilobytes appended to OUT/deform-load-rss.txt after
it renders).

blender -b --factory-startup --addons painterly_render --python deform.py -- OUT CASE"""
import math
import sys

import bpy

out, case = sys.argv[sys.argv.index("--") + 1:][:2]
for o in list(bpy.data.objects):
    bpy.data.objects.remove(o)
rings, around = 33, 32
verts = [(0.3 * math.cos(2 * math.pi * j / around), 0.3 * math.sin(2 * math.pi * j / around), 2.0 * i / (rings - 1))
         for i in range(rings) for j in range(around)]
faces = [(i * around + j, i * around + (j + 1) % around, (i + 1) * around + (j + 1) % around, (i + 1) * around + j)
         for i in range(rings - 1) for j in range(around)]
data = bpy.data.meshes.new("Column")
data.from_pydata(verts, [], faces)
data.update()
for poly in data.polygons:
    poly.use_smooth = case != "bend-flat"
column = bpy.data.objects.new("Column", data)
bpy.context.collection.objects.link(column)
bend = column.modifiers.new("Bend", "SIMPLE_DEFORM")
bend.deform_method = "BEND"
bend.deform_axis = "Y"
bend.origin = None
scene = bpy.context.scene
frames = 200 if case == "load" else 2
for frame in range(1, frames + 1):
    bend.angle = math.radians(30.0 + (0.5 * (frame - 1) if case in ("bend", "bend-flat", "load") else 0.0))
    bend.keyframe_insert("angle", frame=frame)
if case == "turn":
    for frame, turn in ((1, 0.0), (2, 0.5)):
        column.rotation_euler = (0.0, math.radians(turn), 0.0)
        column.keyframe_insert("rotation_euler", frame=frame)
bpy.ops.object.camera_add(location=(0.0, -4.0, 1.2), rotation=(math.radians(90), 0.0, 0.0))
scene.camera = bpy.context.active_object
scene.render.engine = "PAINTERLY"
scene.painterly.stroke_pass = True
r = scene.render
size = 160 if case == "load" else 400
r.resolution_x, r.resolution_y, r.resolution_percentage = size, size, 100
r.image_settings.file_format = "OPEN_EXR_MULTILAYER"
r.filepath = f"{out}/deform-{case}_"
scene.frame_start, scene.frame_end = 1, frames
if case == "load":
    def resident(scene, *_):
        with open("/proc/self/statm") as f:
            pages = int(f.read().split()[1])
        with open(f"{out}/deform-load-rss.txt", "a") as f:
            f.write(f"{pages * 4}\n")

    bpy.app.handlers.render_post.append(resident)
bpy.ops.render.render(animation=True)
