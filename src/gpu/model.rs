//! Host side of `model.wgsl` (and `hertz.wgsl`): [`GpuParams`], the mirror of
//! [`Params<f32>`](crate::model::Params) field for field.

use crate::model::Params;
use bytemuck::{Pod, Zeroable};

/// Mirror of WGSL `Params` (model.wgsl); the fields of [`Params`] in the same order.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
pub struct GpuParams {
    pub speed: f32,
    pub spin: f32,
    pub curvature: f32,
    pub frame_yaw_rate: f32,
    pub lateral_acceleration: f32,
    pub normal_acceleration: f32,
    pub body_mass: f32,
    pub body_roll_inertia: f32,
    pub body_pitch_inertia: f32,
    pub body_yaw_inertia: f32,
    pub body_height: f32,
    pub wheelset_mass: f32,
    pub wheelset_roll_inertia: f32,
    pub wheelset_spin_inertia: f32,
    pub wheelset_yaw_inertia: f32,
    pub r0: f32,
    pub semi_wheelbase: f32,
    pub spring_semi_spacing: f32,
    pub k_primary: [f32; 3],
    pub c_primary: [f32; 3],
    pub rail_mass: f32,
    pub rail_stiffness: f32,
    pub rail_damping: f32,
    pub track_lateral_mass: f32,
    pub track_lateral_stiffness: f32,
    pub track_lateral_damping: f32,
    pub friction: f32,
    pub shear_modulus: f32,
}
const _: () = assert!(std::mem::size_of::<GpuParams>() == 32 * 4);

impl From<&Params<f32>> for GpuParams {
    fn from(p: &Params<f32>) -> GpuParams {
        GpuParams {
            speed: p.speed,
            spin: p.spin,
            curvature: p.curvature,
            frame_yaw_rate: p.frame_yaw_rate,
            lateral_acceleration: p.lateral_acceleration,
            normal_acceleration: p.normal_acceleration,
            body_mass: p.body_mass,
            body_roll_inertia: p.body_roll_inertia,
            body_pitch_inertia: p.body_pitch_inertia,
            body_yaw_inertia: p.body_yaw_inertia,
            body_height: p.body_height,
            wheelset_mass: p.wheelset_mass,
            wheelset_roll_inertia: p.wheelset_roll_inertia,
            wheelset_spin_inertia: p.wheelset_spin_inertia,
            wheelset_yaw_inertia: p.wheelset_yaw_inertia,
            r0: p.r0,
            semi_wheelbase: p.semi_wheelbase,
            spring_semi_spacing: p.spring_semi_spacing,
            k_primary: p.k_primary,
            c_primary: p.c_primary,
            rail_mass: p.rail_mass,
            rail_stiffness: p.rail_stiffness,
            rail_damping: p.rail_damping,
            track_lateral_mass: p.track_lateral_mass,
            track_lateral_stiffness: p.track_lateral_stiffness,
            track_lateral_damping: p.track_lateral_damping,
            friction: p.friction,
            shear_modulus: p.shear_modulus,
        }
    }
}
