//! `railstab gpu-info`: the GPU adapters wgpu finds, their limits that matter to the batch
//! (storage binding and buffer sizes, workgroup grid), and which adapter `--backend auto`
//! and `--backend gpu` would use.

use crate::gpu::{list_adapters, AdapterSelector, AdapterSummary};
use clap::Args;

#[derive(Debug, Clone, Args)]
pub struct GpuInfoArgs {
    /// Show which adapter `--adapter NAME|INDEX` would pick.
    #[arg(long, value_name = "NAME|INDEX", allow_hyphen_values = true)]
    pub adapter: Option<String>,
}

fn describe(a: &AdapterSummary) -> String {
    let l = &a.limits;
    format!(
        "[{}] {}\n    max storage binding {} MiB, max buffer {} MiB, {} storage buffers per stage, \
         {} workgroups per dimension, {} invocations per workgroup",
        a.index,
        a.describe(),
        l.max_storage_buffer_binding_size >> 20,
        l.max_buffer_size >> 20,
        l.max_storage_buffers_per_shader_stage,
        l.max_compute_workgroups_per_dimension,
        l.max_compute_invocations_per_workgroup,
    )
}

pub fn run(args: &GpuInfoArgs) -> anyhow::Result<()> {
    let adapters = list_adapters();
    if adapters.is_empty() {
        println!("no GPU adapter found: --backend auto runs on the CPU, --backend gpu fails");
        return Ok(());
    }
    for a in &adapters {
        println!("{}", describe(a));
    }
    let selector: AdapterSelector = match &args.adapter {
        Some(text) => text.parse().unwrap_or_default(),
        None => AdapterSelector::Best,
    };
    match crate::gpu::context::select(&adapters, &selector) {
        Ok(i) => {
            let chosen = &adapters[i];
            println!("--backend gpu uses [{i}] {}", chosen.info.name);
            if chosen.info.device_type == wgpu::DeviceType::Cpu {
                println!("--backend auto runs on the CPU (only a software adapter)");
            } else {
                println!("--backend auto uses [{i}] {}", chosen.info.name);
            }
        }
        Err(err) => println!("--adapter {selector}: {err}"),
    }
    Ok(())
}
