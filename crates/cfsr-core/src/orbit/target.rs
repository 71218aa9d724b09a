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

impl KeplerianElements {
    /// The elements in their classical order: `a` (m), `e`, `i`, `raan`, `argp`, `nu` (rad).
    pub const fn new(a: f64, e: f64, i: f64, raan: f64, argp: f64, nu: f64) -> Self {
        Self {
            semi_major_axis: a,
            eccentricity: e,
            inclination: i,
            raan,
            argument_of_periapsis: argp,
            true_anomaly: nu,
        }
    }
}

/// The target's (Keplerian, two-body) orbit: the motion of the reference frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TargetOrbit {
    elements: KeplerianElements,
    mu: f64,
    mean_anomaly_epoch: f64,
    mean_motion: f64,
    /// Semi-minor axis b = a √(1 − e²) (m).
    semi_minor_axis: f64,
    /// Perifocal → ECI rotation `R_z(Ω) R_x(i) R_z(ω)`, made once (three sines and cosines
    /// and two 3×3 products less per [`TargetOrbit::state`]).
    perifocal_to_eci: Matrix3<f64>,
}

/// The target's state at one time, and its Hill LVLH frame T (docs/model.md#frames, docs/model.md#lvlh-rate).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TargetState {
    /// Position of the target CoM from the Earth centre, ECI (m).
    pub position_eci: Vector3<f64>,
    /// Velocity, ECI (m/s).
    pub velocity_eci: Vector3<f64>,
    /// Total inertial acceleration a_t, ECI (m/s²).
    pub acceleration_eci: Vector3<f64>,
    /// `C_IT = [x y z]`: Hill LVLH (x radial out, y along-track, z orbit normal) → ECI.
    pub lvlh_to_eci: Matrix3<f64>,
    /// Angular velocity of T relative to inertial space, T components (rad/s): `[r (a_t·z)/h, 0, h/r²]`
    /// (`Ω_x = 0` for a Keplerian target).
    pub omega: Vector3<f64>,
    /// Its time derivative, T components (rad/s²); `[0, 0, −2 ṙ Ω_z / r]` for a Keplerian target.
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
        let ecc_anomaly = libm::atan2(crate::math::sqrt(1.0 - e * e) * libm::sin(nu), e + libm::cos(nu));
        let a = elements.semi_major_axis;
        Ok(Self {
            elements,
            mu,
            mean_anomaly_epoch: ecc_anomaly - e * libm::sin(ecc_anomaly),
            mean_motion: crate::math::sqrt(mu / (a * a * a)),
            semi_minor_axis: a * crate::math::sqrt(1.0 - e * e),
            perifocal_to_eci: rot_z(elements.raan)
                * rot_x(elements.inclination)
                * rot_z(elements.argument_of_periapsis),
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
        // A circular orbit has E = M: Newton's first step is exactly zero there.
        let mut big_e = if e < 0.8 { m } else { core::f64::consts::PI };
        if e != 0.0 {
            for _ in 0..50 {
                let step = (big_e - e * libm::sin(big_e) - m) / (1.0 - e * libm::cos(big_e));
                big_e -= step;
                if step.abs() < 1e-15 {
                    break;
                }
            }
        }
        let (se, ce) = libm::sincos(big_e);
        let b = self.semi_minor_axis;
        let radius = a * (1.0 - e * ce);
        let edot = self.mean_motion / (1.0 - e * ce);
        let pos_pf = Vector3::new(a * (ce - e), b * se, 0.0);
        let vel_pf = Vector3::new(-a * se * edot, b * ce * edot, 0.0);
        let rot = &self.perifocal_to_eci;
        let position_eci = rot * pos_pf;
        let acceleration_eci = position_eci * (-self.mu / (radius * radius * radius));
        TargetState::from_inertial(
            &position_eci,
            &(rot * vel_pf),
            &acceleration_eci,
            &Vector3::zeros(),
            &Vector3::zeros(),
        )
    }
}

impl TargetState {
    /// The Hill LVLH frame and its rates from the target's inertial state (docs/model.md#lvlh-rate):
    /// `a_eci` its total acceleration, `a_perturbing_eci` the part other than central gravity
    /// and `a_perturbing_dot_eci` that part's rate along the trajectory (ECI, SI).
    /// `Ω = [r (a·z)/h, 0, h/r²]`, `Ω̇_z = (a·y)/r − 2ṙΩ_z/r`; `Ω̇_x = d/dt(r a_p·z/h)` with
    /// `ḣ = R × a` and `ż = (ḣ − z (z·ḣ))/h` (central gravity adds nothing to either x term).
    pub fn from_inertial(
        position_eci: &Vector3<f64>,
        velocity_eci: &Vector3<f64>,
        a_eci: &Vector3<f64>,
        a_perturbing_eci: &Vector3<f64>,
        a_perturbing_dot_eci: &Vector3<f64>,
    ) -> Self {
        let radius = position_eci.norm();
        let x = position_eci / radius;
        let h_vec = position_eci.cross(velocity_eci);
        let h = h_vec.norm();
        let z = h_vec / h;
        let y = z.cross(&x);
        let rdot = position_eci.dot(velocity_eci) / radius;
        let omega_z = h / (radius * radius);
        let a_z = a_perturbing_eci.dot(&z);
        let h_vec_dot = position_eci.cross(a_eci);
        let h_dot = z.dot(&h_vec_dot);
        let z_dot = (h_vec_dot - z * h_dot) / h;
        let a_z_dot = a_perturbing_dot_eci.dot(&z) + a_perturbing_eci.dot(&z_dot);
        let omega_x = radius * a_z / h;
        let omega_x_dot = (rdot * a_z + radius * a_z_dot) / h - omega_x * h_dot / h;
        TargetState {
            position_eci: *position_eci,
            velocity_eci: *velocity_eci,
            acceleration_eci: *a_eci,
            lvlh_to_eci: Matrix3::from_columns(&[x, y, z]),
            omega: Vector3::new(omega_x, 0.0, omega_z),
            omega_dot: Vector3::new(omega_x_dot, 0.0, a_eci.dot(&y) / radius - 2.0 * rdot * omega_z / radius),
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
