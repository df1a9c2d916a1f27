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


# How many times a painterly property changed: the Rendered viewport paints again when it does.
changes = 0


def _changed(self, context):
    """A painterly property changed (a panel edit, a script): redraw every 3D view, whose
    Rendered shading paints again."""
    global changes
    changes += 1
    for window in bpy.context.window_manager.windows:
        for area in window.screen.areas:
            if area.type == "VIEW_3D":
                area.tag_redraw()


# painterly's brushes, and an image of one's own (`brush_file`).
BRUSHES = [
    ("bristle", "Bristle", "Parallel bristle streaks with ragged ends"),
    ("flat", "Flat", "A soft rounded rectangle"),
    ("splatter", "Splatter", "Droplets scattered in an ellipse"),
    ("FILE", "Image", "A PNG: its alpha, or its luminance without transparency"),
]


def _brush_annotations(notes, what, items, default):
    """A brush choice and its image file, as `brush_kind` and `brush_file`."""
    notes["brush_kind"] = bpy.props.EnumProperty(
        name="Brush",
        description=f"The brush {what} strokes are painted with",
        items=items,
        default=default,
        update=_changed,
    )
    notes["brush_file"] = bpy.props.StringProperty(
        name="Brush image", subtype="FILE_PATH", description="The brush's PNG (Brush: Image)", update=_changed
    )


def _brush_name(props):
    """The brush `brush_kind` and `brush_file` name, as painterly takes it (None: the scene's)."""
    if props.brush_kind == "FILE":
        return bpy.path.abspath(props.brush_file)
    return None if props.brush_kind == "SCENE" else props.brush_kind


