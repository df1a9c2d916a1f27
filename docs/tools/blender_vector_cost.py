"""The cost of the PAINTERLY engine's Vector pass, as README.md quotes it: Blender's default
cube moving along x over frames 1 to 3, rendered at frame 2 at 1280x720 with the pass off and
on, three times each, interleaved; prints each render's wall time.

    BLENDER_USER_SCRIPTS=DIR blender -b --factory-startup --addons painterly_render \\
        --python docs/tools/blender_vector_cost.py

(DIR: the scripts folder blender/install.sh installed the add-on into.)"""
import time

import bpy

scene = bpy.context.scene
scene.render.engine = "PAINTERLY"
scene.render.resolution_x, scene.render.resolution_y, scene.render.resolution_percentage = 1280, 720, 100
cube = bpy.data.objects["Cube"]
for frame, x in ((1, -0.2), (2, 0.0), (3, 0.2)):
    cube.location.x = x
    cube.keyframe_insert("location", frame=frame)
scene.frame_set(2)
layer = scene.view_layers[0]
for on in (False, True) * 3:
    layer.use_pass_vector = on
    t = time.perf_counter()
    bpy.ops.render.render()
    print(f"Vector pass {'on ' if on else 'off'}: {1000 * (time.perf_counter() - t):.0f} ms")
