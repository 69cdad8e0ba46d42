//! The right-hand side: suspension, contact and inertial (fictitious) forces, and the
//! accelerations of every coordinate of the [`Layout`]. See the module doc of
//! [`crate::model`] for the frames and the contact.

use super::conical::ConicalLaw;
use super::layout::{coordinate, state_index, Layout, WheelsetSlot};
use super::params::Params;
use super::suspension::{add_suspension, frame_turns, Wrench};
use super::table::{ModelTable, TableSample, WheelEntry, MAX_PIECES};
use crate::contact::{creep_forces_shaped_batch, load_from_approach, Creep, Creepage, Patch};
use crate::vehicle::{Dof, MAX_WHEELSETS};
use crate::Real;

/// A model instance: parameters of one case, the vehicle's layout and the contact table.
#[derive(Debug, Clone)]
pub struct Model<R: Real> {
    pub params: Params<R>,
    pub layout: Layout<R>,
    pub table: ModelTable<R>,
    /// The conical-wheel law when it replaces the tables (`contact.law = "conical"`).
    pub conical: Option<ConicalLaw<R>>,
    /// State index of the coordinate a run observes (classifies and stops on): the chosen
    /// wheelset's lateral displacement (the leading wheelset's by default).
    pub observed: usize,
    /// Each element's frame turns (sine, cosine of `κ p_x`) for its two bodies.
    turns: Vec<[(R, R); 2]>,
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
    /// Moment of the wheel's contact forces about the vertical axis through the wheelset
    /// centre [N m].
    pub yaw_moment: R,
}

/// Contact of every wheelset.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ContactReport<R> {
    /// Lateral shift relative to the track mass y_rel per wheelset [m].
    pub y_rel: Vec<R>,
    /// `[wheelset][left, right]`.
    pub wheels: Vec<[WheelReport<R>; 2]>,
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

/// What one contact adds to its wheelset: the force in the track frame and the moments
/// about the wheelset centre (roll, yaw).
#[derive(Debug, Clone, Copy)]
struct ContactAction<R> {
    force: [R; 3],
    roll_moment: R,
    yaw_moment: R,
}

impl<R: Real> ContactAction<R> {
    /// The action of a contact of wheel `j` at entry `e`, with kernel input `input` and
    /// creep forces `creep`.
    fn of(j: usize, input: &WheelInput<R>, creep: &Creep<R>, e: &WheelEntry<R>) -> Self {
        let sigma: R = side(j);
        let (s, c) = input.sin_cos;
        let normal = input.normal;
        // Contact frame: normal n = (0, −σ s, c), lateral t = (0, c, σ s).
        let fx = creep.fx;
        let fy = creep.fy * c - sigma * normal * s;
        let fz = creep.fy * sigma * s + normal * c;
        ContactAction {
            force: [fx, fy, fz],
            roll_moment: sigma * e.arm * fz + e.rolling_radius * fy,
            yaw_moment: e.lead * fy - sigma * e.arm * fx + c * creep.mz,
        }
    }

    fn add(&mut self, other: &Self) {
        for k in 0..3 {
            self.force[k] += other.force[k];
        }
        self.roll_moment += other.roll_moment;
        self.yaw_moment += other.yaw_moment;
    }

    /// `(1 − blend)` of this action and `blend` of `other`.
    fn blend(&self, other: &Self, blend: R) -> Self {
        let mix = |a: R, b: R| a * (R::one() - blend) + b * blend;
        ContactAction {
            force: std::array::from_fn(|k| mix(self.force[k], other.force[k])),
            roll_moment: mix(self.roll_moment, other.roll_moment),
            yaw_moment: mix(self.yaw_moment, other.yaw_moment),
        }
    }
}

/// Side sign: +1 left, −1 right.
fn side<R: Real>(j: usize) -> R {
    if j == 0 {
        R::one()
    } else {
        -R::one()
    }
}

/// A wheelset's coordinates and rates, zero where it does not move in one.
#[derive(Debug, Clone, Copy)]
struct WheelsetMotion<R> {
    q: [R; 6],
    v: [R; 6],
    /// Lateral track mass: displacement and rate.
    track: [R; 2],
    /// Rail vertical masses: displacements.
    rail: [R; 2],
}

