"""Blender side of tests/blender.rs's viewport test, in Blender's GUI (under xvfb-run, a
1280x720 screen): the factory scene's 3D view made the whole window (screen_full_area, panels
hidden: a 1280x720 view) and switched to Rendered shading with the PAINTERLY engine (overlays
off, the Standard view transform), captured with screen.screenshot_area; then the panel's
brush size changed and the view captured again. The engine logs each viewport frame it paints
into OUT ($PAINTERLY_VIEWPORT_LOG: view-N.rgba and views.jsonl); this writes OUT/shot-1.png,
OUT/shot-2.png and OUT/area.json (the view's region), then quits.

xvfb-run -a -s "-screen 0 1280x720x24" blender --factory-startup --addons painterly_render
    START.blend --python viewport.py -- OUT"""
import json
import sys

import bpy

out = sys.argv[sys.argv.index("--") + 1]
scene = bpy.context.scene
scene.render.engine = "PAINTERLY"
scene.view_settings.view_transform = "Standard"
scene.view_settings.look = "None"
window = bpy.context.window_manager.windows[0]
view = {}


def view_3d():
    """The largest 3D view of the window's screen now, and its main region."""
    area = max((a for a in window.screen.areas if a.type == "VIEW_3D"), key=lambda a: a.width * a.height)
    return area, next(r for r in area.regions if r.type == "WINDOW")


def maximise():
    area, region = view_3d()
    with bpy.context.temp_override(window=window, area=area, region=region):
        bpy.ops.screen.screen_full_area(use_hide_panels=True)


def rendered():
    area, region = view_3d()
    space = area.spaces.active
    space.shading.type = "RENDERED"
    space.overlay.show_overlays = False
    space.show_gizmo = False
    view.update(area=area, region=region)
    with open(f"{out}/area.json", "w") as f:
        json.dump({"width": region.width, "height": region.height}, f)


def shot(n):
    with bpy.context.temp_override(window=window, area=view["area"], region=view["region"]):
        bpy.ops.screen.screenshot_area(filepath=f"{out}/shot-{n}.png")


def change():
    scene.painterly.brush_size = 6.0


steps = [maximise, rendered, lambda: shot(1), change, lambda: shot(2), bpy.ops.wm.quit_blender]


def step():
    steps.pop(0)()
    return 3.0 if steps else None


bpy.app.timers.register(step, first_interval=4.0)
