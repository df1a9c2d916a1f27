"""painterly from Python: the pictures are the command line's, the keywords are the parameter
table's, bad input is painterly.Error, and the GPU renders with the GIL released.

Needs the `painterly` binary for the cross-checks (PAINTERLY_BIN, else ../target/release/
painterly from this file); without it those tests skip, and fail where CI is set."""
import json
import math
import os
import subprocess
import sys
import threading
import time
from pathlib import Path

import numpy as np
import pytest

import painterly

ROOT = Path(__file__).resolve().parents[2]
SMALL = dict(width=128, height=96)


def cli():
    path = Path(os.environ.get("PAINTERLY_BIN", ROOT / "target" / "release" / "painterly"))
    if not path.exists():
        reason = f"no painterly binary at {path} (cargo build --release, or set PAINTERLY_BIN)"
        if os.environ.get("CI"):
            pytest.fail(reason)
        pytest.skip(reason)
    return path


@pytest.fixture(scope="module")
def renderer():
    return painterly.Renderer()


def to_srgb_byte(linear):
    v = np.where(linear <= 0.0031308, 12.92 * linear, 1.055 * np.power(np.maximum(linear, 0), 1 / 2.4) - 0.055)
    return np.round(np.clip(v, 0, 1) * 255).astype(np.int32)


def test_the_default_scene_is_an_rgba_array(renderer):
    img = renderer.render(painterly.builtin("knot"), **SMALL)
    assert img.shape == (96, 128, 4) and img.dtype == np.uint8
    assert (img[..., 3] == 255).all()
    # Painted, not blank: the background and the knot's colours.
    assert len(np.unique(img.reshape(-1, 4), axis=0)) > 100


def test_the_picture_and_strokes_are_the_command_lines(renderer, tmp_path):
    # The same scene through `painterly render --aov --strokes`: its EXR's colour (read by
    # OpenEXR) is the array within one 8-bit level (the EXR holds it in half floats), and its
    # strokes are the same strokes.
    import OpenEXR

    exr, js = tmp_path / "t.exr", tmp_path / "t.json"
    subprocess.run(
        [cli(), "render", "--builtin", "torus", "--width", "128", "--height", "96", "--brush-size", "4",
         "--seed", "3", "--aov", exr, "--aov-layers", "color", "--strokes", js, "--out", tmp_path / "t.png"],
        check=True, capture_output=True,
    )
    got = renderer.render(painterly.builtin("torus"), brush_size=4, seed=3, strokes=True, **SMALL)
    with OpenEXR.File(str(exr), separate_channels=True) as f:
        ch = f.channels()
        rgb = np.stack([to_srgb_byte(np.asarray(ch[c].pixels, dtype=np.float32)) for c in "RGB"], axis=-1)
    worst = np.abs(rgb - got["image"][..., :3].astype(np.int32)).max()
    assert worst <= 1, worst
    cli_strokes = json.loads(js.read_text())["strokes"]
    assert len(got["strokes"]) == len(cli_strokes) > 50
    assert [s["id"] for s in got["strokes"]] == [s["id"] for s in cli_strokes]


def test_every_parameter_is_a_keyword_with_its_range(renderer):
    rows = painterly.params()
    names = [p["name"] for p in rows]
    assert "brush_size" in names and "cell" in names and len(names) == len(set(names))
    knot = painterly.builtin("knot")
    with pytest.raises(painterly.Error, match="no keyword 'brush_sise'") as e:
        renderer.render(knot, brush_sise=3, **SMALL)
    assert isinstance(e.value, ValueError) and "brush_size" in str(e.value)
    cell = next(p for p in rows if p["name"] == "cell")
    with pytest.raises(painterly.Error, match=r"strokes.cell \(--cell\) must be a whole number"):
        renderer.render(knot, cell=cell["max"] + 1, **SMALL)
    with pytest.raises(painterly.Error, match="must be a number"):
        renderer.render(knot, brush_size="big", **SMALL)
    with pytest.raises(painterly.Error, match="image.width"):
        renderer.render(knot, width=0, height=10)
    # A keyword changes the picture.
    a = renderer.render(knot, **SMALL)
    b = renderer.render(knot, brush_size=6, **SMALL)
    assert (a != b).any()


def test_the_stubs_are_the_tables():
    stubs = (ROOT / "python" / "painterly.pyi").read_text()
    generated = subprocess.run(
        [sys.executable, ROOT / "python" / "tools" / "make_stubs.py"], check=True, capture_output=True, text=True
    ).stdout
    assert stubs == generated, "python/painterly.pyi is stale: python python/tools/make_stubs.py > python/painterly.pyi"
    for p in painterly.params():
        if p["name"] not in ("width", "height"):
            assert f"        {p['name']}: " in stubs and p["doc"] in stubs


