//! The cost of the input jumps' fronts (`src/rod/front.rs`) under the worst case they bound: a
//! staircase input, held between 1 ms communication points and changed at every one of them
//! (what every FMI 3.0 host feeds), over 2 s, the head acceleration read after every step. The
//! same run with the fronts switched off (the plain scheme) and on, two rods side by side timed
//! in alternating chunks, at N = 100 and 1000 for the Maxwell rod and the standard linear
//! solid; prints the time per communication step of each and the ratio. Asserts nothing about
//! speed.
//!
//! Run: `cargo bench --bench jumps` (add `-- --quick` for a short run, `--cells N` for one
//! grid).

#![allow(clippy::expect_used)]

use std::hint::black_box;
use std::time::Instant;
use viscoelastic_spine::rod::{Material, Rod, RodParams};

const G: f64 = 9.80665;
const H: f64 = 1e-3;
const T_END: f64 = 2.0;

/// The held value at communication point `k`: a 4.5 g plateau reached in 50 ms, with a slow
/// oscillation on top, so that the value changes at every point.
fn held(k: usize) -> f64 {
    let t = k as f64 * H;
    4.5 * G * (t / 0.05).min(1.0) * (1.0 + 0.2 * (6.0 * t).sin())
}

/// Communication steps timed at a time.
const CHUNK: usize = 50;

/// `reps` 2 s staircase runs of two rods side by side, the plain scheme's and the fronts',
/// timed in chunks of [`CHUNK`] steps, alternating: per chunk the fastest of the runs (the
/// least disturbed on a shared machine), summed; in ns per communication step.
fn paired(params: RodParams, reps: usize) -> (f64, f64) {
    let steps = (T_END / H) as usize;
    let chunks = steps / CHUNK;
    let mut best = vec![(f64::INFINITY, f64::INFINITY); chunks];
    let mut sum = 0.0;
    for _ in 0..reps {
        let mut rods = [false, true].map(|on| {
            let mut rod = Rod::new(params).expect("valid parameters");
            rod.set_jump_fronts(on);
            rod
        });
        for (c, b) in best.iter_mut().enumerate() {
            // Which one goes first alternates, so that neither inherits the caches.
            for v in [c % 2, 1 - c % 2] {
                let rod = &mut rods[v];
                let start = Instant::now();
                for k in c * CHUNK..(c + 1) * CHUNK {
                    rod.set_input(black_box(held(k)), 0.0)
                        .expect("finite input");
                    rod.advance(H).expect("finite step");
                    sum += rod.head_acceleration();
                }
                let ns = start.elapsed().as_nanos() as f64;
                if v == 0 {
                    b.0 = b.0.min(ns);
                } else {
                    b.1 = b.1.min(ns);
                }
            }
        }
    }
    black_box(sum);
    let total = |f: fn(&(f64, f64)) -> f64| best.iter().map(f).sum::<f64>() / steps as f64;
    (total(|b| b.0), total(|b| b.1))
}

/// One 2 s staircase run, in ns per communication step.
fn run(params: RodParams, fronts: bool) -> f64 {
    let mut rod = Rod::new(params).expect("valid parameters");
    rod.set_jump_fronts(fronts);
    let steps = (T_END / H) as usize;
    let mut sum = 0.0;
    let start = Instant::now();
    for k in 0..steps {
        rod.set_input(black_box(held(k)), 0.0)
            .expect("finite input");
        rod.advance(H).expect("finite step");
        sum += rod.head_acceleration();
    }
    let ns = start.elapsed().as_nanos() as f64;
    black_box(sum);
    ns / steps as f64
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let quick = args.iter().any(|a| a == "--quick");
    // `--cells N`: one grid only, e.g. for a profiler.
    let only: Option<u32> = args
        .iter()
        .position(|a| a == "--cells")
        .and_then(|i| args.get(i + 1)?.parse().ok());
    let reps = if quick { 3 } else { 15 };
    // `--profile on|off`: only that variant, 200 runs at N = 100 (for a profiler or a counter).
    if let Some(mode) = args
        .iter()
        .position(|a| a == "--profile")
        .and_then(|i| args.get(i + 1))
    {
        let p = RodParams::default();
        let t: f64 = (0..200).map(|_| run(p, mode == "on")).sum();
        println!("{mode}: {:.1} ns per step", t / 200.0);
        return;
    }
    println!(
        "# Staircase input (a jump at every 1 ms step, 2 s): {reps} runs, the plain scheme and the \
         fronts side by side in chunks of {CHUNK} steps, the fastest of each chunk summed"
    );
    println!(
        "{:>7} {:>9} {:>14} {:>14} {:>7}",
        "cells", "material", "plain ns/step", "fronts ns/step", "ratio"
    );
    for cells in [100u32, 1000]
        .into_iter()
        .filter(|c| only.map_or(true, |o| o == *c))
    {
        for material in [Material::Maxwell, Material::StandardLinearSolid] {
            let p = RodParams {
                material,
                cells,
                ..RodParams::default()
            };
            let (off, on) = paired(p, reps);
            let name = match material {
                Material::Maxwell => "Maxwell",
                _ => "SLS",
            };
            println!("{cells:>7} {name:>9} {off:14.1} {on:14.1} {:7.3}", on / off);
        }
    }
}
