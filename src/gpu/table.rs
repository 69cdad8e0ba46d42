//! Host side of `table.wgsl`: the model contact table in a storage buffer (f32, the
//! layout of [`ModelTable::data`]) and its grid description in a uniform ([`GpuTableInfo`]).

use super::context::GpuContext;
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
    pub _pad0: u32,
    pub _pad1: u32,
}
}
const _: () = assert!(std::mem::size_of::<GpuTableInfo>() == 32);

impl GpuTableInfo {
    pub fn of(table: &ModelTable<f32>) -> GpuTableInfo {
        GpuTableInfo {
            y_min: table.y_min,
            y_step: table.y_step,
            yaw_min: table.yaw_min,
            yaw_step: table.yaw_step,
            y_count: table.y_count as u32,
            yaw_count: table.yaw_count as u32,
            _pad0: 0,
            _pad1: 0,
        }
    }
}

/// The table on the device (bindings 0 and 1).
#[derive(Debug)]
pub struct GpuTable {
    pub data: wgpu::Buffer,
    pub info: wgpu::Buffer,
}

impl GpuTable {
    pub fn upload(ctx: &GpuContext, table: &ModelTable<f32>) -> GpuTable {
        GpuTable {
            data: ctx.storage("railstab table", &table.data, wgpu::BufferUsages::empty()),
            info: ctx.uniform("railstab table info", &GpuTableInfo::of(table)),
        }
    }
}
