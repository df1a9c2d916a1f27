//! The glTF extensions a file names, checked before the `gltf` crate reads it: one it
//! *requires* that painterly cannot read is an error naming it; one it *uses* that painterly
//! reads only partly or not at all (material and texture tuning that Gooch shading has no use
//! for) is a warning naming it, and the file loads.

/// What painterly does with each extension it accepts.
const ACCEPTED: &[(&str, &str)] = &[
    (
        "KHR_lights_punctual",
        "read: the first light (or a named one) is the Gooch light",
    ),
    (
        "KHR_materials_emissive_strength",
        "ignored: Gooch shading has no emission",
    ),
    (
        "KHR_texture_transform",
        "ignored: base-colour textures are read at their own uv",
    ),
    (
        "KHR_materials_ior",
        "ignored: Gooch shading reads the base colour only",
    ),
    (
        "KHR_materials_transmission",
        "ignored: Gooch shading reads the base colour only",
    ),
    (
        "KHR_materials_unlit",
        "ignored: every surface is Gooch shaded",
    ),
    (
        "KHR_materials_pbrSpecularGlossiness",
        "ignored: Gooch shading reads the base colour only",
    ),
];

/// Errors on an extension the file requires that painterly cannot read; warns once per
/// extension it uses that painterly ignores (`name` labels the warning).
pub(super) fn check_extensions(json: &gltf::json::Root, name: &str) -> Result<(), String> {
    let accepted: Vec<&str> = ACCEPTED.iter().map(|(n, _)| *n).collect();
    for ext in &json.extensions_required {
        if !accepted.contains(&ext.as_str()) {
            return Err(format!(
                "the file requires the glTF extension {ext}, which painterly cannot read (it \
                 reads {}); export the file without it",
                accepted.join(", ")
            ));
        }
    }
    for ext in &json.extensions_used {
        match ACCEPTED.iter().find(|(n, _)| n == ext) {
            Some((_, what)) if what.starts_with("read") => {}
            Some((_, what)) => log::warn!("{name}: extension {ext} {what}"),
            None => log::warn!(
                "{name}: extension {ext} is not one painterly reads; the file loads without it"
            ),
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_accepted_extension_is_one_the_crate_reads() {
        for (ext, _) in ACCEPTED {
            assert!(
                gltf::json::extensions::ENABLED_EXTENSIONS.contains(ext),
                "{ext}: enable the gltf crate's feature"
            );
        }
    }
}
