//! The G-buffer pass's variants: which attachments, vertex inputs and material bindings
//! one object's draw has.

use super::*;

/// The G-buffer shader and pipeline a frame needs.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct GBufferVariant {
    /// Project the mesh's directions and write the direction attachment.
    pub direction: bool,
    /// With the highlight code.
    pub highlight: bool,
    /// Attachment formats.
    pub precision: Precision,
    /// Also write the depth's bits to an R32Uint colour attachment, for a Generate that reads
    /// it (`GenerateVariant::depth_copy`).
    pub depth_copy: bool,
    /// Read the material vertex buffer's colour into the albedo.
    pub vertex_color: bool,
    /// Sample the mesh's texture array into the albedo (group 2, the material buffer's uv).
    pub texture: bool,
    /// Write each object's id to an R16Uint attachment: frames of more than one object, whose
    /// strokes keep to their own object and take its style (`GenerateVariant::object_ids`).
    pub object_ids: bool,
    /// Write the view-space normal to an Rgba16Float attachment: only in a frame that reads
    /// it back (`Readback::normals`, the EXR's `N` layer); no frame's passes read it.
    pub normals: bool,
    /// Compare each fragment with the shadow map (group 3; the `shadows` effect).
    pub shadows: bool,
    /// Write the painted maps (density, size, opacity and colour-variance scales) to an
    /// Rgba8Unorm attachment: only in a screen-anchor frame of which a mesh has painted maps,
    /// whose Generate reads them under each cell's sample (`GenerateVariant::maps`).
    pub painted: bool,
    /// This object's draw reads its mesh's painted maps as a vertex buffer (else it writes
    /// 1, no scaling, where `painted`).
    pub maps: bool,
    /// With `maps`, its mesh's maps read textures too: it samples them at the UVs (a vertex
    /// buffer) from group 2 (`MAP_TEXTURE`).
    pub map_texture: bool,
    /// Its mesh's flow reads a texture: it turns the projected direction towards the flow
    /// sampled at the UVs (group 2; `FLOW_TEXTURE`, only with `direction`).
    pub flow_texture: bool,
    /// Skip back faces (pipeline state, no shader code): only for an object whose mesh is a
    /// closed surface wound outwards seen from outside, where no back face is ever the nearest
    /// ([`crate::scene::mesh::closed`]); the picture is the same without them.
    pub cull_back: bool,
    /// Also write the colour straight into the frame's canvas (at the location after the
    /// variant's others), as the paint pass's underpainting: in place of paint's full-screen
    /// draw, where the device's colour attachments leave room
    /// (`render::core::targets::underpaint_fits`).
    pub underpaint: Option<Underpaint>,
}

/// The canvas a G-buffer variant writes the underpainting into ([`GBufferVariant::underpaint`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Underpaint {
    /// The canvas's format.
    pub format: wgpu::TextureFormat,
    /// Whether the canvas's alpha counts the strokes' cover (impasto's relief pass reads it),
    /// so the underpainting writes it 0; else the canvas is opaque and it writes 1. Either way
    /// it writes what the canvas was cleared to, all four channels: on llvmpipe a masked channel
    /// makes every write a read-modify-write (the G-buffer pass about 2 ms slower at 1280x720).
    pub cover: bool,
}

impl Underpaint {
    /// An opaque canvas of `format` (no impasto).
    pub fn opaque(format: wgpu::TextureFormat) -> Self {
        Self {
            format,
            cover: false,
        }
    }

    /// The alpha the canvas is cleared to and the underpainting writes: 0 where it counts the
    /// strokes' cover (none yet), else 1.
    pub fn alpha(&self) -> f64 {
        if self.cover { 0.0 } else { 1.0 }
    }
}

impl GBufferVariant {
    /// The variant a frame with these effects and knobs needs.
    pub fn of(e: &Effects, a: &Accuracy) -> Self {
        Self {
            direction: e.direction_attachment(),
            highlight: e.highlight,
            precision: a.precision,
            depth_copy: false,
            vertex_color: e.vertex_color,
            texture: e.texture,
            object_ids: false,
            normals: false,
            shadows: e.shadows,
            painted: false,
            maps: false,
            map_texture: false,
            flow_texture: false,
            cull_back: false,
            underpaint: None,
        }
    }

    /// The variant of a frame that writes the painted-maps attachment (`painted`).
    pub fn with_painted(self, painted: bool) -> Self {
        Self { painted, ..self }
    }

    /// The variant one object's draw uses where its mesh has painted maps (`maps`), some of
    /// them textures (`texture`): read only where the frame writes the attachment.
    pub fn with_maps(self, maps: bool, texture: bool) -> Self {
        Self {
            maps: maps && self.painted,
            map_texture: texture && maps && self.painted,
            ..self
        }
    }