def test_aov_layers_come_back_as_float_arrays(renderer):
    out = renderer.render(painterly.builtin("sphere"), aov=["depth", "normal", "stroke", "coverage"], **SMALL)
    aov = out["aov"]
    assert sorted(aov) == ["N.X", "N.Y", "N.Z", "Z", "coverage", "stroke.id"]
    on = aov["coverage"] > 0.5
    assert on.sum() > 1000 and aov["Z"].dtype == np.float32 and aov["Z"].shape == (96, 128)
    assert np.isfinite(aov["Z"][on]).all() and np.isinf(aov["Z"][~on]).all()
    n = np.sqrt(aov["N.X"] ** 2 + aov["N.Y"] ** 2 + aov["N.Z"] ** 2)
    assert np.abs(n[on] - 1).max() < 2e-3 and (aov["N.Z"][on] > -0.01).all()
    assert len(np.unique(aov["stroke.id"][on])) > 50
    with pytest.raises(painterly.Error, match="no AOV layer 'normals'"):
        renderer.render(painterly.builtin("sphere"), aov=["normals"], **SMALL)
    assert painterly.aov_layers()[0] == "color"


def test_models_load_from_paths_and_bytes(renderer, tmp_path):
    obj = b"v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n"
    path = tmp_path / "tet.obj"
    path.write_bytes(obj)
    from_path = renderer.render(renderer.load(path), **SMALL)
    from_bytes = renderer.render(renderer.load(obj), **SMALL)
    assert (from_path == from_bytes).all()
    assert renderer.load(str(path)).name == str(path)
    with pytest.raises(painterly.Error, match="missing.obj: no such file"):
        renderer.load(tmp_path / "missing.obj")
    with pytest.raises(painterly.Error):
        renderer.load(b"v 0 0 0\nf 1 2 3\n")
    with pytest.raises(painterly.Error, match="takes a path"):
        renderer.load(3.5)


def test_usd_scenes_load_from_their_files(renderer, tmp_path):
    obj = b"v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n"
    (tmp_path / "tet.obj").write_bytes(obj)
    usda = """#usda 1.0
(
    metersPerUnit = 1
    upAxis = "Y"
)
def Mesh "Tet" {
    point3f[] points = [(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1)]
    int[] faceVertexCounts = [3, 3, 3, 3]
    int[] faceVertexIndices = [0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3]
}
"""
    (tmp_path / "tet.usda").write_text(usda)
    from_obj = renderer.render(renderer.load(tmp_path / "tet.obj"), **SMALL)
    from_usd = renderer.render(renderer.load(tmp_path / "tet.usda"), **SMALL)
    assert (from_obj == from_usd).all()
    with pytest.raises(painterly.Error, match="read from its file"):
        renderer.load(usda.encode(), name="tet.usda")
    # A file on which the USD crate aborts (found by the fuzzer): refused by the size check
    # before openusd reads it, an error here, and this interpreter lives on.
    crash = ROOT / "fuzz" / "seeds" / "usd" / "crash-usdc-array-allocation.usdc"
    with pytest.raises(painterly.Error, match="an array asks for .* past what a file of 6344 bytes"):
        renderer.load(crash)


def test_the_camera_and_the_light_are_keywords(renderer):
    knot = painterly.builtin("knot")
    a = renderer.render(knot, camera={"yaw": 40, "pitch": 10}, **SMALL)
    b = renderer.render(knot, **SMALL)
    assert (a != b).any()
    lit = renderer.render(knot, light=(1, 0, 0), **SMALL)
    assert (lit != b).any()
    with pytest.raises(painterly.Error, match="has no key 'roll'"):
        renderer.render(knot, camera={"roll": 3}, **SMALL)
    with pytest.raises(painterly.Error, match="camera"):
        renderer.render(knot, camera=0, **SMALL)


def test_the_gil_is_released_while_rendering():
    # A Python thread keeps counting while another renders: with the GIL held it could not
    # count at all. The renderer makes its seeds (no seed cache), so the render lasts.
    renderer = painterly.Renderer(seed_cache=False)
    model = painterly.builtin("knot")
    done = threading.Event()
    ticks = 0

    def render():
        renderer.render(model, width=640, height=360)
        done.set()

    t = threading.Thread(target=render)
    start = time.perf_counter()
    t.start()
    while not done.is_set():
        ticks += 1
        time.sleep(0)
    t.join()
    elapsed = time.perf_counter() - start
    print(f"{ticks} ticks during a {elapsed:.2f} s render")
    assert ticks > 100 and elapsed > 0.05


# Meshes from arrays, through the caller's camera (what the Blender add-on uses).

