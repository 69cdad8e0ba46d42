//! Contact parameter tables: the contact solution on a grid of lateral shifts `y_rel` and
//! yaw angles, built once per profile pair and interpolated linearly in `y_rel` and yaw by the
//! model.

use super::elastic::{elastic_wheelset, ElasticSettings, ElasticWheel};
use super::grid::{TableEntry, TableGrid};
use super::layout::ContactPair;
use super::mirror::Mirror;
use super::search::{ContactSolution, GeometryError, WheelContact};
use rayon::prelude::*;

/// Contact tables of one wheel/rail pair.
#[derive(Debug, Clone)]
pub struct ContactTables {
    pub grid: TableGrid,
    pub wheel_name: String,
    pub rail_name: String,
    /// Entries, yaw-major: `entries[k * y_count + i]` is yaw `k`, shift `i`.
    pub entries: Vec<TableEntry>,
}

impl ContactTables {
    /// Solves the contact at every grid point (yaw rows in parallel, each row marching out
    /// from the centre so that every roll iteration starts from its neighbour's solution;
    /// for a mirror-symmetric pair and grid only the half y_rel >= 0, the rest mirrored, see
    /// [`super::mirror`]).
    pub fn build(pair: &ContactPair, grid: &TableGrid) -> Result<ContactTables, GeometryError> {
        let mirror = Mirror::of(pair, grid);
        let mut tables = ContactTables::solve_rows(pair, grid, mirror)?;
        if let Some(m) = mirror {
            m.fill(&mut tables.entries);
        }
        Ok(tables)
    }

    /// The rigid tables plus, at every entry, the elastic contact of both wheels under
    /// `settings.wheel_load` (Kik–Piotrowski, see [`super::elastic`]; mirrored like the
    /// rigid entries).
    pub fn build_elastic(
        pair: &ContactPair,
        grid: &TableGrid,
        settings: &ElasticSettings,
    ) -> Result<ContactTables, GeometryError> {
        let mirror = Mirror::of(pair, grid);
        let mut tables = ContactTables::solve_rows(pair, grid, mirror)?;
        let y_count = grid.y_count;
        let elastic: Result<Vec<Option<[ElasticWheel; 2]>>, GeometryError> = tables
            .entries
            .par_iter()
            .enumerate()
            .map(|(n, e)| {
                if mirror.is_some_and(|m| m.is_mirrored(n)) {
                    return Ok(None);
                }
                let (k, i) = (n / y_count, n % y_count);
                elastic_wheelset(pair, &e.contact, grid.y(i), grid.yaws[k], settings).map(Some)
            })
            .collect();
        for (entry, wheels) in tables.entries.iter_mut().zip(elastic?) {
            entry.elastic = wheels;
        }
        if let Some(m) = mirror {
            m.fill(&mut tables.entries);
        }
        Ok(tables)
    }

    /// The rigid entries, those `mirror` fills left at their default.
    fn solve_rows(
        pair: &ContactPair,
        grid: &TableGrid,
        mirror: Option<Mirror>,
    ) -> Result<ContactTables, GeometryError> {
        let centre = pair.solve(0.0, 0.0, 0.0)?;
        let rows: Result<Vec<Vec<TableEntry>>, GeometryError> = grid
            .yaws
            .par_iter()
            .map(|&yaw| build_row(pair, grid, yaw, centre.axle_height, mirror.is_some()))
            .collect();
        Ok(ContactTables {
            grid: grid.clone(),
            wheel_name: pair.wheel_name.clone(),
            rail_name: pair.rail_name.clone(),
            entries: rows?.into_iter().flatten().collect(),
        })
    }

    /// True when the entries carry the elastic contact.
    pub fn is_elastic(&self) -> bool {
        self.entries.first().is_some_and(|e| e.elastic.is_some())
    }

    /// Entry at yaw index `k`, shift index `i`.
    pub fn at(&self, k: usize, i: usize) -> &TableEntry {
        &self.entries[k * self.grid.y_count + i]
    }

    /// The zero-yaw row (or the row nearest zero yaw).
    pub fn zero_yaw_row(&self) -> usize {
        (0..self.grid.yaws.len())
            .min_by(|&a, &b| self.grid.yaws[a].abs().total_cmp(&self.grid.yaws[b].abs()))
            .unwrap_or(0)
    }

    /// Lateral shifts and Δr along the zero-yaw row [m].
    pub fn delta_r_curve(&self) -> (Vec<f64>, Vec<f64>) {
        let k = self.zero_yaw_row();
        let y = (0..self.grid.y_count).map(|i| self.grid.y(i)).collect();
        let dr = (0..self.grid.y_count)
            .map(|i| self.at(k, i).contact.delta_r())
            .collect();
        (y, dr)
    }

