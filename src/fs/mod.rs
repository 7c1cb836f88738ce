//! The file system, at the bottom of the house: atomic writes, one file or
//! a set of them with rollback ([`OutputSet`]), a result's files held in
//! memory until committed as such a set ([`Outputs`]), temporaries named after their process (a killed
//! run's removed by the next), capped reads of inputs,
//! checks of output paths before any work, the shape of the JSON files
//! users write, and numeric CSV tables.

pub mod check;
pub mod files;
pub(crate) mod json;
pub mod outputs;
pub mod read;
pub mod set;
pub mod table;
pub mod temporary;
pub mod write;

pub use check::{check_output, check_output_dir, check_picture, picture_beside};
pub use files::{Files, same_file};
pub use outputs::{Member, Outputs};
pub use read::{MAX_INPUT_BYTES, read_capped, read_input};
pub use set::OutputSet;
pub use write::{atomic_write, create_dir, parent_of, write_json, write_text};
