//! Every WGSL module, every variant, parses and validates with naga, no GPU needed (pipelines
//! compile lazily, so a broken shader would otherwise slip through until a GPU run); and a
//! variant without an effect has none of its bindings, inputs or outputs.

use painterly::render::passes::{gbuffer, generate, paint};
use painterly::settings::effects::{GBufferVariant, GenerateVariant, PaintVariant};

fn parse(name: &str, source: &str) -> naga::Module {
    let module = naga::front::wgsl::parse_str(source)
        .unwrap_or_else(|e| panic!("{name} does not parse:\n{}", e.emit_to_string(source)));
    naga::valid::Validator::new(
        naga::valid::ValidationFlags::all(),
        naga::valid::Capabilities::all(),
    )
    .validate(&module)
    .unwrap_or_else(|e| panic!("{name} does not validate:\n{}", e.emit_to_string(source)));
    module
}

#[test]
fn every_shader_variant_validates() {
    let all = painterly::render::shaders::all_modules();
    assert!(all.len() > 60, "{} modules", all.len());
    for (name, source) in &all {
        parse(name, source);
    }
}

#[test]
fn every_shader_file_is_used() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/shaders");
    let all = painterly::render::shaders::all_modules();
    for entry in std::fs::read_dir(dir).unwrap() {
        let name = entry.unwrap().file_name().into_string().unwrap();
        let stem = name.trim_end_matches(".wgsl");
        let used = all.iter().any(|(n, _)| n.split(' ').next() == Some(stem))
            || stem == "shared"
            || stem == "scan";
        assert!(used, "shaders/{name} is not composed into any module");
    }
    // Generate's parts: each file of shaders/generate/ is one of the parts it is composed of.
    let parts = generate::PARTS;
    let files: Vec<String> = std::fs::read_dir(format!("{dir}/generate"))
        .unwrap()
        .map(|e| format!("generate/{}", e.unwrap().file_name().into_string().unwrap()))
        .collect();
    assert_eq!(files.len(), parts.len(), "{files:?}");
    for f in &files {
        assert!(
            parts.iter().any(|(name, _, _)| name == f),
            "shaders/{f} is not one of Generate's parts"
        );
    }
}

/// The binding numbers of group `group` a module declares.
fn bindings(m: &naga::Module, group: u32) -> Vec<u32> {
    let mut b: Vec<u32> = m
        .global_variables
        .iter()
        .filter_map(|(_, v)| v.binding.as_ref())
        .filter(|b| b.group == group)
        .map(|b| b.binding)
        .collect();
    b.sort();
    b
}

/// A module's bindings of group `group` against a bind group layout's entries, by naga's
/// reflection: the same binding numbers, and each of its entry's kind and type (a uniform; a
/// storage buffer, read-only or not; a texture of the entry's sample type and dimension,
/// depth included; a sampler).
fn check_group(name: &str, m: &naga::Module, group: u32, entries: &[wgpu::BindGroupLayoutEntry]) {
    use naga::{AddressSpace as A, ImageClass as I, ScalarKind as K, TypeInner as T};
    use wgpu::{BindingType as B, BufferBindingType as U, TextureSampleType as S};
    let mut numbers: Vec<u32> = entries.iter().map(|e| e.binding).collect();
    numbers.sort();
    assert_eq!(
        bindings(m, group),
        numbers,
        "{name}: group {group}'s binding numbers"
    );
    for e in entries {
        let (_, var) = m
            .global_variables
            .iter()
            .find(|(_, g)| {
                g.binding
                    .as_ref()
                    .is_some_and(|r| r.group == group && r.binding == e.binding)
            })
            .unwrap();
        let inner = &m.types[var.ty].inner;
        let agrees = match (e.ty, var.space, inner) {
            (B::Buffer { ty: U::Uniform, .. }, A::Uniform, _) => true,
            (
                B::Buffer {
                    ty: U::Storage { read_only },
                    ..
                },
                A::Storage { access },
                _,
            ) => read_only != access.contains(naga::StorageAccess::STORE),
            (
                B::Texture {
                    sample_type,
                    view_dimension,
                    ..
                },
                A::Handle,
                T::Image {
                    class,
                    dim,
                    arrayed,
                },
            ) => {
                matches!(
                    (sample_type, class),
                    (S::Float { .. }, I::Sampled { kind: K::Float, .. })
                        | (S::Uint, I::Sampled { kind: K::Uint, .. })
                        | (S::Sint, I::Sampled { kind: K::Sint, .. })
                        | (S::Depth, I::Depth { .. })
                ) && (*dim, *arrayed)
                    == match view_dimension {
                        wgpu::TextureViewDimension::D2 => (naga::ImageDimension::D2, false),
                        wgpu::TextureViewDimension::D2Array => (naga::ImageDimension::D2, true),
                        other => panic!("{name}: no pass binds a {other:?} texture"),
                    }
            }
            (B::Sampler(kind), A::Handle, T::Sampler { comparison }) => {
                *comparison == (kind == wgpu::SamplerBindingType::Comparison)
            }
            _ => false,
        };
        assert!(
            agrees,
            "{name}: binding {} ({:?}) is {:?} in the table but {:?} {inner:?} in the shader",
            e.binding, var.name, e.ty, var.space
        );
    }
}

