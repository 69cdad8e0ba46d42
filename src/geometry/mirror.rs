//! Mirror symmetry of the contact tables. When the left and right wheels are the same
//! profile placed alike, and so are the rails, the contact at (−y_rel, −yaw) is the mirror
//! image of the contact at (y_rel, yaw): the wheels swap, the roll changes sign, and every
//! quantity of a wheel in its own outward frame stays (rolling radius, contact angle,
//! positions, lead, arm, curvatures, the elastic patches). On a grid symmetric in y_rel and
//! yaw the tables then solve only the entries with y_rel >= 0 and mirror the rest: half the
//! work. The mirrored entry is what solving it gives: the search and the elastic solution
//! run the mirror image of the same floating-point operations (negation is exact), so the
//! two differ only by the grid's own rounding (`y(i)` against `−y(N−1−i)`).

use super::grid::{TableEntry, TableGrid};
use super::layout::ContactPair;

/// Largest asymmetry of the grid, as a fraction of its steps, still taken as symmetric.
const GRID_TOLERANCE: f64 = 1e-9;

/// How the entries of a mirror-symmetric table map onto each other.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) struct Mirror {
    y_count: usize,
    yaw_count: usize,
}

impl Mirror {
    /// The mirror of `grid` for `pair`, when both are mirror-symmetric.
    pub(super) fn of(pair: &ContactPair, grid: &TableGrid) -> Option<Mirror> {
        (pair.is_mirror_symmetric() && grid_is_symmetric(grid)).then_some(Mirror {
            y_count: grid.y_count,
            yaw_count: grid.yaws.len(),
        })
    }

    /// Index of the centred shift (y_rel = 0).
    pub(super) fn centre(&self) -> usize {
        (self.y_count - 1) / 2
    }

    /// True when entry `n` (yaw-major) is filled by mirroring rather than solved.
    pub(super) fn is_mirrored(&self, n: usize) -> bool {
        n % self.y_count < self.centre()
    }

    /// The solved entry whose mirror image entry `n` is.
    fn source(&self, n: usize) -> usize {
        let (k, i) = (n / self.y_count, n % self.y_count);
        (self.yaw_count - 1 - k) * self.y_count + (self.y_count - 1 - i)
    }

    /// Fills every mirrored entry from its solved source.
    pub(super) fn fill(&self, entries: &mut [TableEntry]) {
        for n in 0..entries.len() {
            if self.is_mirrored(n) {
                entries[n] = entries[self.source(n)].mirrored();
            }
        }
    }
}

/// True when the shifts and the yaw angles are symmetric about zero.
fn grid_is_symmetric(grid: &TableGrid) -> bool {
    let n = grid.y_count;
    let yaws = &grid.yaws;
    let yaw_step = if yaws.len() > 1 {
        (yaws[yaws.len() - 1] - yaws[0]) / (yaws.len() - 1) as f64
    } else {
        1.0
    };
    n % 2 == 1
        && (0..n).all(|i| (grid.y(i) + grid.y(n - 1 - i)).abs() <= GRID_TOLERANCE * grid.y_step)
        && (0..yaws.len())
            .all(|k| (yaws[k] + yaws[yaws.len() - 1 - k]).abs() <= GRID_TOLERANCE * yaw_step)
}

impl TableEntry {
    /// The entry of the mirror pose (−y_rel, −yaw) of a mirror-symmetric pair: the wheels
    /// (rigid, second candidates, elastic) swap, the roll changes sign and the elastic
    /// patch shapes (in the contact's axes, lateral `+y`) are mirrored.
    pub fn mirrored(&self) -> TableEntry {
        let c = &self.contact;
        let mut contact = *c;
        contact.left = c.right;
        contact.right = c.left;
        contact.second = [c.second[1], c.second[0]];
        contact.roll = -c.roll;
        TableEntry {
            contact,
            z_shift: self.z_shift,
            elastic: self
                .elastic
                .map(|[left, right]| [right.mirrored(), left.mirrored()]),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::TrackLayout;
    use crate::profile::{resolve, ProfileKind};

    fn pair(r0_right: f64) -> ContactPair {
        let wheel = resolve("s1002", ProfileKind::Wheel).unwrap();
        let rail = resolve("uic60", ProfileKind::Rail).unwrap();
        let layout = TrackLayout {
            r0_right,
            ..TrackLayout::standard(0.375)
        };
        ContactPair::new(&wheel, &rail, layout).unwrap()
    }

    #[test]
    fn only_symmetric_pairs_and_grids_are_mirrored() {
        let grid = TableGrid::standard();
        let m = Mirror::of(&pair(0.375), &grid).unwrap();
        assert_eq!(m.centre(), 150);
        assert!(m.is_mirrored(149) && !m.is_mirrored(150));
        assert_eq!(m.source(3 * 301 + 10), 5 * 301 + 290);
        assert!(Mirror::of(&pair(0.376), &grid).is_none());
        let shifted = TableGrid {
            y_min: -0.0149,
            ..grid.clone()
        };
        assert!(Mirror::of(&pair(0.375), &shifted).is_none());
        let one_sided = TableGrid {
            yaws: vec![-0.01, 0.0, 0.02],
            ..grid
        };
        assert!(Mirror::of(&pair(0.375), &one_sided).is_none());
    }

    #[test]
    fn the_mirror_pose_solves_to_the_mirrored_entry() {
        let pair = pair(0.375);
        let a = pair.solve(0.0043, 0.005, 0.0).unwrap();
        let b = pair.solve(-0.0043, -0.005, 0.0).unwrap();
        let mirrored = TableEntry {
            contact: b,
            z_shift: 0.0,
            elastic: None,
        }
        .mirrored()
        .contact;
        assert!((mirrored.roll - a.roll).abs() < 1e-12);
        assert!((mirrored.left.y_wheel - a.left.y_wheel).abs() < 1e-10);
        assert!((mirrored.right.rolling_radius - a.right.rolling_radius).abs() < 1e-12);
        assert!((mirrored.left.x_lead - a.left.x_lead).abs() < 1e-10);
    }
}
