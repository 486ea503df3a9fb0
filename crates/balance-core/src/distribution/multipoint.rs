//! Multi-point pseudoinverse distribution with a net CoP (section 5.10.1).
//!
//! Indices run over the fixed capacity `K` only.

use crate::error::check_finite;
use crate::{Error, Result, Vec2, Vec3};
use nalgebra::{Matrix2, Matrix3, Vector2, Vector3};

/// Distributes a net force `f_c` (world, N) with a desired net CoP `cop`
/// (ground coordinates `(x_P, y_P)`, m) over `K` point contacts at
/// `points` (world, m; they need not be coplanar: only `x`, `y` enter),
/// by the pseudoinverse solutions of the three systems of section 5.10.1:
///
/// - `[x_P; y_P; 1] f_Cz = [x_1..x_K; y_1..y_K; 1..1] f_z`,
/// - `[x_P; 1] f_Cx = [x_1..x_K; 1..1] f_x`,
/// - `[y_P; 1] f_Cy = [y_1..y_K; 1..1] f_y`,
///
/// each `f = A^+ b + (E - A^+ A) f_a` with the internal tangential forces
/// `internal` (`f_a`, the null-space term for internal force control, e.g.
/// from an impedance law; `None` for zero; it only acts on `x`, `y`).
///
/// The result reproduces `f_c` and the net CoP exactly; the minimum-norm
/// part distributes evenly (equal forces for a CoP at the points'
/// centroid). Errors: non-finite input; [`Error::Singular`] if the points
/// are collinear (the `z` system) or share one `x` or one `y` coordinate.
#[allow(clippy::indexing_slicing)] // indices below the fixed capacity `K`
pub fn multi_point_pseudoinverse<const K: usize>(
    points: &[Vec3; K],
    cop: &Vec2,
    f_c: &Vec3,
    internal: Option<&[Vec2; K]>,
) -> Result<[Vec3; K]> {
    for p in points {
        crate::error::finite_vec("points", p)?;
    }
    check_finite!(cop, f_c);
    // z: A = [x; y; 1] (3 x K).
    let mut aat = Matrix3::<f64>::zeros();
    let mut ax = Matrix2::<f64>::zeros();
    let mut ay = Matrix2::<f64>::zeros();
    for p in points {
        let a = Vector3::new(p.x, p.y, 1.0);
        aat += a * a.transpose();
        let bx = Vector2::new(p.x, 1.0);
        ax += bx * bx.transpose();
        let by = Vector2::new(p.y, 1.0);
        ay += by * by.transpose();
    }
    let inv3 = inverse3(&aat)?;
    let inv_x = inverse2(&ax)?;
    let inv_y = inverse2(&ay)?;
    let bz = Vector3::new(cop.x, cop.y, 1.0) * f_c.z;
    let yz = inv3 * bz;
    // Tangential: f = f_a + A^T (A A^T)^-1 (b - A f_a).
    let mut afa_x = Vector2::zeros();
    let mut afa_y = Vector2::zeros();
    if let Some(fa) = internal {
        for (p, a) in points.iter().zip(fa.iter()) {
            crate::error::finite_vec("internal", a)?;
            afa_x += Vector2::new(p.x, 1.0) * a.x;
            afa_y += Vector2::new(p.y, 1.0) * a.y;
        }
    }
    let yx = inv_x * (Vector2::new(cop.x, 1.0) * f_c.x - afa_x);
    let yy = inv_y * (Vector2::new(cop.y, 1.0) * f_c.y - afa_y);
    let mut out = [Vec3::zeros(); K];
    for (i, p) in points.iter().enumerate() {
        let (ax_i, ay_i) = internal.map_or((0.0, 0.0), |fa| (fa[i].x, fa[i].y));
        out[i] = Vec3::new(
            ax_i + yx.dot(&Vector2::new(p.x, 1.0)),
            ay_i + yy.dot(&Vector2::new(p.y, 1.0)),
            yz.dot(&Vector3::new(p.x, p.y, 1.0)),
        );
    }
    if out.iter().all(|f| f.iter().all(|x| x.is_finite())) {
        Ok(out)
    } else {
        Err(Error::Singular {
            name: "multi-point pseudoinverse",
        })
    }
}

fn inverse3(m: &Matrix3<f64>) -> Result<Matrix3<f64>> {
    let det = m.determinant();
    let d = m.diagonal().amax();
    let scale = d * d * d;
    if det.is_nan() || det.abs() <= 1e-12 * scale {
        return Err(Error::Singular {
            name: "multi-point A A^T (collinear points)",
        });
    }
    m.try_inverse().ok_or(Error::Singular {
        name: "multi-point A A^T",
    })
}

fn inverse2(m: &Matrix2<f64>) -> Result<Matrix2<f64>> {
    let det = m.determinant();
    let d = m.diagonal().amax();
    let scale = d * d;
    if det.is_nan() || det.abs() <= 1e-12 * scale {
        return Err(Error::Singular {
            name: "multi-point A A^T (equal coordinates)",
        });
    }
    m.try_inverse().ok_or(Error::Singular {
        name: "multi-point A A^T",
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn corners() -> [Vec3; 4] {
        [
            Vec3::new(0.058, 0.0715, 0.0),
            Vec3::new(-0.04, 0.0085, 0.0),
            Vec3::new(0.06, -0.01, 0.01),
            Vec3::new(-0.035, -0.07, -0.005),
        ]
    }

    fn net(points: &[Vec3; 4], f: &[Vec3; 4]) -> (Vec3, Vec2) {
        let s: Vec3 = f.iter().sum();
        let x = points.iter().zip(f).map(|(p, f)| p.x * f.z).sum::<f64>() / s.z;
        let y = points.iter().zip(f).map(|(p, f)| p.y * f.z).sum::<f64>() / s.z;
        (s, Vec2::new(x, y))
    }

    #[test]
    fn reproduces_net_force_and_cop_with_internal_forces() {
        let p = corners();
        let f_c = Vec3::new(4.0, -3.0, 68.7);
        let cop = Vec2::new(0.01, -0.005);
        let fa = [
            Vec2::new(3.0, 1.0),
            Vec2::new(-2.0, 0.0),
            Vec2::new(0.5, -4.0),
            Vec2::new(0.0, 2.0),
        ];
        for internal in [None, Some(&fa)] {
            let f = multi_point_pseudoinverse(&p, &cop, &f_c, internal).unwrap();
            let (s, c) = net(&p, &f);
            assert!((s - f_c).norm() < 1e-10);
            assert!((c - cop).norm() < 1e-12);
        }
    }

    #[test]
    fn symmetric_points_split_evenly() {
        let p = [
            Vec3::new(0.05, 0.1, 0.0),
            Vec3::new(-0.05, 0.1, 0.0),
            Vec3::new(-0.05, -0.1, 0.0),
            Vec3::new(0.05, -0.1, 0.0),
        ];
        let f = multi_point_pseudoinverse(&p, &Vec2::zeros(), &Vec3::new(0.0, 0.0, 80.0), None)
            .unwrap();
        for fi in &f {
            assert!((fi.z - 20.0).abs() < 1e-12);
        }
    }

    #[test]
    fn collinear_points_are_singular() {
        let p = [
            Vec3::new(0.0, 0.0, 0.0),
            Vec3::new(0.1, 0.1, 0.0),
            Vec3::new(0.2, 0.2, 0.0),
        ];
        let r = multi_point_pseudoinverse(&p, &Vec2::zeros(), &Vec3::new(0.0, 0.0, 1.0), None);
        assert!(matches!(r, Err(Error::Singular { .. })));
    }
}
