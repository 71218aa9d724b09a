//! Geometric primitives and their tessellation into triangles with vertex normals.

use std::f64::consts::{PI, TAU};
use std::sync::Arc;

use nalgebra::{Matrix3, Vector3};

/// A triangle mesh in its own frame (m): three corners per triangle, counter-clockwise seen
/// from outside where the source says so (the renderer shades both sides either way).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct TriMesh {
    /// The triangles.
    pub triangles: Vec<[Vector3<f64>; 3]>,
}

/// A shape in its item frame (m). `Box`, `Cylinder` and `Sphere` follow URDF: centred on the
/// frame origin, a cylinder along z.
#[derive(Clone, Debug, PartialEq)]
pub enum Shape {
    /// A box with these edge lengths along x, y, z.
    Box {
        /// Edge lengths (m).
        size: Vector3<f64>,
    },
    /// A cylinder along z.
    Cylinder {
        /// Radius (m).
        radius: f64,
        /// Length (m).
        length: f64,
    },
    /// A sphere.
    Sphere {
        /// Radius (m).
        radius: f64,
    },
    /// A capsule: every point within `radius` of the segment `a`–`b`.
    Capsule {
        /// One end of the axis segment (m, item frame).
        a: Vector3<f64>,
        /// The other end (m, item frame).
        b: Vector3<f64>,
        /// Radius (m).
        radius: f64,
    },
    /// An arrow along +z from the origin: a shaft of `radius` and a cone head 3·radius wide
    /// making up the last quarter of `length`.
    Arrow {
        /// Total length (m).
        length: f64,
        /// Shaft radius (m).
        radius: f64,
    },
    /// A triangle mesh (e.g. a URDF mesh visual read by `cfsr::mesh`, already scaled).
    Mesh(Arc<TriMesh>),
}

/// A vertex of a tessellated shape: position and unit normal in the item frame.
pub type ShapeVertex = (Vector3<f64>, Vector3<f64>);

/// Segments around a circle.
const SIDES: usize = 32;
/// Latitude rings of a sphere (a hemisphere of a capsule takes half).
const RINGS: usize = 16;

impl Shape {
    /// Appends the shape's triangles (three vertices each) to `out`.
    pub fn tessellate(&self, out: &mut Vec<ShapeVertex>) {
        let identity = Matrix3::identity();
        let zero = Vector3::zeros();
        match self {
            Shape::Box { size } => tessellate_box(&(size * 0.5), out),
            Shape::Cylinder { radius: r, length } => {
                let h = 0.5 * length;
                let profile = [
                    (0.0, -h, 0.0, -1.0),
                    (*r, -h, 0.0, -1.0),
                    (*r, -h, 1.0, 0.0),
                    (*r, h, 1.0, 0.0),
                    (*r, h, 0.0, 1.0),
                    (0.0, h, 0.0, 1.0),
                ];
                lathe(&profile, &identity, &zero, out)
            }
            Shape::Sphere { radius } => lathe(&arc(*radius, -0.5 * PI, 0.5 * PI, RINGS, 0.0), &identity, &zero, out),
            Shape::Capsule { a, b, radius } => {
                let axis = b - a;
                let mut profile = arc(*radius, -0.5 * PI, 0.0, RINGS / 2, 0.0);
                profile.extend(arc(*radius, 0.0, 0.5 * PI, RINGS / 2, axis.norm()));
                lathe(&profile, &rotation_z_to(&axis), a, out)
            }
            Shape::Arrow { length, radius: r } => {
                let head = 0.25 * length;
                let shaft = length - head;
                let w = 3.0 * r;
                let slant = (head * head + w * w).sqrt();
                let (nr, nz) = (head / slant, w / slant);
                let profile = [
                    (0.0, 0.0, 0.0, -1.0),
                    (*r, 0.0, 0.0, -1.0),
                    (*r, 0.0, 1.0, 0.0),
                    (*r, shaft, 1.0, 0.0),
                    (*r, shaft, 0.0, -1.0),
                    (w, shaft, 0.0, -1.0),
                    (w, shaft, nr, nz),
                    (0.0, *length, nr, nz),
                ];
                lathe(&profile, &identity, &zero, out)
            }
            Shape::Mesh(mesh) => {
                for t in &mesh.triangles {
                    let n = (t[1] - t[0]).cross(&(t[2] - t[0]));
                    let n = if n.norm() > 0.0 { n.normalize() } else { Vector3::z() };
                    out.extend(t.iter().map(|p| (*p, n)));
                }
            }
        }
    }

