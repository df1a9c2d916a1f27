"""Writes tests/usd.rs's USD scenes with Pixar's own library (PyPI usd-core), and what `pxr`
composes of them as JSON: the reference painterly's reader is compared with.

usage: usd_scenes.py OUT_DIR

Writes OUT_DIR/asset.usda (a pyramid, referenced and instanced by the others), still.usda (every
kind of prim and arc painterly reads, Z up in centimetres), still.usdc (the same stage flattened
into the binary format), still.usdz (still.usda packaged with the asset and the texture),
anim.usda (time samples), and for each scene SCENE.json:

- `meters_per_unit`, `up_axis`, `start`, `end`, `tcps`: the stage's metadata;
- `meshes`: per drawn mesh (instance proxies and point-instancer instances included, each
  named as painterly names them) and per time in `times`, its triangles in world space as pxr
  composes them: `corners` (three points a triangle, fan-triangulated, holes left out, winding
  reversed for `leftHanded`), `normals` (authored only, by the inverse transpose, unit) and
  `colors` (displayColor by its interpolation, linear);
- `cameras`: camera-to-world and the frustum's projection per time; `lights`: each light's kind,
  position and direction (its -z) in world space.
"""

import json
import math
import os
import struct
import sys
import zlib

from pxr import Gf, Sdf, Usd, UsdGeom, UsdLux, UsdShade, UsdUtils, Vt

OUT = sys.argv[1]
os.makedirs(OUT, exist_ok=True)


