//! The Maxwell rod against its exact solution (the telegraph equation's reflection expansion in
//! `common::exact`, derived and checked independently of the solver): accuracy at N = 100 and the
//! measured order of convergence for the paper's 4.5 g ramp.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod common;

use common::drive::{grid_walk, paper, G};
use common::exact::{maxwell_head_acceleration, maxwell_stress, PiecewiseLinear};
use viscoelastic_spine::rod::{Material, Rod};

const PLATEAU: f64 = 4.5 * G;
const RISE: f64 = 0.05;
const T_END: f64 = 0.3;

/// Max errors of head acceleration (of A), hip and mid-spine stress (of rho A L) over the grid
/// times that are multiples of `tau / 25` (common to every N that is a multiple of 25).
fn errors(cells: u32) -> (f64, f64, f64) {
    let p = paper(Material::Maxwell, cells);
    let (rho, e, mu, l) = (p.density, p.youngs_modulus, 1.0 / p.viscosity, p.length);
    let g = PiecewiseLinear::ramp(PLATEAU, RISE);
    let stride = u64::from(cells / 25);
    let steps = (T_END / p.internal_step_size()).floor() as u64;
    let mid = cells as usize / 2;
    let mut rod = Rod::new(p).unwrap();
    let (mut eh, mut e0, mut em) = (0.0f64, 0.0f64, 0.0f64);
    grid_walk(&mut rod, &g, steps, |rod, k| {
        if k % stride != 0 {
            return;
        }
        let t = rod.grid_time();
        let head = maxwell_head_acceleration(&g, rho, e, mu, l, t);
        let s0 = maxwell_stress(&g, rho, e, mu, l, 0.0, t);
        let sm = maxwell_stress(&g, rho, e, mu, l, 0.5 * l, t);
        eh = eh.max((rod.outputs().head_acceleration - head).abs());
        e0 = e0.max((rod.stress_profile()[0] - s0).abs());
        em = em.max((rod.stress_profile()[mid] - sm).abs());
    });
    let scale = rho * PLATEAU * l;
    (eh / PLATEAU, e0 / scale, em / scale)
}

#[test]
fn paper_ramp_at_100_cells_meets_the_accuracy_targets() {
    let (eh, e0, em) = errors(100);
    println!("N = 100: head {eh:.3e} of A, hip stress {e0:.3e}, mid stress {em:.3e} of rho A L");
    assert!(eh <= 1e-5, "head acceleration error {eh:e} of the plateau");
    assert!(e0 <= 1e-4, "hip stress error {e0:e} of rho A L");
    assert!(em <= 1e-4, "mid-spine stress error {em:e} of rho A L");
}

#[test]
fn converges_at_second_order() {
    let ns = [25u32, 50, 100, 200, 400];
    let errs: Vec<(f64, f64, f64)> = ns.iter().map(|&n| errors(n)).collect();
    for (w, n) in errs.windows(2).zip(ns.windows(2)) {
        let order = |a: f64, b: f64| (a / b).log2();
        let (oh, o0, om) = (
            order(w[0].0, w[1].0),
            order(w[0].1, w[1].1),
            order(w[0].2, w[1].2),
        );
        println!(
            "N {} -> {}: order head {oh:.3}, hip stress {o0:.3}, mid stress {om:.3}",
            n[0], n[1]
        );
        assert!(
            oh >= 1.9,
            "head acceleration order {oh} from N = {} to {}",
            n[0],
            n[1]
        );
        assert!(
            o0 >= 1.9,
            "hip stress order {o0} from N = {} to {}",
            n[0],
            n[1]
        );
        assert!(
            om >= 1.9,
            "mid stress order {om} from N = {} to {}",
            n[0],
            n[1]
        );
    }
}

#[test]
fn maxwell_rod_damps_the_elastic_overshoot() {
    // The dashpot takes energy out of the wave: the Maxwell peak is below the elastic one. The
    // elastic head reaches exactly twice the plateau here (the ramp ends before the first
    // reflection from the base returns, Y < 2 L / c), and never more.
    let g = PiecewiseLinear::ramp(PLATEAU, RISE);
    let mut peaks = Vec::new();
    for material in [Material::Elastic, Material::Maxwell] {
        let p = paper(material, 100);
        let steps = (T_END / p.internal_step_size()) as u64;
        let mut rod = Rod::new(p).unwrap();
        grid_walk(&mut rod, &g, steps, |_, _| {});
        peaks.push(rod.peaks().head_acceleration);
    }
    assert!(
        peaks[1] < peaks[0],
        "Maxwell {} vs elastic {}",
        peaks[1],
        peaks[0]
    );
    assert!(
        (peaks[0] - 2.0 * PLATEAU).abs() <= 1e-12 * PLATEAU,
        "elastic peak {}",
        peaks[0]
    );
    assert!(peaks[1] > PLATEAU, "Maxwell peak {}", peaks[1]);
}
