// Generate: one invocation per grid cell. `count` counts the cells whose jittered sample lies on
// the object, per block of WG cells; after compact.wgsl has turned those counts into offsets,
// `emit` builds each surviving stroke and writes it at its order-preserving index.
// See src/render/passes/generate.rs; the CPU twin is src/cpu/generate.rs. The module is this
// file with the parts the variant needs (src/render/shaders.rs, `generate`): bindings.wgsl and
// candidates.wgsl always, direction.wgsl, isophotes.wgsl, surface.wgsl, layers.wgsl and
// curves.wgsl with their features.
// Variants (src/settings/effects.rs): DIRECTION_TEXTURE reads the direction attachment (nearest, or
// SAMPLE_BILINEAR, or SAMPLE_TENSOR); DIRECTION_IMAGE takes the isophotes of the colour instead;
// with neither, strokes take the fallback angle. DEPTH_SCALE reads depth; COLOR_JITTER varies
// colour; COLOR_FOOTPRINT averages the colour over the stroke's rectangle. SURFACE takes the
// candidates from the object's surface seeds instead of a screen grid (one dispatch per object;
// DEPTH_TEXTURE is then always on, for their visibility), LOD_FADE fades them in over a band of
// rank. OBJECT_ID (frames of several objects) reads the G-buffer's object ids: a stroke
// belongs to the object under its centre (a seed's to its own), samples only that object's
// texels and takes that object's style. LAYERS (strokes.layers above 1) runs one dispatch
// per coarse-to-fine layer, each over its own grid and blocks (LayerParams; with SURFACE one
// per layer and object, the seeds' uniform carrying the layer's blocks, ids and density); a
// finer layer keeps a candidate only where the colour mips at its stroke scale and the
// coarser layer's differ. DENSITY (screen anchor, a style's strokes.density not 1) keeps a cell
// with its style's density as its chance; OPACITY (a style's brush.opacity not 1) scales each
// stroke's alpha by its style's. MAPS (an object with painted maps) scales a seed's rank
// threshold (a cell's chance, on the screen anchor), size, opacity and colour variance by the
// maps at the seed (under the cell's sample).

#if DEPTH_TEXTURE
fn linear_depth(d: f32) -> f32 {
    return params.near * params.far / (params.far - d * (params.far - params.near));
}
#endif

#if COLOR_FOOTPRINT
// The mean colour of params.color_samples texels over the stroke's rectangle: the centre, then
// a rank-1 lattice (golden-ratio rows), skipping texels off the image or off the object.
fn footprint_color(s: Sample, angle: f32, half_len: f32, half_wid: f32) -> vec3<f32> {
    let along = vec2<f32>(cos(angle), -sin(angle));
    let across = vec2<f32>(-along.y, along.x);
    var sum = textureLoad(color_tex, s.px, 0).rgb;
    var n = 1.0;
    let k = params.color_samples;
    for (var i = 1u; i < k; i = i + 1u) {
        let u = (f32(i) - 0.5) / f32(k - 1u) * 2.0 - 1.0;
        let v = fract(f32(i - 1u) * 0.618034 + 0.5) * 2.0 - 1.0;
        let p = s.pos + along * (u * half_len) + across * (v * half_wid);
        let t = vec2<i32>(floor(p));
        if (covered_at(t, s.object)) {
            sum = sum + textureLoad(color_tex, vec2<u32>(t), 0).rgb;
            n = n + 1.0;
        }
    }
    return sum / n;
}
#endif

fn make_stroke(id: u32, h: u32, s: Sample) -> Stroke {
#if MAPS
    // The painted size and colour-variance scales over the style's.
    var st = style_of(s.object);
    st.length_px = st.length_px * s.paint.y;
    st.color_var = st.color_var * s.paint.w;
#else
    let st = style_of(s.object);
#endif
#if LAYERS
    let length_px = st.length_px * layer.length_scale;
#else
    let length_px = st.length_px;
#endif
    let h3 = pcg(pcg(pcg(h)));
    let h4 = pcg(h3);
    let h5 = pcg(h4);

#if DEPTH_SCALE
    // A depth outside [near, far] (or NaN, or a negative from an infinite depth) is clamped,
    // with NaN and non-positive values read as the far plane.
    let z_raw = linear_depth(depth_at(s.px));
    var z = params.far;
    if (z_raw > 0.0) {
        z = clamp(z_raw, params.near, params.far);
    }
    // Depth scale: (depth_ref / z)^gamma, clamped; nearer is larger.
    let raw_scale = pow(params.depth_ref / z, params.depth_gamma);
    var scale = params.scale_min;
    if (raw_scale >= params.scale_min) {
        scale = min(raw_scale, params.scale_max);
    }
#else
    let z = 0.0;
    let scale = 1.0;
#endif

    // Orientation: the direction field where it is trusted, else the fallback angle. A vector
    // longer than MAX_DIRECTION_SQ cannot come from a G-buffer (confidence <= 1): Inf, as NaN,
    // counts as untrusted.
    var angle = st.fallback_angle + st.angle_var * signed_float(h3);
#if DIRECTION_TEXTURE
    let doubled = sample_direction(s);
    let conf_sq = dot(doubled, doubled);
    if (conf_sq >= st.conf_min_sq && conf_sq <= MAX_DIRECTION_SQ) {
        let conf = min(sqrt(conf_sq), 1.0);
        angle = 0.5 * atan2(doubled.y, doubled.x) + st.angle_var * signed_float(h3) * (1.0 - conf);
    }
#endif
#if DIRECTION_IMAGE
    let doubled = image_direction(s);
    let conf_sq = dot(doubled, doubled);
    if (conf_sq >= st.conf_min_sq && conf_sq <= MAX_DIRECTION_SQ) {
        let conf = min(sqrt(conf_sq), 1.0);
        angle = 0.5 * atan2(doubled.y, doubled.x) + st.angle_var * signed_float(h3) * (1.0 - conf);
    }
#endif

    let len = length_px * scale * max(1.0 + st.size_var * signed_float(h4), 0.1);
    let wid = len * st.width_ratio * max(1.0 + st.size_var * signed_float(h5), 0.1);

#if COLOR_FOOTPRINT
    var rgb = footprint_color(s, angle, 0.5 * len, 0.5 * wid);
#elif SURFACE
    var rgb = bilinear_color(s);
#else
    var rgb = textureLoad(color_tex, s.px, 0).rgb;
#endif
#if COLOR_JITTER
    let h6 = pcg(h5);
    let h7 = pcg(h6);
    let h8 = pcg(h7);
    rgb = rgb + vec3<f32>(signed_float(h6), signed_float(h7), signed_float(h8)) * st.color_var;
#endif

    var out: Stroke;
    out.center = s.pos;
    out.half_size = vec2<f32>(0.5 * len, 0.5 * wid);
    out.angle = angle;
    out.depth = z;
    out.color = pack4x8unorm(vec4<f32>(clamp(rgb, vec3<f32>(0.0), vec3<f32>(1.0)), 1.0));
    out.id = id;
    return out;
}

