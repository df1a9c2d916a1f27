"""Writes python/painterly.pyi, the type stubs editors read, from the installed module's own
parameter table (`painterly.params()`, the rows `painterly params --json` prints): every
parameter is a keyword of `Renderer.render` with its default and its doc. tests/test_painterly.py
checks the file in the tree is what this writes.

    python python/tools/make_stubs.py > python/painterly.pyi
"""
import painterly

HEAD = '''"""painterly: a real-time painterly renderer (Gooch shading repainted by GPU-generated brush
strokes), from Python. Written by python/tools/make_stubs.py from the parameter table."""
from os import PathLike
from typing import Any, Literal, Optional, Sequence, Union, overload

import numpy as np
import numpy.typing as npt

class Error(ValueError):
    """A bad model, scene, keyword or value, or no GPU: the message says which and what to do."""

class Model:
    """Something to render: a model with a scene's camera, light and parameters."""
    @property
    def name(self) -> str: ...

def builtin(name: Literal["sphere", "torus", "knot", "plane"]) -> Model:
    """A built-in model (the knot is the default scene itself)."""

def scene(path_or_name: Union[str, PathLike]) -> Model:
    """A scene file (TOML) or a built-in scene's name."""

def params() -> list[dict[str, Any]]:
    """Every parameter of the table: name, key, flag, default, min, max, integer, doc."""

def aov_layers() -> list[str]:
    """The names `aov=` takes (`aov=True` is all but cryptomatte)."""

def cryptomatte_hash(name: str) -> int:
    """Cryptomatte's id of a name: MurmurHash3_32 with the specification's exponent rule."""

def effects() -> list[tuple[str, bool]]:
    """The effects `effects=` switches, each with its default."""

def style_keys() -> list[str]:
    """The parameters (by `params()` name) a style may set per material or object."""

class Mesh:
    """A mesh on a renderer's GPU, made from arrays by `Renderer.mesh`."""
    @property
    def name(self) -> str: ...
    @property
    def vertices(self) -> int: ...
    @property
    def triangles(self) -> int: ...
    @property
    def bounds(self) -> tuple[tuple[float, float, float], tuple[float, float, float]]: ...
    def update(self, positions: "ArrayLike", *, normals: Optional["ArrayLike"] = None) -> None:
        """Moves the mesh to new positions (as many), in place: its strokes keep their ids."""

class MotionFrame:
    """The surface of a frame `render_objects` painted with the motion layer (its result's
    `motion_frame`): `previous=` of the next frame."""
    @property
    def width(self) -> int: ...
    @property
    def height(self) -> int: ...
    def motion_to(self, other: "MotionFrame") -> dict[str, "npt.NDArray[np.float32]"]:
        """Per pixel: where its surface point is in `other` minus here (px, x right, y down),
        as `X`, `Y` and `valid` arrays."""

ArrayLike = Any  # anything numpy.asarray takes
# A style: the table's dotted per-stroke keys, {"brush.size": 2.0, "strokes.density": 0}.
Style = dict[str, Any]
Placed = Union[
    tuple[Mesh, ArrayLike],
    tuple[Mesh, ArrayLike, Optional[Sequence[float]]],
    tuple[Mesh, ArrayLike, Optional[Sequence[float]], Optional[Style]],
    tuple[Mesh, ArrayLike, Optional[Sequence[float]], Optional[Style], Optional[str]],
]

Camera = Optional[Union[int, dict[str, Union[float, Sequence[float]]]]]

class Renderer:
    """painterly's renderer on a GPU of its own."""
    def __init__(
        self,
        backend: Optional[Literal["vulkan", "gl", "metal", "dx12"]] = None,
        seed_cache: Union[bool, str, PathLike, None] = None,
    ) -> None:
        """`seed_cache`: where surface seeds are kept between runs (True or None: the user's
        cache folder or $PAINTERLY_CACHE; a path; False: none)."""
    @property
    def adapter(self) -> str: ...
    def load(self, path_or_bytes: Union[str, PathLike, bytes], name: Optional[str] = None) -> Model:
        """A model from an OBJ, .gltf or .glb file's path or bytes, checked now."""
    def mesh(
        self,
        positions: ArrayLike,
        indices: ArrayLike,
        *,
        normals: Optional[ArrayLike] = None,
        uvs: Optional[ArrayLike] = None,
        colors: Optional[ArrayLike] = None,
        textures: Optional[Sequence[ArrayLike]] = None,
        texture_of: Optional[ArrayLike] = None,
        name: Optional[str] = None,
        attributes: Optional[dict[str, ArrayLike]] = None,
        maps: Optional[dict[str, str]] = None,
        flow: Optional[str] = None,
        materials: Optional[Sequence[str]] = None,
        material_of: Optional[ArrayLike] = None,
    ) -> Mesh:
        """Uploads a mesh of arrays once: positions (n, 3), indices (t, 3), per-vertex normals
        (n, 3), uvs (n, 2; v down), colors (n, 3|4; sRGB), textures ((h, w, 4) uint8) and
        texture_of (n; -1 none). `attributes`: named (n,) or (n, 1..4) arrays that `maps`
        ({"strokes.density": "NAME.r"}: density, brush.size, brush.opacity or
        strokes.color_variance scaled by a channel, surface anchor) and `flow` (a vector
        attribute combing the strokes' direction) paint from. `materials`: the materials'
        names and `material_of` (n) each vertex's index into them (Cryptomatte's)."""
'''

