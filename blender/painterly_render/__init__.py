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

# Blender's own panels for every engine (Output format, frame range, colour management,
# ...) are the ones that list the old internal engine: they show for painterly too, as
# Blender's custom render engine template does it. The passes panels are Eevee's and
# Cycles' own: painterly draws its passes itself (View Layer > painterly passes).
EXCLUDED = {"VIEWLAYER_PT_filter", "VIEWLAYER_PT_layer_passes"}


def _shared_panels():
    for panel in bpy.types.Panel.__subclasses__():
        engines = getattr(panel, "COMPAT_ENGINES", None)
        if engines is not None and "BLENDER_RENDER" in engines and panel.__name__ not in EXCLUDED:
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
