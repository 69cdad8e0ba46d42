//! The right-hand side: suspension, contact and inertial (fictitious) forces, and the
//! accelerations of all 21 DOFs. See the module doc of [`crate::model`] for the DOF list.

use super::params::Params;
use super::table::{ModelTable, TableSample};
use super::*;
use crate::contact::{creep_forces_shaped_batch, load_from_approach, Creepage, Patch};
use crate::Real;

/// A model instance: parameters of one case and the contact table.
#[derive(Debug, Clone)]
pub struct Model<R: Real> {
    pub params: Params<R>,
    pub table: ModelTable<R>,
}

/// Contact state of one wheel (diagnostics and stopping criteria).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct WheelReport<R> {
    /// Normal force [N].
    pub normal: R,
    /// Contact force on the wheel in the track frame: longitudinal, lateral, vertical [N].
    pub force: [R; 3],
    pub contact_angle: R,
    pub creepage: [R; 3],
}

/// Contact of both wheelsets.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct ContactReport<R> {
    /// Lateral shift relative to the track mass y_rel per wheelset [m].
    pub y_rel: [R; 2],
    /// `[wheelset][left, right]`.
    pub wheels: [[WheelReport<R>; 2]; 2],
}

/// Net contact action on one wheelset (in its track frame, about its centre).
#[derive(Debug, Clone, Copy, Default)]
struct WheelsetContact<R> {
    force: [R; 3],
    roll_moment: R,
    yaw_moment: R,
    wheels: [WheelReport<R>; 2],
}

/// One wheel's contact as the creep-force kernel and the force assembly see it (its table
/// entry, shape included, stays in the wheelset's [`TableSample`]).
#[derive(Debug, Clone, Copy)]
struct WheelInput<R> {
    patch: Patch<R>,
    creepage: Creepage<R>,
    normal: R,
    /// Sine and cosine of the contact angle.
    sin_cos: (R, R),
}

/// Side sign: +1 left, −1 right.
fn side<R: Real>(j: usize) -> R {
    if j == 0 {
        R::one()
    } else {
        -R::one()
    }
}

impl<R: Real> Model<R> {
    pub fn new(params: Params<R>, table: ModelTable<R>) -> Model<R> {
        Model { params, table }
    }

    /// The contact-table entry of wheelset `i` at its lateral shift relative to the track
    /// and its yaw.
    fn wheelset_sample(&self, i: usize, q: &[R]) -> TableSample<R> {
        let w = wheelset(i);
        self.table
            .sample(q[w + WS_Y] - q[track_lateral(i)], q[w + WS_YAW])
    }

    /// What the creep-force kernel needs of wheel `j` of wheelset `i` (table sample
    /// `sample`), and what the assembly of its forces needs besides.
    fn wheel_input(
        &self,
        i: usize,
        j: usize,
        sample: &TableSample<R>,
        q: &[R],
        v: &[R],
    ) -> WheelInput<R> {
        let p = &self.params;
        let w = wheelset(i);
        let x_dot = v[w + WS_X];
        let (z, roll, roll_dot) = (q[w + WS_Z], q[w + WS_ROLL], v[w + WS_ROLL]);
        let (yaw, yaw_dot) = (q[w + WS_YAW], v[w + WS_YAW]);
        let y_rel_dot = v[w + WS_Y] - v[track_lateral(i)];
        let e = &sample.wheels[j];
        let sigma: R = side(j);
        let (s, c) = e.contact_angle.sin_cos();
        // Vertical interpenetration relative to the rigid-contact pose, then along the normal.
        let rail_z = q[rail_vertical(i, j)];
        let gap_closure =
            sample.z_shift + sigma * e.arm * sample.roll + rail_z - (z + sigma * e.arm * roll);
        let normal = load_from_approach(e.approach, gap_closure * c);
        // Kalker creepages (wheel minus rail material velocity over V, contact axes).
        let xi = (x_dot - sigma * e.arm * yaw_dot) / p.speed + (p.r0 - e.rolling_radius) / p.r0
            - sigma * e.arm * p.curvature;
        let eta = ((y_rel_dot + e.rolling_radius * roll_dot) / p.speed - yaw) / c;
        let phi = -sigma * s / p.r0 + (yaw_dot / p.speed + p.curvature) * c;
        let load_root = normal.cbrt();
        let patch = Patch {
            a: e.coeff_a * load_root,
            b: e.coeff_b * load_root,
            mu_n: p.friction * normal,
            g: p.shear_modulus,
            c11: e.c11,
            c22: e.c22,
            c23: e.c23,
        };
        WheelInput {
            patch,
            creepage: Creepage { xi, eta, phi },
            normal,
            sin_cos: (s, c),
        }
    }

