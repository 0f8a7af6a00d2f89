//! The cost of the input jumps' fronts (`src/rod/front.rs`) under the worst case they bound: a
//! staircase input, held between 1 ms communication points and changed at every one of them
//! (what every FMI 3.0 host feeds), over 2 s, the head acceleration read after every step. The
//! same run with the fronts switched off (the plain scheme) and on, interleaved, at N = 100 and
//! 1000 for the Maxwell rod and the standard linear solid; prints the fastest time per
//! communication step of each and the ratios. Asserts nothing about speed.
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

fn min(v: &[f64]) -> f64 {
    v.iter().copied().fold(f64::INFINITY, f64::min)
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let quick = args.iter().any(|a| a == "--quick");
    // `--cells N`: one grid only, e.g. for a profiler.
    let only: Option<u32> = args
        .iter()
        .position(|a| a == "--cells")
        .and_then(|i| args.get(i + 1)?.parse().ok());
    let reps = if quick { 5 } else { 21 };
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
    println!("# Staircase input (a jump at every 1 ms step, 2 s), {reps} runs of each, the fastest, and the median ratio of adjacent runs");
    println!(
        "{:>7} {:>9} {:>14} {:>14} {:>11} {:>13}",
        "cells", "material", "plain ns/step", "fronts ns/step", "ratio (min)", "ratio (pairs)"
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
            let (mut off, mut on, mut ratio) = (Vec::new(), Vec::new(), Vec::new());
            run(p, false);
            run(p, true);
            for _ in 0..reps {
                let (a, b) = (run(p, false), run(p, true));
                off.push(a);
                on.push(b);
                ratio.push(b / a);
            }
            // The machine may be shared: the fastest run of each is the least disturbed, and
            // the ratio of adjacent runs cancels slow drifts.
            let (off, on) = (min(&off), min(&on));
            let ratio = median(ratio);
            let name = match material {
                Material::Maxwell => "Maxwell",
                _ => "SLS",
            };
            println!(
                "{cells:>7} {name:>9} {off:14.1} {on:14.1} {:11.3} {ratio:13.3}",
                on / off
            );
        }
    }
}
