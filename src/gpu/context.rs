//! [`GpuContext`]: the wgpu instance, the chosen adapter, its device and queue, built once
//! and shared by every pipeline; adapter listing and selection (`--adapter NAME|INDEX`), and
//! the helpers every wrapper uses (storage buffers, read-back through a staging buffer,
//! device-error capture).

use bytemuck::Pod;
use std::fmt;
use std::str::FromStr;

/// Why the GPU path cannot run.
#[derive(Debug, thiserror::Error)]
pub enum GpuError {
    #[error("no GPU adapter found (wgpu found no Vulkan, Metal or DX12 device)")]
    NoAdapter,
    #[error("no GPU adapter matches `{0}`; `railstab gpu-info` lists them")]
    NoMatch(String),
    #[error("cannot open GPU device `{adapter}`: {reason}")]
    Device { adapter: String, reason: String },
    #[error("GPU error in {what}: {reason}")]
    Run { what: String, reason: String },
}

/// Which adapter to use: the best one (discrete before integrated before software), its
/// index in `railstab gpu-info`, or the first whose name contains a text (case-insensitive).
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub enum AdapterSelector {
    #[default]
    Best,
    Index(usize),
    Name(String),
}

impl FromStr for AdapterSelector {
    type Err = std::convert::Infallible;
    fn from_str(text: &str) -> Result<Self, Self::Err> {
        let text = text.trim();
        Ok(match text.parse::<usize>() {
            Ok(i) => AdapterSelector::Index(i),
            Err(_) if text.is_empty() => AdapterSelector::Best,
            Err(_) => AdapterSelector::Name(text.to_string()),
        })
    }
}

impl fmt::Display for AdapterSelector {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            AdapterSelector::Best => f.write_str("best"),
            AdapterSelector::Index(i) => write!(f, "{i}"),
            AdapterSelector::Name(n) => f.write_str(n),
        }
    }
}

/// One adapter as `railstab gpu-info` lists it.
#[derive(Debug, Clone)]
pub struct AdapterSummary {
    pub index: usize,
    pub info: wgpu::AdapterInfo,
    pub limits: wgpu::Limits,
}

impl AdapterSummary {
    /// `NAME (TYPE, BACKEND, driver DRIVER INFO)`.
    pub fn describe(&self) -> String {
        let i = &self.info;
        format!(
            "{} ({:?}, {:?}, driver {} {})",
            i.name, i.device_type, i.backend, i.driver, i.driver_info
        )
    }
}

fn instance() -> wgpu::Instance {
    let mut desc = wgpu::InstanceDescriptor::new_without_display_handle();
    desc.backends = wgpu::Backends::PRIMARY;
    wgpu::Instance::new(desc.with_env())
}

/// Preference of a device type for [`AdapterSelector::Best`] (lower is better).
fn rank(kind: wgpu::DeviceType) -> u8 {
    match kind {
        wgpu::DeviceType::DiscreteGpu => 0,
        wgpu::DeviceType::IntegratedGpu => 1,
        wgpu::DeviceType::VirtualGpu => 2,
        wgpu::DeviceType::Cpu => 3,
        wgpu::DeviceType::Other => 4,
    }
}

fn enumerate(instance: &wgpu::Instance) -> Vec<wgpu::Adapter> {
    pollster::block_on(instance.enumerate_adapters(wgpu::Backends::PRIMARY))
}

/// Summaries of `adapters`, indexed in their order.
fn summarize(adapters: &[wgpu::Adapter]) -> Vec<AdapterSummary> {
    adapters
        .iter()
        .enumerate()
        .map(|(index, a)| AdapterSummary {
            index,
            info: a.get_info(),
            limits: a.limits(),
        })
        .collect()
}

/// Every adapter wgpu finds, in the order `--adapter INDEX` counts them.
pub fn list_adapters() -> Vec<AdapterSummary> {
    summarize(&enumerate(&instance()))
}

