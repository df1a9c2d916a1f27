"""The README's "From Blender" screenshot: builds a small still life and saves it (run in
the background), then, in Blender's window, renders it with the PAINTERLY engine and saves a
screenshot of Blender showing the render result beside the painterly panel.

    blender/install.sh /tmp/scripts
    export BLENDER_USER_SCRIPTS=/tmp/scripts
    blender -b --factory-startup --addons painterly_render \\
        --python docs/tools/blender_screenshot.py -- /tmp/still-life.blend
    xvfb-run -s "-screen 0 1600x900x24" blender --addons painterly_render /tmp/still-life.blend \\
        --python docs/tools/blender_screenshot.py -- docs/images/blender.png

(A file named on the command line keeps Blender's splash screen closed.)
"""

import math
import sys

import bpy

out = sys.argv[sys.argv.index("--") + 1]


def material(name, rgb):
    m = bpy.data.materials.new(name)
    m.use_nodes = True
    m.node_tree.nodes["Principled BSDF"].inputs["Base Color"].default_value = (*rgb, 1)
    return m


def build():
    for o in list(bpy.data.objects):
        bpy.data.objects.remove(o)
    scene = bpy.context.scene
    bpy.ops.mesh.primitive_plane_add(size=7)
    bpy.context.object.data.materials.append(material("cloth", (0.45, 0.42, 0.36)))
    bpy.ops.mesh.primitive_monkey_add(location=(0, 0, 0.75), rotation=(math.radians(-10), 0, math.radians(15)))
    monkey = bpy.context.object
    monkey.data.materials.append(material("ochre", (0.75, 0.38, 0.08)))
    monkey.modifiers.new("smooth", "SUBSURF").levels = 2
    bpy.ops.object.shade_smooth()
    bpy.ops.mesh.primitive_cube_add(size=1.1, location=(-1.9, 0.9, 0.55), rotation=(0, 0, 0.5))
    bpy.context.object.data.materials.append(material("red", (0.6, 0.06, 0.05)))
    bpy.ops.mesh.primitive_torus_add(location=(1.9, 0.6, 0.3), major_radius=0.7, minor_radius=0.28)
    bpy.context.object.data.materials.append(material("blue", (0.08, 0.2, 0.6)))
    bpy.ops.object.shade_smooth()
    bpy.ops.object.light_add(type="SUN", rotation=(math.radians(50), 0, math.radians(-40)))
    bpy.ops.object.camera_add(location=(0.5, -7.6, 3.4), rotation=(math.radians(70), 0, math.radians(4)))
    scene.camera = bpy.context.object
    scene.camera.data.lens = 38
    r = scene.render
    r.engine = "PAINTERLY"
    r.resolution_x, r.resolution_y, r.resolution_percentage = 960, 540, 100
    scene.view_settings.view_transform = "Standard"
    scene.painterly.brush_size = 2.2  # the panel's own rows
    scene.painterly.cell = 4


state = {"step": 0}


def step():
    win = bpy.context.window_manager.windows[0]
    screen = win.screen
    s = state["step"]
    state["step"] += 1
    if s == 0:
        for a in screen.areas:
            if a.type == "PROPERTIES":
                a.spaces.active.context = "RENDER"
        view = max((a for a in screen.areas if a.type == "VIEW_3D"), key=lambda a: a.width * a.height)
        with bpy.context.temp_override(window=win, area=view):
            bpy.ops.render.render()
        view.type = "IMAGE_EDITOR"
        view.spaces.active.image = bpy.data.images["Render Result"]
        return 1.0
    if s == 1:
        area = next(a for a in screen.areas if a.type == "IMAGE_EDITOR")
        region = next(r for r in area.regions if r.type == "WINDOW")
        with bpy.context.temp_override(window=win, area=area, region=region):
            bpy.ops.image.view_all(fit_view=True)
        return 1.0
    with bpy.context.temp_override(window=win):
        bpy.ops.screen.screenshot(filepath=out)
    bpy.ops.wm.quit_blender()
    return None


if bpy.app.background:
    build()
    bpy.ops.wm.save_as_mainfile(filepath=out)
else:
    bpy.app.timers.register(step, first_interval=2.0)