def png(path, w, h):
    """A small RGB checker PNG, written with zlib alone."""
    rows = b""
    for y in range(h):
        rows += b"\0" + b"".join(
            bytes((200, 60, 40) if (x // 4 + y // 4) % 2 else (40, 90, 200)) for x in range(w)
        )

    def chunk(kind, data):
        c = kind + data
        return struct.pack(">I", len(data)) + c + struct.pack(">I", zlib.crc32(c) & 0xFFFFFFFF)

    ihdr = struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0)
    with open(path, "wb") as f:
        f.write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", ihdr) + chunk(b"IDAT", zlib.compress(rows)) + chunk(b"IEND", b""))


def pyramid(stage, path):
    m = UsdGeom.Mesh.Define(stage, path)
    m.CreatePointsAttr([(-1, 0, -1), (1, 0, -1), (1, 0, 1), (-1, 0, 1), (0, 1.5, 0)])
    m.CreateFaceVertexCountsAttr([4, 3, 3, 3, 3])
    m.CreateFaceVertexIndicesAttr([0, 1, 2, 3, 0, 4, 1, 1, 4, 2, 2, 4, 3, 3, 4, 0])
    m.CreateDisplayColorAttr([(0.2, 0.5, 0.8)])
    return m


def write_asset():
    stage = Usd.Stage.CreateNew(os.path.join(OUT, "asset.usda"))
    UsdGeom.SetStageUpAxis(stage, UsdGeom.Tokens.y)
    root = UsdGeom.Xform.Define(stage, "/Asset")
    stage.SetDefaultPrim(root.GetPrim())
    pyramid(stage, "/Asset/Pyramid")
    stage.Save()


def grid(stage, path, nx, ny, size):
    """A grid of nx by ny quads in its xy plane."""
    m = UsdGeom.Mesh.Define(stage, path)
    pts = [((i / nx - 0.5) * size, (j / ny - 0.5) * size, 0.0) for j in range(ny + 1) for i in range(nx + 1)]
    counts, idx = [], []
    for j in range(ny):
        for i in range(nx):
            a = j * (nx + 1) + i
            counts.append(4)
            idx += [a, a + 1, a + nx + 2, a + nx + 1]
    m.CreatePointsAttr(pts)
    m.CreateFaceVertexCountsAttr(counts)
    m.CreateFaceVertexIndicesAttr(idx)
    return m, pts, idx


def material(stage, path, color=None, texture=None):
    mat = UsdShade.Material.Define(stage, path)
    surf = UsdShade.Shader.Define(stage, path + "/Surface")
    surf.CreateIdAttr("UsdPreviewSurface")
    if texture:
        tex = UsdShade.Shader.Define(stage, path + "/Albedo")
        tex.CreateIdAttr("UsdUVTexture")
        tex.CreateInput("file", Sdf.ValueTypeNames.Asset).Set(texture)
        tex.CreateOutput("rgb", Sdf.ValueTypeNames.Float3)
        surf.CreateInput("diffuseColor", Sdf.ValueTypeNames.Color3f).ConnectToSource(tex.ConnectableAPI(), "rgb")
    else:
        surf.CreateInput("diffuseColor", Sdf.ValueTypeNames.Color3f).Set(Gf.Vec3f(*color))
    mat.CreateSurfaceOutput().ConnectToSource(surf.ConnectableAPI(), "surface")
    return mat


def bind(prim, mat):
    UsdShade.MaterialBindingAPI.Apply(prim).Bind(mat)


def look_at(eye, centre, up):
    """Camera to world for a camera at `eye` looking at `centre`."""
    return Gf.Matrix4d().SetLookAt(Gf.Vec3d(*eye), Gf.Vec3d(*centre), Gf.Vec3d(*up)).GetInverse()


def write_still():
    path = os.path.join(OUT, "still.usda")
    stage = Usd.Stage.CreateNew(path)
    UsdGeom.SetStageUpAxis(stage, UsdGeom.Tokens.z)
    UsdGeom.SetStageMetersPerUnit(stage, 0.01)
    world = UsdGeom.Xform.Define(stage, "/World")
    stage.SetDefaultPrim(world.GetPrim())

    # A box of six quads: faceVarying normals, uniform colours, translate / rotateXYZ / scale.
    box = UsdGeom.Mesh.Define(stage, "/World/Box")
    c = [(x, y, z) for z in (-50, 50) for y in (-50, 50) for x in (-50, 50)]
    faces = [[0, 2, 3, 1], [4, 5, 7, 6], [0, 1, 5, 4], [2, 6, 7, 3], [0, 4, 6, 2], [1, 3, 7, 5]]
    box.CreatePointsAttr(c)
    box.CreateFaceVertexCountsAttr([4] * 6)
    box.CreateFaceVertexIndicesAttr(sum(faces, []))
    fnormals = [(0, 0, -1), (0, 0, 1), (0, -1, 0), (0, 1, 0), (-1, 0, 0), (1, 0, 0)]
    box.CreateNormalsAttr([n for n in fnormals for _ in range(4)])
    box.SetNormalsInterpolation(UsdGeom.Tokens.faceVarying)
    colors = [(0.9, 0.1, 0.1), (0.1, 0.9, 0.1), (0.1, 0.1, 0.9), (0.9, 0.9, 0.1), (0.1, 0.9, 0.9), (0.9, 0.1, 0.9)]
    pv = UsdGeom.PrimvarsAPI(box).CreatePrimvar("displayColor", Sdf.ValueTypeNames.Color3fArray, UsdGeom.Tokens.uniform)
    pv.Set(colors)
    x = UsdGeom.Xformable(box)
    x.AddTranslateOp().Set(Gf.Vec3d(-150, 0, 50))
    x.AddRotateXYZOp().Set(Gf.Vec3f(10, 20, 30))
    x.AddScaleOp().Set(Gf.Vec3f(1, 1, 0.5))

    # A sheet: indexed faceVarying st, vertex normals and colours, a hole, left-handed, a
    # matrix op, a textured material.
    sheet, pts, idx = grid(stage, "/World/Sheet", 4, 3, 120.0)
    sheet.CreateOrientationAttr(UsdGeom.Tokens.leftHanded)
    sheet.CreateHoleIndicesAttr([5])
    sheet.CreateNormalsAttr([(0.0, 0.3 * p[0] / 60.0, -1.0) for p in pts])
    sheet.SetNormalsInterpolation(UsdGeom.Tokens.vertex)
    sheet.CreateDisplayColorAttr([(0.5 + p[0] / 240.0, 0.5, 0.5 - p[1] / 240.0) for p in pts])
    UsdGeom.PrimvarsAPI(sheet).GetPrimvar("displayColor").SetInterpolation(UsdGeom.Tokens.vertex)
    st = UsdGeom.PrimvarsAPI(sheet).CreatePrimvar("st", Sdf.ValueTypeNames.TexCoord2fArray, UsdGeom.Tokens.faceVarying)
    st.Set([(p[0] / 120.0 + 0.5, p[1] / 120.0 + 0.5) for p in pts])
    st.SetIndices(Vt.IntArray(idx))
    m = Gf.Matrix4d().SetRotate(Gf.Rotation(Gf.Vec3d(1, 0, 0), 70)) * Gf.Matrix4d().SetTranslate(Gf.Vec3d(150, 0, 60))
    UsdGeom.Xformable(sheet).AddTransformOp().Set(m)
    png(os.path.join(OUT, "checker.png"), 16, 16)
    bind(sheet.GetPrim(), material(stage, "/World/Looks/Checker", texture="./checker.png"))

    # A reference under a parent that its child resets away from.
    group = UsdGeom.Xform.Define(stage, "/World/Group")
    UsdGeom.Xformable(group).AddTranslateOp().Set(Gf.Vec3d(0, 0, 400))
    free = UsdGeom.Xform.Define(stage, "/World/Group/Free")
    fx = UsdGeom.Xformable(free)
    fx.SetResetXformStack(True)
    fx.AddTranslateOp().Set(Gf.Vec3d(0, 150, 0))
    fx.AddRotateXOp().Set(90.0)
    fx.AddScaleOp().Set(Gf.Vec3f(30, 30, 30))
    free.GetPrim().GetReferences().AddReference("./asset.usda")

    # A payload with a coloured material.
    pay = UsdGeom.Xform.Define(stage, "/World/Payload")
    px = UsdGeom.Xformable(pay)
    px.AddTranslateOp().Set(Gf.Vec3d(0, -150, 0))
    px.AddRotateXOp().Set(90.0)
    px.AddScaleOp().Set(Gf.Vec3f(30, 30, 30))
    pay.GetPrim().GetPayloads().AddPayload("./asset.usda")
    bind(pay.GetPrim(), material(stage, "/World/Looks/Red", color=(0.9, 0.3, 0.1)))

    # Two instanceable references to the asset.
    for k, y in enumerate((-60.0, 60.0)):
        inst = UsdGeom.Xform.Define(stage, f"/World/Inst{k + 1}")
        ix = UsdGeom.Xformable(inst)
        ix.AddTranslateOp().Set(Gf.Vec3d(0, y, -40))
        ix.AddRotateXOp().Set(90.0)
        ix.AddScaleOp().Set(Gf.Vec3f(20, 20, 20))
        inst.GetPrim().GetReferences().AddReference("./asset.usda")
        inst.GetPrim().SetInstanceable(True)

    # A point instancer: three pyramids.
    pi = UsdGeom.PointInstancer.Define(stage, "/World/Scatter")
    UsdGeom.Xformable(pi).AddTranslateOp().Set(Gf.Vec3d(150, 0, -60))
    proto = UsdGeom.Xform.Define(stage, "/World/Scatter/Protos/Pyr")
    UsdGeom.Xformable(proto).AddRotateXOp().Set(90.0)
    proto.GetPrim().GetReferences().AddReference("./asset.usda")
    pi.CreatePrototypesRel().SetTargets([proto.GetPath()])
    pi.CreateProtoIndicesAttr([0, 0, 0])
    pi.CreatePositionsAttr([(-40, 0, 0), (0, 30, 10), (40, 0, 0)])
    q = Gf.Rotation(Gf.Vec3d(0, 0, 1), 35).GetQuat()
    pi.CreateOrientationsAttr([Gf.Quath(1, 0, 0, 0), Gf.Quath(q.GetReal(), *q.GetImaginary()), Gf.Quath(0.7071, 0, 0.7071, 0)])
    pi.CreateScalesAttr([(10, 10, 10), (15, 15, 15), (12, 8, 12)])

    # What painterly does not read: a sphere gprim and curves.
    UsdGeom.Sphere.Define(stage, "/World/Ball").CreateRadiusAttr(10.0)
    UsdGeom.BasisCurves.Define(stage, "/World/Hair")

    cam = UsdGeom.Camera.Define(stage, "/World/Cam")
    cam.CreateFocalLengthAttr(30.0)
    cam.CreateHorizontalApertureAttr(32.0)
    cam.CreateVerticalApertureAttr(18.0)
    cam.CreateClippingRangeAttr(Gf.Vec2f(10.0, 5000.0))
    UsdGeom.Xformable(cam).AddTransformOp().Set(look_at((-500, -700, 350), (0, 0, 20), (0, 0, 1)))
    cam2 = UsdGeom.Camera.Define(stage, "/World/Side")
    cam2.CreateFocalLengthAttr(50.0)
    cam2.CreateHorizontalApertureOffsetAttr(1.5)
    cam2.CreateVerticalApertureOffsetAttr(-0.5)
    UsdGeom.Xformable(cam2).AddTransformOp().Set(look_at((900, 0, 100), (0, 0, 0), (0, 0, 1)))

    sun = UsdLux.DistantLight.Define(stage, "/World/Sun")
    UsdGeom.Xformable(sun).AddRotateXYZOp().Set(Gf.Vec3f(40, 0, 30))
    stage.Save()
    # The same stage, flattened into the binary format, and packaged with what it refers to.
    stage.Export(os.path.join(OUT, "still.usdc"))
    UsdUtils.CreateNewUsdzPackage(Sdf.AssetPath(path), os.path.join(OUT, "still.usdz"))
    return stage


def write_anim():
    stage = Usd.Stage.CreateNew(os.path.join(OUT, "anim.usda"))
    UsdGeom.SetStageUpAxis(stage, UsdGeom.Tokens.y)
    stage.SetStartTimeCode(1)
    stage.SetEndTimeCode(25)
    stage.SetTimeCodesPerSecond(24)
    UsdGeom.Xform.Define(stage, "/Root")
    spin = pyramid(stage, "/Root/Spinner")
    sx = UsdGeom.Xformable(spin)
    t = sx.AddTranslateOp()
    r = sx.AddRotateYOp()
    for f, x, a in ((1, -2.0, 0.0), (13, -1.0, 45.0), (25, -2.0, 90.0)):
        t.Set(Gf.Vec3d(x, 0, 0), f)
        r.Set(a, f)
    wave, pts, _ = grid(stage, "/Root/Wave", 6, 6, 2.0)
    wx = UsdGeom.Xformable(wave)
    wx.AddTranslateOp().Set(Gf.Vec3d(1.5, 0.5, 0))
    pattr = wave.GetPointsAttr()
    for f in (1, 9, 17, 25):
        k = (f - 1) / 24.0
        pattr.Set([(x, y, 0.3 * math.sin(3 * x + 6.28 * k)) for x, y, _ in pts], f)
    cam = UsdGeom.Camera.Define(stage, "/Root/Cam")
    cam.CreateFocalLengthAttr(35.0)
    op = UsdGeom.Xformable(cam).AddTranslateOp()
    op.Set(Gf.Vec3d(0, 0.5, 8), 1)
    op.Set(Gf.Vec3d(1, 0.5, 7), 25)
    UsdLux.SphereLight.Define(stage, "/Root/Bulb")
    UsdGeom.Xformable(stage.GetPrimAtPath("/Root/Bulb")).AddTranslateOp().Set(Gf.Vec3d(3, 4, 5))
    stage.Save()
    return stage


def corner_values(values, interp, face, corner, point, indices=None):
    if values is None:
        return None
    k = {"constant": 0, "uniform": face, "vertex": point, "varying": point, "faceVarying": corner}[interp]
    if indices is not None and len(indices):
        k = indices[k]
    return values[k]


def mesh_triangles(mesh, time, to_world):
    """The mesh's triangles at `time` through `to_world` (row vectors, as Gf)."""
    pts = mesh.GetPointsAttr().Get(time)
    counts = mesh.GetFaceVertexCountsAttr().Get(time)
    idx = mesh.GetFaceVertexIndicesAttr().Get(time)
    holes = set(mesh.GetHoleIndicesAttr().Get(time) or [])
    left = mesh.GetOrientationAttr().Get(time) == UsdGeom.Tokens.leftHanded
    normals = mesh.GetNormalsAttr().Get(time)
    n_interp = mesh.GetNormalsInterpolation()
    pv = UsdGeom.PrimvarsAPI(mesh).GetPrimvar("displayColor")
    colors = pv.Get(time) if pv and pv.HasAuthoredValue() else None
    c_interp = pv.GetInterpolation() if colors is not None else None
    c_idx = pv.GetIndices(time) if colors is not None else None
    normal_m = to_world.GetInverse().GetTranspose()
    out = {"corners": [], "normals": [], "colors": []}
    corner = 0
    for f, n in enumerate(counts):
        if f not in holes:
            for i in range(1, n - 1):
                tri = [0, i + 1, i] if left else [0, i, i + 1]
                for c in tri:
                    k = corner + c
                    p = to_world.Transform(Gf.Vec3d(*pts[idx[k]]))
                    out["corners"].append(list(p))
                    if normals is not None:
                        nv = corner_values(normals, n_interp, f, k, idx[k])
                        nw = normal_m.TransformDir(Gf.Vec3d(*nv)).GetNormalized()
                        out["normals"].append(list(nw))
                    if colors is not None:
                        out["colors"].append(list(corner_values(colors, c_interp, f, k, idx[k], c_idx)))
        corner += n
    return out


def bound_surface(prim):
    """The bound material's name and UsdPreviewSurface diffuse colour or texture file."""
    mat, _ = UsdShade.MaterialBindingAPI(prim).ComputeBoundMaterial()
    if not mat:
        return None
    src = mat.ComputeSurfaceSource()[0]
    diffuse = src.GetInput("diffuseColor")
    conn = diffuse.GetConnectedSources()[0]
    if conn:
        tex = UsdShade.Shader(conn[0].source.GetPrim())
        return {"name": mat.GetPrim().GetName(), "texture": tex.GetInput("file").Get().path}
    return {"name": mat.GetPrim().GetName(), "diffuse": list(diffuse.Get())}


def instancer_of(prim):
    p = prim.GetParent()
    while p and p.GetPath() != Sdf.Path.absoluteRootPath:
        if p.IsA(UsdGeom.PointInstancer):
            return p
        p = p.GetParent()
    return None


def reference(stage, times):
    meshes = []
    for prim in Usd.PrimRange.Stage(stage, Usd.TraverseInstanceProxies()):
        if prim.IsA(UsdGeom.PointInstancer):
            pi = UsdGeom.PointInstancer(prim)
            protos = pi.GetPrototypesRel().GetTargets()
            for i, proto_index in enumerate(pi.GetProtoIndicesAttr().Get()):
                root = stage.GetPrimAtPath(protos[proto_index])
                for sub in Usd.PrimRange(root):
                    if not sub.IsA(UsdGeom.Mesh):
                        continue
                    entry = {"name": f"{sub.GetPath()}#{i}", "material": bound_surface(sub), "times": []}
                    for t in times:
                        inst = pi.ComputeInstanceTransformsAtTime(t, t, UsdGeom.PointInstancer.ExcludeProtoXform)[i]
                        base = UsdGeom.Xformable(root.GetParent()).ComputeLocalToWorldTransform(t)
                        rel = UsdGeom.Xformable(sub).ComputeLocalToWorldTransform(t) * base.GetInverse()
                        world = rel * inst * pi.ComputeLocalToWorldTransform(t)
                        entry["times"].append(mesh_triangles(UsdGeom.Mesh(sub), t, world))
                    meshes.append(entry)
            continue
        if not prim.IsA(UsdGeom.Mesh) or instancer_of(prim):
            continue
        entry = {"name": str(prim.GetPath()), "material": bound_surface(prim), "times": []}
        for t in times:
            world = UsdGeom.Xformable(prim).ComputeLocalToWorldTransform(t)
            entry["times"].append(mesh_triangles(UsdGeom.Mesh(prim), t, world))
        meshes.append(entry)
    cameras, lights = [], []
    for prim in stage.Traverse():
        if prim.IsA(UsdGeom.Camera):
            per = []
            for t in times:
                gc = UsdGeom.Camera(prim).GetCamera(t)
                proj = gc.frustum.ComputeProjectionMatrix()
                per.append({"to_world": [list(r) for r in gc.transform], "projection": [list(r) for r in proj]})
            cameras.append({"name": str(prim.GetPath()), "times": per})
        if prim.HasAPI(UsdLux.LightAPI):
            m = UsdGeom.Xformable(prim).ComputeLocalToWorldTransform(times[0])
            lights.append({
                "name": str(prim.GetPath()),
                "kind": str(prim.GetTypeName()),
                "position": list(m.Transform(Gf.Vec3d(0, 0, 0))),
                "direction": list(m.TransformDir(Gf.Vec3d(0, 0, -1)).GetNormalized()),
            })
    return {
        "meters_per_unit": UsdGeom.GetStageMetersPerUnit(stage),
        "up_axis": str(UsdGeom.GetStageUpAxis(stage)),
        "start": stage.GetStartTimeCode(),
        "end": stage.GetEndTimeCode(),
        "tcps": stage.GetTimeCodesPerSecond(),
        "times": times,
        "meshes": meshes,
        "cameras": cameras,
        "lights": lights,
    }


write_asset()
for name, stage, times in (
    ("still", write_still(), [Usd.TimeCode.Default().GetValue()]),
    ("anim", write_anim(), [1.0, 5.0, 9.0, 13.0, 20.0, 25.0]),
):
    times = [0.0 if math.isnan(t) else t for t in times]
    with open(os.path.join(OUT, name + ".json"), "w") as f:
        json.dump(reference(stage, times), f)
print("written", OUT)
