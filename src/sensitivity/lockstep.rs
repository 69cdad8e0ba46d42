//! Many samples' v_n searches in lockstep, the GPU's way of running an ensemble: the samples
//! of a group are set up side by side on the CPU cores (contact tables, conicity, v_c:
//! [`prepare`]), then each round runs the pending case of every sample still searching as
//! one batch on a [`MemberBackend`] that holds the group's simulations (each sample its own
//! vehicle values and tables), until no search waits for a run. A bisection over the
//! default 96 speeds takes 7 or 8 rounds, so a group of 200 samples is some 8 batches of up
//! to 200 cases instead of 1 400 batches of one. The searches are the same state machines
//! ([`VnSearch`]) a sample alone runs ([`super::evaluate::evaluate`]), so the outputs are
//! those of the per-sample runs on the same backend.

use super::evaluate::{prepare, BaseVehicle, Prepared, SampleOutputs, VnSearch};
use super::spec::{Ensemble, Value};
use crate::ensemble::{MemberBackend, MemberCase, Summary};
use crate::simulate::Simulation;
use rayon::prelude::*;

/// Makes a backend for the simulations from the first of `simulations` on: as many as it
/// can hold (at least one), and how many that is.
pub type MembersFactory<'a> =
    dyn Fn(&[Simulation]) -> anyhow::Result<(usize, Box<dyn MemberBackend>)> + Sync + 'a;

/// Samples set up at once (their simulations, about 3 MB each, held together).
pub const GROUP_SAMPLES: usize = 256;

/// Evaluates the samples `values` (each one value per input) in groups of at most
/// `group_size`,
/// their runs in lockstep batches on the backends `members` makes; `done(k, outputs)` gets
/// each sample (`k` its index in `values`) as soon as its search has ended, and an error
/// from it ends the run.
pub fn evaluate_in_lockstep<E>(
    ensemble: &Ensemble,
    base: &BaseVehicle,
    values: &[&[Value]],
    group_size: usize,
    members: &MembersFactory<'_>,
    done: &mut dyn FnMut(usize, SampleOutputs) -> Result<(), E>,
) -> Result<(), E> {
    let group_size = group_size.max(1);
    for (g, chunk) in values.chunks(group_size).enumerate() {
        let mut group = Group {
            slots: chunk
                .par_iter()
                .map(|v| Some(prepare(ensemble, base, v)))
                .collect(),
            offset: g * group_size,
            done: &mut *done,
        };
        group.report_ended()?;
        group.search_in_lockstep(members)?;
    }
    Ok(())
}

/// A group's samples, each taken out and reported once its search has ended.
struct Group<'d, E> {
    slots: Vec<Option<Prepared>>,
    /// Index of the group's first sample.
    offset: usize,
    done: &'d mut dyn FnMut(usize, SampleOutputs) -> Result<(), E>,
}

