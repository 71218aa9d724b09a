//! Built-in robot models, available without any file.

mod servicer;

pub use servicer::default_servicer;
