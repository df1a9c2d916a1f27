"""The painterly panel (Render properties, with the painterly engine chosen): one property
per row of painterly's parameter table and one switch per effect, each with the table's
name, range, default and doc (`painterly.params()`, `painterly.effects()`: the rows
`painterly params --json` prints), so the panel never restates them."""

import bpy

# The frame's size is Blender's (Output properties > Format), so these rows are not shown.
SIZED_BY_BLENDER = {"width", "height"}
INT_MAX = 2**31 - 1  # Blender's IntProperty is 32-bit signed


def _label(name):
    return name.replace("_", " ").capitalize()


def _annotations():
    import painterly

    notes = {}
    rows = [p for p in painterly.params() if p["name"] not in SIZED_BY_BLENDER]
    for p in rows:
        common = dict(name=_label(p["name"]), description=p["doc"])
        if p["integer"]:
            notes[p["name"]] = bpy.props.IntProperty(
                default=int(min(p["default"], INT_MAX)),
                min=int(max(p["min"], -INT_MAX)),
                max=int(min(p["max"], INT_MAX)),
                **common,
            )
        else:
            notes[p["name"]] = bpy.props.FloatProperty(
                default=p["default"], min=p["min"], max=p["max"], **common
            )
    for name, on in painterly.effects():
        notes["effect_" + name] = bpy.props.BoolProperty(
            name=_label(name), default=on, description=f"painterly's {name} effect"
        )
    notes["light"] = bpy.props.StringProperty(
        name="Light",
        description="The light whose direction lights the Gooch shading (empty: the first light by name)",
    )
    notes["stroke_pass"] = bpy.props.BoolProperty(
        name="Stroke ID pass",
        default=False,
        description="Write the id + 1 of the stroke on top at each pixel as the pass 'Stroke ID' "
        "(the same stroke keeps its id across an animation's frames)",
    )
    return notes, [p["name"] for p in rows], [name for name, _ in painterly.effects()]


class PainterlySettings(bpy.types.PropertyGroup):
    """painterly's parameters for a scene (`scene.painterly`); the annotations are made from
    the table at registration."""

    param_names = []
    effect_names = []

    def params(self):
        """The parameters as `render_objects` keywords."""
        return {name: getattr(self, name) for name in self.param_names}

    def effects(self):
        """The effects as `render_objects`' `effects=`."""
        return {name: getattr(self, "effect_" + name) for name in self.effect_names}


class PAINTERLY_PT_settings(bpy.types.Panel):
    bl_label = "painterly"
    bl_space_type = "PROPERTIES"
    bl_region_type = "WINDOW"
    bl_context = "render"
    COMPAT_ENGINES = {"PAINTERLY"}

    @classmethod
    def poll(cls, context):
        return context.engine in cls.COMPAT_ENGINES

    def draw(self, context):
        s = context.scene.painterly
        col = self.layout.column()
        col.use_property_split = True
        col.prop_search(s, "light", context.scene, "objects")
        col.prop(s, "stroke_pass")
        for name in s.param_names:
            col.prop(s, name)


class PAINTERLY_PT_effects(bpy.types.Panel):
    bl_label = "Effects"
    bl_parent_id = "PAINTERLY_PT_settings"
    bl_space_type = "PROPERTIES"
    bl_region_type = "WINDOW"
    bl_context = "render"
    COMPAT_ENGINES = {"PAINTERLY"}

    @classmethod
    def poll(cls, context):
        return context.engine in cls.COMPAT_ENGINES

    def draw(self, context):
        s = context.scene.painterly
        col = self.layout.column(heading="On")
        col.use_property_split = True
        for name in s.effect_names:
            col.prop(s, "effect_" + name)


def register():
    notes, params, effects = _annotations()
    PainterlySettings.__annotations__ = notes
    PainterlySettings.param_names = params
    PainterlySettings.effect_names = effects
    bpy.utils.register_class(PainterlySettings)
    bpy.types.Scene.painterly = bpy.props.PointerProperty(type=PainterlySettings)
    bpy.utils.register_class(PAINTERLY_PT_settings)
    bpy.utils.register_class(PAINTERLY_PT_effects)


def unregister():
    bpy.utils.unregister_class(PAINTERLY_PT_effects)
    bpy.utils.unregister_class(PAINTERLY_PT_settings)
    del bpy.types.Scene.painterly
    bpy.utils.unregister_class(PainterlySettings)