    /// The variant of a frame of `objects` objects: object ids where there are several.
    pub fn with_objects(self, objects: usize) -> Self {
        Self {
            object_ids: objects > 1,
            ..self
        }
    }

    /// The variant one object's draw uses: the frame's, with the material code only where the
    /// object's mesh has vertex colours (`colors`) or a texture (`textured`).
    pub fn for_mesh(self, colors: bool, textured: bool) -> Self {
        Self {
            vertex_color: self.vertex_color && colors,
            texture: self.texture && textured,
            ..self
        }
    }

    /// The variant one object's draw uses where its mesh's flow reads a texture (`flow`):
    /// only where the frame projects directions.
    pub fn with_flow_texture(self, flow: bool) -> Self {
        Self {
            flow_texture: flow && self.direction,
            ..self
        }
    }

    /// The variant one object's draw uses when its back faces may be skipped (`cull_back`).
    pub fn culled(self, cull_back: bool) -> Self {
        Self { cull_back, ..self }
    }

    /// The variant that also writes the underpainting into `underpaint` (`None`: not).
    pub fn underpainted(self, underpaint: Option<Underpaint>) -> Self {
        Self { underpaint, ..self }
    }

    /// Whether a draw of this variant reads the material vertex buffer.
    pub fn material(&self) -> bool {
        self.vertex_color || self.texture
    }

    /// The `#if` names of `shaders/gbuffer.wgsl` this variant keeps.
    pub fn defines(&self) -> Vec<&'static str> {
        let mut d = Vec::new();
        if self.direction {
            d.push("DIRECTION");
        }
        if self.highlight {
            d.push("HIGHLIGHT");
        }
        if self.depth_copy {
            d.push("DEPTH_COPY");
        }
        if self.vertex_color {
            d.push("VERTEX_COLOR");
        }
        if self.texture {
            d.push("TEXTURE");
        }
        if self.object_ids {
            d.push("OBJECT_ID");
        }
        if self.normals {
            d.push("NORMAL");
        }
        if self.shadows {
            d.push("SHADOW");
        }
        if self.painted {
            d.push("PAINTED");
            if self.maps {
                d.push("MAPS");
            }
            if self.map_texture {
                d.push("MAP_TEXTURE");
            }
        }
        if self.flow_texture {
            d.push("FLOW_TEXTURE");
        }
        if let Some(u) = self.underpaint {
            d.push("UNDERPAINT");
            if u.cover {
                d.push("UNDERPAINT_COVER");
            }
        }
        d
    }

    /// Every variant, for validation.
    pub fn all() -> Vec<Self> {
        let mut v = Vec::new();
        for direction in [false, true] {
            for highlight in [false, true] {
                for precision in [Precision::U8, Precision::F16, Precision::F32] {
                    for depth_copy in [false, true] {
                        for (vertex_color, texture) in
                            [(false, false), (true, false), (false, true), (true, true)]
                        {
                            for (object_ids, normals, shadows) in [
                                (false, false, false),
                                (true, false, false),
                                (false, true, false),
                                (true, true, false),
                                (false, false, true),
                                (true, true, true),
                            ] {
                                let variant = Self {
                                    direction,
                                    highlight,
                                    precision,
                                    depth_copy,
                                    vertex_color,
                                    texture,
                                    object_ids,
                                    normals,
                                    shadows,
                                    painted: false,
                                    maps: false,
                                    map_texture: false,
                                    flow_texture: false,
                                    cull_back: false,
                                    underpaint: None,
                                };
                                // The painted maps' attachment, read by an object or not
                                // (its code is the same at every precision).
                                let mut painted = vec![variant];
                                if precision == Precision::U8 {
                                    painted.push(variant.with_painted(true));
                                    painted.push(variant.with_painted(true).with_maps(true, false));
                                    painted.push(variant.with_painted(true).with_maps(true, true));
                                    // A flow texture, with texture maps and without.
                                    let flow = variant.with_flow_texture(true);
                                    painted.push(flow);
                                    painted.push(flow.with_painted(true).with_maps(true, true));
                                }
                                for variant in painted {
                                    v.push(variant);
                                    // The underpainting's location follows the others'.
                                    for cover in [false, true] {
                                        v.push(variant.underpainted(Some(Underpaint {
                                            format: wgpu::TextureFormat::Rgba8Unorm,
                                            cover,
                                        })));
                                    }
                                }
                            }
                        }
                    }
                }
            }
        }
        v
    }
}