CUBE_POSITIONS = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)], np.float32)
CUBE_FACES = [(0, 1, 3, 2), (4, 6, 7, 5), (0, 4, 5, 1), (2, 3, 7, 6), (0, 2, 6, 4), (1, 5, 7, 3)]
CUBE_INDICES = [t for a, b, c, d in CUBE_FACES for t in ((a, b, c), (a, c, d))]


def look_at(eye, target, up=(0, 1, 0)):
    eye = np.asarray(eye, np.float64)
    f = np.subtract(target, eye)
    f /= np.linalg.norm(f)
    s = np.cross(f, up)
    s /= np.linalg.norm(s)
    u = np.cross(s, f)
    m = np.eye(4)
    m[0, :3], m[1, :3], m[2, :3] = s, u, -f
    m[:3, 3] = -m[:3, :3] @ eye
    return m


def perspective(fov_y, aspect, near, far):
    t = 1 / math.tan(fov_y / 2)
    return np.array(
        [[t / aspect, 0, 0, 0], [0, t, 0, 0], [0, 0, far / (near - far), near * far / (near - far)], [0, 0, -1, 0]]
    )


def hull_mask(points, width, height):
    """Pixels whose centres lie inside the convex hull of 2D points (CPU, independent)."""
    pts = sorted(map(tuple, points))

    def half(seq):
        h = []
        for p in seq:
            while len(h) >= 2 and (h[-1][0] - h[-2][0]) * (p[1] - h[-2][1]) - (h[-1][1] - h[-2][1]) * (p[0] - h[-2][0]) <= 0:
                h.pop()
            h.append(p)
        return h

    hull = half(pts)[:-1] + half(pts[::-1])[:-1]
    ys, xs = np.mgrid[0:height, 0:width] + 0.5
    inside = np.ones((height, width), bool)
    for (x0, y0), (x1, y1) in zip(hull, hull[1:] + hull[:1]):
        inside &= (x1 - x0) * (ys - y0) - (y1 - y0) * (xs - x0) >= 0
    return inside


def test_a_mesh_of_arrays_covers_its_projection(renderer):
    w, h = 160, 120
    cube = renderer.mesh(CUBE_POSITIONS, CUBE_INDICES, name="cube")
    assert (cube.vertices, cube.triangles) == (8, 12)
    assert cube.bounds == ((-1.0, -1.0, -1.0), (1.0, 1.0, 1.0))
    view, proj = look_at((3.0, 2.2, 4.0), (0, 0, 0)), perspective(0.7, w / h, 0.1, 50)
    out = renderer.render_objects([(cube, np.eye(4))], view=view, projection=proj, width=w, height=h, aov=["coverage", "depth"])
    assert out["image"].shape == (h, w, 4)
    clip = (proj @ view @ np.c_[CUBE_POSITIONS, np.ones(8)].T).T
    ndc = clip[:, :2] / clip[:, 3:]
    px = np.c_[(ndc[:, 0] + 1) / 2 * w, (1 - ndc[:, 1]) / 2 * h]
    want = hull_mask(px, w, h)
    got = out["aov"]["coverage"] > 0.5
    iou = (got & want).sum() / (got | want).sum()
    print(f"a cube of arrays against its CPU projection: IoU {iou:.4f}")
    assert iou > 0.98
    near = np.nanmin(np.where(got, out["aov"]["Z"], np.nan))
    assert abs(near - np.min(-(view @ np.c_[CUBE_POSITIONS, np.ones(8)].T)[2])) < 0.05


def test_placed_copies_carry_their_own_colour_and_id(renderer):
    cube = renderer.mesh(CUBE_POSITIONS, CUBE_INDICES)
    right = np.eye(4)
    right[0, 3] = 2.6
    view, proj = look_at((1.3, 3.0, 7.0), (1.3, 0, 0)), perspective(0.8, 4 / 3, 0.1, 50)
    out = renderer.render_objects(
        [(cube, np.eye(4), (0.9, 0.1, 0.1)), (cube, right, (0.1, 0.2, 0.9))],
        view=view, projection=proj, aov=["object"], strokes=True, **SMALL,
    )
    ids = out["aov"]["object.id"]
    assert {0.0, 1.0, 2.0} <= set(np.unique(ids))
    img = out["image"][..., :3].astype(float)
    a, b = img[ids == 1].mean(0), img[ids == 2].mean(0)
    assert a[0] - a[2] > b[0] - b[2] + 40, (a, b)  # the first redder, the second bluer
    assert {s["object"] for s in out["strokes"]} == {1, 2}  # docs/STROKES.md: the id layer's


