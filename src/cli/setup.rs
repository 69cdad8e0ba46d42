//! Command-line options shared by every command that simulates: the vehicle file, the
//! wheel/rail pair, and the track (radius, turn, cant rule).

use crate::contact::{ContactLaw, ContactModel, CreepPatch, PatchRegion, WheelContacts};
use crate::error::InputError;
use crate::simulate::Simulation;
use crate::track::{parse_radius, CantRule, Track, Turn, DEFAULT_MAX_CANT_M};
use crate::vehicle::Vehicle;
use clap::{Args, ValueEnum};

/// Vehicle and wheel/rail pair; the track layout (gauge, inclination, flange backs, r0)
/// comes from the vehicle file.
#[derive(Debug, Clone, Args)]
pub struct SetupArgs {
    /// Vehicle: a built-in name (hsfv1, cooperrider, coach) or a vehicle file (TOML); default:
    /// the built-in HSFV1.
    #[arg(long)]
    pub vehicle: Option<String>,
    /// Wheel profile: built-in name (s1002, szd) or a file.
    #[arg(long, default_value = "s1002")]
    pub wheel: String,
    /// Rail profile: built-in name (uic60, r65) or a file.
    #[arg(long, default_value = "uic60")]
    pub rail: String,
    /// Normal contact of the tables: `elastic` (Kik–Piotrowski, every loaded patch) or
    /// `rigid` (one point per wheel); default: the vehicle file's `contact_model` (HSFV1:
    /// elastic).
    #[arg(long, value_enum)]
    pub contact: Option<ContactModel>,
    /// What the creep forces see of an elastic patch: `shaped` (its own strips) or
    /// `ellipse` (its equivalent ellipse); default: the vehicle file's `creep_patch`
    /// (HSFV1: shaped).
    #[arg(long, value_enum)]
    pub creep_patch: Option<CreepPatch>,
    /// How many contacts a wheel is: `patches` (each patch, or each contact point of the
    /// rigid tables, its own where a wheel has several) or `one` (one contact per wheel at its
    /// patches' load-weighted geometry); default: the vehicle file's `wheel_contacts`
    /// (HSFV1: patches).
    #[arg(long, value_enum)]
    pub wheel_contacts: Option<WheelContacts>,
    /// How an elastic patch's region is cut from the interpenetration: `hertz-consistent`
    /// (virtual penetrations from Hertz at the patch's curvature ratio, so a Hertzian gap
    /// gives the Hertz ellipse) or `kik-piotrowski` (their ε = 0.55); default: the vehicle file's
    /// `patch_region` (HSFV1: hertz-consistent).
    #[arg(long, value_enum)]
    pub patch_region: Option<PatchRegion>,
    /// The contact law of the dynamics: `tables` (the profiles' contact tables, Hertz and
    /// FASTSIM) or `conical` (the Cooperrider benchmark's conical wheels, heuristic creep
    /// law and dead-band flange; needs the vehicle file's [conical] table); default: the
    /// vehicle file's `contact.law`.
    #[arg(long, value_enum)]
    pub contact_law: Option<ContactLaw>,
    /// Smoothing length of the wheel profile [m] (smoothed along its arc length before the
    /// tables are built; 0: as read); default: the vehicle file's `smoothing.wheel_length_m`
    /// (HSFV1: 0).
    #[arg(long, value_name = "M", allow_hyphen_values = true)]
    pub smooth_wheel: Option<f64>,
    /// Smoothing length of the rail profile [m]; default: the vehicle file's
    /// `smoothing.rail_length_m` (HSFV1: 0).
    #[arg(long, value_name = "M", allow_hyphen_values = true)]
    pub smooth_rail: Option<f64>,
    /// The wheelset a run observes (its lateral displacement is classified, plotted and
    /// stopped on), by its name in the vehicle file; default: the leading wheelset.
    #[arg(long)]
    pub observe: Option<String>,
}