    /// Contact forces of both wheelsets: the four wheels' creep forces on their patch shapes
    /// in one kernel call ([`creep_forces_shaped_batch`], faster than four calls, bitwise
    /// the same forces).
    fn contacts(&self, q: &[R], v: &[R]) -> [WheelsetContact<R>; 2] {
        let samples = [self.wheelset_sample(0, q), self.wheelset_sample(1, q)];
        let entry = |n: usize| &samples[n / 2].wheels[n % 2];
        let inputs: [WheelInput<R>; 4] =
            std::array::from_fn(|n| self.wheel_input(n / 2, n % 2, &samples[n / 2], q, v));
        let creeps = creep_forces_shaped_batch(
            &inputs.map(|input| input.patch),
            std::array::from_fn(|n| &entry(n).shape),
            &inputs.map(|input| input.creepage),
        );
        let mut out = [WheelsetContact::default(); 2];
        for (n, (input, creep)) in inputs.iter().zip(creeps).enumerate() {
            let (i, j) = (n / 2, n % 2);
            let sigma: R = side(j);
            let (s, c) = input.sin_cos;
            let (normal, e) = (input.normal, entry(n));
            // Contact frame: normal n = (0, −σ s, c), lateral t = (0, c, σ s).
            let fx = creep.fx;
            let fy = creep.fy * c - sigma * normal * s;
            let fz = creep.fy * sigma * s + normal * c;
            let ws = &mut out[i];
            ws.force[0] += fx;
            ws.force[1] += fy;
            ws.force[2] += fz;
            ws.roll_moment += sigma * e.arm * fz + e.rolling_radius * fy;
            ws.yaw_moment += e.lead * fy - sigma * e.arm * fx + c * creep.mz;
            ws.wheels[j] = WheelReport {
                normal,
                force: [fx, fy, fz],
                contact_angle: e.contact_angle,
                creepage: [input.creepage.xi, input.creepage.eta, input.creepage.phi],
            };
        }
        out
    }

    /// Contact diagnostics at state `x`.
    pub fn contact_report(&self, x: &[R]) -> ContactReport<R> {
        let (q, v) = x.split_at(N_DOF);
        let mut report = ContactReport::default();
        let contacts = self.contacts(q, v);
        for i in 0..2 {
            report.y_rel[i] = q[wheelset(i) + WS_Y] - q[track_lateral(i)];
            report.wheels[i] = contacts[i].wheels;
        }
        report
    }