def test_cryptomatte_names_the_placed_objects_and_their_materials(renderer):
    # The cube's two materials: its vertices with x < 0 in the first (the cube's 8 corners, each
    # triangle taking its first corner's).
    cube = renderer.mesh(CUBE_POSITIONS, CUBE_INDICES, materials=["Left half", "Right half"],
                         material_of=(np.asarray(CUBE_POSITIONS)[:, 0] > 0).astype(np.int64))
    right = np.eye(4)
    right[0, 3] = 2.6
    view, proj = look_at((1.3, 3.0, 7.0), (1.3, 0, 0)), perspective(0.8, 4 / 3, 0.1, 50)
    out = renderer.render_objects(
        [(cube, np.eye(4), None, None, "Crate"), (cube, right, None, None, "Crate copy")],
        view=view, projection=proj, aov=["object", "cryptomatte"], **SMALL,
    )
    assert "cryptomatte" in painterly.aov_layers()
    manifests = {k: json.loads(v) for k, v in out["cryptomatte"].items()}
    assert set(manifests["CryptoObject"]) == {"Crate", "Crate copy"}
    assert set(manifests["CryptoMaterial"]) <= {"Left half", "Right half"}
    aov, ids = out["aov"], out["aov"]["object.id"]
    for k, name in enumerate(["Crate", "Crate copy"]):
        bits = painterly.cryptomatte_hash(name)
        assert manifests["CryptoObject"][name] == f"{bits:08x}"
        # The matte: the coverage of every rank whose id is the name's.
        matte = np.zeros_like(ids)
        for layer in ("CryptoObject00", "CryptoObject01"):
            for i, c in (("R", "G"), ("B", "A")):
                matte += np.where(aov[f"{layer}.{i}"].view(np.uint32) == bits, aov[f"{layer}.{c}"], 0.0)
        agree = ((matte > 0.5) == (ids == k + 1)).mean()
        print(f"Python's Cryptomatte, {name}: agrees with object.id on {100 * agree:.2f} % of pixels")
        assert agree > 0.99
    with pytest.raises(painterly.Error, match="material_of has 2"):
        renderer.mesh(CUBE_POSITIONS, CUBE_INDICES, materials=["a", "b"], material_of=np.full(8, 2))


def test_ora_writes_the_paintings_layers(renderer, tmp_path):
    import zipfile
    path = tmp_path / "knot.ora"
    img = renderer.render(painterly.builtin("knot"), ora=path, **SMALL)
    with zipfile.ZipFile(path) as z:
        assert z.infolist()[0].filename == "mimetype"
        assert z.read("mimetype") == b"image/openraster"
        names = set(z.namelist())
    assert {"stack.xml", "data/strokes.png", "data/underpainting.png", "mergedimage.png"} <= names
    # The picture is the same as without the file.
    assert (img == renderer.render(painterly.builtin("knot"), **SMALL)).all()
    with pytest.raises(painterly.Error, match="cannot hold impasto"):
        renderer.render(painterly.builtin("knot"), ora=tmp_path / "x.ora", effects={"impasto": True}, **SMALL)
    assert not (tmp_path / "x.ora").exists()


def test_a_texture_paints_where_its_uvs_say(renderer):
    quad = np.array([[-1, -1, 0], [1, -1, 0], [1, 1, 0], [-1, 1, 0]], np.float32)
    uvs = np.array([[0, 1], [1, 1], [1, 0], [0, 0]], np.float32)  # v down the image
    tex = np.zeros((2, 2, 4), np.uint8)
    tex[:, 0] = (230, 30, 30, 255)  # left column red
    tex[:, 1] = (30, 30, 230, 255)  # right column blue
    m = renderer.mesh(quad, [(0, 1, 2), (0, 2, 3)], uvs=uvs, textures=[tex])
    view, proj = look_at((0, 0, 3), (0, 0, 0)), perspective(0.9, 4 / 3, 0.1, 10)
    img = renderer.render_objects([(m, np.eye(4))], view=view, projection=proj, **SMALL)[..., :3].astype(float)
    left, right = img[30:66, 30:50].mean((0, 1)), img[30:66, 78:98].mean((0, 1))
    assert left[0] > right[0] + 30 and right[2] > left[2] + 30, (left, right)