@compute @workgroup_size(WG)
fn count(
    @builtin(local_invocation_index) lane: u32,
    @builtin(workgroup_id) wid: vec3<u32>,
    @builtin(num_workgroups) groups: vec3<u32>,
) {
    let block = wid.x + wid.y * groups.x;
    let range = block_range();
    let total = keep_prefix(lane, candidate(block * WG + lane).keep).y;
    if (block < range.y) {
        if (lane == 0u) {
            block_counts[range.x + block] = total;
        }
        if (lane < WG / 32u) {
            keep_words[(range.x + block) * (WG / 32u) + lane] = atomicLoad(&keep_bits[lane]);
        }
    }
}

// The bit position of the n-th (from 0) set bit of `word`, which has more than n set bits.
fn nth_set_bit(word: u32, n: u32) -> u32 {
    var w = word;
    var k = n;
    var pos = 0u;
    for (var width = 16u; width > 0u; width = width / 2u) {
        let low = countOneBits(w & ((1u << width) - 1u));
        if (k >= low) {
            k = k - low;
            w = w >> width;
            pos = pos + width;
        }
    }
    return pos;
}

@compute @workgroup_size(WG)
fn emit(
    @builtin(local_invocation_index) lane: u32,
    @builtin(workgroup_id) wid: vec3<u32>,
    @builtin(num_workgroups) groups: vec3<u32>,
) {
    let block = wid.x + wid.y * groups.x;
    let range = block_range();
    if (block >= range.y) {
        return;
    }
    // Lane j builds the block's j-th kept candidate (found in count's keep words), so the kept
    // work is packed into the first lanes: a SIMD group of lanes runs together, and with one
    // candidate in ten kept, each lane building its own candidate left most groups running for
    // one or two strokes. Stroke order is still candidate order.
    // count wrote the block's total: the lanes past it have nothing to build.
    if (lane >= block_counts[range.x + block]) {
        return;
    }
    // A block whose every candidate is kept (inside the object) needs no search: lane j's
    // candidate is the j-th (emit at full coverage, 1280x720 cell 1: 74.8 -> 32.3 ms).
    var found = lane;
    if (block_counts[range.x + block] != WG) {
        let base = (range.x + block) * (WG / 32u);
        var before = 0u;
        found = WG;
        for (var w = 0u; w < WG / 32u; w = w + 1u) {
            let word = keep_words[base + w];
            let ones = countOneBits(word);
            if (found == WG && lane < before + ones) {
                found = w * 32u + nth_set_bit(word, lane - before);
            }
            before = before + ones;
        }
        if (found == WG) {
            return;
        }
    }
    let index = block_offsets[range.x + block] + lane;
    if (index >= params.capacity) {
        return;
    }
    let c = candidate(block * WG + found);
    var stroke = make_stroke(c.id, stroke_hash(c.id), c.s);
#if SURFACE
    stroke.depth = c.z;
#endif
#if CURVE
    trace(stroke, c.s, index);
#endif
#if LOD_FADE
    stroke.color = (stroke.color & 0x00ffffffu) | (u32(round(c.alpha * 255.0)) << 24u);
#endif
#if MAPS
    let painted = f32(stroke.color >> 24u) * c.s.paint.z;
    stroke.color = (stroke.color & 0x00ffffffu) | (u32(round(painted)) << 24u);
#endif
#if OPACITY
    let alpha = f32(stroke.color >> 24u) * style_of(c.s.object).opacity;
    stroke.color = (stroke.color & 0x00ffffffu) | (u32(round(alpha)) << 24u);
#endif
#if SPLIT_STROKES
    if (index < params.split) {
        strokes[index] = stroke;
    } else {
        strokes_high[index - params.split] = stroke;
    }
#else
    strokes[index] = stroke;
#endif
}
