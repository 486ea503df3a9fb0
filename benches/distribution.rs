//! Criterion benches of the noniterative body-wrench distribution (5.10):
//! DCM-GI with two feet (issue target <= 0.15 us median; the chapter's
//! Table 5.3 text reports 1.62 us), VRP-GI, the plain pseudoinverse and the
//! ZMP distributor, on the HOAP-2 feet 80 mm apart.

use balance_core::contact::{ContactSet, Wrench};
use balance_core::distribution::{DcmGi, DcmGiSettings, pseudoinverse, vrp_gi, zmp_distributor};
use balance_core::{GRAVITY, Vec3};
use balance_testkit::contacts::{self, HALF_STANCE};
use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;

fn distribution(c: &mut Criterion) {
    let feet: ContactSet<4> = contacts::feet(HALF_STANCE);
    let body = Wrench::new(3.0, -1.0, 7.0 * GRAVITY, 0.2, -0.1, 0.05);
    let r_c = Vec3::new(0.01, -0.01, 0.279);
    let r_x = Vec3::new(0.015, -0.02, 0.279);
    let gi = DcmGi::new(DcmGiSettings::default()).expect("default settings");
    c.bench_function("dcm_gi_2contacts", |b| {
        b.iter(|| gi.distribute(black_box(&feet), black_box(&body), &r_c, black_box(&r_x)))
    });
    let r_vrp = Vec3::new(0.015, -0.02, 0.0);
    c.bench_function("vrp_gi_2contacts", |b| {
        b.iter(|| vrp_gi(black_box(&feet), black_box(&body), &r_c, black_box(&r_vrp)))
    });
    c.bench_function("pseudoinverse_2contacts", |b| {
        b.iter(|| pseudoinverse(black_box(&feet), black_box(&body), &r_c))
    });
    // The ZMP distributor takes exactly two feet: a set of capacity two (the
    // output holds one wrench per slot; with the capacity-4 set above it
    // writes four, about 10 ns more).
    let two: ContactSet<2> = contacts::feet(HALF_STANCE);
    c.bench_function("zmp_distributor_2feet", |b| {
        b.iter(|| zmp_distributor(black_box(&two), black_box(&body), &r_c))
    });
}

criterion_group!(benches, distribution);
criterion_main!(benches);