def test_bad_arrays_and_cameras_are_errors_that_say_so(renderer):
    cube = renderer.mesh(CUBE_POSITIONS, CUBE_INDICES)
    view, proj = look_at((3, 2, 4), (0, 0, 0)), perspective(0.7, 4 / 3, 0.1, 50)
    cases = [
        (lambda: renderer.mesh(CUBE_POSITIONS[:, :2], CUBE_INDICES), r"positions must have shape \(n, 3\)"),
        (lambda: renderer.mesh(CUBE_POSITIONS, [(0, 1, 9)]), "indices has 9, outside the 8 positions"),
        (lambda: renderer.mesh(CUBE_POSITIONS, CUBE_INDICES, normals=np.ones((3, 3))), "normals has 3 rows"),
        (lambda: renderer.mesh(CUBE_POSITIONS, CUBE_INDICES, textures=[np.zeros((2, 2, 4), np.uint8)]), "needs uvs"),
        (lambda: renderer.mesh(CUBE_POSITIONS * np.nan, CUBE_INDICES), "finite"),
        (lambda: renderer.render_objects([], view=view, projection=proj), "objects is empty"),
        (lambda: renderer.render_objects([(1, np.eye(4))], view=view, projection=proj), r"objects\[0\] must be"),
        (lambda: renderer.render_objects([(cube, np.eye(3))], view=view, projection=proj), "must be a 4x4 matrix"),
        (lambda: renderer.render_objects([(cube, np.eye(4))], view=view, projection=np.eye(4)), "perspective"),
        (lambda: renderer.render_objects([(cube, np.eye(4))], view=view, projection=proj, cell=0), "cell"),
        (lambda: renderer.render_objects([(cube, np.eye(4))], view=view, projection=proj, effects={"shadow": True}), "no effect 'shadow'"),
    ]
    for call, message in cases:
        with pytest.raises(painterly.Error, match=message):
            call()


def test_effects_switch_by_name(renderer):
    names = dict(painterly.effects())
    assert names["underpainting"] and not names["shadows"]
    knot = painterly.builtin("knot")
    a = renderer.render(knot, **SMALL)
    b = renderer.render(knot, effects={"underpainting": False}, **SMALL)
    assert (a != b).any()
    with pytest.raises(painterly.Error, match="no effect 'glow'"):
        renderer.render(knot, effects={"glow": True}, **SMALL)


def test_surface_seeds_are_kept_in_the_seed_cache(tmp_path):
    sphere = painterly.builtin("sphere")
    a = painterly.Renderer(seed_cache=tmp_path).render(sphere, **SMALL)
    assert len(list(tmp_path.glob("*.seeds"))) == 1
    b = painterly.Renderer(seed_cache=tmp_path).render(sphere, **SMALL)  # read back
    c = painterly.Renderer(seed_cache=False).render(sphere, **SMALL)  # made again
    assert (a == b).all() and (a == c).all()
    assert len(list(tmp_path.glob("*.seeds"))) == 1
    with pytest.raises(painterly.Error, match="seed_cache must be"):
        painterly.Renderer(seed_cache=3.5)


def two_material_glb(fine=None, broad=None):
    """One node whose two primitives, two quads side by side, have the materials Fine and
    Broad, each with these extras (a dict, or none): tests/styles.rs writes the same file."""
    import struct

    def quad(x0, x1):
        return [(x0, -1, 0), (x1, -1, 0), (x1, 1, 0), (x0, 1, 0)]

    pos = b"".join(struct.pack("<3f", *p) for q in (quad(-2, -0.2), quad(0.2, 2)) for p in q)
    idx = struct.pack("<6H", 0, 1, 2, 0, 2, 3) * 2
    binary = pos + idx

    def material(name, extras):
        return {"name": name, **({"extras": extras} if extras else {})}

    doc = {
        "asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
        "materials": [material("Fine", fine), material("Broad", broad)],
        "meshes": [{"primitives": [
            {"attributes": {"POSITION": 0}, "indices": 2, "material": 0},
            {"attributes": {"POSITION": 1}, "indices": 3, "material": 1},
        ]}],
        "buffers": [{"byteLength": len(binary)}],
        "bufferViews": [
            {"buffer": 0, "byteOffset": 0, "byteLength": 48}, {"buffer": 0, "byteOffset": 48, "byteLength": 48},
            {"buffer": 0, "byteOffset": 96, "byteLength": 12}, {"buffer": 0, "byteOffset": 108, "byteLength": 12},
        ],
        "accessors": [
            {"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3", "min": [-2, -1, 0], "max": [-0.2, 1, 0]},
            {"bufferView": 1, "componentType": 5126, "count": 4, "type": "VEC3", "min": [0.2, -1, 0], "max": [2, 1, 0]},
            {"bufferView": 2, "componentType": 5123, "count": 6, "type": "SCALAR"},
            {"bufferView": 3, "componentType": 5123, "count": 6, "type": "SCALAR"},
        ],
    }
    j = json.dumps(doc).encode()
    j += b" " * (-len(j) % 4)
    binary += b"\0" * (-len(binary) % 4)
    total = 12 + 8 + len(j) + 8 + len(binary)
    return (struct.pack("<4sII", b"glTF", 2, total) + struct.pack("<I4s", len(j), b"JSON") + j
            + struct.pack("<I4s", len(binary), b"BIN\0") + binary)


FINE = {"brush.size": 1.5, "brush": {"width": 0.9, "kind": "flat"}}
BROAD = {"brush.size": 6.0, "brush.kind": "splatter", "strokes.angle_variance": 0}


