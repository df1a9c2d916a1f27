"""Blender's scene at the current frame in painterly's terms: every visible mesh object
(modifiers applied) as arrays with its world matrix, its materials' base colours and textures,
the active camera's view and projection (lens, sensor fit, shift, clip planes), and the
direction towards the scene's light.

Blender's world is Z-up and painterly's built-in views are Y-up, but nothing here converts
axes: the camera is handed over as its own view matrix, so painterly sees the scene as the
camera does whatever way is up. Lengths stay in Blender units (the unit scale only names
them): strokes are sized against the view depth of the scene's centre, so a scene and its
copy a thousand times larger paint alike (tests/blender.rs checks it)."""

import hashlib
import os
import struct
import zlib

import numpy as np
from mathutils import Matrix, Vector

# Blender's material-less surface, linear: Cycles' and Eevee's default grey.
DEFAULT_ALBEDO = (0.8, 0.8, 0.8)

# OpenGL's clip depth (-1..1) to wgpu's (0..1): what calc_matrix_camera gives to what
# painterly takes.
GL_TO_WGPU_DEPTH = Matrix(((1, 0, 0, 0), (0, 1, 0, 0), (0, 0, 0.5, 0.5), (0, 0, 0, 1)))


class SceneError(Exception):
    """Something in the scene painterly cannot render, said so it can be fixed."""


def srgb_encode(linear):
    """Linear colour values to sRGB-encoded ones (painterly's colours are display-referred)."""
    c = np.clip(np.asarray(linear, np.float64), 0.0, 1.0)
    return np.where(c <= 0.0031308, 12.92 * c, 1.055 * np.power(c, 1 / 2.4) - 0.055)


def srgb_decode(encoded):
    """sRGB-encoded values to linear ones (what Blender's Combined pass holds)."""
    c = np.asarray(encoded, np.float32)
    return np.where(c <= 0.04045, c / 12.92, np.power((c + 0.055) / 1.055, 2.4)).astype(np.float32)


def texture_pixels(image):
    """A Blender image as (h, w, 4) uint8, top row first, display-referred as painterly
    samples it (byte images as stored; float images encoded to sRGB)."""
    w, h = image.size
    if w == 0 or h == 0:
        raise SceneError(f"image '{image.name}' has no pixels (is its file missing?)")
    px = np.empty(w * h * 4, np.float32)
    image.pixels.foreach_get(px)
    px = px.reshape(h, w, 4)[::-1]
    if image.is_float:
        px[..., :3] = srgb_encode(px[..., :3])
    return np.ascontiguousarray(np.round(np.clip(px, 0, 1) * 255).astype(np.uint8))


def material_albedo(material):
    """(linear base colour, Blender image or None) of a material: a Principled BSDF's Base
    Color (its value, or the image of an Image Texture node linked to it), else the
    material's viewport colour; Blender's default grey for an empty slot."""
    if material is None:
        return DEFAULT_ALBEDO, None
    if material.use_nodes and material.node_tree is not None:
        for node in material.node_tree.nodes:
            if node.type != "BSDF_PRINCIPLED":
                continue
            base = node.inputs["Base Color"]
            if base.is_linked:
                source = base.links[0].from_node
                if source.type == "TEX_IMAGE" and source.image is not None:
                    return (1.0, 1.0, 1.0), source.image
            return tuple(base.default_value[:3]), None
    return tuple(material.diffuse_color[:3]), None


