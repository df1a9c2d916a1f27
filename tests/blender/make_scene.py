"""Builds the scene tests/blender.rs renders, in a real Blender with the painterly add-on
enabled: a ground, a red cube, a subdivided blue sphere, a textured torus, a sun, and a
camera that is not the default one (its own lens, a vertical sensor fit, a shift) on a rig
that turns it 1 degree about Z from frame 1 to frame 2. It renders both frames with Cycles
(the reference silhouettes: object index, transparent film), then saves

  DIR/default.glb, DIR/default_lit.glb, DIR/default_cycles.exr
                   Blender's default scene exported (without and with its light and
                   camera) and as Cycles renders it at 320x180
  DIR/scene.blend  set to render with PAINTERLY into DIR/painterly_####.exr
  DIR/big.blend    the same scene a thousand times larger, unit scale 0.001, into DIR/big_####.exr

Run: blender -b --factory-startup --addons painterly_render --python-exit-code 1
     --python tests/blender/make_scene.py -- DIR
"""

import math
import os
import sys

import bpy

out = sys.argv[sys.argv.index("--") + 1]
os.makedirs(out, exist_ok=True)

# Blender's own default scene (cube, light, camera) through its glTF exporter: at the
# operator's defaults (which in 3.4 leave lights and cameras out) and with its punctual
# lights and cameras, and rendered by Cycles through its camera for the silhouette.
bpy.ops.export_scene.gltf(filepath=os.path.join(out, "default.glb"))
bpy.ops.export_scene.gltf(
    filepath=os.path.join(out, "default_lit.glb"), export_lights=True, export_cameras=True
)
scene = bpy.context.scene
scene.render.resolution_x, scene.render.resolution_y = 320, 180
scene.render.film_transparent = True
scene.render.image_settings.file_format = "OPEN_EXR"
scene.cycles.samples = 4
scene.cycles.use_denoising = False
scene.render.engine = "CYCLES"
scene.render.filepath = os.path.join(out, "default_cycles.exr")
bpy.ops.render.render(write_still=True)

bpy.ops.wm.read_factory_settings(use_empty=True)
scene = bpy.context.scene


def material(name, rgb, image=None):
    m = bpy.data.materials.new(name)
    m.use_nodes = True
    bsdf = m.node_tree.nodes["Principled BSDF"]
    bsdf.inputs["Base Color"].default_value = (*rgb, 1.0)
    if image is not None:
        tex = m.node_tree.nodes.new("ShaderNodeTexImage")
        tex.image = image
        m.node_tree.links.new(tex.outputs["Color"], bsdf.inputs["Base Color"])
    return m


def checker(name, side=64, squares=8):
    img = bpy.data.images.new(name, side, side)
    px = []
    for y in range(side):
        for x in range(side):
            on = ((x * squares // side) + (y * squares // side)) % 2
            px += [0.9, 0.75, 0.2, 1.0] if on else [0.15, 0.5, 0.3, 1.0]
    img.pixels = px
    img.pack()
    return img


def add(obj, mat, index):
    obj.data.materials.append(mat)
    obj.pass_index = index
    return obj


bpy.ops.mesh.primitive_plane_add(size=12, location=(0, 0, 0))
add(bpy.context.object, material("ground", (0.55, 0.5, 0.42)), 1)
bpy.ops.mesh.primitive_cube_add(size=1.6, location=(-1.6, 0.4, 0.8), rotation=(0, 0, 0.4))
add(bpy.context.object, material("red", (0.7, 0.08, 0.05)), 2)
bpy.ops.mesh.primitive_uv_sphere_add(radius=0.9, location=(0.9, -0.9, 0.9), segments=24, ring_count=12)
sphere = add(bpy.context.object, material("blue", (0.06, 0.2, 0.7)), 3)
sphere.modifiers.new("subdivide", "SUBSURF").levels = 1
bpy.ops.object.shade_smooth()
bpy.ops.mesh.primitive_torus_add(location=(0.9, 1.8, 0.35), major_radius=0.8, minor_radius=0.3)
torus = add(bpy.context.object, material("checker", (1, 1, 1), checker("checker")), 4)
bpy.ops.object.shade_smooth()

bpy.ops.object.light_add(type="SUN", rotation=(math.radians(40), math.radians(15), math.radians(30)))
bpy.context.object.data.energy = 4.0
world = bpy.data.worlds.new("world")
world.color = (0.05, 0.05, 0.05)
scene.world = world

bpy.ops.object.empty_add(location=(0, 0, 0))
rig = bpy.context.object
rig.name = "camera rig"
bpy.ops.object.camera_add(location=(7.5, -6.0, 4.8))
camera = bpy.context.object
camera.parent = rig
direction = camera.location - rig.location
camera.rotation_euler = direction.to_track_quat("Z", "Y").to_euler()
camera.data.lens = 42
camera.data.sensor_fit = "VERTICAL"
camera.data.shift_x = 0.06
camera.data.shift_y = -0.03
scene.camera = camera
rig.rotation_euler = (0, 0, 0)
rig.keyframe_insert("rotation_euler", frame=1)
rig.rotation_euler = (0, 0, math.radians(1.0))
rig.keyframe_insert("rotation_euler", frame=2)
for fc in rig.animation_data.action.fcurves:
    for k in fc.keyframe_points:
        k.interpolation = "LINEAR"

scene.frame_start, scene.frame_end = 1, 2
r = scene.render
r.resolution_x, r.resolution_y, r.resolution_percentage = 480, 270, 100
r.film_transparent = True
r.image_settings.file_format = "OPEN_EXR_MULTILAYER"
r.image_settings.color_depth = "32"
scene.view_settings.view_transform = "Standard"
layer = scene.view_layers[0]
layer.use_pass_object_index = True
layer.use_pass_z = True
layer.use_pass_normal = True
scene.painterly.stroke_pass = True

r.engine = "CYCLES"
scene.cycles.device = "CPU"
scene.cycles.samples = 4
scene.cycles.use_denoising = False
r.filepath = os.path.join(out, "cycles_####")
bpy.ops.render.render(animation=True)

r.engine = "PAINTERLY"
r.filepath = "//painterly_####"
bpy.ops.wm.save_as_mainfile(filepath=os.path.join(out, "scene.blend"))

# The same scene in millimetres: every length a thousand times larger.
scene.unit_settings.scale_length = 0.001
for obj in scene.objects:
    obj.location *= 1000
    if obj.type == "MESH":
        obj.scale *= 1000
camera.data.clip_start *= 1000
camera.data.clip_end *= 1000
r.filepath = "//big_####"
bpy.ops.wm.save_as_mainfile(filepath=os.path.join(out, "big.blend"))
print("made", out)
