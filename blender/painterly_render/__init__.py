"""painterly for Blender: a render engine (PAINTERLY) that paints the scene with painterly's
GPU brush strokes over Gooch shading.

Install with `blender/install.sh [SCRIPTS_DIR]` (the add-on and the `painterly` Python
module it imports), then enable "Render: painterly" or run
`blender -b --addons painterly_render FILE.blend -E PAINTERLY -f 1`."""

bl_info = {
    "name": "painterly",
    "author": "painterly's developers",
    "version": (0, 1, 0),
    "blender": (3, 4, 0),
    "location": "Render properties > Render Engine > painterly",
    "description": "Paints the scene with GPU-generated brush strokes over Gooch shading",
    "category": "Render",
}

try:
    import painterly  # noqa: F401  (the compiled module; install.sh puts it beside the add-on)
except ImportError as e:
    raise ImportError(
        f"painterly_render needs the painterly Python module ({e}): run blender/install.sh, "
        "which installs both into Blender's scripts folder"
    ) from e

import bpy

from . import engine, props

# Blender's own panels that apply to any engine, shown for painterly too (Output format,
# frame range, colour management, passes).
SHARED_PANELS = [
    "RENDER_PT_format",
    "RENDER_PT_frame_range",
    "RENDER_PT_output",
    "RENDER_PT_color_management",
    "RENDER_PT_film",
    "VIEWLAYER_PT_layer_passes",
    "VIEWLAYER_PT_layer_passes_data",
    "CYCLES_RENDER_PT_passes_data",
]


def _shared_panels():
    for name in SHARED_PANELS:
        panel = getattr(bpy.types, name, None)
        if panel is not None and hasattr(panel, "COMPAT_ENGINES"):
            yield panel


def register():
    props.register()
    bpy.utils.register_class(engine.PainterlyRenderEngine)
    for panel in _shared_panels():
        panel.COMPAT_ENGINES.add("PAINTERLY")


def unregister():
    for panel in _shared_panels():
        panel.COMPAT_ENGINES.discard("PAINTERLY")
    bpy.utils.unregister_class(engine.PainterlyRenderEngine)
    props.unregister()
