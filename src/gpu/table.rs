//! Host side of `table.wgsl`: the model contact tables of a batch in one storage buffer
//! (f32, each in the layout of [`ModelTable::data`], one after the other) and their grid
//! descriptions with each table's offset in it ([`GpuTableInfo`], one per table). A case
//! names its table by index ([`GpuCase::table_index`](super::run::GpuCase::table_index)).

use super::context::{GpuContext, GpuError};
use crate::model::ModelTable;
use crate::wgsl::wgsl_struct;

wgsl_struct! {
/// WGSL `TableInfo` (table.wgsl).
#[derive(Debug, PartialEq)]
pub struct GpuTableInfo => TableInfo {
    pub y_min: f32,
    pub y_step: f32,
    pub yaw_min: f32,
    pub yaw_step: f32,
    pub y_count: u32,
    pub yaw_count: u32,
    /// Where the table's entries start in the data buffer [f32].
    pub data_base: u32,
    pub _pad: u32,
}
}
const _: () = assert!(std::mem::size_of::<GpuTableInfo>() == 32);

impl GpuTableInfo {
    /// The grid of `table`, its entries from `data_base` on.
    pub fn of(table: &ModelTable<f32>, data_base: u32) -> GpuTableInfo {
        GpuTableInfo {
            y_min: table.y_min,
            y_step: table.y_step,
            yaw_min: table.yaw_min,
            yaw_step: table.yaw_step,
            y_count: table.y_count as u32,
            yaw_count: table.yaw_count as u32,
            data_base,
            _pad: 0,
        }
    }
}

/// Bytes the tables `tables` take in the data buffer.
pub fn data_bytes(tables: &[&ModelTable<f32>]) -> u64 {
    tables
        .iter()
        .map(|t| (t.data.len() * std::mem::size_of::<f32>()) as u64)
        .sum()
}

/// The tables on the device (bindings 0 and 1).
#[derive(Debug)]
pub struct GpuTable {
    pub data: wgpu::Buffer,
    pub info: wgpu::Buffer,
}

impl GpuTable {
    /// Uploads `tables` (table `k` is the cases' `table_index = k`); an error when they do
    /// not fit one storage binding of the device.
    pub fn upload(ctx: &GpuContext, tables: &[&ModelTable<f32>]) -> Result<GpuTable, GpuError> {
        let limit = ctx.binding_limit();
        let bytes = data_bytes(tables);
        if bytes > limit || tables.is_empty() {
            return Err(GpuError::Run {
                what: "uploading the contact tables".into(),
                reason: format!(
                    "{} tables of {bytes} bytes in all; one storage binding of {} holds {limit}",
                    tables.len(),
                    ctx.adapter.info.name
                ),
            });
        }
        let mut data = Vec::with_capacity(bytes as usize / std::mem::size_of::<f32>());
        let mut infos = Vec::with_capacity(tables.len());
        for table in tables {
            infos.push(GpuTableInfo::of(table, data.len() as u32));
            data.extend_from_slice(&table.data);
        }
        let none = wgpu::BufferUsages::empty();
        Ok(GpuTable {
            data: ctx.storage("railstab tables", &data, none),
            info: ctx.storage("railstab table infos", &infos, none),
        })
    }
}
