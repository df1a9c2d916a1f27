"""The PAINTERLY render engine: hands Blender's scene at the current frame to painterly
and writes the painted frame, and the layers the view layer asks for, into Blender's render
result.

Passes, as Blender's own engines name them (View Layer properties > Passes): Combined (the
painted frame, scene-linear: Blender's Standard view transform shows painterly's picture
as `painterly render` writes it), Depth (`use_pass_z`: distance along the camera's axis,
Blender units, 1e10 on the background as Cycles writes it), Normal (`use_pass_normal`:
world-space shading normal), Vector (`use_pass_vector`: Cycles' motion vectors, in pixels with
y up, towards the previous frame and from the next: the scene is also painted at the frames
either side, so the pass costs two frames more), IndexOB (`use_pass_object_index`: each object's Pass Index),
and painterly's own Stroke ID (the painterly panel: the id + 1 of the stroke on top at each
pixel, the same stroke's in every frame of an animation). A pass that is off is not read
back: painterly does not build the attachment or the pass that makes it.
"""

import json
import os
import time

import bpy
import numpy as np

from . import props
from . import scene as bscene

_renderer = None
_meshes = {}  # part key -> (painterly.Mesh, its shape's digest), kept across frames and renders


def renderer():
    """One painterly renderer for the Blender session: its GPU, pipelines and meshes stay
    between frames, so an animation uploads each distinct mesh once."""
    global _renderer
    if _renderer is None:
        import painterly

        _renderer = painterly.Renderer()
    return _renderer


# A viewport frame slower than this (seconds) is drawn at half size first after a change.
SLOW_VIEW_S = 0.25
# The viewport of a scene with nothing to paint: painterly's default background.
EMPTY_BACKGROUND = (0.93, 0.91, 0.86)


def _paint(depsgraph, view, projection, width, height, aov, stats):
    """The scene at the current frame painted through `view` and `projection` at `width` x
    `height` with the `aov` layers: `render_objects`' result (None with nothing to paint) and
    the placed objects. Meshes are uploaded once and moved in place where they deform."""
    scene = depsgraph.scene
    settings = scene.painterly
    if stats:
        stats("", "painterly: reading the scene")
    placed, arrays = bscene.mesh_objects(depsgraph)
    r = renderer()
    # Upload what is new (a texture's pixels are read only then), move what deformed in
    # place (its strokes keep their ids), let go of what this frame no longer draws.
    for key in set(_meshes) - set(arrays):
        del _meshes[key]
    for key, a in arrays.items():
        shape = bscene.arrays_key({k: a[k] for k in bscene.SHAPE})
        held = _meshes.get(key)
        if held is None:
            images = a.pop("textures", None)
            if images:
                a["textures"] = [bscene.texture_pixels(i) for i in images]
            _meshes[key] = (r.mesh(name=key, **a), shape)
        elif held[1] != shape:
            held[0].update(a["positions"], normals=a["normals"])
            _meshes[key] = (held[0], shape)
    kwargs = settings.params()
    light = bscene.light_direction(depsgraph, settings.light, bscene.scene_bounds_centre(placed))
    if light is not None:
        kwargs["light"] = tuple((view.to_3x3() @ light).normalized())
    if stats:
        stats("", f"painterly: painting {len(placed)} objects")
    if not placed:
        return None, placed
    out = r.render_objects(
        [(_meshes[p.key][0], p.matrix, None, p.style, p.name) for p in placed],
        view=[list(row) for row in view],
        projection=[list(row) for row in projection],
        width=width,
        height=height,
        effects=settings.effects(),
        aov=aov or None,
        **kwargs,
    )
    return out, placed