/// Every pass's modules (each variant) and the viewer's blit: each group's table against what
/// the shader declares, by reflection, and no group the pass does not bind.
#[test]
fn every_pass_binds_what_its_shaders_declare() {
    let mut checks = painterly::render::passes::shader_checks();
    checks.push(painterly::render::blit::shader_check());
    assert!(checks.len() > 60, "{} modules", checks.len());
    for c in &checks {
        let m = parse(&c.name, &c.source);
        for (group, entries) in &c.groups {
            check_group(&c.name, &m, *group, entries);
        }
        let declared: std::collections::BTreeSet<u32> = m
            .global_variables
            .iter()
            .filter_map(|(_, v)| v.binding.as_ref().map(|b| b.group))
            .collect();
        for group in declared {
            assert!(
                c.groups.iter().any(|(g, _)| *g == group),
                "{}: group {group} is declared but no table binds it",
                c.name
            );
        }
    }
}

#[test]
fn paint_variants_declare_only_their_own_code() {
    for v in PaintVariant::all() {
        let source = paint::source(&v);
        let m = parse("paint", &source);
        // The stroke-id pass's entry point and the id it carries only in its own variant.
        assert_eq!(
            m.entry_points.iter().any(|e| e.name == "stroke_id_fs"),
            v.stroke_id
        );
        assert_eq!(source.contains("out.id"), v.stroke_id);
        // The brush array and its per-stroke layer only where the objects' brushes differ.
        assert_eq!(source.contains("texture_2d_array"), v.brushes);
        assert_eq!(source.contains("brush_layer("), v.brushes);
        assert_eq!(
            source.contains("var<storage, read> styles"),
            v.reads_styles()
        );
        // The per-object bleed only where the objects' bleeds differ, the per-object relief
        // only where their reliefs differ.
        assert_eq!(source.contains("styles[out.object"), v.object_bleed);
        assert_eq!(source.contains("object_relief(s.center)"), v.object_relief);
        assert_eq!(
            source.contains("h = h * in.relief"),
            v.object_relief && v.impasto
        );
    }
}

#[test]
fn generate_variants_bind_only_what_they_read() {
    for v in GenerateVariant::every() {
        // Its bindings against GenerateBinding's table: every_pass_binds_what_its_shaders_declare.
        let source = generate::source(&v);
        assert_eq!(
            source.contains("direction_tex"),
            v.reads_direction_texture()
        );
        assert_eq!(source.contains("linear_depth"), v.reads_depth());
        assert_eq!(source.contains("seed_candidate"), v.surface.is_some());
        assert_eq!(source.contains("strokes_high"), v.split_strokes);
        assert_eq!(
            source.contains("fade_band *"),
            v.surface.is_some_and(|s| s.fade)
        );
        assert_eq!(source.contains("* st.color_var;"), v.color_jitter);
        // Styles and maps: their code only where a style or a painted mesh asks for it.
        assert_eq!(source.contains("density_draw("), v.density);
        assert_eq!(source.contains(").opacity"), v.opacity);
        assert_eq!(
            source.contains("var<storage, read> maps"),
            v.maps && v.surface.is_some()
        );
        assert_eq!(
            source.contains("painted_tex"),
            v.maps && v.surface.is_none()
        );
        // The per-object layer test only where the objects' layers differ (screen anchor).
        assert_eq!(
            source.contains("style_of(s.object).layers"),
            v.object_layers && v.layers && v.surface.is_none()
        );
        // Object ids: the id texture, the styles buffer and the per-object style lookup only
        // in frames of several objects.
        assert_eq!(source.contains("object_tex"), v.object_ids);
        assert_eq!(source.contains("styles[object"), v.object_ids);
        assert_eq!(source.contains("footprint_color"), v.color_footprint);
    }
}

