//! Thrust allocation (docs/actuators.md#allocation): the thrusts `0 ≤ u ≤ max_thrust` whose
//! base wrench `B u` best matches a commanded wrench `w` on the commanded axes,
//!
//! `min_u ½ ‖S (B u − w)‖² + ½ ε ‖u‖²  subject to  0 ≤ u_j ≤ max_thrust_j`,
//!
//! with `S` the axis selection, the columns of `B` the nominal wrench per newton of each
//! thruster, and `ε = REGULARIZATION · max_j ‖S B_j‖²`. The small Tikhonov term makes the
//! solution unique (among exact fits it takes the least ‖u‖, so opposed thrusters do not fire
//! against each other) and continuous in `w`. A reachable wrench is met to about
//! `REGULARIZATION` relative; an unreachable one gets the bounded least-squares best fit.
//! Solved by a primal active-set method on the box, in at most `6 n + 12` iterations.

use super::{ThrusterLayout, MAX_THRUSTERS};
use crate::{Error, Result};

/// Relative weight `ε / max_j ‖S B_j‖²` of the least-thrust term.
pub const REGULARIZATION: f64 = 1e-6;

/// The wrench axes an allocation must match (base axes): `[fx, fy, fz, mx, my, mz]`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct AxisMask(pub [bool; 6]);

impl AxisMask {
    /// Force and moment.
    pub const ALL: AxisMask = AxisMask([true; 6]);
    /// The force only (the moment is left to other actuators).
    pub const FORCE: AxisMask = AxisMask([true, true, true, false, false, false]);
    /// The moment only.
    pub const MOMENT: AxisMask = AxisMask([false, false, false, true, true, true]);
}

/// The thrusts of one allocation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Allocation {
    /// Thrust of each thruster (N), `0 ≤ u_j ≤ max_thrust_j`, first `n` entries.
    pub thrust_n: [f64; MAX_THRUSTERS],
    /// The nominal base wrench `B u` of those thrusts on every axis (N; N m about the base
    /// origin, base axes).
    pub wrench_b: [f64; 6],
    /// Active-set iterations taken.
    pub iterations: usize,
    /// Whether the optimality conditions hold; false only if the iteration bound was reached,
    /// and `thrust_n` is then the last feasible iterate.
    pub converged: bool,
}

/// Where a thrust stands in the active-set method.
#[derive(Clone, Copy, PartialEq)]
enum Bound {
    Lower,
    Upper,
    Free,
}

/// The bounded allocation of `wrench_b` (N; N m about the base origin, base axes) to the
/// thrusters of `layout`, matching the axes of `axes` (see the module docs).
pub fn allocate(layout: &ThrusterLayout, wrench_b: &[f64; 6], axes: AxisMask) -> Result<Allocation> {
    let thrusters = layout.thrusters();
    let mut columns = [[0.0; 6]; MAX_THRUSTERS];
    let mut upper = [0.0; MAX_THRUSTERS];
    for (j, t) in thrusters.iter().enumerate() {
        columns[j] = t.nominal_wrench_per_newton_b();
        upper[j] = t.max_thrust_n;
    }
    let actuators = Actuators { columns, lower: [0.0; MAX_THRUSTERS], upper, len: thrusters.len() };
    bounded_least_squares(&actuators, wrench_b, axes)
}

/// Actuators for [`bounded_least_squares`]: the first `len` columns of `B` (each one's wrench
/// per unit input) and bounds `lower ≤ u ≤ upper` (finite, `lower ≤ upper`).
pub(crate) struct Actuators {
    pub(crate) columns: [[f64; 6]; MAX_THRUSTERS],
    pub(crate) lower: [f64; MAX_THRUSTERS],
    pub(crate) upper: [f64; MAX_THRUSTERS],
    pub(crate) len: usize,
}