def test_materials_take_their_styles_from_extras_or_a_keyword(renderer, tmp_path):
    kw = dict(width=320, height=160, camera={"yaw": 0, "pitch": 0}, strokes=True, cell=4, size_variance=0.0,
              effects={"depth_scale": False})
    extras = renderer.load(two_material_glb({"painterly": FINE}, {"painterly": BROAD}), "two.glb")
    plain = renderer.load(two_material_glb(), "two.glb")
    out_a = renderer.render(extras, **kw)
    out_b = renderer.render(plain, materials={"Fine": FINE, "Broad": BROAD}, **kw)
    a, b = out_a["strokes"], out_b["strokes"]
    assert a == b and len(a) > 200
    assert (out_a["image"] == out_b["image"]).all(), "extras and materials= paint differently"
    lengths = {s["object"]: round(s["length"], 3) for s in a}
    assert lengths == {1: 6.0, 2: 24.0}, lengths
    brushes = {s["object"]: s["brush"] for s in a}
    assert brushes == {1: "flat", 2: "splatter"}, brushes
    # The scene file's [[material]] entries give the same strokes through the command line.
    (tmp_path / "two.glb").write_bytes(two_material_glb())
    (tmp_path / "two.toml").write_text(
        '[model]\nfile = "two.glb"\n[camera]\nyaw = 0.0\npitch = 0.0\n[image]\nwidth = 320\nheight = 160\n'
        '[strokes]\ncell = 4\nsize_variance = 0.0\n[effects]\ndepth_scale = false\n'
        '[[material]]\nname = "Fine"\nbrush.size = 1.5\nbrush.width = 0.9\nbrush.kind = "flat"\n'
        '[[material]]\nname = "Broad"\nbrush.size = 6.0\nbrush.kind = "splatter"\nstrokes.angle_variance = 0.0\n'
    )
    subprocess.run([cli(), "render", "--scene", tmp_path / "two.toml", "--out", tmp_path / "two.png",
                    "--strokes", tmp_path / "two.json"], check=True, capture_output=True)
    c = json.loads((tmp_path / "two.json").read_text())["strokes"]
    key = [(s["id"], s["object"], s["length"], s["brush"]) for s in a]
    assert [(s["id"], s["object"], s["length"], s["brush"]) for s in c] == key
    with pytest.raises(painterly.Error, match=r"materials\['Fine'\]: 'brush.sise' is not a style key"):
        renderer.render(plain, materials={"Fine": {"brush.sise": 2}}, **kw)


def test_the_frames_brush_is_a_keyword(renderer):
    knot = painterly.builtin("knot")
    bristle = renderer.render(knot, strokes=True, **SMALL)
    flat = renderer.render(knot, strokes=True, brush="flat", **SMALL)
    same = lambda strokes: [{k: v for k, v in s.items() if k != "brush"} for s in strokes]
    assert same(bristle["strokes"]) == same(flat["strokes"])
    assert {s["brush"] for s in flat["strokes"]} == {"flat"}
    assert (bristle["image"] != flat["image"]).any()
    with pytest.raises(painterly.Error, match="unknown brush 'oil'"):
        renderer.render(knot, brush="oil", **SMALL)