def _log_view(state, image, view, projection, width, height):
    """Where $PAINTERLY_VIEWPORT_LOG names a folder (tests/blender.rs), each viewport frame's
    picture (view-N.rgba: its rows from the top, four bytes a pixel) and a JSON line of its
    size, scale, time and matrices in views.jsonl."""
    folder = os.environ.get("PAINTERLY_VIEWPORT_LOG")
    if not folder:
        return
    n = state["draws"]
    if image is not None:
        with open(os.path.join(folder, f"view-{n}.rgba"), "wb") as f:
            f.write(np.ascontiguousarray(image, np.uint8).tobytes())
    with open(os.path.join(folder, "views.jsonl"), "a") as f:
        f.write(json.dumps({"draw": n, "width": width, "height": height, "scale": state["scale"],
                            "seconds": state["seconds"], "view": [list(r) for r in view],
                            "projection": [list(r) for r in projection]}) + "\n")


def _crypto_kinds(layer):
    """The Cryptomatte layers the view layer asks for (View Layer > Passes > Cryptomatte)."""
    kinds = []
    if getattr(layer, "use_pass_cryptomatte_object", False):
        kinds.append("CryptoObject")
    if getattr(layer, "use_pass_cryptomatte_material", False):
        kinds.append("CryptoMaterial")
    return kinds


def _crypto_levels(layer):
    """Its passes per kind: two ranks each, for the view layer's levels."""
    return (getattr(layer, "pass_cryptomatte_depth", 6) + 1) // 2


def _flip(a):
    """Top row first (painterly) to bottom row first (Blender), as (pixels, channels)."""
    a = a[::-1]
    return np.ascontiguousarray(a.reshape(a.shape[0] * a.shape[1], -1), dtype=np.float32)