#[test]
fn gbuffer_variants_write_only_what_is_needed() {
    for v in GBufferVariant::all() {
        let source = gbuffer::source(&v);
        let m = parse("gbuffer", &source);
        let entry = |name: &str| m.entry_points.iter().find(|e| e.name == name).unwrap();
        let struct_len = |ty: naga::Handle<naga::Type>| match &m.types[ty].inner {
            naga::TypeInner::Struct { members, .. } => members.len(),
            _ => 1,
        };
        let fs = entry("fs_main");
        let outputs = struct_len(fs.function.result.as_ref().unwrap().ty);
        assert_eq!(
            outputs,
            1 + v.direction as usize
                + v.depth_copy as usize
                + v.object_ids as usize
                + v.normals as usize
                + v.painted as usize
                + v.underpaint.is_some() as usize,
            "{:?}",
            v.defines()
        );
        assert_eq!(source.contains("depth_copy"), v.depth_copy);
        assert_eq!(source.contains("out.underpaint"), v.underpaint.is_some());
        // The underpainting takes the last attachment, with no gap before it.
        if let Some(location) = painterly::render::core::targets::underpaint_location(&v) {
            let formats = painterly::render::core::targets::attachment_formats(&v);
            assert_eq!(location as usize, formats.len() - 1);
            assert!(location == 0 || formats[location as usize - 1].is_some());
            let u = v.underpaint.expect("an underpainting location");
            assert_eq!(formats[location as usize], Some(u.format));
            assert!(source.contains(&format!("@location({location}) underpaint")));
            // All four channels written, the alpha as the canvas was cleared.
            let alpha = if u.cover { "0.0" } else { "1.0" };
            assert!(source.contains(&format!(
                "out.underpaint = vec4<f32>(out.color.rgb, {alpha});"
            )));
        }
        assert_eq!(source.contains("out.object"), v.object_ids);
        assert_eq!(source.contains("out.normal"), v.normals);
        // The painted maps: the attachment only in a frame that reads it, the vertex buffer
        // only for an object with maps.
        assert_eq!(source.contains("out.painted"), v.painted);
        assert_eq!(source.contains("v.paint"), v.maps);
        // Each output at the location whose attachment the pass binds (gaps are None there).
        let formats = painterly::render::core::targets::attachment_formats(&v);
        if let naga::TypeInner::Struct { members, .. } =
            &m.types[fs.function.result.as_ref().unwrap().ty].inner
        {
            for member in members {
                let Some(naga::Binding::Location { location, .. }) = member.binding else {
                    panic!("{:?}: an output without a location", v.defines());
                };
                assert!(
                    formats.get(location as usize).is_some_and(|f| f.is_some()),
                    "{:?}: output {:?} at location {location} has no attachment",
                    v.defines(),
                    member.name
                );
            }
            assert_eq!(
                members.len(),
                formats.iter().flatten().count(),
                "{:?}",
                v.defines()
            );
        }
        let vs = entry("vs_main");
        let inputs = struct_len(vs.function.arguments[0].ty);
        let material_inputs = v.vertex_color as usize + 3 * v.texture as usize;
        assert_eq!(
            inputs,
            2 + v.direction as usize
                + material_inputs
                + v.maps as usize
                + v.map_texture as usize
                + v.flow_texture as usize,
            "{:?}",
            v.defines()
        );
        assert_eq!(source.contains("project_direction"), v.direction);
        assert_eq!(source.contains("frame.highlight"), v.highlight);
        // Material code and bindings only where the mesh has them.
        assert_eq!(source.contains("in.color"), v.vertex_color);
        assert_eq!(source.contains("albedo_texture"), v.texture);
        let group2 = m
            .global_variables
            .iter()
            .filter(|(_, g)| g.binding.as_ref().is_some_and(|b| b.group == 2))
            .count();
        let slots = painterly::render::passes::gbuffer::material_bindings(&v).len();
        assert_eq!(group2, slots, "{:?}", v.defines());
        // The texture maps' image and UVs only for an object whose maps read a texture.
        assert_eq!(source.contains("map_texture"), v.map_texture);
        assert_eq!(
            slots,
            2 * (v.texture as usize + v.map_texture as usize + v.flow_texture as usize)
        );
        // The flow texture only for an object whose flow reads one, in a frame of directions.
        assert_eq!(source.contains("flow_texture"), v.flow_texture);
        assert!(!v.flow_texture || v.direction);
    }
}
