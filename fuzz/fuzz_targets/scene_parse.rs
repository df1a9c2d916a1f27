//! Any bytes as a scene file: parsing never panics, and a scene that parses passes every range
//! check and resolves its effects and shader variants.
#![no_main]

use libfuzzer_sys::fuzz_target;
use painterly::settings::effects::{GBufferVariant, GenerateVariant};
use painterly::settings::scene_file::SceneSpec;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    if let Ok(spec) = SceneSpec::parse(text, "fuzz.toml", std::path::Path::new(".")) {
        spec.check().expect("a parsed scene passes its own checks");
        let s = &spec.settings;
        let g = GBufferVariant::of(&s.effects, &s.accuracy);
        let v = GenerateVariant::of(&s.effects, &s.accuracy);
        // The variants exist and their shaders can be cut (preprocess panics on a bad define).
        let _ = painterly::render::passes::gbuffer::source(&g);
        let _ = painterly::render::passes::generate::source(&v);
    }
});
