//! Measurements, each run through the one [`harness`] (timed rounds, medians, outputs): the
//! stroke-count sweep ([`sweep`]), what each effect costs ([`effect_cost`]),
//! every accuracy knob's error and time ([`accuracy`]), the image metrics they use
//! ([`metrics`]), temporal coherence ([`coherence`]), the knobs priced against it
//! ([`temporal`]), the two anchors side by side ([`anchors`]) and what real scenes cost
//! ([`scenes`]: skinning, objects, textures).

pub mod accuracy;
pub mod anchors;
pub mod coherence;
pub mod effect_cost;
pub mod harness;
pub mod metrics;
pub mod report;
pub mod scenes;
pub mod sweep;
pub mod temporal;

/// Writes a measurement's text output (CSV, Markdown) to `path`; the error names the file.
pub(crate) fn write_text(path: &std::path::Path, text: &str) -> anyhow::Result<()> {
    use anyhow::Context;
    std::fs::write(path, text).with_context(|| format!("cannot write {}", path.display()))
}
