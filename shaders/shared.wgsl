// Structs and helpers shared by every pass. Must be kept in sync with src/types.rs
// (a unit test there checks each struct's size against this file).

const WG: u32 = 256u;

struct FrameUniforms {
    view_proj: mat4x4<f32>,
    view: mat4x4<f32>,
    light_dir: vec4<f32>,
    highlight: vec4<f32>,
    viewport: vec4<f32>,
    background: vec4<f32>,
    // The paint pass: x bleed (0: strokes clipped to their object, 1: free), y impasto relief,
    // z canvas strength, w canvas size in pixels.
    paint: vec4<f32>,
    // x: curve strokes' control points per stroke (0: dabs); y: where their step counts
    // start in the curve buffer.
    curve: vec4<u32>,
}

// One object's slot of the object uniform buffer (OBJECT_STRIDE apart).
struct ObjectUniforms {
    model: mat4x4<f32>,
    normal: mat4x4<f32>,
    // The object's diffuse colour; the albedo is kd x vertex colour x texture.
    kd: vec3<f32>,
    // Its id in the frame (slot + 1; 0 is the background): the object-id attachment's value.
    id: u32,
    // Gooch constants: k_blue, k_yellow, alpha, beta.
    gooch: vec4<f32>,
}

struct StrokeParams {
    width: u32,
    height: u32,
    grid_w: u32,
    grid_h: u32,
    cell: u32,
    candidates: u32,
    capacity: u32,
    seed: u32,
    num_blocks: u32,
    tensor_radius: u32,
    color_samples: u32,
    split: u32,
    // The frame's stroke style: the same struct an object's entry of the styles buffer is.
    style: ObjectStyle,
    depth_gamma: f32,
    depth_ref: f32,
    scale_min: f32,
    scale_max: f32,
    near: f32,
    far: f32,
    strip_vertices: u32,
    curve_points: u32,
    curve_threshold: f32,
    curve_length: f32,
    curve_tolerance: f32,
    _pad1: u32,
}

// 32 bytes; also read as a per-instance vertex buffer by paint.wgsl.
struct Stroke {
    center: vec2<f32>,
    half_size: vec2<f32>,
    angle: f32,
    depth: f32,
    color: u32,
    id: u32,
}

// A vertex's joints and weights (src/frame/types.rs SkinVertex).
struct SkinVertex {
    joints: vec4<u32>,
    weights: vec4<f32>,
}

// The skinning pass's uniform (src/frame/types.rs SkinParams).
struct SkinParams {
    vertex_count: u32,
    palette_len: u32,
    _pad: vec2<u32>,
}

// One surface seed (src/scene/mesh/seeds.rs): barycentric weights of the triangle's second and
// third vertex, the triangle, the level-of-detail rank.
struct Seed {
    bary: vec2<f32>,
    triangle: u32,
    rank: f32,
}

// One object's surface-anchor uniform (src/frame/types.rs SurfaceParams).
struct SurfaceParams {
    mvp: mat4x4<f32>,
    seed_count: u32,
    block_base: u32,
    id_base: u32,
    num_blocks: u32,
    density: f32,
    inv_cell_sq: f32,
    fade_band: f32,
    depth_tolerance: f32,
    // The object's id: with OBJECT_ID a seed is seen only where the G-buffer shows it.
    object: u32,
    // Runs in the dispatch's run table (`runs`, Generate's binding 17).
    run_count: u32,
    // A power of two near sqrt(density): object-space edges times it are about a seed spacing.
    edge_scale: f32,
    // 1 where the object has painted maps (MAPS: Generate's binding 18), else 0.
    maps: u32,
}

// One layer of a layered Generate (src/frame/types.rs LayerParams).
struct ShadowUniforms {
    light_view_proj: mat4x4<f32>,
    bias: f32,
    texel: f32,
    _pad: vec2<f32>,
}

struct LayerParams {
    grid_w: u32,
    grid_h: u32,
    cell: u32,
    candidates: u32,
    block_base: u32,
    num_blocks: u32,
    id_base: u32,
    index: u32,
    fine_level: u32,
    coarse_level: u32,
    threshold: f32,
    length_scale: f32,
}

// A stroke style (src/frame/types.rs ObjectStyle): Generate reads entry id - 1 of the styles
// buffer where the frame has object ids, else the frame's own, StrokeParams.style.
struct ObjectStyle {
    length_px: f32,
    width_ratio: f32,
    size_var: f32,
    angle_var: f32,
    color_var: f32,
    fallback_angle: f32,
    conf_min_sq: f32,
    // Strokes per unit area over the cell's (the screen anchor's DENSITY keeps a candidate with
    // this chance; the surface anchor's SurfaceParams.inv_cell_sq carries it).
    density: f32,
    // Each stroke's opacity (OPACITY).
    opacity: f32,
    // Its brush's layer of the paint pass's brush array (paint.wgsl BRUSHES).
    brush: u32,
    // How far its strokes bleed (paint.wgsl OBJECT_BLEED).
    bleed: f32,
    // How strongly its strokes' relief is lit (paint.wgsl OBJECT_RELIEF).
    relief: f32,
    // Its coarse-to-fine layers: a layered frame keeps its strokes of the first this many
    // (generate/layers.wgsl OBJECT_LAYERS).
    layers: u32,
    _pad0: u32,
    _pad1: u32,
    _pad2: u32,
}

struct DrawArgs {
    vertex_count: u32,
    instance_count: u32,
    first_vertex: u32,
    first_instance: u32,
    kept: u32,
    _pad_a: u32,
    _pad_b: u32,
    _pad_c: u32,
}

// PCG hash (Jarzynski and Olano, "Hash Functions for GPU Rendering", JCGT 2020).
// Mirrored exactly by src/cpu/hash.rs.
fn pcg(v: u32) -> u32 {
    let state = v * 747796405u + 2891336453u;
    let word = ((state >> ((state >> 28u) + 4u)) ^ state) * 277803737u;
    return (word >> 22u) ^ word;
}

// Uniform float in [0, 1) from the top 24 bits of a hash.
fn unit_float(h: u32) -> f32 {
    return f32(h >> 8u) * (1.0 / 16777216.0);
}

// Uniform float in [-1, 1).
fn signed_float(h: u32) -> f32 {
    return unit_float(h) * 2.0 - 1.0;
}

// Pixel position (x right, y down) to clip space.
fn pixel_to_clip(px: vec2<f32>, viewport: vec2<f32>) -> vec4<f32> {
    return vec4<f32>(px.x * 2.0 / viewport.x - 1.0, 1.0 - px.y * 2.0 / viewport.y, 0.0, 1.0);
}

// Clip position of vertex `i` (0, 1, 2) of a triangle that covers the viewport.
fn fullscreen_triangle(i: u32) -> vec4<f32> {
    let uv = vec2<f32>(f32((i << 1u) & 2u), f32(i & 2u));
    return vec4<f32>(uv * 2.0 - 1.0, 0.0, 1.0);
}
