//! Measurements: the stroke-count sweep ([`sweep`]), what each effect costs ([`effect_cost`]),
//! every accuracy knob's error and time ([`accuracy`]), the image metrics they use
//! ([`metrics`]) and temporal coherence ([`coherence`]).

pub mod accuracy;
pub mod anchors;
pub mod coherence;
pub mod effect_cost;
pub mod metrics;
pub mod sweep;
