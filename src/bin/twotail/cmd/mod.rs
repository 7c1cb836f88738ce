//! One module per command: flags -> library configuration -> library call
//! -> files written and tables printed.

pub mod compare;
pub mod design;
pub mod discriminate;
pub mod field;
pub mod field_map;
pub mod fit;
pub mod hydro_map;
pub mod indent;
pub mod merge;
pub mod params;
pub mod resistance;
pub mod simulate;
pub mod steer;
pub mod sweep;
pub mod uncertainty;