/// The index of the adapter `selector` picks among `adapters`.
pub fn select(adapters: &[AdapterSummary], selector: &AdapterSelector) -> Result<usize, GpuError> {
    if adapters.is_empty() {
        return Err(GpuError::NoAdapter);
    }
    let found = match selector {
        AdapterSelector::Best => adapters
            .iter()
            .min_by_key(|a| (rank(a.info.device_type), a.index))
            .map(|a| a.index),
        AdapterSelector::Index(i) => adapters.iter().find(|a| a.index == *i).map(|a| a.index),
        AdapterSelector::Name(name) => {
            let name = name.to_lowercase();
            adapters
                .iter()
                .find(|a| a.info.name.to_lowercase().contains(&name))
                .map(|a| a.index)
        }
    };
    found.ok_or_else(|| GpuError::NoMatch(selector.to_string()))
}

/// Invocations per workgroup (`@workgroup_size` of every entry point, the WGSL override
/// `WORKGROUP_SIZE`) on a hardware adapter.
pub const WORKGROUP_SIZE: u32 = 64;

/// Invocations per workgroup on a software adapter (llvmpipe): one workgroup runs on one
/// CPU thread in 8-lane vectors, so 8 lets a batch of fewer than 64 cases use every core.
pub const SOFTWARE_WORKGROUP_SIZE: u32 = 8;

/// The device everything runs on (a clone shares the device and its queue).
#[derive(Clone)]
pub struct GpuContext {
    pub adapter: AdapterSummary,
    pub device: wgpu::Device,
    pub queue: wgpu::Queue,
    /// The limits the device was opened with (those of the adapter).
    pub limits: wgpu::Limits,
}

impl fmt::Debug for GpuContext {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("GpuContext")
            .field("adapter", &self.adapter.describe())
            .finish()
    }
}

impl GpuContext {
    /// Opens the adapter `selector` picks, with that adapter's own limits (the largest
    /// storage buffers it allows).
    pub fn new(selector: &AdapterSelector) -> Result<GpuContext, GpuError> {
        let instance = instance();
        let adapters = enumerate(&instance);
        let summaries = summarize(&adapters);
        let index = select(&summaries, selector)?;
        let adapter = &adapters[index];
        let summary = summaries[index].clone();
        let limits = summary.limits.clone();
        let desc = wgpu::DeviceDescriptor {
            label: Some("railstab"),
            required_features: wgpu::Features::empty(),
            required_limits: limits.clone(),
            ..Default::default()
        };
        let (device, queue) =
            pollster::block_on(adapter.request_device(&desc)).map_err(|e| GpuError::Device {
                adapter: summary.info.name.clone(),
                reason: e.to_string(),
            })?;
        Ok(GpuContext {
            adapter: summary,
            device,
            queue,
            limits,
        })
    }

    /// Bytes one storage binding may hold on this device (the binding and the buffer
    /// limits).
    pub fn binding_limit(&self) -> u64 {
        self.limits
            .max_storage_buffer_binding_size
            .min(self.limits.max_buffer_size)
    }

    /// Invocations per workgroup of the kernels on this device: [`WORKGROUP_SIZE`], or
    /// [`SOFTWARE_WORKGROUP_SIZE`] on a software adapter.
    pub fn workgroup_size(&self) -> u32 {
        if self.adapter.info.device_type == wgpu::DeviceType::Cpu {
            SOFTWARE_WORKGROUP_SIZE
        } else {
            WORKGROUP_SIZE
        }
    }

    /// `gpu (NAME, BACKEND)` for messages.
    pub fn name(&self) -> String {
        format!(
            "gpu ({}, {:?})",
            self.adapter.info.name, self.adapter.info.backend
        )
    }