def mesh_arrays(obj):
    """An evaluated mesh object's triangles as painterly's arrays (`Renderer.mesh`'s
    keywords, but `textures` the Blender images: their pixels are read only for an upload),
    or None where it has none. Corners that share a vertex, normal, uv and
    material become one vertex, so smooth surfaces stay connected for the stroke directions
    and flat or split edges stay sharp. A flat face's corners are its own, never shared with
    another face's of the same normal: its vertices then depend on the mesh's topology, not
    on its shape, so a flat-shaded mesh that deforms keeps its vertices (and its strokes and
    motion) where coplanar faces stop being coplanar."""
    me = obj.to_mesh()
    try:
        me.calc_loop_triangles()
        nt = len(me.loop_triangles)
        if nt == 0:
            return None
        if hasattr(me, "calc_normals_split"):
            me.calc_normals_split()  # Blender < 4.1: custom and auto-smooth normals
        nl = len(me.loops)
        tri = np.empty(nt * 3, np.int32)
        me.loop_triangles.foreach_get("loops", tri)
        tri_material = np.empty(nt, np.int32)
        me.loop_triangles.foreach_get("material_index", tri_material)
        vertex_of = np.empty(nl, np.int32)
        me.loops.foreach_get("vertex_index", vertex_of)
        normal = np.empty(nl * 3, np.float32)
        me.loops.foreach_get("normal", normal)
        co = np.empty(len(me.vertices) * 3, np.float32)
        me.vertices.foreach_get("co", co)
        uv_layer = me.uv_layers.active
        uv = None
        if uv_layer is not None:
            uv = np.empty(nl * 2, np.float32)
            uv_layer.data.foreach_get("uv", uv)
            uv = uv.reshape(-1, 2)[tri]
        # A flat face's own group (its polygon), -1 for smooth ones: before the normal, so the
        # vertices' order too is the topology's.
        polygon = np.empty(nt, np.int32)
        me.loop_triangles.foreach_get("polygon_index", polygon)
        smooth = np.empty(len(me.polygons), bool)
        me.polygons.foreach_get("use_smooth", smooth)
        group = np.where(smooth[polygon], -1, polygon)
        columns = [vertex_of[tri, None], np.repeat(group, 3)[:, None], np.repeat(tri_material, 3)[:, None]]
        if uv is not None:
            columns.append(uv)
        density_name, density = density_map(obj, me, tri, vertex_of)
        if density is not None:
            columns.append(density[:, None])
        columns.append(normal.reshape(-1, 3)[tri])
        corners = np.concatenate([c.astype(np.float64) for c in columns], axis=1)
        unique, inverse = np.unique(corners, axis=0, return_inverse=True)
        # The columns: vertex, group, material, uv (2), density, normal (3).
        uv_at, density_at = 3, 3 + 2 * (uv is not None)
        materials = [s.material for s in obj.material_slots] or [None]
        albedos = [material_albedo(m) for m in materials]
        images = []
        for _, image in albedos:
            if image is not None and image not in images:
                images.append(image)
        slot = np.clip(unique[:, 2].astype(np.int64), 0, len(albedos) - 1)
        out = {
            "positions": co.reshape(-1, 3)[unique[:, 0].astype(np.int64)],
            "indices": inverse.reshape(-1, 3).astype(np.int64),
            "normals": unique[:, -3:].astype(np.float32),
            # Each vertex's material slot (the style split reads it; not painterly's).
            "slot": slot,
            # Cryptomatte's materials: each slot's material by name, each vertex's slot.
            "materials": [m.name if m is not None else "default material" for m in materials],
            "material_of": slot.astype(np.int64),
        }
        # An object without a material shows Blender's default surface (DEFAULT_ALBEDO), as
        # Cycles and Eevee show it, not painterly's own default colour.
        base = srgb_encode([a for a, _ in albedos])
        out["colors"] = base[slot].astype(np.float32)
        if density is not None:
            # The density map: its column, painterly's attribute of the same name.
            out["attributes"] = {density_name: unique[:, density_at].astype(np.float32)}
            out["maps"] = {"strokes.density": f"{density_name}.r"}
        textures = painted_textures(obj)
        if textures and uv is None:
            raise SceneError(
                f"object '{obj.name}': its density or flow texture is read at its UVs, and its "
                "mesh has no UV map (UV Editing > Unwrap)"
            )
        # Clamped: a painted map covers the UV square, and its edges do not blend with the
        # opposite side's.
        if "density" in textures:
            density_map_texture = {"texture": textures["density"], "channel": "r", "wrap": "clamp"}
            out.setdefault("maps", {})["strokes.density"] = density_map_texture
        if "flow" in textures:
            out["flow"] = {"texture": textures["flow"], "wrap": "clamp"}
        if uv is not None:
            # Blender's v runs up the image, painterly's (glTF's) down.
            out["uvs"] = np.column_stack([unique[:, uv_at], 1.0 - unique[:, uv_at + 1]]).astype(np.float32)
            if images:
                which = np.array([images.index(i) if i is not None else -1 for _, i in albedos])
                out["textures"] = images  # Blender images: read on upload (engine.py)
                out["texture_of"] = which[slot]
        return out
    finally:
        obj.to_mesh_clear()


# Where the painted textures are written for painterly to read (a folder of this session's).
_TEXTURE_DIR = []