impl<R: Real> Model<R> {
    pub fn new(params: Params<R>, layout: Layout<R>, table: ModelTable<R>) -> Model<R> {
        let turns = frame_turns(&layout, params.curvature);
        let observed = layout.observed_state(layout.leading_wheelset());
        Model {
            params,
            layout,
            table,
            conical: None,
            observed,
            turns,
        }
    }

    /// Length of the state.
    pub fn state_len(&self) -> usize {
        self.layout.n_state
    }

    fn motion(&self, slot: &WheelsetSlot, x: &[R]) -> WheelsetMotion<R> {
        let n = self.layout.n_dof;
        let (q, v) = (&x[..n], &x[n..2 * n]);
        let body = &self.layout.bodies[slot.body as usize];
        WheelsetMotion {
            q: body.dof.map(|i| coordinate(q, i)),
            v: body.dof.map(|i| coordinate(v, i)),
            track: [
                coordinate(q, slot.track_lateral),
                coordinate(v, slot.track_lateral),
            ],
            rail: slot.rail.map(|i| coordinate(q, i)),
        }
    }

    /// The contact-table entry of a wheelset at its lateral shift relative to the track
    /// and its yaw.
    fn wheelset_sample(&self, m: &WheelsetMotion<R>) -> TableSample<R> {
        self.table
            .sample(m.q[Dof::Y.index()] - m.track[0], m.q[Dof::Yaw.index()])
    }

    /// What the creep-force kernel needs of wheel `j` of a wheelset (table sample
    /// `sample`), and what the assembly of its forces needs besides.
    fn wheel_input(
        &self,
        j: usize,
        sample: &TableSample<R>,
        m: &WheelsetMotion<R>,
    ) -> WheelInput<R> {
        let (zi, ri) = (Dof::Z.index(), Dof::Roll.index());
        let (z, roll) = (m.q[zi], m.q[ri]);
        let e = &sample.wheels[j];
        let sigma: R = side(j);
        let sin_cos = e.contact_angle.sin_cos();
        // Vertical interpenetration relative to the rigid-contact pose, then along the normal.
        let rail_z = m.rail[j];
        let gap_closure =
            sample.z_shift + sigma * e.arm * sample.roll + rail_z - (z + sigma * e.arm * roll);
        let normal = load_from_approach(e.approach, gap_closure * sin_cos.1);
        self.contact_input(j, e, sin_cos, normal, m)
    }