    /// A storage buffer holding `data` (`extra` usages added, e.g. `COPY_SRC`).
    pub fn storage<T: Pod>(
        &self,
        label: &str,
        data: &[T],
        extra: wgpu::BufferUsages,
    ) -> wgpu::Buffer {
        use wgpu::util::DeviceExt;
        self.device
            .create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some(label),
                contents: bytemuck::cast_slice(data),
                usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST | extra,
            })
    }

    /// A uniform buffer holding `value`.
    pub fn uniform<T: Pod>(&self, label: &str, value: &T) -> wgpu::Buffer {
        use wgpu::util::DeviceExt;
        self.device
            .create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some(label),
                contents: bytemuck::bytes_of(value),
                usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            })
    }

    /// A `MAP_READ` buffer of `size` bytes that copies land in for [`Self::read_mapped`].
    pub fn staging(&self, label: &str, size: u64) -> wgpu::Buffer {
        self.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some(label),
            size,
            usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        })
    }

    /// Copies `buffer` (a `COPY_SRC` buffer of `T`s) back to the host. The GPU cannot map a
    /// storage buffer for reading, so it is copied into a `MAP_READ` staging buffer, and the
    /// device is polled until the map callback has run.
    pub fn read_back<T: Pod>(&self, what: &str, buffer: &wgpu::Buffer) -> Result<Vec<T>, GpuError> {
        let size = buffer.size();
        let staging = self.staging("railstab staging", size);
        let mut encoder = self.device.create_command_encoder(&Default::default());
        encoder.copy_buffer_to_buffer(buffer, 0, &staging, 0, size);
        self.queue.submit([encoder.finish()]);
        self.read_mapped(what, &staging)
    }

    /// The content of the staging buffer `staging` (its copies submitted): maps it, waits for
    /// the map, copies the data out and unmaps it again (so it can be reused).
    pub fn read_mapped<T: Pod>(
        &self,
        what: &str,
        staging: &wgpu::Buffer,
    ) -> Result<Vec<T>, GpuError> {
        let (sender, receiver) = std::sync::mpsc::channel();
        staging.map_async(wgpu::MapMode::Read, .., move |result| {
            let _ = sender.send(result);
        });
        self.wait(what)?;
        let run_error = |reason: String| GpuError::Run {
            what: what.to_string(),
            reason,
        };
        receiver
            .recv()
            .map_err(|e| run_error(e.to_string()))?
            .map_err(|e| run_error(format!("cannot map the result buffer: {e}")))?;
        let view = staging
            .get_mapped_range(..)
            .map_err(|e| run_error(e.to_string()))?;
        let out = bytemuck::cast_slice::<u8, T>(&view).to_vec();
        drop(view);
        staging.unmap();
        Ok(out)
    }

    /// Blocks until the queue is idle (all submitted work done).
    pub fn wait(&self, what: &str) -> Result<(), GpuError> {
        self.device
            .poll(wgpu::PollType::Wait {
                submission_index: None,
                timeout: None,
            })
            .map(|_| ())
            .map_err(|e| GpuError::Run {
                what: what.to_string(),
                reason: e.to_string(),
            })
    }

    /// Runs `work` inside validation and out-of-memory error scopes: a device error becomes
    /// a [`GpuError::Run`] naming `what` instead of wgpu's default panic.
    pub fn capture<T>(
        &self,
        what: &str,
        work: impl FnOnce() -> Result<T, GpuError>,
    ) -> Result<T, GpuError> {
        let oom = self.device.push_error_scope(wgpu::ErrorFilter::OutOfMemory);
        let validation = self.device.push_error_scope(wgpu::ErrorFilter::Validation);
        let internal = self.device.push_error_scope(wgpu::ErrorFilter::Internal);
        let result = work();
        let errors = [internal.pop(), validation.pop(), oom.pop()]
            .into_iter()
            .filter_map(pollster::block_on)
            .map(|e| e.to_string())
            .collect::<Vec<_>>();
        match (result, errors.is_empty()) {
            (Ok(value), true) => Ok(value),
            (Err(err), _) => Err(err),
            (Ok(_), false) => Err(GpuError::Run {
                what: what.to_string(),
                reason: errors.join("; "),
            }),
        }
    }
}

/// True when `RAILSTAB_REQUIRE_GPU=1`: tests that need a GPU then fail instead of skipping.
pub fn gpu_required() -> bool {
    std::env::var("RAILSTAB_REQUIRE_GPU").is_ok_and(|v| v.trim() == "1")
}
