//! Wheel and rail cross-section profiles: the one in-memory form every reader produces and
//! every contact calculation consumes.
//!
//! Conventions (SI, metres), the same for wheels and rails, left or right:
//! * `y` lateral, positive towards the **field side** (away from the track centre); the
//!   wheel's origin is its taping line, the rail's origin is the top of its head on its own
//!   (un-inclined) vertical axis unless the profile is marked as already inclined.
//! * `z` vertical, positive **upwards**. A wheel profile gives the height of the tread
//!   surface, so the rolling radius at `y` is `r0 - z(y)`; the flange points down (negative
//!   `z`) at negative `y`. A rail profile gives the height of the head surface.
//! * points in strictly increasing `y`.

mod builtin;
pub mod generate;
pub mod rail_head;
mod raw;
mod read;
pub mod russian;
pub mod s1002;
mod sampling;
pub mod simpack;
pub mod smooth;
pub mod spline;
mod text;
pub mod uic60;
pub mod validate;

pub use builtin::{builtin, builtin_names, resolve, resolve_smoothed};
pub use raw::RawPoint;
pub(crate) use read::decode_utf8;
pub use read::{parse_str, read_file, Format};
pub use smooth::{smooth, smooth_along_arc, smoothed_profile};
pub use spline::{Spline, SplinePoint};

/// Which body a profile describes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ProfileKind {
    Wheel,
    Rail,
}

/// A validated profile in the conventions of this module.
#[derive(Debug, Clone, PartialEq)]
pub struct Profile {
    /// Human-readable name (file name or built-in name), used in messages and plots.
    pub name: String,
    pub kind: ProfileKind,
    /// Lateral coordinates [m], strictly increasing.
    pub y: Vec<f64>,
    /// Heights [m].
    pub z: Vec<f64>,
    /// Inclination already built into the coordinates [rad] (rails only; e.g. a canted
    /// measured rail). The contact geometry applies only the remainder of the track's
    /// rail inclination.
    pub built_in_inclination: f64,
}

impl Profile {
    /// The interpolating cubic spline through the points.
    pub fn spline(&self) -> Spline {
        Spline::interpolate(&self.y, &self.z)
    }

    /// The same profile marked as carrying `inclination` [rad] in its coordinates (e.g. a
    /// canted measured rail such as `MBench_UIC60_v3.prr`, canted 1:40).
    pub fn with_built_in_inclination(mut self, inclination: f64) -> Profile {
        self.built_in_inclination = inclination;
        self
    }

    /// Lateral extent `(y_min, y_max)` [m].
    pub fn y_range(&self) -> (f64, f64) {
        (self.y[0], self.y[self.y.len() - 1])
    }
}