    /// The kernel's input for one contact of wheel `j` (the wheel's own, or one of its
    /// pieces) at table entry `e` (its contact angle's sine and cosine `sin_cos`) carrying
    /// `normal` [N].
    fn contact_input(
        &self,
        j: usize,
        e: &WheelEntry<R>,
        (s, c): (R, R),
        normal: R,
        m: &WheelsetMotion<R>,
    ) -> WheelInput<R> {
        let p = &self.params;
        let (xi_, yi, ri, yawi) = (
            Dof::X.index(),
            Dof::Y.index(),
            Dof::Roll.index(),
            Dof::Yaw.index(),
        );
        let x_dot = m.v[xi_];
        let roll_dot = m.v[ri];
        let (yaw, yaw_dot) = (m.q[yawi], m.v[yawi]);
        let y_rel_dot = m.v[yi] - m.track[1];
        let sigma: R = side(j);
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

    /// The contact forces of the wheelsets in `slots` (one or two): their wheels' creep
    /// forces on their patch shapes in one kernel call ([`creep_forces_shaped_batch`],
    /// faster than one call per wheel, bitwise the same forces).
    fn contacts_of<const W: usize, const N: usize>(
        &self,
        motions: [WheelsetMotion<R>; W],
    ) -> [WheelsetContact<R>; W] {
        let samples: [TableSample<R>; W] = motions.map(|m| self.wheelset_sample(&m));
        let entry = |n: usize| &samples[n / 2].wheels[n % 2];
        let inputs: [WheelInput<R>; N] =
            std::array::from_fn(|n| self.wheel_input(n % 2, &samples[n / 2], &motions[n / 2]));
        let creeps = creep_forces_shaped_batch(
            &inputs.map(|input| input.patch),
            std::array::from_fn(|n| &entry(n).shape),
            &inputs.map(|input| input.creepage),
        );
        let mut out = [WheelsetContact::default(); W];
        for (n, (input, creep)) in inputs.iter().zip(creeps).enumerate() {
            let (i, j) = (n / 2, n % 2);
            let (normal, e) = (input.normal, entry(n));
            let mut action = ContactAction::of(j, input, &creep, e);
            let blend = samples[i].blend[j];
            if blend > R::zero() {
                let pieces = self.table.pieces(&samples[i], j);
                let theirs = self.pieces_action(j, &pieces, normal, &motions[i]);
                action = action.blend(&theirs, blend);
            }
            let ws = &mut out[i];
            ws.force[0] += action.force[0];
            ws.force[1] += action.force[1];
            ws.force[2] += action.force[2];
            ws.roll_moment += action.roll_moment;
            ws.yaw_moment += action.yaw_moment;
            ws.wheels[j] = WheelReport {
                normal,
                force: action.force,
                contact_angle: e.contact_angle,
                creepage: [input.creepage.xi, input.creepage.eta, input.creepage.phi],
                yaw_moment: action.yaw_moment,
            };
        }
        out
    }

    /// The summed action of wheel `j`'s pieces (the wheel carrying `normal` [N]): each its
    /// own contact, all in one kernel call.
    fn pieces_action(
        &self,
        j: usize,
        pieces: &[WheelEntry<R>; MAX_PIECES],
        normal: R,
        m: &WheelsetMotion<R>,
    ) -> ContactAction<R> {
        let inputs: [WheelInput<R>; MAX_PIECES] = std::array::from_fn(|k| {
            let e = &pieces[k];
            self.contact_input(j, e, e.contact_angle.sin_cos(), e.approach * normal, m)
        });
        let creeps = creep_forces_shaped_batch(
            &inputs.map(|input| input.patch),
            std::array::from_fn(|k| &pieces[k].shape),
            &inputs.map(|input| input.creepage),
        );
        let mut sum = ContactAction::of(j, &inputs[0], &creeps[0], &pieces[0]);
        for k in 1..MAX_PIECES {
            sum.add(&ContactAction::of(j, &inputs[k], &creeps[k], &pieces[k]));
        }
        sum
    }

    /// A wheelset's contact under the conical-wheel law: both wheels' creep forces and the
    /// flange force (on the wheel whose flange touches: the right one when the wheelset is
    /// shifted left).
    fn conical_contact(&self, law: &ConicalLaw<R>, m: &WheelsetMotion<R>) -> WheelsetContact<R> {
        let (yi, yawi) = (Dof::Y.index(), Dof::Yaw.index());
        let y_rel = m.q[yi] - m.track[0];
        let rates = [m.v[Dof::X.index()], m.v[yi] - m.track[1], m.v[yawi]];
        let flange = law.flange(y_rel);
        let normal = law.saturation / self.params.friction;
        let mut out = WheelsetContact::default();
        for j in 0..2 {
            let sigma: R = side(j);
            let wheel = law.wheel(j, self.params.speed, y_rel, m.q[yawi], rates);
            let touching = (j == 1 && y_rel > law.flange_clearance)
                || (j == 0 && y_rel < -law.flange_clearance);
            let fy = if touching {
                wheel.force[1] + flange
            } else {
                wheel.force[1]
            };
            let fx = wheel.force[0];
            out.force[0] += fx;
            out.force[1] += fy;
            let yaw_moment = -sigma * law.semi_distance * fx;
            out.yaw_moment += yaw_moment;
            out.wheels[j] = WheelReport {
                normal,
                force: [fx, fy, normal],
                contact_angle: law.conicity.atan(),
                creepage: [wheel.creepage[0], wheel.creepage[1], R::zero()],
                yaw_moment,
            };
        }
        out
    }

    /// The contact forces of every wheelset (the first `layout.wheelsets.len()` entries),
    /// two wheelsets per kernel call.
    fn contacts(&self, x: &[R]) -> [WheelsetContact<R>; MAX_WHEELSETS] {
        let mut out = [WheelsetContact::default(); MAX_WHEELSETS];
        let wheelsets = &self.layout.wheelsets;
        if let Some(law) = &self.conical {
            for (i, slot) in wheelsets.iter().enumerate() {
                out[i] = self.conical_contact(law, &self.motion(slot, x));
            }
            return out;
        }
        for (k, pair) in wheelsets.chunks(2).enumerate() {
            match pair {
                [a, b] => {
                    let motions = [self.motion(a, x), self.motion(b, x)];
                    let [first, second] = self.contacts_of::<2, 4>(motions);
                    (out[2 * k], out[2 * k + 1]) = (first, second);
                }
                [a] => {
                    let [only] = self.contacts_of::<1, 2>([self.motion(a, x)]);
                    out[2 * k] = only;
                }
                _ => unreachable!("chunks of two"),
            }
        }
        out
    }

    /// Contact diagnostics at state `x`.
    pub fn contact_report(&self, x: &[R]) -> ContactReport<R> {
        let contacts = self.contacts(x);
        let n = self.layout.wheelsets.len();
        ContactReport {
            y_rel: (0..n).map(|i| self.layout.y_rel(i, x)).collect(),
            wheels: contacts[..n].iter().map(|c| c.wheels).collect(),
        }
    }

    /// Time derivative of the state `x` (length [`Self::state_len`]) into `dx`.
    pub fn rhs(&self, x: &[R], dx: &mut [R]) {
        let p = &self.params;
        let layout = &self.layout;
        let n = layout.n_dof;
        let zero = R::zero();
        dx[..n].copy_from_slice(&x[n..2 * n]);
        let mut wrenches: [Wrench<R>; MAX_BODIES] = [[zero; 6]; MAX_BODIES];
        let wrenches = &mut wrenches[..layout.bodies.len()];
        add_suspension(layout, &self.turns, p.curvature, x, wrenches, dx);
        let contacts = self.contacts(x);
        let (q, v) = (&x[..n], &x[n..2 * n]);
        let omega = p.frame_yaw_rate;
        let a = &mut dx[n..2 * n];
        for (slot, contact) in layout.wheelsets.iter().zip(&contacts) {
            let w = &mut wrenches[slot.body as usize];
            w[0] += contact.force[0];
            w[1] += contact.force[1];
            w[2] += contact.force[2];
            w[3] += contact.roll_moment;
            w[5] += contact.yaw_moment;
            // Track: the lateral mass takes both wheels' lateral contact forces, each rail
            // mass its wheel's vertical force.
            if let Some(t) = state_index(slot.track_lateral) {
                let lateral_load = contact.wheels[0].force[1] + contact.wheels[1].force[1];
                a[t] = (-p.track_lateral_stiffness * q[t]
                    - p.track_lateral_damping * v[t]
                    - lateral_load)
                    / p.track_lateral_mass;
            }
            for j in 0..2 {
                if let Some(r) = state_index(slot.rail[j]) {
                    a[r] = (-p.rail_stiffness * q[r]
                        - p.rail_damping * v[r]
                        - contact.wheels[j].force[2])
                        / p.rail_mass;
                }
            }
        }
        for (body, w) in layout.bodies.iter().zip(wrenches.iter()) {
            let [ix, iy, iz, iroll, ipitch, iyaw] = body.dof.map(state_index);
            let m = body.mass;
            let at = |i: Option<usize>, x: &[R]| i.map_or(zero, |i| x[i]);
            if let Some(k) = ix {
                a[k] = (w[0] + R::of(2.0) * m * omega * at(iy, v)) / m;
            }
            if let Some(k) = iy {
                let mut f = w[1] + m * p.lateral_acceleration;
                if let Some(kx) = ix {
                    f -= R::of(2.0) * m * omega * v[kx];
                }
                a[k] = (f + m * omega * omega * q[k]) / m;
            }
            if let Some(k) = iz {
                a[k] = (w[2] - m * p.normal_acceleration) / m;
            }
            if body.is_wheelset == 1 {
                let gyro = body.inertia[1] * p.spin;
                if let Some(k) = iroll {
                    a[k] = (w[3] + gyro * (at(iyaw, v) + omega)) / body.inertia[0];
                }
                if let Some(k) = iyaw {
                    a[k] = (w[5] - gyro * at(iroll, v)) / body.inertia[2];
                }
            } else {
                let weight_moment = m * p.normal_acceleration * body.gravity_height;
                if let Some(k) = iroll {
                    a[k] = (w[3] + weight_moment * q[k]) / body.inertia[0];
                }
                if let Some(k) = ipitch {
                    a[k] = (w[4] + weight_moment * q[k]) / body.inertia[1];
                }
                if let Some(k) = iyaw {
                    a[k] = w[5] / body.inertia[2];
                }
            }
        }
    }
}

pub use crate::vehicle::MAX_BODIES;

impl<R: Real> crate::integrate::OdeSystem<R> for Model<R> {
    fn dim(&self) -> usize {
        self.layout.n_state
    }

    fn rhs(&self, _t: R, x: &[R], dxdt: &mut [R]) {
        Model::rhs(self, x, dxdt)
    }
}
