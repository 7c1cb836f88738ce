//! Pictures of the magnet's field: the field over a plane of the workspace
//! ([`field_map`]) and the field at the centre over one period of the drive
//! ([`field_period`]).
//!
//! | module     | contents                                                    |
//! |------------|-------------------------------------------------------------|
//! | `map`      | the field map: its checks, layout, cells and colour bar     |
//! | `scale`    | the map's colour scale: viridis levels on a log `|B|` axis  |
//! | `arrows`   | the arrows of the field's direction on the map              |
//! | `windings` | the winding cross-sections on the map and their coil names  |
//! | `period`   | the field's angle and magnitude over one period             |

mod arrows;
mod map;
mod period;
mod scale;
mod windings;

pub use map::field_map;
pub use period::field_period;
