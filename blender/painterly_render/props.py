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
    groups = {}
    for p in rows:  # the scene file's table names the group: brush.size is the brush's
        groups.setdefault(p["key"].split(".")[0], []).append(p["name"])
    return notes, list(groups.items()), [name for name, _ in painterly.effects()]


class PainterlySettings(bpy.types.PropertyGroup):
    """painterly's parameters for a scene (`scene.painterly`); the annotations are made from
    the table at registration."""

    param_groups = []  # (the scene file's table, its parameters)
    effect_names = []

    def params(self):
        """The parameters as `render_objects` keywords."""
        return {n: getattr(self, n) for _, names in self.param_groups for n in names}

    def effects(self):
        """The effects as `render_objects`' `effects=`."""
        return {name: getattr(self, "effect_" + name) for name in self.effect_names}


class PainterlyPanel:
    """A properties panel shown while painterly is the render engine."""

    bl_space_type = "PROPERTIES"
    bl_region_type = "WINDOW"
    COMPAT_ENGINES = {"PAINTERLY"}

    @classmethod
    def poll(cls, context):
        return context.engine in cls.COMPAT_ENGINES


class PAINTERLY_PT_settings(PainterlyPanel, bpy.types.Panel):
    bl_label = "painterly"
    bl_context = "render"

    def draw(self, context):
        s = context.scene.painterly
        col = self.layout.column()
        col.use_property_split = True
        col.prop_search(s, "light", context.scene, "objects")
        for group, names in s.param_groups:
            col.separator()
            col.label(text=group.capitalize())
            for name in names:
                col.prop(s, name)


class PAINTERLY_PT_effects(PainterlyPanel, bpy.types.Panel):
    bl_label = "Effects"
    bl_parent_id = "PAINTERLY_PT_settings"
    bl_context = "render"

    def draw(self, context):
        s = context.scene.painterly
        col = self.layout.column(heading="On")
        col.use_property_split = True
        for name in s.effect_names:
            col.prop(s, "effect_" + name)


class PAINTERLY_PT_passes(PainterlyPanel, bpy.types.Panel):
    """The passes painterly writes, on the view layer (each off costs nothing)."""

    bl_label = "painterly passes"
    bl_context = "view_layer"

    def draw(self, context):
        layer = context.view_layer
        col = self.layout.column(heading="Include")
        col.use_property_split = True
        col.prop(layer, "use_pass_z")
        col.prop(layer, "use_pass_normal")
        col.prop(layer, "use_pass_object_index")
        col.prop(context.scene.painterly, "stroke_pass")


PANELS = (PAINTERLY_PT_settings, PAINTERLY_PT_effects, PAINTERLY_PT_passes)


def register():
    notes, params, effects = _annotations()
    PainterlySettings.__annotations__ = notes
    PainterlySettings.param_groups = params
    PainterlySettings.effect_names = effects
    bpy.utils.register_class(PainterlySettings)
    bpy.types.Scene.painterly = bpy.props.PointerProperty(type=PainterlySettings)
    for panel in PANELS:
        bpy.utils.register_class(panel)


def unregister():
    for panel in reversed(PANELS):
        bpy.utils.unregister_class(panel)
    del bpy.types.Scene.painterly
    bpy.utils.unregister_class(PainterlySettings)
