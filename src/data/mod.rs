//! What the crate reads: the paper's measurements, adjustable parameters by
//! name, tail-length hypotheses, indentation curves, the shipped robots and settings changed on the
//! command line.

pub mod experiment;
pub mod geometry;
pub mod indent;
pub mod measured;
pub mod parameter;
pub mod robots;
pub mod setting;