    /// Time derivative of the state `x` (length [`N_STATE`]) into `dx`.
    pub fn rhs(&self, x: &[R], dx: &mut [R]) {
        let p = &self.params;
        let (q, v) = x.split_at(N_DOF);
        let (dq, a) = dx.split_at_mut(N_DOF);
        dq.copy_from_slice(v);
        let zero = R::zero();
        let mut body_force = [zero; 3];
        let mut body_moment = [zero; 3];
        let contacts = self.contacts(q, v);
        for (i, contact) in contacts.iter().enumerate() {
            let w = wheelset(i);
            let xi = p.wheelset_x(i);
            let alpha = p.curvature * xi; // tangent rotation of the wheelset frame
            let mut ws_force = [zero; 3];
            let mut ws_roll = zero;
            let mut ws_yaw = zero;
            for j in 0..2 {
                let sigma: R = side(j);
                let sb = sigma * p.spring_semi_spacing;
                let h = p.body_height;
                // Body attachment displacement in the wheelset's frame, minus the axlebox's.
                let body_yaw_rel = q[BODY_YAW] - alpha;
                let db = [
                    -h * q[BODY_PITCH] - sb * body_yaw_rel,
                    q[BODY_Y] + xi * q[BODY_YAW] + h * q[BODY_ROLL]
                        - R::of(0.5) * p.curvature * xi * xi,
                    q[BODY_Z] + sb * q[BODY_ROLL] - xi * q[BODY_PITCH],
                ];
                let vb = [
                    -h * v[BODY_PITCH] - sb * v[BODY_YAW],
                    v[BODY_Y] + xi * v[BODY_YAW] + h * v[BODY_ROLL],
                    v[BODY_Z] + sb * v[BODY_ROLL] - xi * v[BODY_PITCH],
                ];
                let dw = [
                    q[w + WS_X] - sb * q[w + WS_YAW],
                    q[w + WS_Y],
                    q[w + WS_Z] + sb * q[w + WS_ROLL],
                ];
                let vw = [
                    v[w + WS_X] - sb * v[w + WS_YAW],
                    v[w + WS_Y],
                    v[w + WS_Z] + sb * v[w + WS_ROLL],
                ];
                // Force of the spring-damper on the wheelset (the body gets the opposite).
                let mut f = [zero; 3];
                for d in 0..3 {
                    f[d] = p.k_primary[d] * (db[d] - dw[d]) + p.c_primary[d] * (vb[d] - vw[d]);
                    ws_force[d] += f[d];
                }
                ws_roll += sb * f[2];
                ws_yaw -= sb * f[0];
                // On the body, rotated into the body frame.
                let (sa, ca) = alpha.sin_cos();
                let fb = [-(f[0] * ca - f[1] * sa), -(f[0] * sa + f[1] * ca), -f[2]];
                for d in 0..3 {
                    body_force[d] += fb[d];
                }
                body_moment[0] += sb * fb[2] + h * fb[1];
                body_moment[1] += -h * fb[0] - xi * fb[2];
                body_moment[2] += xi * fb[1] - sb * fb[0];
            }
            let m = p.wheelset_mass;
            let omega = p.frame_yaw_rate;
            let gyro = p.wheelset_spin_inertia * p.spin;
            a[w + WS_X] =
                (ws_force[0] + contact.force[0] + R::of(2.0) * m * omega * v[w + WS_Y]) / m;
            a[w + WS_Y] = (ws_force[1] + contact.force[1] + m * p.lateral_acceleration
                - R::of(2.0) * m * omega * v[w + WS_X]
                + m * omega * omega * q[w + WS_Y])
                / m;
            a[w + WS_Z] = (ws_force[2] + contact.force[2] - m * p.normal_acceleration) / m;
            a[w + WS_ROLL] = (ws_roll + contact.roll_moment + gyro * (v[w + WS_YAW] + omega))
                / p.wheelset_roll_inertia;
            a[w + WS_YAW] =
                (ws_yaw + contact.yaw_moment - gyro * v[w + WS_ROLL]) / p.wheelset_yaw_inertia;
            // Track: the lateral mass takes both wheels' lateral contact forces, each rail
            // mass its wheel's vertical force.
            let t = track_lateral(i);
            let lateral_load = contact.wheels[0].force[1] + contact.wheels[1].force[1];
            a[t] =
                (-p.track_lateral_stiffness * q[t] - p.track_lateral_damping * v[t] - lateral_load)
                    / p.track_lateral_mass;
            for j in 0..2 {
                let r = rail_vertical(i, j);
                a[r] =
                    (-p.rail_stiffness * q[r] - p.rail_damping * v[r] - contact.wheels[j].force[2])
                        / p.rail_mass;
            }
        }
        let mb = p.body_mass;
        let weight_moment = mb * p.normal_acceleration * p.body_height;
        a[BODY_Y] = (body_force[1]
            + mb * p.lateral_acceleration
            + mb * p.frame_yaw_rate * p.frame_yaw_rate * q[BODY_Y])
            / mb;
        a[BODY_Z] = (body_force[2] - mb * p.normal_acceleration) / mb;
        a[BODY_ROLL] = (body_moment[0] + weight_moment * q[BODY_ROLL]) / p.body_roll_inertia;
        a[BODY_PITCH] = (body_moment[1] + weight_moment * q[BODY_PITCH]) / p.body_pitch_inertia;
        a[BODY_YAW] = body_moment[2] / p.body_yaw_inertia;
    }
}

impl<R: Real> crate::integrate::OdeSystem<R> for Model<R> {
    fn dim(&self) -> usize {
        N_STATE
    }

    fn rhs(&self, _t: R, x: &[R], dxdt: &mut [R]) {
        Model::rhs(self, x, dxdt)
    }
}
