//! The one place for a frame's sizes, dispatch counts and GPU uniforms ([`layout`]), the structs
//! the GPU reads and writes ([`types`]), and which surface seeds a view runs ([`cull`]).

pub mod cull;
pub mod layout;
pub mod types;