def painted_textures(obj):
    """The object's density and flow textures (its style's `density_texture` and
    `flow_texture`), each written as a PNG of its stored values for painterly to read: {"density":
    path, "flow": path}, empty without them. A file is named by the image and a digest of its
    pixels, so a repainted image is read again."""
    st = getattr(obj, "painterly_style", None)
    out = {}
    for kind in ("density", "flow"):
        image = getattr(st, kind + "_texture", None) if st is not None else None
        if image is None:
            continue
        w, h = image.size
        if w == 0 or h == 0:
            raise SceneError(f"object '{obj.name}': its {kind} texture '{image.name}' has no pixels")
        px = np.empty(w * h * 4, np.float32)
        image.pixels.foreach_get(px)
        if not _TEXTURE_DIR:
            import tempfile

            _TEXTURE_DIR.append(tempfile.mkdtemp(prefix="painterly-textures-"))
        digest = hashlib.sha1(px.tobytes()).hexdigest()[:16]
        path = os.path.join(_TEXTURE_DIR[0], f"{kind}-{digest}.png")
        if not os.path.exists(path):
            # Top row first, 8 bits, as stored (a map is data: no colour management).
            rgba = (np.clip(px.reshape(h, w, 4)[::-1], 0.0, 1.0) * 255.0 + 0.5).astype(np.uint8)
            write_png(path, rgba)
        out[kind] = path
    return out


def write_png(path, rgba):
    """An RGBA8 image (rows top first) as a PNG file, with the standard library."""
    h, w, _ = rgba.shape
    raw = b"".join(b"\x00" + rgba[y].tobytes() for y in range(h))

    def chunk(kind, data):
        body = kind + data
        return struct.pack(">I", len(data)) + body + struct.pack(">I", zlib.crc32(body) & 0xFFFFFFFF)

    png = b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 6, 0, 0, 0))
    png += chunk(b"IDAT", zlib.compress(raw, 6)) + chunk(b"IEND", b"")
    with open(path + ".part", "wb") as f:
        f.write(png)
    os.replace(path + ".part", path)


def density_map(obj, me, tri, vertex_of):
    """The object's density map (its style's `density_attribute`: a colour attribute's red
    channel, per triangle corner), or (None, None) without one."""
    name = obj.painterly_style.density_attribute if hasattr(obj, "painterly_style") else ""
    if not name:
        return None, None
    attr = me.color_attributes.get(name)
    if attr is None:
        have = ", ".join(a.name for a in me.color_attributes) or "none"
        raise SceneError(
            f"object '{obj.name}': its density map '{name}' is not a colour attribute of its mesh "
            f"(its colour attributes: {have}; paint one in Vertex Paint)"
        )
    rgba = np.empty(len(attr.data) * 4, np.float32)
    attr.data.foreach_get("color", rgba)
    red = rgba.reshape(-1, 4)[:, 0]
    return name, (red[vertex_of[tri]] if attr.domain == "POINT" else red[tri])


def style_of(obj, material=None):
    """A style dict (the file form) of an object's part painted with `material`: the
    material's panel keys, then the object's own over them; None where neither overrides
    anything."""
    style = {}
    if material is not None:
        style.update(material.painterly_style.style())
    style.update(obj.painterly_style.style())
    return style or None


# The arrays of a mesh with one value per vertex (the rest describe the whole mesh).
PER_VERTEX = ("positions", "normals", "colors", "uvs", "texture_of", "material_of")


def style_parts(obj, arrays):
    """An object's arrays split by style: [(style, arrays)], one part per group of material
    slots whose styles (`style_of`) are the same, each with its own vertices, in slot
    order; the whole mesh as one part where every slot paints alike."""
    materials = [s.material for s in obj.material_slots] or [None]
    styles = [style_of(obj, m) for m in materials]
    keys = [repr(sorted((st or {}).items())) for st in styles]
    if len(set(keys)) == 1:
        return [(styles[0], arrays)]
    tri_slot = np.clip(arrays["slot"][arrays["indices"][:, 0]], 0, len(styles) - 1)
    parts = []
    for key in dict.fromkeys(keys):
        slots = [i for i, k in enumerate(keys) if k == key]
        tris = arrays["indices"][np.isin(tri_slot, slots)]
        if len(tris) == 0:
            continue
        used, local = np.unique(tris, return_inverse=True)
        part = {k: v for k, v in arrays.items() if k not in PER_VERTEX and k != "slot"}
        for k in PER_VERTEX:
            if k in arrays:
                part[k] = arrays[k][used]
        if "attributes" in arrays:
            part["attributes"] = {n: v[used] for n, v in arrays["attributes"].items()}
        part["indices"] = local.reshape(-1, 3).astype(np.int64)
        parts.append((styles[slots[0]], part))
    return parts


# The arrays a deforming mesh changes from frame to frame (`Mesh.update` moves them).
SHAPE = ("positions", "normals")


