"""painterly: a real-time painterly renderer (Gooch shading repainted by GPU-generated brush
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
    @overload
    def render(
        self,
        model: Model,
        *,
        camera: Camera = None,
        materials: Optional[dict[str, Style]] = None,
        width: Optional[int] = None,
        height: Optional[int] = None,
        time: float = 0.0,
        light: Optional[Sequence[float]] = None,
        effects: Optional[dict[str, bool]] = None,
        aov: None = None,
        strokes: Literal[False] = False,
        brush: Optional[str] = None,
        ora: Optional[Union[str, PathLike]] = None,
        seed: int = 1,
        brush_size: float = 3.0,
        brush_width: float = 0.45,
        bleed: float = 1.0,
        max_segments: int = 8,
        curve_tolerance: float = 0.25,
        curve_threshold: float = 0.12,
        curve_length: float = 1.5,
        relief: float = 0.5,
        opacity: float = 1.0,
        cell: int = 5,
        density: float = 1.0,
        size_variance: float = 0.3333333333333333,
        angle_variance: float = 15.0,
        color_variance: float = 0.05,
        fallback_angle: float = -30.0,
        confidence_min: float = 0.3,
        depth_gamma: float = 1.0,
        depth_scale_min: float = 0.5,
        depth_scale_max: float = 2.0,
        layers: int = 1,
        layer_threshold: float = 0.04,
        layer_scale: float = 0.5,
        seeds: int = 500000,
        fade_band: float = 0.3,
        depth_tolerance: float = 0.01,
        canvas_size: int = 256,
        canvas_strength: float = 0.35,
        k_blue: float = 0.4,
        k_yellow: float = 0.4,
        alpha: float = 0.2,
        beta: float = 0.6,
        highlight: float = 0.6,
        shininess: float = 40.0,
    ) -> npt.NDArray[np.uint8]:
        """Renders `model`: a (height, width, 4) uint8 array, the bytes `painterly render` writes.

        With `aov` (True or layer names) or `strokes=True`, a dict: `image`, `aov` (channel name
        to a (height, width) float32 array), `strokes` (the export's records), and with the
        cryptomatte layer `cryptomatte` (each layer's manifest, JSON, by its type name). `camera`: a file
        camera's index or a dict of yaw, pitch, fov, distance, target. `light`: towards the light
        in view space, overriding a glTF file's light. `effects`: effect names (`effects()`) on
        or off. `materials`: the model's material names to styles, over the file's own.
        `ora`: also write the painting's layers to this OpenRaster file.
        Parameters (default: the scene's):

        seed (0..4.29497e+09): Seed of every random stroke attribute: the same seed gives the same picture.
        brush_size (0.1..20): Stroke length in grid cells at the model's centre depth.
        brush_width (0.05..4): Stroke width as a fraction of its length.
        bleed (0..1): How far strokes paint past their object's silhouette: 0 clipped to it, 1 free, between a soft falloff.
        max_segments (1..16): Curve strokes: segments of each ribbon.
        curve_tolerance (0..8): Curve strokes: how far in pixels a ribbon may depart from its trace (points that near the chord around them are not drawn; 0 draws every point).
        curve_threshold (0..1): Curve strokes: a trace stops where the image departs from the stroke's colour by more than this.
        curve_length (0..4): Curve strokes: the longest trace, in stroke lengths.
        relief (0..1): Impasto: how strongly the brush's relief is lit (with the impasto effect on).
        opacity (0..1): Each stroke's opacity over the brush's own.
        cell (1..256): Stroke density: edge of a grid cell in pixels, one candidate stroke per cell; smaller is denser.
        density (0..4): Strokes per unit area over the cell's (0: none); the screen anchor paints at most one per cell.
        size_variance (0..0.9): Relative size variance: each stroke is scaled by 1 +- this.
        angle_variance (0..180): Angle variance in degrees, full where the surface direction is not trusted.
        color_variance (0..1): Per-channel colour variance (with the color_variance effect on).
        fallback_angle (-360..360): Stroke angle in degrees (counter-clockwise) where there is no trusted direction.
        confidence_min (0..1): Direction confidence below which the fallback angle is used.
        depth_gamma (0..8): Exponent of the depth scale (reference depth / depth)^gamma.
        depth_scale_min (0.01..100): Smallest depth scale.
        depth_scale_max (0.01..100): Largest depth scale (at least depth_scale_min).
        layers (1..4): Coarse-to-fine layers: the first covers the object, each finer one paints only where detail needs it.
        layer_threshold (0..1): A finer layer's cell is painted where the colour at its scale and the coarser layer's differ by at least this.
        layer_scale (0.1..0.9): Each layer's stroke size (and cell) over the coarser layer's.
        seeds (1..1.67772e+07): Surface anchor: seeds per mesh; a view denser than they allow thins out, with a warning.
        fade_band (0.01..1): Surface anchor: share of the rank threshold over which a stroke fades in (with lod_fade).
        depth_tolerance (0..0.5): Surface anchor: relative depth under which a seed is on the visible surface (plus its slope).
        canvas_size (1..4096): Canvas: side of the weave texture in pixels, tiled over the frame (with the canvas effect on).
        canvas_strength (0..1): Canvas: how much the weave thins and darkens the paint (with the canvas effect on).
        k_blue (0..1): Gooch: blue in the cool colour.
        k_yellow (0..1): Gooch: yellow in the warm colour.
        alpha (0..1): Gooch: share of the object colour in the cool colour.
        beta (0..1): Gooch: share of the object colour in the warm colour.
        highlight (0..1): Highlight strength (with the highlight effect on).
        shininess (1..1000): Blinn-Phong exponent of the highlight.
        """
    @overload
    def render(
        self,
        model: Model,
        *,
        camera: Camera = None,
        materials: Optional[dict[str, Style]] = None,
        width: Optional[int] = None,
        height: Optional[int] = None,
        time: float = 0.0,
        light: Optional[Sequence[float]] = None,
        effects: Optional[dict[str, bool]] = None,
        aov: Union[bool, Sequence[str]] = None,
        strokes: bool = False,
        brush: Optional[str] = None,
        ora: Optional[Union[str, PathLike]] = None,
        seed: int = 1,
        brush_size: float = 3.0,
        brush_width: float = 0.45,
        bleed: float = 1.0,
        max_segments: int = 8,
        curve_tolerance: float = 0.25,
        curve_threshold: float = 0.12,
        curve_length: float = 1.5,
        relief: float = 0.5,
        opacity: float = 1.0,
        cell: int = 5,
        density: float = 1.0,
        size_variance: float = 0.3333333333333333,
        angle_variance: float = 15.0,
        color_variance: float = 0.05,
        fallback_angle: float = -30.0,
        confidence_min: float = 0.3,
        depth_gamma: float = 1.0,
        depth_scale_min: float = 0.5,
        depth_scale_max: float = 2.0,
        layers: int = 1,
        layer_threshold: float = 0.04,
        layer_scale: float = 0.5,
        seeds: int = 500000,
        fade_band: float = 0.3,
        depth_tolerance: float = 0.01,
        canvas_size: int = 256,
        canvas_strength: float = 0.35,
        k_blue: float = 0.4,
        k_yellow: float = 0.4,
        alpha: float = 0.2,
        beta: float = 0.6,
        highlight: float = 0.6,
        shininess: float = 40.0,
    ) -> Union[npt.NDArray[np.uint8], dict[str, Any]]:
        """Renders `model`: a (height, width, 4) uint8 array, the bytes `painterly render` writes.

        With `aov` (True or layer names) or `strokes=True`, a dict: `image`, `aov` (channel name
        to a (height, width) float32 array), `strokes` (the export's records), and with the
        cryptomatte layer `cryptomatte` (each layer's manifest, JSON, by its type name). `camera`: a file
        camera's index or a dict of yaw, pitch, fov, distance, target. `light`: towards the light
        in view space, overriding a glTF file's light. `effects`: effect names (`effects()`) on
        or off. `materials`: the model's material names to styles, over the file's own.
        `ora`: also write the painting's layers to this OpenRaster file.
        Parameters (default: the scene's):

        seed (0..4.29497e+09): Seed of every random stroke attribute: the same seed gives the same picture.
        brush_size (0.1..20): Stroke length in grid cells at the model's centre depth.
        brush_width (0.05..4): Stroke width as a fraction of its length.
        bleed (0..1): How far strokes paint past their object's silhouette: 0 clipped to it, 1 free, between a soft falloff.
        max_segments (1..16): Curve strokes: segments of each ribbon.
        curve_tolerance (0..8): Curve strokes: how far in pixels a ribbon may depart from its trace (points that near the chord around them are not drawn; 0 draws every point).
        curve_threshold (0..1): Curve strokes: a trace stops where the image departs from the stroke's colour by more than this.
        curve_length (0..4): Curve strokes: the longest trace, in stroke lengths.
        relief (0..1): Impasto: how strongly the brush's relief is lit (with the impasto effect on).
        opacity (0..1): Each stroke's opacity over the brush's own.
        cell (1..256): Stroke density: edge of a grid cell in pixels, one candidate stroke per cell; smaller is denser.
        density (0..4): Strokes per unit area over the cell's (0: none); the screen anchor paints at most one per cell.
        size_variance (0..0.9): Relative size variance: each stroke is scaled by 1 +- this.
        angle_variance (0..180): Angle variance in degrees, full where the surface direction is not trusted.
        color_variance (0..1): Per-channel colour variance (with the color_variance effect on).
        fallback_angle (-360..360): Stroke angle in degrees (counter-clockwise) where there is no trusted direction.
        confidence_min (0..1): Direction confidence below which the fallback angle is used.
        depth_gamma (0..8): Exponent of the depth scale (reference depth / depth)^gamma.
        depth_scale_min (0.01..100): Smallest depth scale.
        depth_scale_max (0.01..100): Largest depth scale (at least depth_scale_min).
        layers (1..4): Coarse-to-fine layers: the first covers the object, each finer one paints only where detail needs it.
        layer_threshold (0..1): A finer layer's cell is painted where the colour at its scale and the coarser layer's differ by at least this.
        layer_scale (0.1..0.9): Each layer's stroke size (and cell) over the coarser layer's.
        seeds (1..1.67772e+07): Surface anchor: seeds per mesh; a view denser than they allow thins out, with a warning.
        fade_band (0.01..1): Surface anchor: share of the rank threshold over which a stroke fades in (with lod_fade).
        depth_tolerance (0..0.5): Surface anchor: relative depth under which a seed is on the visible surface (plus its slope).
        canvas_size (1..4096): Canvas: side of the weave texture in pixels, tiled over the frame (with the canvas effect on).
        canvas_strength (0..1): Canvas: how much the weave thins and darkens the paint (with the canvas effect on).
        k_blue (0..1): Gooch: blue in the cool colour.
        k_yellow (0..1): Gooch: yellow in the warm colour.
        alpha (0..1): Gooch: share of the object colour in the cool colour.
        beta (0..1): Gooch: share of the object colour in the warm colour.
        highlight (0..1): Highlight strength (with the highlight effect on).
        shininess (1..1000): Blinn-Phong exponent of the highlight.
        """
    @overload
    def render_objects(
        self,
        objects: Sequence[Placed],
        *,
        view: ArrayLike,
        projection: ArrayLike,
        reference_depth: Optional[float] = None,
        previous: Optional[MotionFrame] = None,
        width: Optional[int] = None,
        height: Optional[int] = None,
        time: float = 0.0,
        light: Optional[Sequence[float]] = None,
        effects: Optional[dict[str, bool]] = None,
        aov: None = None,
        strokes: Literal[False] = False,
        brush: Optional[str] = None,
        ora: Optional[Union[str, PathLike]] = None,
        seed: int = 1,
        brush_size: float = 3.0,
        brush_width: float = 0.45,
        bleed: float = 1.0,
        max_segments: int = 8,
        curve_tolerance: float = 0.25,
        curve_threshold: float = 0.12,
        curve_length: float = 1.5,
        relief: float = 0.5,
        opacity: float = 1.0,
        cell: int = 5,
        density: float = 1.0,
        size_variance: float = 0.3333333333333333,
        angle_variance: float = 15.0,
        color_variance: float = 0.05,
        fallback_angle: float = -30.0,
        confidence_min: float = 0.3,
        depth_gamma: float = 1.0,
        depth_scale_min: float = 0.5,
        depth_scale_max: float = 2.0,
        layers: int = 1,
        layer_threshold: float = 0.04,
        layer_scale: float = 0.5,
        seeds: int = 500000,
        fade_band: float = 0.3,
        depth_tolerance: float = 0.01,
        canvas_size: int = 256,
        canvas_strength: float = 0.35,
        k_blue: float = 0.4,
        k_yellow: float = 0.4,
        alpha: float = 0.2,
        beta: float = 0.6,
        highlight: float = 0.6,
        shininess: float = 40.0,
    ) -> npt.NDArray[np.uint8]:
        """Renders placed meshes through a 4x4 view (world to view) and projection (view to clip,
        depth 0..1), both row by row, each placed copy in its own style where it has one and
        under its name (Cryptomatte's; default `object N`); the
        result is `render`'s. `reference_depth`: the view
        depth of the strokes' nominal size (default: the objects' centre). `aov` may name
        `motion`: `motion.X`, `motion.Y` (px, x right, y down) and `motion.valid` against
        `previous` (the earlier frame's `motion_frame`), and the result's `motion_frame` for
        the next. Parameters (default: the default scene's):

        seed (0..4.29497e+09): Seed of every random stroke attribute: the same seed gives the same picture.
        brush_size (0.1..20): Stroke length in grid cells at the model's centre depth.
        brush_width (0.05..4): Stroke width as a fraction of its length.
        bleed (0..1): How far strokes paint past their object's silhouette: 0 clipped to it, 1 free, between a soft falloff.
        max_segments (1..16): Curve strokes: segments of each ribbon.
        curve_tolerance (0..8): Curve strokes: how far in pixels a ribbon may depart from its trace (points that near the chord around them are not drawn; 0 draws every point).
        curve_threshold (0..1): Curve strokes: a trace stops where the image departs from the stroke's colour by more than this.
        curve_length (0..4): Curve strokes: the longest trace, in stroke lengths.
        relief (0..1): Impasto: how strongly the brush's relief is lit (with the impasto effect on).
        opacity (0..1): Each stroke's opacity over the brush's own.
        cell (1..256): Stroke density: edge of a grid cell in pixels, one candidate stroke per cell; smaller is denser.
        density (0..4): Strokes per unit area over the cell's (0: none); the screen anchor paints at most one per cell.
        size_variance (0..0.9): Relative size variance: each stroke is scaled by 1 +- this.
        angle_variance (0..180): Angle variance in degrees, full where the surface direction is not trusted.
        color_variance (0..1): Per-channel colour variance (with the color_variance effect on).
        fallback_angle (-360..360): Stroke angle in degrees (counter-clockwise) where there is no trusted direction.
        confidence_min (0..1): Direction confidence below which the fallback angle is used.
        depth_gamma (0..8): Exponent of the depth scale (reference depth / depth)^gamma.
        depth_scale_min (0.01..100): Smallest depth scale.
        depth_scale_max (0.01..100): Largest depth scale (at least depth_scale_min).
        layers (1..4): Coarse-to-fine layers: the first covers the object, each finer one paints only where detail needs it.
        layer_threshold (0..1): A finer layer's cell is painted where the colour at its scale and the coarser layer's differ by at least this.
        layer_scale (0.1..0.9): Each layer's stroke size (and cell) over the coarser layer's.
        seeds (1..1.67772e+07): Surface anchor: seeds per mesh; a view denser than they allow thins out, with a warning.
        fade_band (0.01..1): Surface anchor: share of the rank threshold over which a stroke fades in (with lod_fade).
        depth_tolerance (0..0.5): Surface anchor: relative depth under which a seed is on the visible surface (plus its slope).
        canvas_size (1..4096): Canvas: side of the weave texture in pixels, tiled over the frame (with the canvas effect on).
        canvas_strength (0..1): Canvas: how much the weave thins and darkens the paint (with the canvas effect on).
        k_blue (0..1): Gooch: blue in the cool colour.
        k_yellow (0..1): Gooch: yellow in the warm colour.
        alpha (0..1): Gooch: share of the object colour in the cool colour.
        beta (0..1): Gooch: share of the object colour in the warm colour.
        highlight (0..1): Highlight strength (with the highlight effect on).
        shininess (1..1000): Blinn-Phong exponent of the highlight.
        """
    @overload
    def render_objects(
        self,
        objects: Sequence[Placed],
        *,
        view: ArrayLike,
        projection: ArrayLike,
        reference_depth: Optional[float] = None,
        previous: Optional[MotionFrame] = None,
        width: Optional[int] = None,
        height: Optional[int] = None,
        time: float = 0.0,
        light: Optional[Sequence[float]] = None,
        effects: Optional[dict[str, bool]] = None,
        aov: Union[bool, Sequence[str]] = None,
        strokes: bool = False,
        brush: Optional[str] = None,
        ora: Optional[Union[str, PathLike]] = None,
        seed: int = 1,
        brush_size: float = 3.0,
        brush_width: float = 0.45,
        bleed: float = 1.0,
        max_segments: int = 8,
        curve_tolerance: float = 0.25,
        curve_threshold: float = 0.12,
        curve_length: float = 1.5,
        relief: float = 0.5,
        opacity: float = 1.0,
        cell: int = 5,
        density: float = 1.0,
        size_variance: float = 0.3333333333333333,
        angle_variance: float = 15.0,
        color_variance: float = 0.05,
        fallback_angle: float = -30.0,
        confidence_min: float = 0.3,
        depth_gamma: float = 1.0,
        depth_scale_min: float = 0.5,
        depth_scale_max: float = 2.0,
        layers: int = 1,
        layer_threshold: float = 0.04,
        layer_scale: float = 0.5,
        seeds: int = 500000,
        fade_band: float = 0.3,
        depth_tolerance: float = 0.01,
        canvas_size: int = 256,
        canvas_strength: float = 0.35,
        k_blue: float = 0.4,
        k_yellow: float = 0.4,
        alpha: float = 0.2,
        beta: float = 0.6,
        highlight: float = 0.6,
        shininess: float = 40.0,
    ) -> Union[npt.NDArray[np.uint8], dict[str, Any]]:
        """Renders placed meshes through a 4x4 view (world to view) and projection (view to clip,
        depth 0..1), both row by row, each placed copy in its own style where it has one and
        under its name (Cryptomatte's; default `object N`); the
        result is `render`'s. `reference_depth`: the view
        depth of the strokes' nominal size (default: the objects' centre). `aov` may name
        `motion`: `motion.X`, `motion.Y` (px, x right, y down) and `motion.valid` against
        `previous` (the earlier frame's `motion_frame`), and the result's `motion_frame` for
        the next. Parameters (default: the default scene's):

        seed (0..4.29497e+09): Seed of every random stroke attribute: the same seed gives the same picture.
        brush_size (0.1..20): Stroke length in grid cells at the model's centre depth.
        brush_width (0.05..4): Stroke width as a fraction of its length.
        bleed (0..1): How far strokes paint past their object's silhouette: 0 clipped to it, 1 free, between a soft falloff.
        max_segments (1..16): Curve strokes: segments of each ribbon.
        curve_tolerance (0..8): Curve strokes: how far in pixels a ribbon may depart from its trace (points that near the chord around them are not drawn; 0 draws every point).
        curve_threshold (0..1): Curve strokes: a trace stops where the image departs from the stroke's colour by more than this.
        curve_length (0..4): Curve strokes: the longest trace, in stroke lengths.
        relief (0..1): Impasto: how strongly the brush's relief is lit (with the impasto effect on).
        opacity (0..1): Each stroke's opacity over the brush's own.
        cell (1..256): Stroke density: edge of a grid cell in pixels, one candidate stroke per cell; smaller is denser.
        density (0..4): Strokes per unit area over the cell's (0: none); the screen anchor paints at most one per cell.
        size_variance (0..0.9): Relative size variance: each stroke is scaled by 1 +- this.
        angle_variance (0..180): Angle variance in degrees, full where the surface direction is not trusted.
        color_variance (0..1): Per-channel colour variance (with the color_variance effect on).
        fallback_angle (-360..360): Stroke angle in degrees (counter-clockwise) where there is no trusted direction.
        confidence_min (0..1): Direction confidence below which the fallback angle is used.
        depth_gamma (0..8): Exponent of the depth scale (reference depth / depth)^gamma.
        depth_scale_min (0.01..100): Smallest depth scale.
        depth_scale_max (0.01..100): Largest depth scale (at least depth_scale_min).
        layers (1..4): Coarse-to-fine layers: the first covers the object, each finer one paints only where detail needs it.
        layer_threshold (0..1): A finer layer's cell is painted where the colour at its scale and the coarser layer's differ by at least this.
        layer_scale (0.1..0.9): Each layer's stroke size (and cell) over the coarser layer's.
        seeds (1..1.67772e+07): Surface anchor: seeds per mesh; a view denser than they allow thins out, with a warning.
        fade_band (0.01..1): Surface anchor: share of the rank threshold over which a stroke fades in (with lod_fade).
        depth_tolerance (0..0.5): Surface anchor: relative depth under which a seed is on the visible surface (plus its slope).
        canvas_size (1..4096): Canvas: side of the weave texture in pixels, tiled over the frame (with the canvas effect on).
        canvas_strength (0..1): Canvas: how much the weave thins and darkens the paint (with the canvas effect on).
        k_blue (0..1): Gooch: blue in the cool colour.
        k_yellow (0..1): Gooch: yellow in the warm colour.
        alpha (0..1): Gooch: share of the object colour in the cool colour.
        beta (0..1): Gooch: share of the object colour in the warm colour.
        highlight (0..1): Highlight strength (with the highlight effect on).
        shininess (1..1000): Blinn-Phong exponent of the highlight.
        """
