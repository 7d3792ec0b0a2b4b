//! [`GpuError`]: what can go wrong on the GPU, each with what and where.

/// Why the GPU cannot do what was asked.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum GpuError {
    /// No GPU (nor a software one) is at hand.
    NoAdapter(String),
    /// The GPU was found but refused a device.
    Device(String),
    /// The world needs something the GPU backend does not run yet.
    Unsupported {
        /// What (a mode, a setting), and of which body.
        what: String,
        /// What to do instead.
        instead: String,
    },
    /// The world is larger than the GPU's buffers may be.
    TooLarge {
        /// The bytes one buffer would need.
        bytes: u64,
        /// The largest the device allows.
        limit: u64,
    },
    /// Reading results back failed.
    Readback(String),
}

impl std::fmt::Display for GpuError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            GpuError::NoAdapter(why) => write!(
                f,
                "no GPU found ({why}): install the GPU's Vulkan, Metal or DX12 driver (on Linux \
                 without a GPU, lavapipe runs Vulkan on the CPU: apt-get install \
                 mesa-vulkan-drivers), or use the CPU backend"
            ),
            GpuError::Device(why) => write!(f, "the GPU refused a device: {why}"),
            GpuError::Unsupported { what, instead } => {
                write!(f, "not on the GPU yet: {what}; {instead}")
            }
            GpuError::TooLarge { bytes, limit } => write!(
                f,
                "too large for this GPU: a buffer of {bytes} bytes, past its limit of {limit} \
                 bytes; use fewer particles or the CPU backend"
            ),
            GpuError::Readback(why) => write!(f, "reading the GPU's results failed: {why}"),
        }
    }
}

impl std::error::Error for GpuError {}
