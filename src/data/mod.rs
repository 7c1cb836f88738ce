//! What the crate reads: the paper's measurements, adjustable parameters by
//! name, tail-length hypotheses, numeric tables, indentation curves and the
//! shipped robots.

pub mod experiment;
pub mod geometry;
pub mod indent;
pub(crate) mod json;
pub mod parameter;
pub mod robots;
pub mod table;