def test_placed_copies_and_painted_attributes_take_their_own_style(renderer, tmp_path):
    quad = np.array([[-1, -1, 0], [1, -1, 0], [1, 1, 0], [-1, 1, 0]], np.float32)
    tris = np.array([[0, 1, 2], [0, 2, 3]])
    plane = renderer.mesh(quad, tris)
    right = np.eye(4)
    right[0, 3] = 2.3
    view, proj = look_at((1.15, 0, 6.0), (1.15, 0, 0)), perspective(0.6, 2.0, 0.1, 50)
    kw = dict(view=view, projection=proj, width=320, height=160, strokes=True)
    out = renderer.render_objects([(plane, np.eye(4)), (plane, right, None, {"strokes.density": 0})], **kw)
    assert {s["object"] for s in out["strokes"]} == {1}, "strokes on the copy at density 0"
    with pytest.raises(painterly.Error, match="give them to Renderer.mesh"):
        renderer.render_objects([(plane, np.eye(4), None, {"flow": "_F"})], **kw)
    # A vertex attribute painted 0 over the left half: no stroke centre there (surface anchor).
    n = 9
    xs, ys = np.meshgrid(np.linspace(-1, 1, n), np.linspace(-1, 1, n))
    grid = np.c_[xs.ravel(), ys.ravel(), np.zeros(n * n)].astype(np.float32)
    quads = [(j * n + i, j * n + i + 1, (j + 1) * n + i + 1, (j + 1) * n + i) for j in range(n - 1) for i in range(n - 1)]
    tris = np.array([t for a, b, c, d in quads for t in ((a, b, c), (a, c, d))])
    half = np.c_[(grid[:, 0] > 1e-6).astype(np.float32), np.zeros((n * n, 3), np.float32)]
    painted = renderer.mesh(grid, tris, attributes={"Col": half}, maps={"strokes.density": "Col.r"})
    view = look_at((0, 0, 4.0), (0, 0, 0))
    out = renderer.render_objects([(painted, np.eye(4))], view=view, projection=perspective(0.6, 1.0, 0.1, 50),
                                  width=200, height=200, strokes=True)
    xs = [s["center"][0] for s in out["strokes"]]
    assert len(xs) > 300 and min(xs) >= 99.0, (len(xs), min(xs))
    # The same half from a texture map (an image file, read at the mesh's UVs): none left.
    from PIL import Image
    png = tmp_path / "half.png"
    Image.fromarray(np.array([[0] * 128 + [255] * 128], np.uint8)).save(png)
    uvs = np.c_[(grid[:, 0] + 1) / 2, (grid[:, 1] + 1) / 2].astype(np.float32)
    textured = renderer.mesh(grid, tris, uvs=uvs,
                             maps={"strokes.density": {"texture": str(png), "channel": "r", "wrap": "clamp"}})
    out = renderer.render_objects([(textured, np.eye(4))], view=view, projection=perspective(0.6, 1.0, 0.1, 50),
                                  width=200, height=200, strokes=True)
    xs = [s["center"][0] for s in out["strokes"]]
    assert len(xs) > 300 and min(xs) >= 99.0, (len(xs), min(xs))
    with pytest.raises(painterly.Error, match="the mesh has none"):
        renderer.mesh(grid, tris, maps={"strokes.density": {"texture": str(png)}})
    with pytest.raises(painterly.Error, match="no vertex attribute Colour"):
        renderer.mesh(grid, tris, attributes={"Col": half}, maps={"strokes.density": "Colour.r"})


def bent_grid(n, degrees):
    """An n x n grid over [-1, 1]^2 bent towards +z about its left edge by `degrees` in all,
    and its triangles."""
    u, v = np.meshgrid(np.linspace(-1, 1, n), np.linspace(-1, 1, n))
    u, v = u.ravel(), v.ravel()
    theta = np.radians(degrees)
    a = theta * (u + 1) / 2
    r = 2 / theta
    pos = np.c_[-1 + r * np.sin(a), v, r * (1 - np.cos(a))].astype(np.float32)
    normals = np.c_[-np.sin(a), np.zeros_like(a), np.cos(a)].astype(np.float32)
    quads = [(j * n + i, j * n + i + 1, (j + 1) * n + i + 1, (j + 1) * n + i)
             for j in range(n - 1) for i in range(n - 1)]
    tris = np.array([t for a_, b, c, d in quads for t in ((a_, b, c), (a_, c, d))])
    return pos, normals, tris


def test_a_mesh_updated_in_place_keeps_its_strokes_and_its_memory(renderer):
    import resource

    pos, normals, tris = bent_grid(17, 30.0)
    mesh = renderer.mesh(pos, tris, normals=normals, uvs=(pos[:, :2] + 1) / 2)
    kw = dict(view=look_at((0, 0, 5.0), (0, 0, 0.3)), projection=perspective(0.7, 4 / 3, 0.1, 50),
              width=160, height=120, strokes=True)
    first = renderer.render_objects([(mesh, np.eye(4))], **kw)["strokes"]
    bent, bent_normals, _ = bent_grid(17, 30.5)
    mesh.update(bent, normals=bent_normals)
    second = renderer.render_objects([(mesh, np.eye(4))], **kw)["strokes"]
    ids = {s["id"] for s in second}
    kept = sum(s["id"] in ids for s in first) / len(first)
    assert len(first) > 100 and kept >= 0.95, (len(first), kept)
    assert mesh.bounds[1][2] > 0.5
    with pytest.raises(painterly.Error, match="keeps the mesh's 289 vertices"):
        mesh.update(bent[:10])
    # 500 updates and renders: the resident memory stays flat past the 20th.
    rss = []
    for k in range(500):
        p, nrm, _ = bent_grid(17, 30.0 + 0.01 * k)
        mesh.update(p, normals=nrm)
        renderer.render_objects([(mesh, np.eye(4))], view=kw["view"], projection=kw["projection"],
                                width=64, height=48)
        rss.append(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss)
    assert rss[-1] <= rss[19] * 1.05, (rss[19], rss[-1])


