//! The `painterly` program: the command line ([`cli`]), the viewer ([`viewer`]), turntable
//! sequences ([`animate`]) and PNG output ([`output`]). Behind the `app` feature.

pub mod animate;
pub mod cli;
pub mod output;
pub mod viewer;
