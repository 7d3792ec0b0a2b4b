//! [`Gpu`]: the adapter, device and queue, found once.

use std::sync::{Arc, OnceLock};

use crate::GpuError;
use crate::kernels::Kernels;

/// A GPU to run bodies on: its device and queue, and its name. Cloning shares them.
#[derive(Clone, Debug)]
pub struct Gpu {
    pub(crate) device: wgpu::Device,
    pub(crate) queue: wgpu::Queue,
    name: String,
    backend: String,
    limits: wgpu::Limits,
    /// Whether the device writes timestamps (`wgpu::Features::TIMESTAMP_QUERY`).
    timestamps: bool,
    /// The compiled pipelines, made by the first upload and shared by every later one.
    kernels: Arc<OnceLock<Arc<Kernels>>>,
}

impl Gpu {
    /// The system's best GPU (high performance first), or a software one (lavapipe) where there
    /// is no other.
    ///
    /// # Errors
    /// [`GpuError::NoAdapter`] where none is found, [`GpuError::Device`] where it refuses.
    pub fn new() -> Result<Self, GpuError> {
        let instance = wgpu::Instance::new(wgpu::InstanceDescriptor::new_without_display_handle());
        let adapter = pollster::block_on(instance.request_adapter(&wgpu::RequestAdapterOptions {
            power_preference: wgpu::PowerPreference::HighPerformance,
            ..Default::default()
        }))
        .map_err(|e| GpuError::NoAdapter(e.to_string()))?;
        let info = adapter.get_info();
        // The adapter's own limits: a large world needs buffers past the portable defaults.
        let limits = adapter.limits();
        // Timestamps where the adapter has them: the bench times the GPU's own work with them.
        let features = adapter.features() & wgpu::Features::TIMESTAMP_QUERY;
        let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
            label: Some("softbody"),
            required_limits: limits.clone(),
            required_features: features,
            ..Default::default()
        }))
        .map_err(|e| GpuError::Device(e.to_string()))?;
        Ok(Self {
            device,
            queue,
            name: info.name,
            backend: format!("{:?}", info.backend),
            limits,
            timestamps: !features.is_empty(),
            kernels: Arc::default(),
        })
    }

    /// The adapter's name, as its driver gives it (`NVIDIA H100 …`, `llvmpipe …`).
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The graphics API it runs on (`Vulkan`, `Metal`, `Dx12`).
    pub fn backend(&self) -> &str {
        &self.backend
    }

    /// Whether the device writes timestamps, so that [`GpuWorld::step_many_timed`] reports the
    /// GPU's own time.
    ///
    /// [`GpuWorld::step_many_timed`]: crate::GpuWorld::step_many_timed
    pub fn has_timestamps(&self) -> bool {
        self.timestamps
    }

    /// The compute pipelines, compiled on first use.
    pub(crate) fn kernels(&self) -> Arc<Kernels> {
        Arc::clone(
            self.kernels
                .get_or_init(|| Arc::new(Kernels::new(&self.device))),
        )
    }

    /// The largest storage buffer the device binds, bytes.
    pub fn max_buffer(&self) -> u64 {
        self.limits
            .max_storage_buffer_binding_size
            .min(self.limits.max_buffer_size)
    }
}