/// `min_u ½ ‖S (B u − w)‖² + ½ ε ‖u‖²` subject to `lower ≤ u ≤ upper`: the module docs'
/// problem for any actuators (the result's `thrust_n` holds the inputs, in their units).
pub(crate) fn bounded_least_squares(actuators: &Actuators, wrench_b: &[f64; 6], axes: AxisMask) -> Result<Allocation> {
    if let Some(index) = wrench_b.iter().position(|x| !x.is_finite()) {
        return Err(Error::NonFinite { what: "wrench_b", index });
    }
    let Actuators { columns, lower, upper, len: n } = *actuators;
    if n > MAX_THRUSTERS {
        return Err(Error::CapacityExceeded { what: "allocated actuators", max: MAX_THRUSTERS });
    }
    for i in 0..n {
        if !(lower[i].is_finite() && upper[i].is_finite() && lower[i] <= upper[i]) {
            return Err(Error::NonFinite { what: "allocation bounds", index: i });
        }
    }
    // Normal equations of the selected rows: H = Bᵀ S B + ε I, g = −Bᵀ S w.
    let mut h = [[0.0; MAX_THRUSTERS]; MAX_THRUSTERS];
    let mut g = [0.0; MAX_THRUSTERS];
    let mut largest = 0.0f64;
    for i in 0..n {
        for j in 0..n {
            h[i][j] = (0..6).filter(|&k| axes.0[k]).map(|k| columns[i][k] * columns[j][k]).sum();
        }
        g[i] = -(0..6).filter(|&k| axes.0[k]).map(|k| columns[i][k] * wrench_b[k]).sum::<f64>();
        largest = largest.max(h[i][i]);
    }
    let epsilon = REGULARIZATION * if largest > 0.0 { largest } else { 1.0 };
    for (i, row) in h.iter_mut().enumerate().take(n) {
        row[i] += epsilon;
    }
    // Scale of the gradient, for the optimality tolerance.
    let scale = (0..n)
        .map(|i| g[i].abs() + (0..n).map(|j| h[i][j].abs() * upper[j].abs().max(lower[j].abs())).sum::<f64>())
        .fold(0.0f64, f64::max);
    let tolerance = 1e-12 * scale;

    // Start at the inputs nearest zero: on a bound, or free between them.
    let mut u = [0.0; MAX_THRUSTERS];
    let mut bound = [Bound::Lower; MAX_THRUSTERS];
    for i in 0..n {
        if lower[i] < 0.0 && upper[i] > 0.0 {
            bound[i] = Bound::Free;
        } else if lower[i] >= 0.0 {
            u[i] = lower[i];
        } else {
            (u[i], bound[i]) = (upper[i], Bound::Upper);
        }
    }
    let mut out = Allocation { thrust_n: [0.0; MAX_THRUSTERS], wrench_b: [0.0; 6], iterations: 0, converged: false };
    for iteration in 1..=6 * n + 12 {
        out.iterations = iteration;
        let mut z = [0.0; MAX_THRUSTERS];
        free_minimizer(&h, &g, &u, &bound, n, &mut z)?;
        // The largest step toward the free minimizer that keeps every free thrust in bounds.
        let (mut alpha, mut blocking) = (1.0, None);
        for i in (0..n).filter(|&i| bound[i] == Bound::Free) {
            let limit = if z[i] < lower[i] {
                Some(((lower[i] - u[i]) / (z[i] - u[i]), Bound::Lower))
            } else if z[i] > upper[i] {
                Some(((upper[i] - u[i]) / (z[i] - u[i]), Bound::Upper))
            } else {
                None
            };
            if let Some((a, side)) = limit.filter(|&(a, _)| a < alpha) {
                (alpha, blocking) = (a.max(0.0), Some((i, side)));
            }
        }
        for i in (0..n).filter(|&i| bound[i] == Bound::Free) {
            u[i] += alpha * (z[i] - u[i]);
        }
        if let Some((i, side)) = blocking {
            bound[i] = side;
            u[i] = if side == Bound::Lower { lower[i] } else { upper[i] };
            continue;
        }
        // At the minimizer of the free set: release the bound thrust whose multiplier has the
        // wrong sign the most, or stop.
        let mut release = None;
        let mut worst = tolerance;
        for i in 0..n {
            let gradient = g[i] + (0..n).map(|j| h[i][j] * u[j]).sum::<f64>();
            let violation = match bound[i] {
                Bound::Lower => -gradient,
                Bound::Upper => gradient,
                Bound::Free => continue,
            };
            if violation > worst {
                (worst, release) = (violation, Some(i));
            }
        }
        match release {
            Some(i) => bound[i] = Bound::Free,
            None => {
                out.converged = true;
                break;
            }
        }
    }
    for (j, column) in columns.iter().enumerate().take(n) {
        out.thrust_n[j] = u[j].max(lower[j]).min(upper[j]);
        for (k, w) in out.wrench_b.iter_mut().enumerate() {
            *w += column[k] * out.thrust_n[j];
        }
    }
    Ok(out)
}