impl<E> Group<'_, E> {
    /// Reports every sample whose search waits for no run (or that has none).
    fn report_ended(&mut self) -> Result<(), E> {
        for (k, slot) in self.slots.iter_mut().enumerate() {
            let ended = slot
                .as_ref()
                .is_some_and(|p| p.search.as_ref().and_then(VnSearch::pending).is_none());
            if ended {
                let p = slot.take().expect("an ended sample is in its slot");
                (self.done)(self.offset + k, p.finish())?;
            }
        }
        Ok(())
    }

    /// Runs the searches to their ends, round by round, on as many backends as the
    /// simulations need.
    fn search_in_lockstep(&mut self, members: &MembersFactory<'_>) -> Result<(), E> {
        let (mut searching, mut sims) = (Vec::new(), Vec::new());
        for (i, slot) in self.slots.iter_mut().enumerate() {
            if let Some(sim) = slot.as_mut().and_then(|p| p.simulation.take()) {
                searching.push(i);
                sims.push(sim);
            }
        }
        let mut start = 0;
        while start < sims.len() {
            let (taken, backend) = match members(&sims[start..]) {
                Ok((taken, backend)) => (taken.clamp(1, sims.len() - start), backend),
                Err(e) => {
                    // Its first simulation may be the one that cannot be held: that search
                    // ends, and the rest are tried again.
                    self.fail(searching[start], &e);
                    self.report_ended()?;
                    start += 1;
                    continue;
                }
            };
            let part = &searching[start..start + taken];
            while self.run_round(part, backend.as_ref()) {
                self.report_ended()?;
            }
            start += taken;
        }
        self.report_ended()
    }

    /// Ends sample `i`'s search with the error `e`.
    fn fail(&mut self, i: usize, e: &anyhow::Error) {
        if let Some(p) = self.slots[i].as_mut() {
            p.fail_search(format!("{e:#}"));
        }
    }

    /// One round: the pending case of every search among `part` (sample `part[m]` is
    /// member `m`) in one batch; false when none was pending.
    fn run_round(&mut self, part: &[usize], backend: &dyn MemberBackend) -> bool {
        let (mut owners, mut cases) = (Vec::new(), Vec::new());
        for (member, &i) in part.iter().enumerate() {
            let pending = self.slots[i]
                .as_ref()
                .and_then(|p| p.search.as_ref()?.pending());
            if let Some(case) = pending {
                owners.push(i);
                cases.push(MemberCase {
                    member,
                    case: case.clone(),
                });
            }
        }
        if cases.is_empty() {
            return false;
        }
        let mut got: Vec<Option<Summary>> = vec![None; cases.len()];
        let ran = backend.run_members(&cases, &mut |k, summary| {
            if let Some(slot) = got.get_mut(k) {
                *slot = Some(summary);
            }
            Ok(())
        });
        if let Err(e) = ran {
            for &i in &owners {
                self.fail(i, &e);
            }
            return true;
        }
        for (&i, summary) in owners.iter().zip(got) {
            let Some(summary) = summary else {
                self.fail(i, &anyhow::anyhow!("the backend returned no summary"));
                continue;
            };
            if let Some(search) = self.slots[i].as_mut().and_then(|p| p.search.as_mut()) {
                search.record(summary);
            }
        }
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ensemble::{Backend, CpuBackend, CpuMembers};

    /// A friction and gauge grid of 4 samples on a short search (4 speeds, 600 m runs).
    fn small_ensemble() -> Ensemble {
        let text = r#"
name = "lockstep test"
vehicle = "hsfv1"
wheel = "s1002"
rail = "uic60"
radius_m = inf
[sampling]
method = "grid"
levels = 2
seed = 1
[search]
min_mps = 40.0
max_mps = 70.0
step_mps = 10.0
y0_m = 0.0045
distance_m = 600.0
[[input]]
name = "friction"
key = "contact.friction_coefficient"
values = [0.2, 0.4]
[[input]]
name = "gauge"
key = "track_geometry.gauge_m"
values = [1.433, 1.437]
"#;
        Ensemble::from_toml_str(text, "lockstep.toml").unwrap()
    }

    /// The small ensemble, HSFV1 as its base (no table cache) and its samples.
    fn fixture() -> (Ensemble, BaseVehicle, Vec<super::super::run::Sample>) {
        let ensemble = small_ensemble();
        let (text, file) = crate::vehicle::Vehicle::source("hsfv1").unwrap();
        let base = BaseVehicle {
            text,
            file,
            table_cache: None,
        };
        let (samples, _) = super::super::run::samples(&ensemble).unwrap();
        (ensemble, base, samples)
    }

    /// The lockstep rounds on the CPU's member backend, in groups of 3 (so two groups, the
    /// second of one sample) and with a factory that takes at most 2 members per backend,
    /// give every sample exactly the outputs of its own per-sample search.
    #[test]
    fn lockstep_rounds_give_the_per_sample_outputs() {
        let (ensemble, base, samples) = fixture();
        assert_eq!(samples.len(), 4);
        let values: Vec<&[Value]> = samples.iter().map(|s| s.values.as_slice()).collect();
        let alone: Vec<SampleOutputs> = values
            .iter()
            .map(|v| {
                super::super::evaluate::evaluate(&ensemble, &base, v, &|sim| {
                    Ok(Box::new(CpuBackend::new(sim, 1)) as Box<dyn Backend>)
                })
            })
            .collect();
        let factory = |sims: &[Simulation]| -> anyhow::Result<(usize, Box<dyn MemberBackend>)> {
            let taken = sims.len().min(2);
            let members = CpuMembers {
                members: sims[..taken].to_vec(),
                threads: 2,
            };
            Ok((taken, Box::new(members)))
        };
        let mut together: Vec<Option<SampleOutputs>> = vec![None; values.len()];
        evaluate_in_lockstep::<()>(&ensemble, &base, &values, 3, &factory, &mut |k, out| {
            assert!(together[k].replace(out).is_none(), "sample {k} twice");
            Ok(())
        })
        .unwrap();
        for (k, (a, b)) in alone.iter().zip(&together).enumerate() {
            assert_eq!(Some(a), b.as_ref(), "sample {k}");
            assert!(a.ok && a.runs >= 1, "sample {k}: {a:?}");
        }
        let bisected = alone.iter().filter(|o| o.v_n_mps.is_some() && o.runs >= 3);
        assert!(
            bisected.count() > 0,
            "some sample bisects to v_n: {alone:?}"
        );
    }

    /// A factory error, or a backend that fails the round, ends the searches it concerns
    /// with a note naming the error; the samples keep their conicity and v_c. A factory
    /// error ends the first search it was asked to hold, and the others are tried again.
    #[test]
    fn a_failing_backend_notes_every_search_it_ends() {
        let (ensemble, base, samples) = fixture();
        let values: Vec<&[Value]> = samples.iter().map(|s| s.values.as_slice()).collect();
        struct Failing;
        impl MemberBackend for Failing {
            fn name(&self) -> String {
                "failing".into()
            }
            fn run_members(
                &self,
                _: &[MemberCase],
                _: &mut crate::ensemble::OnDone<'_>,
            ) -> anyhow::Result<()> {
                anyhow::bail!("device lost (test)")
            }
        }
        let failing = |sims: &[Simulation]| -> anyhow::Result<(usize, Box<dyn MemberBackend>)> {
            Ok((sims.len(), Box::new(Failing)))
        };
        let refusing = |_: &[Simulation]| -> anyhow::Result<(usize, Box<dyn MemberBackend>)> {
            anyhow::bail!("no adapter (test)")
        };
        for (factory, message) in [
            (&failing as &MembersFactory<'_>, "device lost (test)"),
            (&refusing, "no adapter (test)"),
        ] {
            let mut outs = Vec::new();
            evaluate_in_lockstep::<()>(&ensemble, &base, &values[..2], 8, factory, &mut |_, o| {
                outs.push(o);
                Ok(())
            })
            .unwrap();
            for o in &outs {
                let note = o.note.as_deref().unwrap_or("");
                assert!(note.contains(&format!("v_n: {message}")), "{note}");
                assert!(o.v_n_mps.is_none() && o.runs == 0, "{o:?}");
                assert!(o.v_c_mps.is_some() || o.v_c_above_range, "{o:?}");
                assert!(o.conicity[2].is_some());
            }
        }
        // A factory that cannot hold the first of several simulations fails that search only.
        let picky = |sims: &[Simulation]| -> anyhow::Result<(usize, Box<dyn MemberBackend>)> {
            if sims.len() > 1 {
                anyhow::bail!("too big (test)")
            }
            let members = CpuMembers {
                members: sims.to_vec(),
                threads: 1,
            };
            Ok((1, Box::new(members)))
        };
        let mut outs = [None, None];
        evaluate_in_lockstep::<()>(&ensemble, &base, &values[..2], 8, &picky, &mut |k, o| {
            outs[k] = Some(o);
            Ok(())
        })
        .unwrap();
        let (first, second) = (outs[0].as_ref().unwrap(), outs[1].as_ref().unwrap());
        assert!(first
            .note
            .as_deref()
            .unwrap_or("")
            .contains("v_n: too big (test)"));
        assert!(first.runs == 0 && second.runs >= 1, "{first:?}\n{second:?}");
        assert!(!second.note.as_deref().unwrap_or("").contains("too big"));
    }
}