    /// Lateral shifts and the elastic Δr along the zero-yaw row [m]; `None` for rigid
    /// tables.
    pub fn elastic_delta_r_curve(&self) -> Option<(Vec<f64>, Vec<f64>)> {
        let k = self.zero_yaw_row();
        let dr = (0..self.grid.y_count)
            .map(|i| self.at(k, i).elastic_delta_r())
            .collect::<Option<Vec<f64>>>()?;
        Some(((0..self.grid.y_count).map(|i| self.grid.y(i)).collect(), dr))
    }

    /// Linear interpolation in `y_rel` and yaw (clamped to the grid).
    pub fn interpolate(&self, y_rel: f64, yaw: f64) -> TableEntry {
        let g = &self.grid;
        let u = ((y_rel - g.y_min) / g.y_step).clamp(0.0, (g.y_count - 1) as f64);
        let i = (u as usize).min(g.y_count - 2);
        let fy = u - i as f64;
        let (k, fk) = yaw_cell(&g.yaws, yaw);
        let row = |k: usize| lerp_entry(self.at(k, i), self.at(k, i + 1), fy);
        if g.yaws.len() == 1 {
            return row(0);
        }
        lerp_entry(&row(k), &row(k + 1), fk)
    }
}

/// One yaw row, marching out from the centre (only towards y_rel > 0 when `half`).
fn build_row(
    pair: &ContactPair,
    grid: &TableGrid,
    yaw: f64,
    centre_height: f64,
    half: bool,
) -> Result<Vec<TableEntry>, GeometryError> {
    let mut row = vec![TableEntry::default(); grid.y_count];
    let centre = ((0.0 - grid.y_min) / grid.y_step)
        .round()
        .clamp(0.0, (grid.y_count - 1) as f64) as usize;
    for order in [
        (centre..grid.y_count).collect::<Vec<_>>(),
        if half {
            Vec::new()
        } else {
            (0..centre).rev().collect()
        },
    ] {
        let mut roll = if order.first() == Some(&centre) {
            0.0
        } else {
            row[centre].contact.roll
        };
        for i in order {
            let contact = pair.solve(grid.y(i), yaw, roll)?;
            roll = contact.roll;
            row[i] = TableEntry {
                contact,
                z_shift: contact.axle_height - centre_height,
                elastic: None,
            };
        }
    }
    Ok(row)
}

/// Cell index and fraction of `yaw` among the grid's yaw angles (clamped).
fn yaw_cell(yaws: &[f64], yaw: f64) -> (usize, f64) {
    if yaws.len() < 2 {
        return (0, 0.0);
    }
    let k = yaws.partition_point(|&v| v <= yaw).clamp(1, yaws.len() - 1) - 1;
    let f = ((yaw - yaws[k]) / (yaws[k + 1] - yaws[k])).clamp(0.0, 1.0);
    (k, f)
}

fn lerp(a: f64, b: f64, f: f64) -> f64 {
    a + (b - a) * f
}

fn lerp_wheel(a: &WheelContact, b: &WheelContact, f: f64) -> WheelContact {
    WheelContact {
        rolling_radius: lerp(a.rolling_radius, b.rolling_radius, f),
        contact_angle: lerp(a.contact_angle, b.contact_angle, f),
        y_wheel: lerp(a.y_wheel, b.y_wheel, f),
        y_rail: lerp(a.y_rail, b.y_rail, f),
        x_lead: lerp(a.x_lead, b.x_lead, f),
        lateral_arm: lerp(a.lateral_arm, b.lateral_arm, f),
        curv_x: lerp(a.curv_x, b.curv_x, f),
        curv_y: lerp(a.curv_y, b.curv_y, f),
    }
}

fn lerp_entry(a: &TableEntry, b: &TableEntry, f: f64) -> TableEntry {
    TableEntry {
        contact: ContactSolution {
            left: lerp_wheel(&a.contact.left, &b.contact.left, f),
            right: lerp_wheel(&a.contact.right, &b.contact.right, f),
            // Second candidates appear and vanish between grid points: take the nearer one's.
            second: if f < 0.5 {
                a.contact.second
            } else {
                b.contact.second
            },
            roll: lerp(a.contact.roll, b.contact.roll, f),
            axle_height: lerp(a.contact.axle_height, b.contact.axle_height, f),
        },
        z_shift: lerp(a.z_shift, b.z_shift, f),
        // Patch sets differ between grid points: the nearer one's (a diagnostic only).
        elastic: if f < 0.5 { a.elastic } else { b.elastic },
    }
}