    /// Corners of an axis-aligned box (item frame) that contains the shape.
    pub fn bounding_corners(&self) -> [Vector3<f64>; 8] {
        let (lo, hi) = match self {
            Shape::Box { size } => (-size * 0.5, size * 0.5),
            Shape::Cylinder { radius, length } => {
                let h = Vector3::new(*radius, *radius, 0.5 * length);
                (-h, h)
            }
            Shape::Sphere { radius } => (Vector3::repeat(-radius), Vector3::repeat(*radius)),
            Shape::Capsule { a, b, radius } => (a.inf(b).add_scalar(-radius), a.sup(b).add_scalar(*radius)),
            Shape::Arrow { length, radius } => {
                (Vector3::new(-3.0 * radius, -3.0 * radius, 0.0), Vector3::new(3.0 * radius, 3.0 * radius, *length))
            }
            Shape::Mesh(mesh) => mesh
                .triangles
                .iter()
                .flatten()
                .fold((Vector3::repeat(f64::INFINITY), Vector3::repeat(f64::NEG_INFINITY)), |(lo, hi), p| {
                    (lo.inf(p), hi.sup(p))
                }),
        };
        let (lo, hi) = if lo.x <= hi.x { (lo, hi) } else { (Vector3::zeros(), Vector3::zeros()) };
        core::array::from_fn(|i| {
            Vector3::new(
                if i & 1 == 0 { lo.x } else { hi.x },
                if i & 2 == 0 { lo.y } else { hi.y },
                if i & 4 == 0 { lo.z } else { hi.z },
            )
        })
    }
}

/// A rotation taking +z to the direction of `v` (identity for a zero `v`).
pub fn rotation_z_to(v: &Vector3<f64>) -> Matrix3<f64> {
    let n = v.norm();
    if n.is_nan() || n <= 0.0 {
        return Matrix3::identity();
    }
    let z = v / n;
    let helper = if z.x.abs() < 0.9 { Vector3::x() } else { Vector3::y() };
    let x = helper.cross(&z).normalize();
    let y = z.cross(&x);
    Matrix3::from_columns(&[x, y, z])
}

/// Points `(radius, height, normal radial, normal z)` of a circular arc of `radius` about
/// `(0, z0)` from angle `t0` to `t1` (from the equator, towards +z), in `steps` steps.
fn arc(radius: f64, t0: f64, t1: f64, steps: usize, z0: f64) -> Vec<ProfilePoint> {
    (0..=steps)
        .map(|i| {
            let t = t0 + (t1 - t0) * i as f64 / steps as f64;
            (radius * t.cos(), z0 + radius * t.sin(), t.cos(), t.sin())
        })
        .collect()
}

/// A point of a lathe profile: radius, height, and the outward normal's radial and z parts.
type ProfilePoint = (f64, f64, f64, f64);