def arrays_key(arrays, skip=()):
    """A digest of a mesh's arrays but `skip` (and its textures' names)."""
    h = hashlib.blake2b(digest_size=16)
    for k in sorted(k for k in arrays if k not in skip):
        h.update(k.encode())
        if k == "textures":
            for image in arrays[k]:
                h.update(image.name_full.encode())
        elif isinstance(arrays[k], dict):
            for name in sorted(arrays[k]):
                h.update(name.encode())
                v = arrays[k][name]
                if isinstance(v, str):
                    h.update(v.encode())
                elif isinstance(v, dict):  # a texture map or flow: its file, named by its pixels
                    h.update(repr(sorted(v.items())).encode())
                else:
                    h.update(np.ascontiguousarray(v).tobytes())
        else:
            h.update(np.ascontiguousarray(arrays[k]).tobytes())
    return h.hexdigest()


class Placed:
    """One mesh object of the frame: its arrays' key, its world matrix, its pass index, its
    world bounding-box corners and its style (`style_of`)."""

    def __init__(self, name, key, matrix, pass_index, corners, style=None):
        self.name, self.key, self.matrix = name, key, matrix
        self.pass_index, self.corners, self.style = pass_index, corners, style


def mesh_objects(depsgraph):
    """The frame's mesh objects (modifiers applied; instances from collections, particles
    and geometry nodes included) in a stable order, and the arrays of each distinct mesh by
    key. An instance's data is valid only while the depsgraph iterates, so everything is
    read here."""
    placed, arrays, key_of = [], {}, {}
    for inst in depsgraph.object_instances:
        obj = inst.object
        if obj.type not in {"MESH", "CURVE", "SURFACE", "META", "FONT"}:
            continue
        if not getattr(inst, "show_self", True):
            continue
        source = obj.original.name
        if source not in key_of:
            a = mesh_arrays(obj)
            key_of[source] = []
            if a is not None:
                for k, (style, part) in enumerate(style_parts(obj.original, a)):
                    part.pop("slot", None)
                    # Keyed by the object's part and its topology (all but the positions and
                    # normals): a deforming mesh keeps its uploaded mesh, moved in place, and
                    # so its surface seeds and stroke ids.
                    key = f"{source}/{k}/{arrays_key(part, SHAPE)}"
                    arrays.setdefault(key, part)
                    key_of[source].append((key, style))
        matrix = inst.matrix_world.copy()
        parent = inst.parent.original.name if inst.is_instance and inst.parent else ""
        corners = [matrix @ Vector(c) for c in obj.bound_box]
        for k, (key, style) in enumerate(key_of[source]):
            order = (source, k, parent, inst.random_id if inst.is_instance else 0)
            p = Placed(source, key, matrix, obj.original.pass_index, corners, style)
            placed.append((order, p))
    placed.sort(key=lambda p: p[0])
    return [p for _, p in placed], arrays


def camera_matrices(depsgraph, camera, width, height):
    """The active camera's view (world to view, rigid) and projection (wgpu's clip depth),
    as Blender renders through it: lens, sensor fit, shift and clip planes included."""
    if camera is None:
        raise SceneError("the scene has no active camera: add one (Add > Camera) and set it active")
    if camera.data.type != "PERSP":
        raise SceneError(
            f"camera '{camera.name}' is {camera.data.type.lower()}: painterly renders through a "
            "perspective camera (Camera properties > Lens > Type: Perspective)"
        )
    render = depsgraph.scene.render
    gl = camera.calc_matrix_camera(
        depsgraph, x=width, y=height, scale_x=render.pixel_aspect_x, scale_y=render.pixel_aspect_y
    )
    world = camera.matrix_world.normalized()
    return world.inverted(), GL_TO_WGPU_DEPTH @ gl, world


def scene_bounds_centre(placed):
    """The centre of the placed objects' world bounding boxes."""
    corners = [c for p in placed for c in p.corners]
    if not corners:
        return Vector((0, 0, 0))
    lo = Vector(map(min, *corners)) if len(corners) > 1 else corners[0]
    hi = Vector(map(max, *corners)) if len(corners) > 1 else corners[0]
    return (lo + hi) / 2


def light_direction(depsgraph, name, centre):
    """The world direction towards the scene's light, or None without one: `name`'s light,
    else the first light by name. A sun shines along its -Z; a point, spot or area
    light from where it stands towards the scene's centre."""
    lights = sorted(
        (o for o in depsgraph.objects if o.type == "LIGHT"),
        key=lambda o: o.name,
    )
    if name:
        lights = [o for o in lights if o.name == name]
        if not lights:
            raise SceneError(f"no light called '{name}' (painterly panel > Light)")
    if not lights:
        return None
    light = lights[0]
    m = light.matrix_world
    if light.data.type == "SUN":
        d = m.to_3x3() @ Vector((0, 0, 1))
    else:
        d = m.translation - centre
    return d.normalized() if d.length > 0 else None
