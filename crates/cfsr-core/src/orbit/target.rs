use nalgebra::{Matrix3, Vector3};

use super::EARTH_MU;
use crate::{Error, Result};

/// Classical orbital elements of the target at epoch (t = 0): SI units, angles in rad.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct KeplerianElements {
    /// Semi-major axis a (m), > 0.
    pub semi_major_axis: f64,
    /// Eccentricity e, 0 ≤ e < 1.
    pub eccentricity: f64,
    /// Inclination i.
    pub inclination: f64,
    /// Right ascension of the ascending node Ω.
    pub raan: f64,
    /// Argument of periapsis ω.
    pub argument_of_periapsis: f64,
    /// True anomaly at epoch ν₀.
    pub true_anomaly: f64,
}

/// The target's (Keplerian, two-body) orbit: the motion of the reference frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TargetOrbit {
    elements: KeplerianElements,
    mu: f64,
    mean_anomaly_epoch: f64,
    mean_motion: f64,
}

/// The target's state at one time, and its Hill LVLH frame T (PHYSICS.md §2, §9.1).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TargetState {
    /// Position of the target CoM from the Earth centre, ECI (m).
    pub position_eci: Vector3<f64>,
    /// Velocity, ECI (m/s).
    pub velocity_eci: Vector3<f64>,
    /// `C_IT = [x y z]`: Hill LVLH (x radial out, y along-track, z orbit normal) → ECI.
    pub lvlh_to_eci: Matrix3<f64>,
    /// Angular velocity of T relative to inertial space, T components (rad/s): `[0, 0, h/r²]`.
    pub omega: Vector3<f64>,
    /// Its time derivative, T components (rad/s²): `[0, 0, −2 ṙ Ω_z / r]`.
    pub omega_dot: Vector3<f64>,
    /// Orbit radius r = |R_t| (m).
    pub radius: f64,
}

impl TargetOrbit {
    /// A circular equatorial orbit of radius `radius` (m) about the Earth.
    pub fn circular(radius: f64) -> Result<Self> {
        Self::keplerian(
            KeplerianElements {
                semi_major_axis: radius,
                eccentricity: 0.0,
                inclination: 0.0,
                raan: 0.0,
                argument_of_periapsis: 0.0,
                true_anomaly: 0.0,
            },
            EARTH_MU,
        )
    }

    /// A Keplerian orbit about a body of gravitational parameter `mu` (m³/s²).
    pub fn keplerian(elements: KeplerianElements, mu: f64) -> Result<Self> {
        let e = elements.eccentricity;
        let all = [
            elements.semi_major_axis,
            e,
            elements.inclination,
            elements.raan,
            elements.argument_of_periapsis,
            elements.true_anomaly,
            mu,
        ];
        if let Some(index) = all.iter().position(|x| !x.is_finite()) {
            return Err(Error::NonFinite { what: "orbital elements", index });
        }
        if !(elements.semi_major_axis > 0.0 && (0.0..1.0).contains(&e) && mu > 0.0) {
            return Err(Error::InvalidOrbit);
        }
        let nu = elements.true_anomaly;
        let ecc_anomaly = libm::atan2(libm::sqrt(1.0 - e * e) * libm::sin(nu), e + libm::cos(nu));
        let a = elements.semi_major_axis;
        Ok(Self {
            elements,
            mu,
            mean_anomaly_epoch: ecc_anomaly - e * libm::sin(ecc_anomaly),
            mean_motion: libm::sqrt(mu / (a * a * a)),
        })
    }

