//! The model table of a vehicle on a wheel/rail pair: the contact tables solved over the
//! standard grid (ending short of ±15 mm where the contact search fails), turned into the
//! model's table, and optionally kept in a cache folder under a hash of everything they
//! depend on, so that runs with the same geometry build them once.
//!
//! **The cache.** A table's key is the text of its inputs — the placed, sampled pair (both
//! profiles' points, the track layout), the normal-contact model, region rule and creep
//! patch, the material, the static wheel load, the grid — hashed to 128 bits as it is
//! formatted, with [`CACHE_VERSION`] and the crate's version. The file
//! `table-<64-bit digest>.bin` holds the whole key, so a file of another version or other
//! inputs is never taken for the table (it is rebuilt and the file replaced). A cache that
//! cannot be written is a warning. Written to a temporary name and renamed, so a reader never sees a
//! half-written file. A cache made by another build of the same version with changed table
//! code is not detected: delete the folder after changing the code.

use crate::contact::{ContactLaw, ContactModel, Material, WheelContacts};
use crate::digest::TextDigest;
use crate::error::InputError;
use crate::geometry::{ContactPair, ContactTables, ElasticSettings, GeometryError, TableGrid};
use crate::model::{Layout, ModelTable};
use crate::vehicle::Vehicle;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// Lateral step of the contact tables [m].
const TABLE_STEP_M: f64 = 1e-4;

/// Narrowest lateral range of the contact tables a vehicle may have [m]: profiles whose
/// contact search fails nearer the centre are refused.
const MIN_TABLE_Y_M: f64 = 0.006;

/// Bumped whenever the table's content or file layout changes.
pub const CACHE_VERSION: u32 = 2;

const MAGIC: &[u8; 8] = b"RSTABLE\n";

/// The model table of `vehicle` (compiled as `layout`) on `pair`, and why it ends short of
/// the standard range when it does; from and to the cache folder `cache` when given.
pub fn model_table(
    vehicle: &Vehicle,
    layout: &Layout<f64>,
    pair: &ContactPair,
    cache: Option<&Path>,
) -> Result<(ModelTable<f64>, Option<String>), InputError> {
    let c = &vehicle.contact;
    let wheel_load = crate::simulate::static_wheel_load(layout);
    // The conical law does not use the profiles' contact: their rigid tables give only the
    // run's lateral and yaw limits.
    let model = match c.law {
        ContactLaw::Conical => ContactModel::Rigid,
        ContactLaw::Tables => c.contact_model,
    };
    let material = Material::from_shear_modulus(c.shear_modulus_pa, c.poisson_ratio);
    let settings = ElasticSettings {
        region: c.patch_region,
        ..ElasticSettings::new(material, wheel_load)
    };
    // The key: a readable head and a 128-bit hash of the full text of the inputs (the pair's
    // sampled curves make that text megabytes long, so it is hashed as it is formatted).
    let mut hash = TextDigest::new();
    write!(
        hash,
        "{model:?}\n{settings:?}\n{:?} {:?}\n{:?}\n{:?} {:?}\n{pair:?}",
        c.creep_patch,
        c.wheel_contacts,
        TableGrid::standard(),
        c.shear_modulus_pa,
        c.poisson_ratio,
    )
    .expect("hashing never fails");
    let key = format!(
        "railstab {} table cache {CACHE_VERSION}: {} on {}, {model:?}, wheel load {} N, inputs {}",
        env!("CARGO_PKG_VERSION"),
        pair.wheel_name,
        pair.rail_name,
        wheel_load,
        hash.hex()
    );
    let file = cache.map(|dir| dir.join(format!("table-{:016x}.bin", hash.short())));
    if let Some(hit) = file.as_deref().and_then(|f| read(f, &key)) {
        return Ok(hit);
    }
    let build = |grid: &TableGrid| match model {
        ContactModel::Rigid => ContactTables::build(pair, grid),
        ContactModel::Elastic => ContactTables::build_elastic(pair, grid, &settings),
    };
    // Where the profiles stop overlapping inside the standard ±15 mm (a wide gauge with
    // narrow flange backs: the flange has climbed the rail by then), the tables end one step
    // short of it; runs that reach the end stop as unbounded.
    let mut grid = TableGrid::standard();
    let mut note = None;
    let tables = loop {
        match build(&grid) {
            Err(
                GeometryError::NoOverlap { y_rel, .. } | GeometryError::NoConvergence { y_rel, .. },
            ) if y_rel.abs() - TABLE_STEP_M >= MIN_TABLE_Y_M => {
                let y_max = ((y_rel.abs() / TABLE_STEP_M).round() - 1.0) * TABLE_STEP_M;
                let yaw_max = grid.yaws[grid.yaws.len() - 1];
                grid = TableGrid::symmetric(y_max, TABLE_STEP_M, yaw_max, grid.yaws.len());
                note = Some(format!(
                    "contact tables end at y_rel = ±{:.1} mm: beyond, the contact search fails (the flange has climbed the rail)",
                    y_max * 1e3
                ));
            }
            other => break other,
        }
    }
    .map_err(|e| InputError::parameter("contact tables", &pair.wheel_name, e.to_string()))?;
    let mut table = ModelTable::build(
        &tables,
        c.shear_modulus_pa,
        c.poisson_ratio,
        wheel_load,
        c.creep_patch,
    )?;
    if c.wheel_contacts == WheelContacts::One {
        table.one_contact_per_wheel();
    }
    if let Some(file) = &file {
        // A cache that cannot be written costs only the next run's time.
        if let Err(e) = write(file, &key, &table, note.as_deref()) {
            eprintln!("warning: contact-table cache not written: {e}");
        }
    }
    Ok((table, note))
}