class PainterlyRenderEngine(bpy.types.RenderEngine):
    """painterly: Gooch shading repainted by GPU-generated brush strokes."""

    bl_idname = "PAINTERLY"
    bl_label = "painterly"
    bl_use_preview = False
    bl_use_postprocess = True

    def update_render_passes(self, scene=None, renderlayer=None):
        self.register_pass(scene, renderlayer, "Combined", 4, "RGBA", "COLOR")
        if renderlayer.use_pass_z:
            self.register_pass(scene, renderlayer, "Depth", 1, "Z", "VALUE")
        if renderlayer.use_pass_normal:
            self.register_pass(scene, renderlayer, "Normal", 3, "XYZ", "VECTOR")
        if renderlayer.use_pass_vector:
            self.register_pass(scene, renderlayer, "Vector", 4, "XYZW", "VECTOR")
        if renderlayer.use_pass_object_index:
            self.register_pass(scene, renderlayer, "IndexOB", 1, "X", "VALUE")
        if scene.painterly.stroke_pass:
            self.register_pass(scene, renderlayer, "Stroke ID", 1, "X", "VALUE")
        for kind in _crypto_kinds(renderlayer):
            for level in range(_crypto_levels(renderlayer)):
                self.register_pass(scene, renderlayer, f"{kind}{level:02}", 4, "RGBA", "COLOR")

    def render(self, depsgraph):
        try:
            self._render(depsgraph)
        except Exception as e:  # a SceneError, a painterly.Error, the rest: said, not swallowed
            self.report({"ERROR"}, f"painterly: {e}")
            raise

    def _render(self, depsgraph):
        scene = depsgraph.scene
        layer = depsgraph.view_layer
        scale = scene.render.resolution_percentage / 100
        width = max(1, int(scene.render.resolution_x * scale))
        height = max(1, int(scene.render.resolution_y * scale))
        view, projection, camera_world = bscene.camera_matrices(depsgraph, depsgraph.scene_eval.camera, width, height)
        aov = []
        if layer.use_pass_object_index:
            aov.append("object")
        if layer.use_pass_z:
            aov.append("depth")
        if layer.use_pass_normal:
            aov.append("normal")
        if scene.painterly.stroke_pass:
            aov.append("stroke")
        if _crypto_kinds(layer):
            aov.append("cryptomatte")
        if layer.use_pass_vector:
            aov.append("motion")
        film_transparent = scene.render.film_transparent
        if film_transparent:
            aov.append("coverage")
        out, placed = _paint(depsgraph, view, projection, width, height, aov, self.update_stats)
        if out is not None and not aov:
            out = {"image": out, "aov": {}}
        if out is not None and layer.use_pass_vector:
            out["vector"] = self._vector(depsgraph, out["motion_frame"], width, height)
        self._write(out, placed, width, height, layer, camera_world, film_transparent)

    def _vector(self, depsgraph, now, width, height):
        """Blender's Vector pass of the frame whose surface is `now` (a painterly.MotionFrame),
        as Cycles writes it (raster pixels, y up): the previous frame's position minus this
        one's, then this one's minus the next's, for every surface point, hidden there or not
        (0 where a point cannot be carried: the background, an object not in that frame). The
        frames either side are painted after this one, so that a mesh first seen here has its
        strokes born on this frame's pose, as without the pass."""
        scene = depsgraph.scene
        frame = scene.frame_current
        towards = {}
        for step in (-1, 1):
            self.frame_set(frame + step, 0.0)
            view, projection, _ = bscene.camera_matrices(depsgraph, depsgraph.scene_eval.camera, width, height)
            other, _ = _paint(depsgraph, view, projection, width, height, ["motion"], None)
            towards[step] = None if other is None else now.motion_to(other["motion_frame"])
        self.frame_set(frame, 0.0)
        vector = np.zeros((height, width, 4), np.float32)
        for step, (x, y) in ((-1, (0, 1)), (1, (2, 3))):
            d = towards[step]
            if d is not None:
                sign = 1.0 if step < 0 else -1.0  # previous minus now; now minus next
                vector[..., x] = sign * d["X"]
                vector[..., y] = -sign * d["Y"]  # painterly's y runs down, Blender's up
        return vector

    # The Rendered viewport: painted through the viewport's own view, again after an edit, a
    # move or a panel change, a half-size frame first where a full one is slow.

    def view_update(self, context, depsgraph):
        """The scene changed (an edit, a frame, a panel value): paint it again when drawn."""
        self._view_dirty = True
        self.tag_redraw()

    def view_draw(self, context, depsgraph):
        import gpu
        from gpu_extras.presets import draw_texture_2d

        region, rv3d = context.region, context.region_data
        width, height = region.width, region.height
        view = rv3d.view_matrix.copy()
        projection = bscene.GL_TO_WGPU_DEPTH @ rv3d.window_matrix
        key = (width, height, tuple(map(tuple, view)), tuple(map(tuple, projection)), props.changes)
        state = getattr(self, "_view", None)
        stale = state is None or state["key"] != key or getattr(self, "_view_dirty", True)
        if stale or state["scale"] < 1:
            # A new view of a scene whose last frame was slow: half size first, then full.
            slow = state is not None and state["seconds"] > SLOW_VIEW_S
            scale = 0.5 if stale and slow else 1.0
            w, h = max(1, int(width * scale)), max(1, int(height * scale))
            t = time.perf_counter()
            try:
                image, _ = _paint(depsgraph, view, projection, w, h, [], None)
            except Exception as e:  # said in the header, the viewport keeps its last frame
                self.report({"ERROR"}, f"painterly: {e}")
                return
            seconds = time.perf_counter() - t
            rgba = np.zeros((h, w, 4), np.float32)
            rgba[..., 3] = 1.0
            if image is not None:
                rgba[..., :3] = bscene.srgb_decode(image[..., :3] / 255.0)
            else:
                rgba[..., :3] = bscene.srgb_decode(EMPTY_BACKGROUND)
            buffer = gpu.types.Buffer("FLOAT", w * h * 4, _flip(rgba).ravel())
            texture = gpu.types.GPUTexture((w, h), format="RGBA16F", data=buffer)
            state = {"key": key, "scale": scale, "seconds": seconds if scale == 1 else 0.0,
                     "texture": texture, "draws": (state or {}).get("draws", 0) + 1}
            self._view, self._view_dirty = state, False
            _log_view(state, image, view, projection, width, height)
            if scale < 1:
                self.tag_redraw()
        gpu.state.blend_set("ALPHA_PREMULT")
        self.bind_display_space_shader(depsgraph.scene)
        draw_texture_2d(state["texture"], (0, 0), width, height)
        self.unbind_display_space_shader()
        gpu.state.blend_set("NONE")

    def _write(self, out, placed, width, height, layer, camera_world, film_transparent):
        result = self.begin_result(0, 0, width, height)
        passes = result.layers[0].passes
        if out is None:  # nothing to paint: the background
            rgba = np.zeros((height, width, 4), np.float32)
            rgba[..., 3] = 0.0 if film_transparent else 1.0
            passes["Combined"].rect.foreach_set(_flip(rgba))
            self.end_result(result)
            return
        image, aov = out["image"], out["aov"]
        rgba = np.empty(image.shape, np.float32)
        rgba[..., :3] = bscene.srgb_decode(image[..., :3] / 255.0)
        rgba[..., 3] = aov["coverage"] if film_transparent else 1.0
        if film_transparent:
            rgba[..., :3] *= rgba[..., 3:]  # Blender's Combined is premultiplied
        passes["Combined"].rect.foreach_set(_flip(rgba))
        if "Depth" in passes and "Z" in aov:
            z = np.where(np.isfinite(aov["Z"]), aov["Z"], 1e10)
            passes["Depth"].rect.foreach_set(_flip(z[..., None]))
        if "Normal" in passes and "N.X" in aov:
            n = np.stack([aov["N.X"], aov["N.Y"], aov["N.Z"]], axis=-1)
            rot = np.array(camera_world.to_3x3(), np.float32)
            passes["Normal"].rect.foreach_set(_flip(n @ rot.T))
        if "Vector" in passes and "vector" in out:
            passes["Vector"].rect.foreach_set(_flip(out["vector"]))
        if "IndexOB" in passes and "object.id" in aov:
            ids = aov["object.id"].astype(np.int64)
            index = np.array([0] + [p.pass_index for p in placed], np.float32)
            passes["IndexOB"].rect.foreach_set(_flip(index[ids][..., None]))
        if "Stroke ID" in passes and "stroke.id" in aov:
            passes["Stroke ID"].rect.foreach_set(_flip(aov["stroke.id"][..., None]))
        self._write_cryptomatte(result, passes, out, layer)
        self.end_result(result)

    def _write_cryptomatte(self, result, passes, out, layer):
        """The Cryptomatte passes under Blender's names (`CryptoObject00`, ...: painterly's
        ranks, zero past them) and their manifests in the result's metadata, keyed by the
        view layer's `ViewLayer.CryptoObject` as Blender's own engines write them, so that
        the Cryptomatte node picks an object or a material by name."""
        import painterly

        aov = out["aov"]
        for kind in _crypto_kinds(layer):
            for level in range(_crypto_levels(layer)):
                name = f"{kind}{level:02}"
                if name not in passes:
                    continue
                rgba = np.zeros(out["image"].shape[:2] + (4,), np.float32)
                for c, channel in enumerate("RGBA"):
                    if f"{name}.{channel}" in aov:
                        rgba[..., c] = aov[f"{name}.{channel}"]
                passes[name].rect.foreach_set(_flip(rgba))
            full = f"{layer.name}.{kind}"
            key = f"{painterly.cryptomatte_hash(full):08x}"[:7]
            for field, value in (("name", full), ("hash", "MurmurHash3_32"),
                                 ("conversion", "uint32_to_float32"),
                                 ("manifest", out["cryptomatte"][kind])):
                result.stamp_data_add_field(f"cryptomatte/{key}/{field}", value)
