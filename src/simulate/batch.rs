//! The batch engine's side of a run: an [`crate::ensemble::Case`] set up (track, stationary
//! solution, initial state) and run to its [`crate::ensemble::Summary`].

use super::*;

/// The batch engine's view of a run: a [`crate::ensemble::Case`] in, its summary out.
impl crate::ensemble::Simulator for Simulation {
    fn simulate(&self, case: &crate::ensemble::Case) -> crate::ensemble::Summary {
        use crate::ensemble::Summary;
        let run = |p: Prepared| -> Result<Summary, RunError> {
            let result = self.run_from(&p.run_case, &p.track, &p.stationary, p.x0, None)?;
            let summary = Summary::classified(
                &result.classification,
                Some(p.track.cant_m),
                Some(result.final_state),
            );
            Ok(Summary {
                note: p.note,
                ..summary
            })
        };
        match self.prepare(case, self.batch_precision).and_then(run) {
            Ok(summary) => summary,
            Err(err) => Summary::failed(err.to_string()),
        }
    }

    fn simulation(&self) -> Option<&Simulation> {
        Some(self)
    }

    fn set_precision(&mut self, precision: Precision) {
        self.batch_precision = precision;
    }
}

/// A batch case made ready to integrate: the run, its track quantities, the stationary
/// state and the initial state. Where the stationary iteration fails (no quasi-static
/// curving position, e.g. a large cant deficiency in a tight curve, or a non-smooth
/// contact the iteration cannot settle on), the run starts from the centred static
/// position instead and the dynamics decide; `note` says so.
#[derive(Debug, Clone)]
pub struct Prepared {
    pub run_case: RunCase,
    pub track: TrackCase,
    pub stationary: Vec<f64>,
    pub x0: Vec<f64>,
    pub note: Option<String>,
}

impl Simulation {
    /// Sets a batch case up (track, stationary solution, initial state: the case's own
    /// `initial_state` or the disturbed stationary state), to be integrated in `precision`,
    /// with early stop (batch analyses need the class and metrics, not the full series).
    pub fn prepare(
        &self,
        case: &crate::ensemble::Case,
        precision: Precision,
    ) -> Result<Prepared, RunError> {
        let track = if case.is_straight() {
            Track::straight()
        } else {
            Track::new(case.radius_m, case.turn, case.cant)?
        };
        let run_case = RunCase {
            track,
            speed_mps: case.v_mps,
            y0_m: case.y0_m,
            yaw0_rad: case.yaw0_rad,
            distance_m: case.distance_m,
            dt_s: case.dt_s,
            precision,
            early_stop: true,
        };
        let track = self.track_case(&run_case.track, case.v_mps)?;
        let (stationary, note) = start_state(&self.model(&track));
        let x0 = match &case.initial_state {
            Some(x) if x.len() == N_STATE => x.clone(),
            _ => self.disturbed(&stationary, &run_case),
        };
        check_case(&run_case)?;
        Ok(Prepared {
            run_case,
            track,
            stationary,
            x0,
            note,
        })
    }
}
