// Shadow pass (the `shadows` effect): every object's depth as the light sees it, into the
// shadow map the G-buffer compares against. See src/render/passes/shadow.rs.

@group(0) @binding(0) var<uniform> shadow: ShadowUniforms;
@group(1) @binding(0) var<uniform> object: ObjectUniforms;

@vertex
fn vs_main(@location(0) position: vec3<f32>) -> @builtin(position) vec4<f32> {
    return shadow.light_view_proj * (object.model * vec4<f32>(position, 1.0));
}
