"""Blender side of tests/blender.rs's Cryptomatte test: a cube named Left (material Red) and a
sphere named Right (material Blue) seen from above, painted by the PAINTERLY engine with the
view layer's Cryptomatte Object and Material passes and the object index (Left 1, Right 2).
The compositor's own Cryptomatte node picks Left by name from the render; a File Output node
writes its matte. Writes OUT/crypto.exr (the passes) and OUT/matte0001.exr (the matte).

blender -b --factory-startup --addons painterly_render --python cryptomatte.py -- OUT"""
import sys

import bpy

out = sys.argv[sys.argv.index("--") + 1]
for o in list(bpy.data.objects):
    bpy.data.objects.remove(o)
bpy.ops.mesh.primitive_cube_add(size=1.6, location=(-1.1, 0.0, 0.0), rotation=(0.3, 0.2, 0.5))
left = bpy.context.active_object
left.name, left.pass_index = "Left", 1
left.data.materials.append(bpy.data.materials.new("Red"))
bpy.ops.mesh.primitive_uv_sphere_add(radius=0.9, location=(1.0, 0.2, 0.0))
right = bpy.context.active_object
right.name, right.pass_index = "Right", 2
right.data.materials.append(bpy.data.materials.new("Blue"))
bpy.ops.object.camera_add(location=(0.0, 0.0, 6.0), rotation=(0.0, 0.0, 0.0))
scene = bpy.context.scene
scene.camera = bpy.context.active_object
scene.render.engine = "PAINTERLY"
layer = scene.view_layers[0]
layer.use_pass_cryptomatte_object = True
layer.use_pass_cryptomatte_material = True
layer.use_pass_object_index = True
r = scene.render
r.resolution_x, r.resolution_y, r.resolution_percentage = 240, 160, 100
r.image_settings.file_format = "OPEN_EXR_MULTILAYER"
r.filepath = f"{out}/crypto"

scene.use_nodes = True
tree = scene.node_tree
for n in list(tree.nodes):
    tree.nodes.remove(n)
layers = tree.nodes.new("CompositorNodeRLayers")
crypto = tree.nodes.new("CompositorNodeCryptomatteV2")
crypto.source = "RENDER"
crypto.scene = scene
crypto.matte_id = "Left"
composite = tree.nodes.new("CompositorNodeComposite")
file = tree.nodes.new("CompositorNodeOutputFile")
file.base_path = out
file.format.file_format = "OPEN_EXR"
file.format.color_mode = "RGB"
file.file_slots[0].path = "matte"
tree.links.new(layers.outputs["Image"], crypto.inputs["Image"])
tree.links.new(crypto.outputs["Image"], composite.inputs["Image"])
tree.links.new(crypto.outputs["Matte"], file.inputs[0])
bpy.ops.render.render(write_still=True)
print("painterly cryptomatte test: the node's layer is", crypto.layer_name)
