//! The error type of the renderer: every fallible call returns `Result<T, VizError>`.

use std::fmt;

/// What went wrong while building a scene, rendering or writing an image (field names say
/// what they hold).
#[allow(missing_docs)]
#[derive(Debug)]
pub enum VizError {
    /// No graphics adapter was found (`tried`: the backends searched). On a machine without a
    /// GPU, install a CPU driver: Debian's `mesa-vulkan-drivers libvulkan1` (lavapipe).
    NoAdapter { tried: String, detail: String },
    /// The adapter refused to open a device.
    Device(String),
    /// The GPU reported an error while rendering (validation or out of memory).
    Gpu(String),
    /// Image size outside `1..=max` pixels per side.
    InvalidSize { width: u32, height: u32, max: u32 },
    /// A camera or scene parameter is not usable (`what` says which and why).
    InvalidInput(String),
    /// The robot model rejected the configuration (wrong length, NaN, non-unit quaternion).
    Model(cfsr_core::Error),
    /// Encoding, decoding or writing an image failed.
    Image(String),
}

impl fmt::Display for VizError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            VizError::NoAdapter { tried, detail } => write!(
                f,
                "no graphics adapter found (tried {tried}{detail}); on a machine without a GPU install a CPU \
                 driver, e.g. `apt-get install mesa-vulkan-drivers libvulkan1` (lavapipe), or set WGPU_BACKEND=gl \
                 to use EGL/llvmpipe"
            ),
            VizError::Device(e) => write!(f, "the graphics adapter could not open a device: {e}"),
            VizError::Gpu(e) => write!(f, "rendering failed on the GPU: {e}"),
            VizError::InvalidSize { width, height, max } => {
                write!(f, "image size {width} x {height} is not in 1..={max} pixels per side")
            }
            VizError::InvalidInput(e) => f.write_str(e),
            VizError::Model(e) => write!(f, "{e}"),
            VizError::Image(e) => write!(f, "image: {e}"),
        }
    }
}

impl std::error::Error for VizError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            VizError::Model(e) => Some(e),
            _ => None,
        }
    }
}

impl From<cfsr_core::Error> for VizError {
    fn from(e: cfsr_core::Error) -> Self {
        VizError::Model(e)
    }
}

/// Result of the renderer.
pub type Result<T> = std::result::Result<T, VizError>;
