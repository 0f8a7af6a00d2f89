//! The linear Maxwell rod's AVX2 cost per cell update at N = 100 and 1000: the median of 150
//! samples of about 2e6 cell updates each, under a 4.5 g input reached by a
//! 50 ms ramp (no jump, whose front the rod now tracks at a cost of its own: benches/jumps.rs). Written against the rod's
//! API as it was before the materials change too, so that `bench/before.sh` builds the same
//! probe at an older commit and compares the two builds. Prints `ns(100) ns(1000)`.

use std::hint::black_box;
use std::time::Instant;
use viscoelastic_spine::rod::{Kernel, Material, Rod, RodParams};

fn main() {
    let mut figures = Vec::new();
    for cells in [100u32, 1000] {
        let params = RodParams {
            cells,
            material: Material::Maxwell,
            ..RodParams::default()
        };
        let Ok(mut rod) = Rod::new(params) else {
            return eprintln!("invalid parameters");
        };
        rod.set_kernel(Kernel::Avx2);
        let dt = params.internal_step_size();
        let steps = (2e6 / f64::from(cells + 1)) as u64;
        let (g, rise) = (9.80665 * 4.5, 0.05);
        let ramped = rod.set_input(0.0, g / rise).is_ok()
            && rod.advance(rise).is_ok()
            && rod.set_input(g, 0.0).is_ok();
        if !ramped || rod.advance(dt * steps as f64).is_err() {
            return eprintln!("the rod failed");
        }
        let mut samples: Vec<f64> = (0..150)
            .map(|_| {
                let start = Instant::now();
                let ok = rod.advance(black_box(dt * steps as f64)).is_ok();
                let ns = start.elapsed().as_nanos() as f64;
                if ok {
                    ns / (steps as f64 * f64::from(cells + 1))
                } else {
                    f64::NAN
                }
            })
            .collect();
        samples.sort_by(f64::total_cmp);
        figures.push(format!("{:.4}", samples[samples.len() / 2]));
    }
    println!("{}", figures.join(" "));
}