/// Appends a length-prefixed byte string.
fn put(out: &mut Vec<u8>, bytes: &[u8]) {
    out.extend((bytes.len() as u64).to_le_bytes());
    out.extend(bytes);
}

fn write(
    file: &Path,
    key: &str,
    table: &ModelTable<f64>,
    note: Option<&str>,
) -> Result<(), InputError> {
    let dir = file.parent().unwrap_or(Path::new("."));
    std::fs::create_dir_all(dir).map_err(|e| InputError::io(dir, e))?;
    let mut out = MAGIC.to_vec();
    put(&mut out, key.as_bytes());
    put(&mut out, note.unwrap_or("").as_bytes());
    for x in [table.y_min, table.y_step, table.yaw_min, table.yaw_step] {
        out.extend(x.to_le_bytes());
    }
    for n in [table.y_count, table.yaw_count, table.data.len()] {
        out.extend((n as u64).to_le_bytes());
    }
    for x in &table.data {
        out.extend(x.to_le_bytes());
    }
    // A unique temporary name per writer: parallel samples, or shards on other hosts
    // sharing the folder, may write the same table.
    static WRITES: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);
    let nanos = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_nanos());
    let tmp: PathBuf = file.with_extension(format!(
        "tmp-{}-{nanos}-{}",
        std::process::id(),
        WRITES.fetch_add(1, std::sync::atomic::Ordering::Relaxed)
    ));
    std::fs::write(&tmp, &out).map_err(|e| InputError::io(&tmp, e))?;
    std::fs::rename(&tmp, file).map_err(|e| InputError::io(file, e))
}

/// Reads a file written by [`write`] from the front.
struct Cursor<'a>(&'a [u8]);

impl<'a> Cursor<'a> {
    fn take(&mut self, n: usize) -> Option<&'a [u8]> {
        let (head, rest) = (self.0.get(..n)?, self.0.get(n..)?);
        self.0 = rest;
        Some(head)
    }
    fn word(&mut self) -> Option<u64> {
        Some(u64::from_le_bytes(self.take(8)?.try_into().ok()?))
    }
    fn float(&mut self) -> Option<f64> {
        Some(f64::from_le_bytes(self.take(8)?.try_into().ok()?))
    }
    fn text(&mut self) -> Option<&'a [u8]> {
        let n = self.word()? as usize;
        self.take(n)
    }
}

/// The table in `file` if it is there, whole, and made from `key`.
fn read(file: &Path, key: &str) -> Option<(ModelTable<f64>, Option<String>)> {
    let bytes = std::fs::read(file).ok()?;
    let mut c = Cursor(bytes.strip_prefix(MAGIC.as_slice())?);
    if c.text()? != key.as_bytes() {
        return None;
    }
    let note = String::from_utf8(c.text()?.to_vec()).ok()?;
    let (y_min, y_step, yaw_min, yaw_step) = (c.float()?, c.float()?, c.float()?, c.float()?);
    let (y_count, yaw_count, len) = (c.word()? as usize, c.word()? as usize, c.word()? as usize);
    let data: Option<Vec<f64>> = (0..len).map(|_| c.float()).collect();
    if !c.0.is_empty() {
        return None;
    }
    Some((
        ModelTable {
            y_min,
            y_step,
            y_count,
            yaw_min,
            yaw_step,
            yaw_count,
            data: data?,
        },
        Some(note).filter(|n| !n.is_empty()),
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_cached_table_is_the_built_one_and_another_key_misses() {
        let vehicle = Vehicle::hsfv1();
        let layout = Layout::of(&vehicle).unwrap();
        let pair = crate::simulate::Simulation::pair_of(
            &vehicle,
            "s1002",
            "uic60",
            crate::geometry::RollModel::Rigid,
        )
        .unwrap();
        let dir = tempfile::tempdir().unwrap();
        let (built, note) = model_table(&vehicle, &layout, &pair, Some(dir.path())).unwrap();
        assert!(note.is_none());
        let files: Vec<_> = std::fs::read_dir(dir.path()).unwrap().flatten().collect();
        assert_eq!(files.len(), 1);
        let file = files[0].path();
        // A second build reads the file: same table, bitwise.
        let (cached, _) = model_table(&vehicle, &layout, &pair, Some(dir.path())).unwrap();
        assert_eq!(cached, built);
        // A damaged file or another key is not taken for the table.
        let bytes = std::fs::read(&file).unwrap();
        std::fs::write(&file, &bytes[..bytes.len() / 2]).unwrap();
        let (rebuilt, _) = model_table(&vehicle, &layout, &pair, Some(dir.path())).unwrap();
        assert_eq!(rebuilt, built);
        let mut other = vehicle.clone();
        other.contact.poisson_ratio = 0.28;
        let (changed, _) = model_table(&other, &layout, &pair, Some(dir.path())).unwrap();
        assert_ne!(changed, built);
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 2);
    }
}