impl SetupArgs {
    /// Reads the vehicle and the profiles and builds the contact tables.
    pub fn simulation(&self) -> Result<Simulation, InputError> {
        let mut vehicle = match &self.vehicle {
            Some(name_or_path) => Vehicle::named_or_file(name_or_path)?,
            None => Vehicle::hsfv1(),
        };
        if let Some(model) = self.contact {
            vehicle.contact.contact_model = model;
        }
        if let Some(patch) = self.creep_patch {
            vehicle.contact.creep_patch = patch;
        }
        if let Some(contacts) = self.wheel_contacts {
            vehicle.contact.wheel_contacts = contacts;
        }
        if let Some(region) = self.patch_region {
            vehicle.contact.patch_region = region;
        }
        if let Some(law) = self.contact_law {
            vehicle.contact.law = law;
        }
        if let Some(length) = self.smooth_wheel {
            vehicle.smoothing.wheel_length_m = length;
        }
        if let Some(length) = self.smooth_rail {
            vehicle.smoothing.rail_length_m = length;
        }
        vehicle.validate()?;
        let mut sim = Simulation::from_profiles(vehicle, &self.wheel, &self.rail)?;
        if let Some(name) = &self.observe {
            sim.observe(name)?;
        }
        Ok(sim)
    }
}

/// Curve direction.
#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum TurnArg {
    Left,
    Right,
}

/// Parses `--cant`: `auto` (balanced for each speed, capped at 0.16 m), `ref:V` (balanced for
/// speed V m/s, capped) or a cant in m.
pub fn parse_cant(text: &str) -> Result<CantRule, String> {
    let text = text.trim();
    if text == "auto" {
        return Ok(CantRule::BalancedForEachSpeed {
            max_cant_m: DEFAULT_MAX_CANT_M,
        });
    }
    if let Some(v) = text.strip_prefix("ref:") {
        let v: f64 = v
            .parse()
            .map_err(|_| format!("bad reference speed in `{text}`"))?;
        return Ok(CantRule::BalancedForReferenceSpeed {
            reference_speed_mps: v,
            max_cant_m: DEFAULT_MAX_CANT_M,
        });
    }
    let h: f64 = text
        .parse()
        .map_err(|_| format!("`{text}` is not `auto`, `ref:SPEED` or a cant in m"))?;
    Ok(CantRule::Given { cant_m: h })
}

/// The track options of one run or one radius of a sweep.
#[derive(Debug, Clone, Args)]
pub struct TrackArgs {
    /// Curve radius [m], or `inf` for straight track.
    #[arg(long, default_value = "inf", allow_hyphen_values = true)]
    pub radius: String,
    /// Curve direction.
    #[arg(long, value_enum, default_value = "right")]
    pub turn: TurnArg,
    /// Cant: a value in m, `auto` (balanced for each speed) or `ref:SPEED`; default balanced
    /// for 43 m/s, capped at 0.16 m (one value per radius).
    #[arg(long, value_parser = parse_cant, allow_hyphen_values = true)]
    pub cant: Option<CantRule>,
}

impl TrackArgs {
    /// The curve direction.
    pub fn turn(&self) -> Turn {
        match self.turn {
            TurnArg::Left => Turn::Left,
            TurnArg::Right => Turn::Right,
        }
    }

    /// The track for radius text `radius` with these options.
    pub fn track_for(&self, radius: &str) -> Result<Track, InputError> {
        let r = parse_radius(radius)?;
        if r.is_infinite() {
            return Ok(Track::straight());
        }
        Track::new(r, self.turn(), self.cant.unwrap_or_default())
    }

    /// The case grid of these track options over radii, speeds and initial displacements.
    pub fn case_grid(
        &self,
        radii: &[f64],
        speeds: Vec<f64>,
        y0s: Vec<f64>,
        distance_m: f64,
        dt: crate::simulate::StepRule,
    ) -> crate::ensemble::CaseGrid {
        crate::ensemble::CaseGrid {
            radii: radii.to_vec(),
            speeds,
            y0s,
            yaw0s: vec![0.0],
            turn: self.turn(),
            cant: self.cant.unwrap_or_default(),
            distance_m,
            dt,
        }
    }

    pub fn track(&self) -> Result<Track, InputError> {
        self.track_for(&self.radius)
    }
}
