//! The `painterly` program: the command line ([`cli`]), the viewer ([`viewer`]), turntable
//! sequences ([`animate`]), PNG and text output ([`output`]) and video ([`video`]). Behind the `app` feature.

pub mod animate;
pub mod cli;
pub mod output;
pub mod video;
pub mod viewer;
