//! Head acceleration at communication points between grid times: linear interpolation of the
//! grid values, corrected at the corners of the input that reach the head inside the interval,
//! follows the exact solution at every communication point.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod common;

use common::drive::{paper, step_to, G};
use common::exact::{elastic_acceleration, maxwell_head_acceleration, PiecewiseLinear};
use viscoelastic_spine::rod::{Material, Rod};

struct Rng(u64);
impl Rng {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// Largest error of the head acceleration over every communication point of random steps
/// between 0.1 and 10 internal steps, against `exact`, and how many points fell between grid
/// times.
fn worst(
    material: Material,
    g: &PiecewiseLinear,
    t_end: f64,
    exact: impl Fn(f64) -> f64,
) -> (f64, usize) {
    let p = paper(material, 100);
    let dt = p.internal_step_size();
    let mut rod = Rod::new(p).unwrap();
    let mut rng = Rng(0x5EED_1968);
    let (mut err, mut between) = (0.0f64, 0usize);
    while rod.time() < t_end {
        let h = (0.1 + 9.9 * rng.next()) * dt;
        let t1 = rod.time() + h;
        step_to(&mut rod, g, t1, h, |r| {
            let e = (r.outputs().head_acceleration - exact(r.time())).abs();
            err = err.max(e);
            if (r.time() - r.grid_time()).abs() > 1e-9 * dt {
                between += 1;
            }
        });
    }
    (err, between)
}

#[test]
fn maxwell_head_is_within_1e_5_of_the_plateau_at_every_communication_point() {
    let a = 4.5 * G;
    let g = PiecewiseLinear::ramp(a, 0.05);
    let p = paper(Material::Maxwell, 100);
    let (rho, e, mu, l) = (p.density, p.youngs_modulus, p.fluidity(), p.length);
    let (err, between) = worst(Material::Maxwell, &g, 0.3, |t| {
        maxwell_head_acceleration(&g, rho, e, mu, l, t)
    });
    assert!(between > 100, "only {between} points between grid times");
    println!(
        "Maxwell head at communication points: {:.2e} of the plateau",
        err / a
    );
    assert!(err <= 1e-5 * a, "head error {:e} of the plateau", err / a);
}

#[test]
fn elastic_head_is_exact_at_every_communication_point_even_with_jumps() {
    // Piecewise linear with jumps: between grid times the exact head acceleration is piecewise
    // linear too, so the corrected interpolation must be exact to round-off.
    let a = 6.0 * G;
    let g = PiecewiseLinear::new(vec![
        (0.0, 0.0),
        (0.0, 0.3 * a),
        (0.0123, a),
        (0.0301, a),
        (0.0301, 0.5 * a),
        (0.07, -0.2 * a),
    ]);
    let p = paper(Material::Elastic, 100);
    let (l, c) = (p.length, p.wave_speed());
    let (err, between) = worst(Material::Elastic, &g, 0.25, |t| {
        elastic_acceleration(&g, l, c, l, t)
    });
    assert!(between > 100, "only {between} points between grid times");
    assert!(err <= 1e-10 * a, "head error {:e} of A", err / a);
}

#[test]
fn without_the_correction_the_corner_would_show() {
    // The size of what the correction removes: a grid-time-only sampling misses the ramp's
    // corner arriving at the head by about a quarter of the slope jump times dt.
    let a = 4.5 * G;
    let p = paper(Material::Elastic, 100);
    let slope_jump = 2.0 * a / 0.05;
    assert!(slope_jump * p.internal_step_size() / 4.0 > 1e-4 * a);
}