/// The minimizer `z` over the free thrusts with the bound ones held at `u`:
/// `H_FF z_F = −(g_F + H_FB u_B)`, by Cholesky (`H` is positive definite).
fn free_minimizer(
    h: &[[f64; MAX_THRUSTERS]; MAX_THRUSTERS],
    g: &[f64; MAX_THRUSTERS],
    u: &[f64; MAX_THRUSTERS],
    bound: &[Bound; MAX_THRUSTERS],
    n: usize,
    z: &mut [f64; MAX_THRUSTERS],
) -> Result<()> {
    let mut free = [0usize; MAX_THRUSTERS];
    let mut m = 0;
    for i in (0..n).filter(|&i| bound[i] == Bound::Free) {
        free[m] = i;
        m += 1;
    }
    z[..n].copy_from_slice(&u[..n]);
    if m == 0 {
        return Ok(());
    }
    let mut l = [[0.0; MAX_THRUSTERS]; MAX_THRUSTERS];
    let mut rhs = [0.0; MAX_THRUSTERS];
    for (a, &i) in free[..m].iter().enumerate() {
        rhs[a] = -g[i] - (0..n).filter(|&j| bound[j] != Bound::Free).map(|j| h[i][j] * u[j]).sum::<f64>();
        for (b, &j) in free[..m].iter().enumerate() {
            l[a][b] = h[i][j];
        }
    }
    // L Lᵀ = H_FF in place (lower triangle).
    for a in 0..m {
        for b in 0..=a {
            let s = l[a][b] - (0..b).map(|k| l[a][k] * l[b][k]).sum::<f64>();
            if a == b {
                if s.is_nan() || s <= 0.0 {
                    return Err(Error::NotPositiveDefinite { what: "thrust allocation normal matrix" });
                }
                l[a][a] = crate::math::sqrt(s);
            } else {
                l[a][b] = s / l[b][b];
            }
        }
    }
    for a in 0..m {
        rhs[a] = (rhs[a] - (0..a).map(|k| l[a][k] * rhs[k]).sum::<f64>()) / l[a][a];
    }
    for a in (0..m).rev() {
        rhs[a] = (rhs[a] - (a + 1..m).map(|k| l[k][a] * rhs[k]).sum::<f64>()) / l[a][a];
    }
    for (a, &i) in free[..m].iter().enumerate() {
        z[i] = rhs[a];
    }
    Ok(())
}

/// Checks that `layout` produces every axis of `axes` in both signs while holding the other
/// selected axes at zero (`Error::UnreachableAxis` names the first that it cannot): each
/// `±s e_k`, with `s` a thousandth of the weakest thruster's thrust, must be allocated to
/// within 1 % on the selected axes.
pub fn check_reachable(layout: &ThrusterLayout, axes: AxisMask) -> Result<()> {
    let weakest = layout.thrusters().iter().map(|t| t.max_thrust_n).fold(f64::INFINITY, f64::min);
    let s = if weakest.is_finite() { 1e-3 * weakest } else { 1.0 };
    for axis in (0..6).filter(|&k| axes.0[k]) {
        for sign in [1.0, -1.0] {
            let mut w = [0.0; 6];
            w[axis] = sign * s;
            let a = allocate(layout, &w, axes)?;
            let miss =
                (0..6).filter(|&k| axes.0[k]).map(|k| (a.wrench_b[k] - w[k]) * (a.wrench_b[k] - w[k])).sum::<f64>();
            if crate::math::sqrt(miss).is_nan() || crate::math::sqrt(miss) > 1e-2 * s {
                return Err(Error::UnreachableAxis { axis });
            }
        }
    }
    Ok(())
}
