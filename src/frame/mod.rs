//! The one place for a frame's sizes, dispatch counts and GPU uniforms ([`layout`]), the structs
//! the GPU reads and writes ([`types`]), and what a frame builds ([`plan`]).

pub mod layout;
pub mod plan;
pub mod types;
