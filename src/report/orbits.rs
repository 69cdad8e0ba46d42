//! Drawing a computed branch of periodic orbits: the stable stretches solid, the unstable
//! ones dashed (shared by `railstab orbits` and `railstab diagram`).

use super::{Series, Style};

/// One orbit of a branch as drawn: speed, the plotted amplitude, stability.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DrawnOrbit {
    pub v_mps: f64,
    pub value: f64,
    pub stable: bool,
}

/// The branch as two series, `"{label} stable"` (solid) and `"{label} unstable"` (dashed),
/// in branch order; each stretch also takes the next orbit, so the two join where the
/// stability changes.
pub fn branch_series(label: &str, orbits: &[DrawnOrbit]) -> [Series; 2] {
    let stretch = |stable: bool| -> Vec<(f64, f64)> {
        orbits
            .iter()
            .enumerate()
            .map(|(i, o)| {
                let keep = o.stable == stable || (i > 0 && orbits[i - 1].stable == stable);
                match keep {
                    true => (o.v_mps, o.value),
                    false => (f64::NAN, f64::NAN),
                }
            })
            .collect()
    };
    [
        Series::new(format!("{label} stable"), stretch(true), Style::Line),
        Series::new(format!("{label} unstable"), stretch(false), Style::Dashed),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stretches_join_where_stability_changes() {
        let o = |v: f64, stable| DrawnOrbit {
            v_mps: v,
            value: v,
            stable,
        };
        let [stable, unstable] = branch_series("x", &[o(1.0, true), o(2.0, true), o(3.0, false)]);
        assert_eq!(stable.points[2], (3.0, 3.0));
        assert!(unstable.points[1].0.is_nan() && unstable.points[2] == (3.0, 3.0));
        assert_eq!(stable.style, Style::Line);
        assert_eq!(unstable.style, Style::Dashed);
    }
}
