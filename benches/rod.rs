//! Core throughput: nanoseconds per cell update (one node advanced by one internal step, with
//! both characteristic pairs, the compression, the peaks and the strain), for N = 10 ... 10000,
//! every material, and the Maxwell rod and the standard linear solid with the rate-dependent
//! dashpot (`Cross0.5`, `Cross0.8`, `SLSCross0.5`, `SLSCross0.8`), portable and AVX2 kernels;
//! then those against the linear Maxwell rod of the same run, at N = 100 and 1000, with the
//! issue's cost targets; then the spread over heap layouts; then the cost of a head mass;
//! then, at N = 100 and 1000, a plain C loop of each scheme (`benches/reference/loops.c`,
//! compiled here with `gcc -O3 -mavx2 -ffp-contract=off`) as the reference, with the ratios.
//! Prints tables; asserts nothing about speed.
//!
//! Run: `cargo bench --bench rod` (add `-- --quick` for a short run, `--only NAME` for one
//! material).

#![allow(clippy::expect_used)]

mod reference;

use std::hint::black_box;
use std::time::Instant;
use viscoelastic_spine::rod::{Kernel, Material, Rod, RodParams};

/// Median of `reps` timings of `steps` internal steps, in ns per cell update.
pub(crate) fn ns_per_cell_update(
    params: RodParams,
    kernel: Kernel,
    steps: u64,
    reps: usize,
) -> f64 {
    let mut rod = Rod::new(params).expect("valid parameters");
    rod.set_kernel(kernel);
    rod.set_input(9.80665 * 4.5, 0.0).expect("finite input");
    let dt = params.internal_step_size();
    let nodes = f64::from(params.cells + 1);
    // Warm up caches and the branch predictor.
    rod.advance(dt * steps as f64 / 4.0).expect("finite step");
    let mut samples: Vec<f64> = (0..reps)
        .map(|_| {
            let start = Instant::now();
            // One communication step spanning `steps` internal steps: the per-step work is
            // what is measured, not the per-communication-point work.
            rod.advance(black_box(dt * steps as f64))
                .expect("finite step");
            let ns = start.elapsed().as_nanos() as f64;
            ns / (steps as f64 * nodes)
        })
        .collect();
    black_box(rod.outputs());
    samples.sort_by(f64::total_cmp);
    samples[samples.len() / 2]
}

fn main() {
    let quick = std::env::args().any(|a| a == "--quick");
    // `--only NAME`: one material (as printed) only, e.g. for a profiler.
    let args: Vec<String> = std::env::args().collect();
    let only = args
        .iter()
        .position(|a| a == "--only")
        .and_then(|i| args.get(i + 1).cloned());
    let budget = if quick { 2e6 } else { 2e7 }; // cell updates per sample
    let reps = if quick { 5 } else { 15 };
    println!("# Rod core throughput (median of {reps} samples, ns per cell update)");
    println!(
        "# kernels: detected {:?}; elastic and Maxwell use the same update, the standard \
         linear solid adds a memory field",
        Kernel::detect()
    );
    println!(
        "{:>7} {:>11} {:>10} {:>10}",
        "N", "material", "portable", "avx2"
    );
    // The materials, then the Maxwell rod with the rate-dependent dashpot (rateDependentViscosity,
    // halfViscosityStrainRate 1 /s) at the default exponent 0.5 (a square root) and at 0.8 (a
    // power from the project's own exp and ln).
    let laws: Vec<(Material, Option<f64>)> = Material::ALL
        .into_iter()
        .map(|m| (m, None))
        .chain([
            (Material::Maxwell, Some(0.5)),
            (Material::Maxwell, Some(0.8)),
            (Material::StandardLinearSolid, Some(0.5)),
            (Material::StandardLinearSolid, Some(0.8)),
        ])
        .collect();
    let mut rows = Vec::new();
    for cells in [10u32, 100, 1000, 10000] {
        for &(material, exponent) in &laws {
            let params = RodParams {
                cells,
                material,
                rate_dependent_viscosity: exponent.is_some(),
                viscosity_rate_exponent: exponent.unwrap_or(0.5),
                ..RodParams::default()
            };
            let steps = (budget / f64::from(cells + 1)).max(100.0) as u64;
            let name = match (material, exponent) {
                (Material::StandardLinearSolid, Some(n)) => format!("SLSCross{n}"),
                (_, Some(n)) => format!("Cross{n}"),
                (Material::StandardLinearSolid, _) => "SLS".to_string(),
                (m, _) => format!("{m:?}"),
            };
            if only.as_ref().is_some_and(|o| *o != name) {
                continue;
            }
            let portable = ns_per_cell_update(params, Kernel::Portable, steps, reps);
            let column = |kernel: Kernel| {
                if kernel <= Kernel::detect() {
                    format!("{:10.3}", ns_per_cell_update(params, kernel, steps, reps))
                } else {
                    format!("{:>10}", "n/a")
                }
            };
            let avx2 = column(Kernel::Avx2);
            println!("{cells:>7} {name:>11} {portable:10.3} {avx2}");
            rows.push((cells, name, portable, avx2.trim().parse::<f64>().ok()));
        }
    }
    rate_dependence(&rows);
    heap_layouts(budget, reps, only.as_deref());
    head_mass(budget, reps, only.as_deref());
    reference::compare(budget, reps);
}