def _annotations():
    import painterly

    notes = {}
    rows = [p for p in painterly.params() if p["name"] not in SIZED_BY_BLENDER]
    for p in rows:
        common = dict(name=_label(p["name"]), description=p["doc"])
        if p["integer"]:
            notes[p["name"]] = bpy.props.IntProperty(
                update=_changed,
                default=int(min(p["default"], INT_MAX)),
                min=int(max(p["min"], -INT_MAX)),
                max=int(min(p["max"], INT_MAX)),
                **common,
            )
        else:
            notes[p["name"]] = bpy.props.FloatProperty(
                default=p["default"], min=p["min"], max=p["max"], update=_changed, **common
            )
    for name, on in painterly.effects():
        notes["effect_" + name] = bpy.props.BoolProperty(
            name=_label(name), default=on, description=f"painterly's {name} effect", update=_changed
        )
    _brush_annotations(notes, "the scene's", BRUSHES, "bristle")
    notes["light"] = bpy.props.StringProperty(
        update=_changed,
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
        """The parameters as `render_objects` keywords, the brush among them."""
        out = {n: getattr(self, n) for _, names in self.param_groups for n in names}
        out["brush"] = _brush_name(self)
        return out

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
            if group == "brush":
                col.prop(s, "brush_kind")
                if s.brush_kind == "FILE":
                    col.prop(s, "brush_file")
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
        col.prop(layer, "use_pass_cryptomatte_object", text="Cryptomatte Object")
        col.prop(layer, "use_pass_cryptomatte_material", text="Cryptomatte Material")
        sub = col.column()
        sub.active = layer.use_pass_cryptomatte_object or layer.use_pass_cryptomatte_material
        sub.prop(layer, "pass_cryptomatte_depth", text="Levels")
        col.prop(context.scene.painterly, "stroke_pass")


def _style_annotations():
    """A style's properties: for each parameter a style may set (`painterly.style_keys()`),
    a switch `use_NAME` and its value with the table's range and default; and the colour
    attribute whose red channel scales the density (painted in Vertex Paint)."""
    import painterly

    rows = {p["name"]: p for p in painterly.params()}
    notes = {}
    names = painterly.style_keys()
    for name in names:
        p = rows[name]
        notes["use_" + name] = bpy.props.BoolProperty(
            name=_label(name), default=False, description=f"Override the scene's {p['key']}", update=_changed
        )
        notes[name] = bpy.props.FloatProperty(
            name=_label(name),
            default=p["default"],
            min=p["min"],
            max=p["max"],
            description=p["doc"],
            update=_changed,
        )
    _brush_annotations(notes, "this material's or object's", [("SCENE", "Scene's", "The scene's brush")] + BRUSHES, "SCENE")
    notes["density_attribute"] = bpy.props.StringProperty(
        update=_changed,
        name="Density map",
        description="A colour attribute whose red channel (0..1) scales the density: 0 paints no "
        "stroke there (Vertex Paint; the surface anchor reads it)",
    )
    notes["density_texture"] = bpy.props.PointerProperty(
        type=bpy.types.Image,
        update=_changed,
        name="Density texture",
        description="An image in the mesh's UV space whose red channel (0..1, as stored) scales "
        "the density: 0 paints no stroke there (Texture Paint)",
    )
    notes["flow_texture"] = bpy.props.PointerProperty(
        type=bpy.types.Image,
        update=_changed,
        name="Flow texture",
        description="An image in the mesh's UV space whose red and green channels are the "
        "strokes' direction along u and v (0.5 none), its length the weight (Texture Paint)",
    )
    return notes, names


class PainterlyStyle(bpy.types.PropertyGroup):
    """painterly's style of a material or an object (`material.painterly_style`,
    `object.painterly_style`): the keys it overrides, over the scene's (an object's over its
    material's)."""

    style_names = []

    def style(self):
        """The overridden keys as a style dict (`{"brush.size": 2.0}`, the file form)."""
        import painterly

        keys = {p["name"]: p["key"] for p in painterly.params()}
        style = {keys[n]: getattr(self, n) for n in self.style_names if getattr(self, "use_" + n)}
        brush = _brush_name(self)
        if brush is not None:
            style["brush.kind"] = brush
        return style


class PainterlyStylePanel(PainterlyPanel):
    """A style's rows: each key's switch beside its value."""

    def style_of(self, context):
        raise NotImplementedError

    def draw(self, context):
        st = self.style_of(context)
        col = self.layout.column()
        col.use_property_split = True
        for name in st.style_names:
            row = col.row(heading=_label(name))
            row.prop(st, "use_" + name, text="")
            sub = row.row()
            sub.active = getattr(st, "use_" + name)
            sub.prop(st, name, text="")
        col.prop(st, "brush_kind")
        if st.brush_kind == "FILE":
            col.prop(st, "brush_file")
        if self.bl_context == "object" and context.object.type == "MESH":
            col.prop_search(st, "density_attribute", context.object.data, "color_attributes")
            col.template_ID(st, "density_texture", open="image.open")
            col.template_ID(st, "flow_texture", open="image.open")


class PAINTERLY_PT_material_style(PainterlyStylePanel, bpy.types.Panel):
    bl_label = "painterly style"
    bl_context = "material"

    @classmethod
    def poll(cls, context):
        return super().poll(context) and context.material is not None

    def style_of(self, context):
        return context.material.painterly_style


class PAINTERLY_PT_object_style(PainterlyStylePanel, bpy.types.Panel):
    bl_label = "painterly style"
    bl_context = "object"

    @classmethod
    def poll(cls, context):
        return super().poll(context) and context.object is not None

    def style_of(self, context):
        return context.object.painterly_style


PANELS = (
    PAINTERLY_PT_settings,
    PAINTERLY_PT_effects,
    PAINTERLY_PT_passes,
    PAINTERLY_PT_material_style,
    PAINTERLY_PT_object_style,
)


def register():
    notes, params, effects = _annotations()
    PainterlySettings.__annotations__ = notes
    PainterlySettings.param_groups = params
    PainterlySettings.effect_names = effects
    bpy.utils.register_class(PainterlySettings)
    bpy.types.Scene.painterly = bpy.props.PointerProperty(type=PainterlySettings)
    notes, names = _style_annotations()
    PainterlyStyle.__annotations__ = notes
    PainterlyStyle.style_names = names
    bpy.utils.register_class(PainterlyStyle)
    bpy.types.Material.painterly_style = bpy.props.PointerProperty(type=PainterlyStyle)
    bpy.types.Object.painterly_style = bpy.props.PointerProperty(type=PainterlyStyle)
    for panel in PANELS:
        bpy.utils.register_class(panel)


def unregister():
    for panel in reversed(PANELS):
        bpy.utils.unregister_class(panel)
    del bpy.types.Object.painterly_style
    del bpy.types.Material.painterly_style
    bpy.utils.unregister_class(PainterlyStyle)
    del bpy.types.Scene.painterly
    bpy.utils.unregister_class(PainterlySettings)
