//! Per-tick stability analysis (margins, critical times, classifier, region
//! membership, characteristic points) allocates nothing.

use balance_core::math::ConvexPolygon;
use balance_core::stability::{critical, margin, points, region, states};
use balance_core::{Vec2, Vec3};
use balance_testkit::allocations_in;
use balance_testkit::contacts::foot_bos;

fn octagon() -> ConvexPolygon {
    let v: [Vec2; 8] = core::array::from_fn(|k| {
        let a = core::f64::consts::TAU * k as f64 / 8.0;
        Vec2::new(0.05 * a.cos(), 0.04 * a.sin())
    });
    ConvexPolygon::from_vertices(&v).unwrap()
}

#[test]
fn stability_per_tick_functions_do_not_allocate() {
    let bos = region::Interval::symmetric(0.096).unwrap();
    let foot = foot_bos();
    let oct = octagon();
    let w = points::omega_lip(0.279, 9.81).unwrap();
    let x_rw = region::x_rw_max(2.0, 7.0, 9.81).unwrap();
    let (n, acc) = allocations_in(|| {
        let mut acc = 0.0;
        for k in 0..2000 {
            let s = k as f64 * 1e-3;
            let x_g = 0.05 * (s * 3.0).sin();
            let v_g = 0.4 * (s * 2.0).cos();
            let x_p = 0.02 * s.sin();
            // Characteristic points.
            acc += points::omega_time_varying(0.279, 0.5 * s.sin(), 9.81).unwrap_or(0.0);
            let x_ex = points::xcom(x_g, v_g, w).unwrap_or(0.0);
            acc += x_ex + points::capture_point(x_g, v_g, w).unwrap_or(0.0);
            acc += points::xcom_rate(x_ex, x_p, w).unwrap_or(0.0);
            let r_g = Vec2::new(x_g, 0.5 * x_g);
            let v2 = Vec2::new(v_g, -0.3 * v_g);
            let r_ex = points::xcom_2d(&r_g, &v2, w).unwrap_or_else(|_| Vec2::zeros());
            let r_c = Vec3::new(x_g, 0.0, 0.279);
            let x3 =
                points::dcm(&r_c, &Vec3::new(v_g, 0.0, 0.0), w).unwrap_or_else(|_| Vec3::zeros());
            let vrp = points::vrp_from_dcm(&x3, &Vec3::new(0.1, 0.0, 0.0), w)
                .unwrap_or_else(|_| Vec3::zeros());
            acc += points::ecmp_from_vrp(&vrp, w, 9.81)
                .map(|e| e.x)
                .unwrap_or(0.0);
            acc += points::cmp(x_p, 0.5, 7.0, 9.81).unwrap_or(0.0);
            acc += points::cmp_2d(&r_g, &v2, 7.0, 9.81)
                .map(|r| r.y)
                .unwrap_or(0.0);
            acc += points::lip_closed_form(x_g, v_g, x_p, w, 0.01)
                .map(|r| r.0)
                .unwrap_or(0.0);
            acc += points::xcom_closed_form(x_ex, x_p, w, 0.01).unwrap_or(0.0);
            // Margins.
            acc += margin::margin(&bos, x_ex).unwrap_or(0.0);
            acc += margin::margin_toward(&bos, x_ex, v_g).unwrap_or(0.0);
            acc += margin::margin_lrwp(&bos, x_ex, x_rw).unwrap_or(0.0);
            let m2 = margin::margin_2d(&foot, &r_ex).unwrap_or(0.0);
            acc += m2 + margin::margin_2d(&oct, &r_ex).unwrap_or(0.0);
            acc += margin::margin_2d_along(&oct, &r_ex, &v2).unwrap_or(0.0);
            acc += margin::min_destabilizing_impulse(7.0, w, m2).unwrap_or(0.0);
            // Critical times.
            for ct in [
                critical::critical_time_printed(&bos, x_ex, v_g),
                critical::critical_time_exact(&bos, x_ex, x_p, w),
                critical::critical_time_first_order(&bos, x_ex, x_p, w),
                critical::critical_time_printed_lrwp(&bos, x_rw, x_ex, v_g),
                critical::critical_time_exact_lrwp(&bos, x_rw, x_ex, x_p, w),
                critical::critical_time_first_order_lrwp(&bos, x_rw, x_ex, x_p, w),
            ] {
                acc += ct.ok().and_then(|c| c.time()).unwrap_or(0.0);
            }
            // Classifier.
            let c = states::classify(&bos, x_g, x_ex, x_p).unwrap();
            acc += c.state as u8 as f64;
            let c = states::classify_along(&oct, &r_g, &r_ex, &Vec2::new(x_p, 0.0), &v2);
            acc += c.map(|c| c.state as u8 as f64).unwrap_or(0.0);
            // Region membership and boundary lines.
            acc += f64::from(u8::from(
                region::in_stability_region(&bos, x_g, v_g, w).unwrap_or(false),
            ));
            acc += f64::from(u8::from(
                region::in_stability_region_strict_shifted(&bos, 0.01, x_g, v_g, w)
                    .unwrap_or(false),
            ));
            acc += f64::from(u8::from(
                region::in_stability_region_2d(&foot, &r_ex).unwrap_or(false),
            ));
            acc += region::region_boundary_velocities(&bos, w, x_g)
                .map(|r| r.1)
                .unwrap_or(0.0);
            acc += region::lrwp_region(&bos, 2.0, 7.0, 9.81)
                .map(|r| r.max())
                .unwrap_or(0.0);
            acc += region::lrwp_region_2d(&foot, 2.0, 7.0, 9.81)
                .map(|p| p.area())
                .unwrap_or(0.0);
            acc += region::capture_region(x_p, 2.0, 7.0, 9.81)
                .map(|r| r.min())
                .unwrap_or(0.0);
            acc += region::capture_region_2d(&r_g, 2.0, 7.0, 9.81)
                .map(|p| p.area())
                .unwrap_or(0.0);
            // Error paths allocate nothing either.
            acc += points::xcom(f64::NAN, v_g, w).unwrap_or(0.0);
            acc += margin::margin_2d(&foot, &Vec2::new(f64::INFINITY, 0.0)).unwrap_or(0.0);
        }
        acc
    });
    assert!(acc.is_finite());
    assert_eq!(n, 0, "stability functions allocated {n} times");
}