/// The rate-dependent dashpot's cost per cell update over the linear Maxwell rod's, from the
/// rows `(N, name, portable, avx2)` of the same run, each kernel against itself, with the
/// issue's targets (at most 3 times for the exponent 0.5, 10 times for the others).
fn rate_dependence(rows: &[(u32, String, f64, Option<f64>)]) {
    println!(
        "\n# The rate-dependent dashpot over the linear Maxwell rod, per cell update (same run)"
    );
    println!(
        "{:>7} {:>11} {:>9} {:>9} {:>7} {:>9}",
        "N", "material", "portable", "avx2", "target", "verdict"
    );
    for cells in [100u32, 1000] {
        let Some(base) = rows.iter().find(|r| r.0 == cells && r.1 == "Maxwell") else {
            continue;
        };
        for r in rows
            .iter()
            .filter(|r| r.0 == cells && r.1.contains("Cross"))
        {
            let target = if r.1.ends_with("0.5") { 3.0 } else { 10.0 };
            let portable = r.2 / base.2;
            let avx2 = r.3.zip(base.3).map(|(a, b)| a / b);
            // The verdict on the kernel the rod runs (AVX2 where the CPU has it).
            let ratio = avx2.unwrap_or(portable);
            let verdict = if ratio <= target { "met" } else { "not met" };
            let avx2 = avx2.map_or("n/a".to_string(), |a| format!("{a:.2}"));
            println!(
                "{cells:>7} {:>11} {portable:>9.2} {avx2:>9} {target:>7} {verdict:>9}",
                r.1
            );
        }
    }
}

/// The cost per cell update over heap layouts: where the allocator puts the rod's 10 to 24
/// arrays decides how often a load and an earlier store a multiple of 4 KiB apart stall each
/// other (4K aliasing), so one binary gives different figures in different processes. Before
/// each rod, a set of other allocations of a given count shifts its arrays; the table gives the
/// smallest and largest median over those layouts (AVX2 kernel), and the ratios of the
/// smallest to the linear Maxwell rod's.
fn heap_layouts(budget: f64, reps: usize, only: Option<&str>) {
    let kernel = Kernel::Avx2.supported();
    println!(
        "\n# Heap layouts: {kernel:?} kernel, ns per cell update, smallest and largest over 8 \
         layouts"
    );
    println!(
        "{:>7} {:>11} {:>9} {:>9} {:>14}",
        "N", "material", "smallest", "largest", "/ Maxwell (sm)"
    );
    for cells in [100u32, 1000] {
        let laws = [
            ("Maxwell", Material::Maxwell, false),
            ("SLS", Material::StandardLinearSolid, false),
            ("Cross0.5", Material::Maxwell, true),
            ("SLSCross0.5", Material::StandardLinearSolid, true),
        ];
        let mut base = None;
        for (name, material, rate) in laws {
            if only.is_some_and(|o| o != name) {
                continue;
            }
            let params = RodParams {
                cells,
                material,
                rate_dependent_viscosity: rate,
                ..RodParams::default()
            };
            let steps = (budget / f64::from(cells + 1)).max(100.0) as u64;
            let mut figures: Vec<f64> = [0usize, 1, 8, 64, 100, 512, 1000, 4096]
                .into_iter()
                .map(|count| {
                    let shift: Vec<Vec<f64>> = (0..count).map(|i| vec![0.0; 1 + i % 200]).collect();
                    let ns = ns_per_cell_update(params, kernel, steps, reps);
                    black_box(shift);
                    ns
                })
                .collect();
            figures.sort_by(f64::total_cmp);
            let (lo, hi) = (figures[0], figures[figures.len() - 1]);
            if name == "Maxwell" {
                base = Some(lo);
            }
            // The ratio with its " x" (or "-" without the Maxwell rod's row, under `--only`), so
            // that no parser of the other tables reads this row.
            let ratio = base.map_or("-".to_string(), |b| format!("{:.2} x", lo / b));
            println!("{cells:>7} {name:>11} {lo:9.3} {hi:9.3} {ratio:>14}");
        }
    }
}

/// The cost of a head mass (its closure runs once per internal step): each material with and
/// without a 5 kg head, at N = 100 and 1000, AVX2 kernel.
fn head_mass(budget: f64, reps: usize, only: Option<&str>) {
    println!("\n# A 5 kg head mass, AVX2 kernel, ns per cell update");
    println!(
        "{:>7} {:>9} {:>10} {:>10}",
        "N", "material", "free end", "5 kg head"
    );
    for cells in [100u32, 1000] {
        for material in Material::ALL {
            let name = match material {
                Material::StandardLinearSolid => "SLS".to_string(),
                m => format!("{m:?}"),
            };
            if only.is_some_and(|o| o != name) {
                continue;
            }
            let free = RodParams {
                cells,
                material,
                ..RodParams::default()
            };
            let headed = RodParams {
                head_mass: 5.0,
                ..free
            };
            let steps = (budget / f64::from(cells + 1)).max(100.0) as u64;
            let kernel = Kernel::Avx2.supported();
            let a = ns_per_cell_update(free, kernel, steps, reps);
            let b = ns_per_cell_update(headed, kernel, steps, reps);
            println!("{cells:>7} {name:>9} {a:10.3} {b:10.3}");
        }
    }
}
