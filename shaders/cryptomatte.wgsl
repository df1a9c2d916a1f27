// Cryptomatte pass (a frame that reads Cryptomatte back): every object drawn again into a
// target several times the frame's size each way, each sample its object and material. See
// src/render/passes/cryptomatte.rs.

@group(0) @binding(0) var<uniform> frame: FrameUniforms;
@group(1) @binding(0) var<uniform> object: ObjectUniforms;

struct CryptoOut {
    @builtin(position) clip: vec4<f32>,
    // The draw's first instance: the run's material + 1.
    @location(0) @interpolate(flat) material: u32,
}

@vertex
fn vs_main(@location(0) position: vec3<f32>, @builtin(instance_index) material: u32) -> CryptoOut {
    var out: CryptoOut;
    // As the G-buffer places it, so that each sample is the G-buffer's surface there.
    out.clip = frame.view_proj * (object.model * vec4<f32>(position, 1.0));
    out.material = material;
    return out;
}

@fragment
fn fs_main(in: CryptoOut) -> @location(0) u32 {
    return object.id | (in.material << 16u);
}
