//! Ensembles and global sensitivity: many vehicles at once, each a sample of uncertain or
//! toleranced inputs (any value of the vehicle file, the radius and cant, the profiles),
//! turning one critical speed into a band with the inputs ranked by their Sobol indices.
//!
//! * [`spec`]: the ensemble file (inputs, distributions, sampling, the speed search);
//! * [`sampling`], [`distribution`], [`rng`]: unit designs (scrambled Sobol, Latin
//!   hypercube, grid) and the distributions that map them to values;
//! * [`indices`]: Saltelli's design and the first-order and total index estimators with
//!   bootstrap intervals;
//! * [`evaluate`]: one sample's v_c, v_n, v_s and equivalent conicities;
//! * [`lockstep`]: many samples' searches in rounds, each round one batch of a backend that
//!   holds every sample's simulation (the GPU's way);
//! * [`run`]: the samples on all cores (or in lockstep) into `samples.csv`, resumable and
//!   shardable;
//! * [`summary`]: bands, indices, `summary.json` and the printed ranking.

pub mod distribution;
pub mod evaluate;
pub mod indices;
pub mod lockstep;
pub mod rng;
pub mod run;
pub mod sampling;
pub mod spec;
pub mod summary;
