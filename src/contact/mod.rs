//! Wheel/rail contact mechanics: the Hertz ellipse ([`hertz`]), the non-Hertzian normal
//! contact of Kik and Piotrowski on strips ([`elastic`]), Kalker's linear creepage
//! coefficients ([`kalker`]), the reference FASTSIM ([`fastsim`], on an ellipse or strip by
//! strip on a non-elliptic patch) and the fixed-work, GPU-ready FASTSIM kernel
//! ([`simplified`]).
//!
//! # Axes and signs (shared by every function here)
//! Contact-local, right-handed axes at the contact point:
//! * `x`: rolling direction (the direction in which the contact point travels along the rail;
//!   material of both bodies flows through the patch from the leading edge `x = +a` to the
//!   trailing edge `x = -a`),
//! * `y`: lateral, in the contact plane,
//! * `z = x × y`: the contact normal; the caller orients `x`, `y` so that `z` points from the
//!   rail into the wheel.
//!
//! Creepages are the rigid slip velocity of the **wheel** material relative to the **rail**
//! material at the contact point, divided by the rolling speed `V`:
//! `xi = (v_wheel - v_rail)_x / V`, `eta = (v_wheel - v_rail)_y / V`,
//! `phi = (omega_wheel - omega_rail)_z / V` [1/m] (relative spin about `+z`). The rigid slip
//! at a point `(x, y)` of the patch is then `(xi - phi y, eta + phi x)`.
//!
//! Forces and moment are those the **rail exerts on the wheel**, in the same axes, `mz` about
//! the patch centre. Kalker's linear theory reads, in this convention,
//! `fx = -G a b C11 xi`, `fy = -G a b (C22 eta + sqrt(ab) C23 phi)`.
//!
//! Semi-axes: `a` along `x` (rolling direction), `b` along `y`; SI units throughout.

pub mod elastic;
pub mod fastsim;
pub mod halfspace;
pub mod hertz;
pub mod kalker;
pub mod simplified;
mod strip_kernel;

/// Which normal-contact model the contact tables are built with.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ContactModel {
    /// Kik–Piotrowski virtual penetration: every loaded patch under the static wheel load
    /// ([`elastic`], `geometry::elastic`); the default for dynamics.
    #[default]
    Elastic,
    /// Rigid single-point contact (minimum gap) with a Hertz ellipse; EN 15302's convention.
    Rigid,
}

/// The wheel/rail contact law of the dynamics.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ContactLaw {
    /// The profiles' contact tables with Hertz normal contact and FASTSIM creep forces.
    #[default]
    Tables,
    /// The Cooperrider benchmark's law: conical wheels (linear geometry), a heuristic
    /// saturating creep law, a flange that is a stiff spring beyond a dead band.
    Conical,
}

/// How the creep-force kernel sees an elastic contact's patch.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum CreepPatch {
    /// The patch's own strips: half-lengths and bounds along the band
    /// ([`simplified::PatchShape`], [`creep_forces_shaped`]); the default.
    #[default]
    Shaped,
    /// The equivalent ellipse only (the earlier model; rigid tables always use Hertz's).
    Ellipse,
}

/// How many contacts a wheel is in the dynamics.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum WheelContacts {
    /// Each patch (elastic) or contact point (rigid) its own contact, blended in as a second
    /// one takes load (`geometry::elastic::SECOND_PATCH_SHARE`); the default.
    #[default]
    Patches,
    /// One contact per wheel at the load-weighted geometry of its patches (the earlier model).
    One,
}

impl std::fmt::Display for ContactModel {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            ContactModel::Elastic => "elastic",
            ContactModel::Rigid => "rigid",
        })
    }
}

pub use elastic::PatchRegion;
pub use fastsim::{
    fastsim, fastsim_strips, fastsim_strips_with_bound, Contact, FastsimConfig, FastsimResult,
    PatchStrip, TractionBound,
};
pub use hertz::{hertz_shape, load_from_approach, HertzEllipse, HertzShape, Material};
pub use kalker::{creep_coefficients, CreepCoefficients};
pub use simplified::{
    creep_forces, creep_forces_batch, creep_forces_shaped, creep_forces_shaped_batch, Patch,
    PatchShape,
};

/// Creepages in contact-local axes (see the module doc for signs).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Creepage<R> {
    /// Longitudinal creepage [-].
    pub xi: R,
    /// Lateral creepage [-].
    pub eta: R,
    /// Spin creepage [1/m].
    pub phi: R,
}

/// Tangential contact forces the rail exerts on the wheel, contact-local axes.
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize)]
pub struct Creep<R> {
    /// Longitudinal force [N].
    pub fx: R,
    /// Lateral force [N].
    pub fy: R,
    /// Moment about the contact normal, about the patch centre [N m].
    pub mz: R,
}