    /// The orbit through the inertial state `(r, v)` (ECI, m and m/s) at epoch, about a body
    /// of gravitational parameter `mu`. Circular or equatorial orbits get the conventional
    /// zero node / periapsis (the state is reproduced either way).
    pub fn from_state(r: &Vector3<f64>, v: &Vector3<f64>, mu: f64) -> Result<Self> {
        if let Some(index) = r.iter().chain(v.iter()).position(|x| !x.is_finite()) {
            return Err(Error::NonFinite { what: "orbital state", index });
        }
        let h = r.cross(v);
        let (rn, hn) = (r.norm(), h.norm());
        if !(rn > 0.0 && hn > 0.0 && mu > 0.0) {
            return Err(Error::InvalidOrbit);
        }
        let e_vec = v.cross(&h) / mu - r / rn;
        let e = e_vec.norm();
        let energy = v.norm_squared() / 2.0 - mu / rn;
        if energy >= 0.0 {
            return Err(Error::InvalidOrbit);
        }
        let a = -mu / (2.0 * energy);
        let z = h / hn;
        let inclination = libm::acos(z.z.clamp(-1.0, 1.0));
        let node = Vector3::new(-h.y, h.x, 0.0);
        let raan = if node.norm() > 1e-12 * hn { libm::atan2(node.y, node.x) } else { 0.0 };
        // In-plane reference direction: the node line (or inertial x for equatorial orbits).
        let n_hat = Vector3::new(libm::cos(raan), libm::sin(raan), 0.0);
        let m_hat = z.cross(&n_hat);
        let angle = |u: &Vector3<f64>| libm::atan2(u.dot(&m_hat), u.dot(&n_hat));
        let (argp, nu) = if e > 1e-12 {
            let w = angle(&e_vec);
            (w, angle(r) - w)
        } else {
            (0.0, angle(r))
        };
        Self::keplerian(
            KeplerianElements {
                semi_major_axis: a,
                eccentricity: e,
                inclination,
                raan,
                argument_of_periapsis: argp,
                true_anomaly: nu,
            },
            mu,
        )
    }

    /// Mean motion n = √(μ/a³) (rad/s).
    pub fn mean_motion(&self) -> f64 {
        self.mean_motion
    }

    /// Orbital period 2π/n (s).
    pub fn period(&self) -> f64 {
        2.0 * core::f64::consts::PI / self.mean_motion
    }

    /// Gravitational parameter μ (m³/s²).
    pub fn mu(&self) -> f64 {
        self.mu
    }

    /// The elements at epoch.
    pub fn elements(&self) -> &KeplerianElements {
        &self.elements
    }

    /// The target state `t` seconds after epoch (Kepler's equation solved by Newton's method).
    pub fn state(&self, t: f64) -> TargetState {
        let el = &self.elements;
        let (a, e) = (el.semi_major_axis, el.eccentricity);
        let m = self.mean_anomaly_epoch + self.mean_motion * t;
        let mut big_e = if e < 0.8 { m } else { core::f64::consts::PI };
        for _ in 0..50 {
            let step = (big_e - e * libm::sin(big_e) - m) / (1.0 - e * libm::cos(big_e));
            big_e -= step;
            if step.abs() < 1e-15 {
                break;
            }
        }
        let (se, ce) = libm::sincos(big_e);
        let b = a * libm::sqrt(1.0 - e * e);
        let radius = a * (1.0 - e * ce);
        let edot = self.mean_motion / (1.0 - e * ce);
        let pos_pf = Vector3::new(a * (ce - e), b * se, 0.0);
        let vel_pf = Vector3::new(-a * se * edot, b * ce * edot, 0.0);
        let rot = rot_z(el.raan) * rot_x(el.inclination) * rot_z(el.argument_of_periapsis);
        let position_eci = rot * pos_pf;
        let velocity_eci = rot * vel_pf;
        let x = position_eci / radius;
        let h = position_eci.cross(&velocity_eci);
        let h_norm = h.norm();
        let z = h / h_norm;
        let y = z.cross(&x);
        let lvlh_to_eci = Matrix3::from_columns(&[x, y, z]);
        let omega_z = h_norm / (radius * radius);
        let rdot = position_eci.dot(&velocity_eci) / radius;
        TargetState {
            position_eci,
            velocity_eci,
            lvlh_to_eci,
            omega: Vector3::new(0.0, 0.0, omega_z),
            omega_dot: Vector3::new(0.0, 0.0, -2.0 * rdot * omega_z / radius),
            radius,
        }
    }
}

fn rot_z(a: f64) -> Matrix3<f64> {
    let (s, c) = libm::sincos(a);
    Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0)
}

fn rot_x(a: f64) -> Matrix3<f64> {
    let (s, c) = libm::sincos(a);
    Matrix3::new(1.0, 0.0, 0.0, 0.0, c, -s, 0.0, s, c)
}
