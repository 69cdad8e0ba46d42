//! Model parameters of one case: the vehicle's parameters plus the case's speed and track
//! quantities, converted once into the float type the model runs in. The one declaration
//! of these fields: the GPU takes [`Params<f32>`] as it is (`bytemuck::Pod`), and its WGSL
//! `struct Params` is generated from this declaration ([`wgsl_struct!`]).

use crate::track::TrackCase;
use crate::vehicle::Vehicle;
use crate::wgsl::wgsl_struct;
use crate::Real;

wgsl_struct! {
/// Everything the right-hand side needs apart from the state and the contact table.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Params<R: Real> => Params<f32> {
    /// Running speed V [m/s].
    pub speed: R,
    /// Wheel angular speed V / r0 [rad/s].
    pub spin: R,
    /// Signed track curvature κ [1/m], left positive.
    pub curvature: R,
    /// Frame yaw rate Ω = V κ [rad/s].
    pub frame_yaw_rate: R,
    /// Lateral acceleration of the moving frame felt by the vehicle (centrifugal and
    /// gravity in the canted plane), along +y [m/s²].
    pub lateral_acceleration: R,
    /// Acceleration pressing onto the track plane (gravity and centrifugal) [m/s²].
    pub normal_acceleration: R,
    pub body_mass: R,
    pub body_roll_inertia: R,
    pub body_pitch_inertia: R,
    pub body_yaw_inertia: R,
    /// Body centre of mass above the wheelset centres [m].
    pub body_height: R,
    pub wheelset_mass: R,
    pub wheelset_roll_inertia: R,
    pub wheelset_spin_inertia: R,
    pub wheelset_yaw_inertia: R,
    /// Rolling radius r0 the wheel rotation refers to [m] (the vehicle's nominal radius; the
    /// simulator sets the centred wheelset's actual rolling radius).
    pub r0: R,
    /// Semi-wheelbase a [m].
    pub semi_wheelbase: R,
    /// Lateral semi-spacing of the primary springs b [m].
    pub spring_semi_spacing: R,
    /// Primary stiffness per axlebox, longitudinal / lateral / vertical [N/m].
    pub k_primary: [R; 3],
    /// Primary damping per axlebox, longitudinal / lateral / vertical [N s/m].
    pub c_primary: [R; 3],
    pub rail_mass: R,
    pub rail_stiffness: R,
    pub rail_damping: R,
    pub track_lateral_mass: R,
    pub track_lateral_stiffness: R,
    pub track_lateral_damping: R,
    /// Friction coefficient μ.
    pub friction: R,
    /// Shear modulus G [Pa].
    pub shear_modulus: R,
}
}

impl<R: Real> Params<R> {
    /// Parameters of `vehicle` running on the track case `track` (speed, curve, cant).
    pub fn new(vehicle: &Vehicle, track: &TrackCase) -> Params<R> {
        let v = track.speed_mps;
        let r0 = vehicle.wheelset.nominal_rolling_radius_m;
        let p = &vehicle.primary;
        let t = &vehicle.track;
        let kappa = track.curvature_per_m();
        Params {
            speed: R::of(v),
            spin: R::of(v / r0),
            curvature: R::of(kappa),
            frame_yaw_rate: R::of(v * kappa),
            lateral_acceleration: R::of(track.lateral_acceleration_y_mps2()),
            normal_acceleration: R::of(track.normal_acceleration_mps2()),
            body_mass: R::of(vehicle.car_body.mass_kg),
            body_roll_inertia: R::of(vehicle.car_body.roll_inertia_kg_m2),
            body_pitch_inertia: R::of(vehicle.car_body.pitch_inertia_kg_m2),
            body_yaw_inertia: R::of(vehicle.car_body.yaw_inertia_kg_m2),
            body_height: R::of(vehicle.car_body.height_above_axle_m),
            wheelset_mass: R::of(vehicle.wheelset.mass_kg),
            wheelset_roll_inertia: R::of(vehicle.wheelset.roll_inertia_kg_m2),
            wheelset_spin_inertia: R::of(vehicle.wheelset.spin_inertia_kg_m2),
            wheelset_yaw_inertia: R::of(vehicle.wheelset.yaw_inertia_kg_m2),
            r0: R::of(r0),
            semi_wheelbase: R::of(vehicle.layout.semi_wheelbase_m),
            spring_semi_spacing: R::of(vehicle.layout.spring_lateral_semi_spacing_m),
            k_primary: [
                R::of(p.longitudinal_stiffness_n_per_m),
                R::of(p.lateral_stiffness_n_per_m),
                R::of(p.vertical_stiffness_n_per_m),
            ],
            c_primary: [
                R::of(p.longitudinal_damping_n_s_per_m),
                R::of(p.lateral_damping_n_s_per_m),
                R::of(p.vertical_damping_n_s_per_m),
            ],
            rail_mass: R::of(t.rail_vertical_mass_kg),
            rail_stiffness: R::of(t.rail_vertical_stiffness_n_per_m),
            rail_damping: R::of(t.rail_vertical_damping_n_s_per_m),
            track_lateral_mass: R::of(t.lateral_mass_kg),
            track_lateral_stiffness: R::of(t.lateral_stiffness_n_per_m),
            track_lateral_damping: R::of(t.lateral_damping_n_s_per_m),
            friction: R::of(vehicle.contact.friction_coefficient),
            shear_modulus: R::of(vehicle.contact.shear_modulus_pa),
        }
    }

    /// Longitudinal position of wheelset `i` (0 leading at +a, 1 trailing at −a) [m].
    pub fn wheelset_x(&self, i: usize) -> R {
        if i == 0 {
            self.semi_wheelbase
        } else {
            -self.semi_wheelbase
        }
    }
}