def uv_sphere(rings=32, around=64):
    """A unit sphere's positions (its normals too) and triangles."""
    th, ph = np.meshgrid(np.linspace(0, np.pi, rings + 1), np.linspace(0, 2 * np.pi, around + 1), indexing="ij")
    pos = np.c_[(np.sin(th) * np.cos(ph)).ravel(), np.cos(th).ravel(), (np.sin(th) * np.sin(ph)).ravel()]
    k = lambda i, j: i * (around + 1) + j  # noqa: E731
    tris = [t for i in range(rings) for j in range(around)
            for t in ((k(i, j), k(i, j + 1), k(i + 1, j + 1)), (k(i, j), k(i + 1, j + 1), k(i + 1, j)))]
    return pos.astype(np.float32), np.array(tris)


def test_motion_vectors_are_the_analytic_motion_of_moved_and_updated_meshes(renderer):
    # Two unit spheres: the left one moved in place (Mesh.update), the right one by its
    # transform; the camera still. Where valid, motion.X/Y is this frame's pixel minus the
    # projection of the same point of the sphere in the first frame (a ray-sphere hit, CPU).
    w, h = 240, 160
    pos, tris = uv_sphere()
    left = renderer.mesh(pos, tris, normals=pos, name="left")
    right = renderer.mesh(pos, tris, normals=pos, name="right")
    view, proj = look_at((0, 1.0, 7.0), (0, 0, 0)), perspective(0.6, w / h, 0.5, 50)
    at = lambda x, y=0.0: np.array([[1, 0, 0, x], [0, 1, 0, y], [0, 0, 1, 0], [0, 0, 0, 1.0]])  # noqa: E731
    kw = dict(view=view, projection=proj, width=w, height=h, aov=["motion", "object"])
    first = renderer.render_objects([(left, at(-1.3)), (right, at(1.3))], **kw)
    assert first["aov"]["motion.valid"].max() == 0.0  # a sequence's first frame
    shift = np.array([0.05, 0.03, 0.0])
    left.update((pos + shift).astype(np.float32), normals=pos)
    second = renderer.render_objects([(left, at(-1.3)), (right, at(1.25, -0.04))],
                                     previous=first["motion_frame"], **kw)
    a = second["aov"]
    valid = a["motion.valid"] == 1.0
    ys, xs = np.nonzero(valid)
    px, py = xs + 0.5, ys + 0.5
    inv = np.linalg.inv(proj @ view)
    ndc = lambda z: np.c_[px / w * 2 - 1, 1 - py / h * 2, np.full(px.size, z), np.ones(px.size)]  # noqa: E731
    near, far = (inv @ ndc(0.0).T).T, (inv @ ndc(1.0).T).T
    near, far = near[:, :3] / near[:, 3:], far[:, :3] / far[:, 3:]
    d = (far - near) / np.linalg.norm(far - near, axis=1)[:, None]
    best, earlier = np.full(px.size, np.inf), np.zeros((px.size, 3))
    for centre, back in (((-1.3, 0, 0) + shift, -shift), ((1.25, -0.04, 0), np.array([0.05, 0.04, 0.0]))):
        oc = near - centre
        b = (oc * d).sum(1)
        disc = b * b - ((oc * oc).sum(1) - 1.0)
        t = np.where(disc >= 0, -b - np.sqrt(np.maximum(disc, 0)), np.inf)
        nearer = t < best
        best = np.where(nearer, t, best)
        earlier[nearer] = near[nearer] + d[nearer] * t[nearer, None] + back
    hit = np.isfinite(best)
    clip = (proj @ view @ np.c_[earlier, np.ones(px.size)].T).T
    was = np.c_[(clip[:, 0] / clip[:, 3] + 1) / 2 * w, (1 - clip[:, 1] / clip[:, 3]) / 2 * h]
    err = np.hypot(a["motion.X"][valid] - (px - was[:, 0]), a["motion.Y"][valid] - (py - was[:, 1]))[hit]
    print(f"motion of a moved and an updated sphere: {valid.sum()} valid pixels, error "
          f"{np.median(err):.4f} px (median), {np.percentile(err, 99):.4f} px (99th percentile)")
    assert valid.sum() > 3000 and hit.mean() > 0.99
    assert np.median(err) < 0.1 and np.percentile(err, 99) < 0.5
    assert not valid[a["object.id"] == 0].any()  # the background is never valid
    # The motion towards another frame: of a frame towards itself, none.
    still = second["motion_frame"].motion_to(second["motion_frame"])
    on = still["valid"] == 1.0
    assert on.sum() > 0.99 * valid.sum() and np.abs(still["X"][on]).max() < 1e-3
    with pytest.raises(painterly.Error, match="add \"motion\" to aov"):
        renderer.render_objects([(left, at(0))], view=view, projection=proj, previous=first["motion_frame"])
    with pytest.raises(painterly.Error, match="render_objects"):
        renderer.render(painterly.builtin("sphere"), aov=["motion"])
