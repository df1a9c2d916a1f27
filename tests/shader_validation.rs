//! Every WGSL module parses and validates with naga, no GPU needed (pipelines compile lazily,
//! so a broken shader would otherwise slip through until a GPU run).

#[test]
fn every_shader_validates() {
    for (name, source) in painterly::shaders::ALL {
        let module = naga::front::wgsl::parse_str(source).unwrap_or_else(|e| {
            panic!("{name}.wgsl does not parse:\n{}", e.emit_to_string(source))
        });
        naga::valid::Validator::new(
            naga::valid::ValidationFlags::all(),
            naga::valid::Capabilities::all(),
        )
        .validate(&module)
        .unwrap_or_else(|e| {
            panic!(
                "{name}.wgsl does not validate:\n{}",
                e.emit_to_string(source)
            )
        });
    }
}

#[test]
fn every_shader_file_is_used() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/shaders");
    for entry in std::fs::read_dir(dir).unwrap() {
        let name = entry.unwrap().file_name().into_string().unwrap();
        let stem = name.trim_end_matches(".wgsl");
        let used = painterly::shaders::ALL.iter().any(|(n, _)| *n == stem)
            || stem == "shared"
            || stem == "scan";
        assert!(used, "shaders/{name} is not composed into any module");
    }
}