/// Surface of revolution about z of `profile` (ordered from the bottom), placed by
/// `rotation` and `offset`. Consecutive points are joined; a point repeated with another
/// normal makes a sharp edge (the zero-length band between the two is skipped).
fn lathe(profile: &[ProfilePoint], rotation: &Matrix3<f64>, offset: &Vector3<f64>, out: &mut Vec<ShapeVertex>) {
    // Plain arithmetic (fast in debug builds): ring directions once, each vertex as r R e(φ).
    let ring: Vec<[f64; 3]> = (0..=SIDES)
        .map(|k| {
            let phi = TAU * (k % SIDES) as f64 / SIDES as f64;
            let d = rotation * Vector3::new(phi.cos(), phi.sin(), 0.0);
            [d.x, d.y, d.z]
        })
        .collect();
    let axis = rotation.column(2).into_owned();
    let vertex = |&(r, z, nr, nz): &ProfilePoint, d: &[f64; 3]| {
        (
            Vector3::new(
                r * d[0] + z * axis.x + offset.x,
                r * d[1] + z * axis.y + offset.y,
                r * d[2] + z * axis.z + offset.z,
            ),
            Vector3::new(nr * d[0] + nz * axis.x, nr * d[1] + nz * axis.y, nr * d[2] + nz * axis.z),
        )
    };
    for seg in profile.windows(2) {
        let (p0, p1) = (&seg[0], &seg[1]);
        if p0.0 == p1.0 && p0.1 == p1.1 {
            continue;
        }
        for k in 0..SIDES {
            let (a, b) = (vertex(p0, &ring[k]), vertex(p0, &ring[k + 1]));
            let (c, d) = (vertex(p1, &ring[k + 1]), vertex(p1, &ring[k]));
            if p0.0 > 0.0 {
                out.extend([a, b, c]);
            }
            if p1.0 > 0.0 {
                out.extend([a, c, d]);
            }
        }
    }
}

fn tessellate_box(h: &Vector3<f64>, out: &mut Vec<ShapeVertex>) {
    for axis in 0..3 {
        for sign in [-1.0, 1.0] {
            let mut n = Vector3::zeros();
            n[axis] = sign;
            let (u, v) = ((axis + 1) % 3, (axis + 2) % 3);
            let corner = |a: f64, b: f64| {
                let mut p = Vector3::zeros();
                p[axis] = sign * h[axis];
                p[u] = a * h[u];
                p[v] = b * h[v];
                (p, n)
            };
            let (p00, p10, p11, p01) = (corner(-1.0, -1.0), corner(1.0, -1.0), corner(1.0, 1.0), corner(-1.0, 1.0));
            if sign > 0.0 {
                out.extend([p00, p10, p11, p00, p11, p01]);
            } else {
                out.extend([p00, p11, p10, p00, p01, p11]);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every tessellated vertex lies on the shape's surface, with a unit normal.
    #[test]
    fn vertices_lie_on_the_surfaces() {
        let a = Vector3::new(0.1, -0.2, 0.3);
        let b = Vector3::new(0.5, 0.4, -0.2);
        type Distance = Box<dyn Fn(&Vector3<f64>) -> f64>;
        let cases: Vec<(Shape, Distance)> = vec![
            (Shape::Sphere { radius: 0.7 }, Box::new(|p: &Vector3<f64>| p.norm() - 0.7)),
            (
                Shape::Capsule { a, b, radius: 0.2 },
                Box::new(move |p: &Vector3<f64>| {
                    let t = ((p - a).dot(&(b - a)) / (b - a).norm_squared()).clamp(0.0, 1.0);
                    (p - (a + (b - a) * t)).norm() - 0.2
                }),
            ),
            (
                Shape::Box { size: Vector3::new(1.0, 2.0, 3.0) },
                Box::new(|p: &Vector3<f64>| {
                    let d = Vector3::new(p.x.abs() - 0.5, p.y.abs() - 1.0, p.z.abs() - 1.5);
                    d.max()
                }),
            ),
        ];
        for (shape, distance) in cases {
            let mut v = Vec::new();
            shape.tessellate(&mut v);
            assert!(!v.is_empty() && v.len() % 3 == 0);
            for (p, n) in &v {
                assert!(distance(p).abs() < 1e-12, "{shape:?}: {p}");
                assert!((n.norm() - 1.0).abs() < 1e-12);
            }
            for c in shape.bounding_corners() {
                assert!(c.iter().all(|x| x.is_finite()));
            }
        }
    }

    #[test]
    fn rotation_z_to_maps_z_onto_the_direction() {
        for v in [Vector3::new(0.0, 0.0, 2.0), Vector3::new(1.0, 0.0, 0.0), Vector3::new(-0.3, 0.8, -0.2)] {
            let r = rotation_z_to(&v);
            assert!((r * Vector3::z() - v.normalize()).norm() < 1e-12);
            assert!((r.transpose() * r - Matrix3::identity()).norm() < 1e-12 && r.determinant() > 0.0);
        }
    }
}
