/// Earth's gravitational parameter μ (m³/s², PHYSICS.md §9).
pub const EARTH_MU: f64 = 3.986004418e14;
/// Earth's equatorial radius R_E (m).
pub const EARTH_RADIUS: f64 = 6378137.0;
