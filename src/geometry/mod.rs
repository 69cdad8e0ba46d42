//! Wheel/rail contact geometry: a rigid wheelset (both wheels, mirrored profiles) on two
//! inclined rails, the contact point search that makes both wheels touch, the elastic
//! (non-Hertzian) contact of a wheel at a pose, the contact parameter tables the model
//! interpolates, and the EN 15302 equivalent conicity.
//!
//! Track frame: `x` forward, `y` lateral positive to the **left**, `z` up. The left wheel and
//! rail use their profiles as given (profile `y` = field side = track `+y`); the right ones are
//! mirrored. The wheelset pose is its lateral shift relative to the track `y_rel`, its yaw `ψ`
//! (positive turning the nose left, about `+z`) and its roll `φ` (positive lifting the left
//! wheel, about `+x`).
//!
//! Flange contact, **rigid**: the single contact point's jump — per wheel the point of
//! minimum gap is the contact point, so when the flange closes the gap first the point jumps
//! from the tread to the flange root (the tables then show a step in rolling radius, contact
//! angle and contact position; see `tests/geometry.rs`). **Elastic** ([`elastic`]): every
//! region that interpenetrates under the wheel load is a patch, so tread and flange root
//! share the load and the jumps become gradual (`tests/elastic_contact.rs`).

pub mod conicity;
pub mod elastic;
pub mod grid;
pub mod layout;
mod mirror;
pub mod patch;
pub mod search;
pub mod tables;

pub use conicity::{
    conicity_table, delta_r_function, equivalent_conicity, ConicityError, ConicityRow,
};
pub use elastic::{ElasticSettings, ElasticWheel, PatchSummary};
pub use grid::{TableEntry, TableGrid};
pub use layout::{ContactPair, RollModel, TrackLayout, WheelSide};
pub use search::{ContactSolution, GeometryError, SecondContact, WheelContact};
pub use tables::ContactTables;
