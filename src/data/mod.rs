//! What the crate reads: the paper's measurements, adjustable parameters by
//! name, tail-length hypotheses, numeric tables and indentation curves.

pub mod experiment;
pub mod geometry;
pub mod indent;
pub(crate) mod json;
pub mod parameter;
pub mod table;
