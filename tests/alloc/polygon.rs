//! Polygon queries used per tick.

use balance_core::Vec2;
use balance_testkit::allocations_in;
use balance_testkit::contacts::foot_bos;

#[test]
fn polygon_queries_do_not_allocate() {
    let bos = foot_bos();
    let (n, acc) = allocations_in(|| {
        let mut acc = 0.0;
        for k in 0..1000 {
            let r = Vec2::new(0.0001 * k as f64 - 0.05, 0.00003 * k as f64);
            acc += bos.signed_distance(&r);
            acc += bos.project(&r).x;
            acc += bos.distance_along(&r, &Vec2::new(1.0, 0.3)).unwrap_or(0.0);
            acc += f64::from(u8::from(bos.contains(&r)));
            acc += bos.enlarged(0.01).map(|p| p.area()).unwrap_or(0.0);
        }
        acc
    });
    assert!(acc.is_finite());
    assert_eq!(n, 0, "polygon queries allocated {n} times");
}