SIGNATURE = '''
    def {name}(
        self,
{leading}        width: Optional[int] = None,
        height: Optional[int] = None,
        time: float = 0.0,
        light: Optional[Sequence[float]] = None,
        effects: Optional[dict[str, bool]] = None,
        aov: {aov} = None,
        strokes: {strokes} = False,
        brush: Optional[str] = None,
        ora: Optional[Union[str, PathLike]] = None,
{params}
    ) -> {ret}:
        """{doc}"""
'''

RENDER = (
    "render",
    """        model: Model,
        *,
        camera: Camera = None,
        materials: Optional[dict[str, Style]] = None,
""",
    """Renders `model`: a (height, width, 4) uint8 array, the bytes `painterly render` writes.

        With `aov` (True or layer names) or `strokes=True`, a dict: `image`, `aov` (channel name
        to a (height, width) float32 array), `strokes` (the export's records), and with the
        cryptomatte layer `cryptomatte` (each layer's manifest, JSON, by its type name). `camera`: a file
        camera's index or a dict of yaw, pitch, fov, distance, target. `light`: towards the light
        in view space, overriding a glTF file's light. `effects`: effect names (`effects()`) on
        or off. `materials`: the model's material names to styles, over the file's own.
        `ora`: also write the painting's layers to this OpenRaster file.
        Parameters (default: the scene's):""",
)

RENDER_OBJECTS = (
    "render_objects",
    """        objects: Sequence[Placed],
        *,
        view: ArrayLike,
        projection: ArrayLike,
        reference_depth: Optional[float] = None,
        previous: Optional[MotionFrame] = None,
""",
    """Renders placed meshes through a 4x4 view (world to view) and projection (view to clip,
        depth 0..1), both row by row, each placed copy in its own style where it has one and
        under its name (Cryptomatte's; default `object N`); the
        result is `render`'s. `reference_depth`: the view
        depth of the strokes' nominal size (default: the objects' centre). `aov` may name
        `motion`: `motion.X`, `motion.Y` (px, x right, y down) and `motion.valid` against
        `previous` (the earlier frame's `motion_frame`), and the result's `motion_frame` for
        the next. Parameters (default: the default scene's):""",
)

DOC = """{head}

{rows}
        """


def main():
    rows = []
    keywords = []
    for p in painterly.params():
        if p["name"] in ("width", "height"):
            continue
        kind = "int" if p["integer"] else "float"
        default = int(p["default"]) if p["integer"] else p["default"]
        keywords.append(f"        {p['name']}: {kind} = {default!r},")
        rows.append(f"        {p['name']} ({p['min']:g}..{p['max']:g}): {p['doc']}.")
    out = HEAD
    for name, leading, head in (RENDER, RENDER_OBJECTS):
        doc = DOC.format(head=head, rows="\n".join(rows))
        for aov, strokes, ret in [
            ("None", "Literal[False]", "npt.NDArray[np.uint8]"),
            ("Union[bool, Sequence[str]]", "bool", "Union[npt.NDArray[np.uint8], dict[str, Any]]"),
        ]:
            out += "    @overload" + SIGNATURE.format(
                name=name, leading=leading, aov=aov, strokes=strokes,
                params="\n".join(keywords), ret=ret, doc=doc,
            )
    print(out, end="")


main()
