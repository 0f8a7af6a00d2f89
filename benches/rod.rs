//! Core throughput: nanoseconds per cell update (one node advanced by one internal step, with
//! both characteristic pairs, the compression, the peaks and the strain), for N = 10 ... 10000,
//! every material, and the Maxwell rod and the standard linear solid with the rate-dependent
//! dashpot (`Cross0.5`, `Cross0.8`, `SLSCross0.5`, `SLSCross0.8`), portable and AVX2 kernels;
//! then each against the linear Maxwell rod of the same rounds, at every N, and the issue's
//! cost targets at N = 100 and 1000; then the spread over heap layouts; then the cost of a head
//! mass; then, at N = 100 and 1000, a plain C loop of each scheme (`benches/reference/loops.c`,
//! compiled here with `gcc -O3 -mavx2 -ffp-contract=off`) as the reference, with the ratios.
//! Prints tables; asserts nothing about speed.
//!
//! # Method
//!
//! On a shared (virtual) machine the speed of one process changes by up to 1.6 times for
//! stretches of a fraction of a second to seconds, whatever it runs: one rod timed for a few
//! seconds in a row shows it. So nothing is timed in one block: every table's cases are
//! prepared (built and warmed up) first, then sampled in rounds (`sample_rounds`): each round
//! visits every case in turn, and a case compared with another (a law with the linear Maxwell
//! rod on the same kernel, a head mass with the free end, a rod with its C loop) takes its
//! sample right next to one of that base's. A figure is the median of a case's samples; a ratio
//! is the median over the rounds of the ratio of such a pair of samples, taken within tens of
//! milliseconds of each other. That reduces the drift's share of a ratio; it does not remove
//! it (two tables of one run still give one ratio some 10 % apart).
//!
//! Run: `cargo bench --bench rod` (add `-- --quick` for a short run, `--only NAME` for one
//! material).

#![allow(clippy::expect_used)]

mod reference;

use std::hint::black_box;
use std::time::Instant;
use viscoelastic_spine::rod::{Kernel, Material, Rod, RodParams};

/// One timed case: each call takes one sample and returns its ns per cell update.
pub(crate) type Case<'a> = Box<dyn FnMut() -> f64 + 'a>;

/// A rod of `params` on `kernel` under a 4.5 g input reached by a 50 ms ramp (no jump, so no
/// jump's front: `benches/jumps.rs` times those), warmed up (caches, branch predictor), whose
/// samples span `steps` internal steps in one communication step each: the per-step work is
/// what is measured, not the per-communication-point work.
pub(crate) fn rod_case(params: RodParams, kernel: Kernel, steps: u64) -> Case<'static> {
    let mut rod = Rod::new(params).expect("valid parameters");
    rod.set_kernel(kernel);
    let (g, rise) = (9.80665 * 4.5, 0.05);
    rod.set_input(0.0, g / rise).expect("finite input");
    rod.advance(rise).expect("finite step");
    rod.set_input(g, 0.0).expect("finite input");
    let dt = params.internal_step_size();
    let nodes = f64::from(params.cells + 1);
    rod.advance(dt * steps as f64 / 4.0).expect("finite step");
    // The velocity pair's deferred steps of the warm-up, before the first timed sample.
    black_box(rod.outputs());
    Box::new(move || {
        let start = Instant::now();
        rod.advance(black_box(dt * steps as f64))
            .expect("finite step");
        let ns = start.elapsed().as_nanos() as f64;
        black_box(rod.outputs());
        ns / (steps as f64 * nodes)
    })
}

/// Samples taken in rounds, per case: its own, and those of its base taken next to them.
pub(crate) struct Rounds {
    pub own: Vec<Vec<f64>>,
    pub base: Vec<Vec<f64>>,
}

impl Rounds {
    /// Case `i`'s samples.
    pub fn of(&self, i: usize) -> &[f64] {
        &self.own[i]
    }

    /// Case `i` over its base: the median of the ratios of the samples taken next to each other.
    pub fn ratio(&self, i: usize) -> f64 {
        paired(&self.own[i], &self.base[i])
    }
}

/// Samples every case over `rounds` rounds, each case compared with the case `bases[i]` (`i`
/// itself for a base): each round visits the cases in turn, starting from case `round % len`;
/// a base takes one sample, any other case one sample right next to one of its base's (the
/// base first in even rounds, second in odd ones), so that a ratio compares two samples taken
/// within milliseconds of each other.
pub(crate) fn sample_rounds(cases: &mut [Case<'_>], bases: &[usize], rounds: usize) -> Rounds {
    let len = cases.len();
    assert_eq!(bases.len(), len);
    let mut r = Rounds {
        own: vec![Vec::with_capacity(rounds); len],
        base: vec![Vec::with_capacity(rounds); len],
    };
    for round in 0..rounds {
        for k in 0..len {
            let i = (round + k) % len;
            let b = bases[i];
            if b == i {
                r.own[i].push(cases[i]());
                continue;
            }
            let (x, y) = if round % 2 == 0 {
                let y = cases[b]();
                (cases[i](), y)
            } else {
                let x = cases[i]();
                (x, cases[b]())
            };
            r.own[i].push(x);
            r.base[i].push(y);
        }
    }
    r
}

/// The median of `values` (not empty).
pub(crate) fn median(values: impl IntoIterator<Item = f64>) -> f64 {
    let mut v: Vec<f64> = values.into_iter().collect();
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// The median of the ratios `a[k] / b[k]` (samples taken next to each other).
pub(crate) fn paired(a: &[f64], b: &[f64]) -> f64 {
    median(a.iter().zip(b).map(|(x, y)| x / y))
}

/// How much to measure: cell updates per sample and rounds.
#[derive(Clone, Copy)]
pub(crate) struct Budget {
    pub cells_per_sample: f64,
    pub rounds: usize,
}

impl Budget {
    /// Internal steps per sample at N = `cells`.
    pub fn steps(&self, cells: u32) -> u64 {
        (self.cells_per_sample / f64::from(cells + 1)).max(100.0) as u64
    }
}

/// The printed name of a material, with the rate-dependent dashpot's exponent.
fn name(material: Material, exponent: Option<f64>) -> String {
    match (material, exponent) {
        (Material::StandardLinearSolid, Some(n)) => format!("SLSCross{n}"),
        (_, Some(n)) => format!("Cross{n}"),
        (Material::StandardLinearSolid, _) => "SLS".to_string(),
        (m, _) => format!("{m:?}"),
    }
}

/// The rod parameters of a law at N = `cells`.
fn params(cells: u32, material: Material, exponent: Option<f64>) -> RodParams {
    RodParams {
        cells,
        material,
        rate_dependent_viscosity: exponent.is_some(),
        viscosity_rate_exponent: exponent.unwrap_or(0.5),
        ..RodParams::default()
    }
}

fn main() {
    let quick = std::env::args().any(|a| a == "--quick");
    // `--only NAME`: one material (as printed) only, e.g. for a profiler.
    let args: Vec<String> = std::env::args().collect();
    let only = args
        .iter()
        .position(|a| a == "--only")
        .and_then(|i| args.get(i + 1).cloned());
    let budget = if quick {
        Budget {
            cells_per_sample: 5e5,
            rounds: 9,
        }
    } else {
        Budget {
            cells_per_sample: 2e6,
            rounds: 41,
        }
    };
    println!(
        "# Rod core throughput (median of {} samples in rounds, ns per cell update)",
        budget.rounds
    );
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
        .filter(|&(m, x)| {
            only.as_ref().map_or(true, |o| {
                *o == name(m, x) || m == Material::Maxwell && x.is_none()
            })
        })
        .collect();
    let mut ratios = Vec::new();
    for cells in [10u32, 100, 1000, 10000] {
        let table = throughput(cells, &laws, budget);
        for row in &table {
            let avx2 = row
                .avx2
                .map_or(format!("{:>10}", "n/a"), |x| format!("{x:10.3}"));
            let shown = only.as_ref().map_or(true, |o| *o == row.name);
            if shown {
                println!("{cells:>7} {:>11} {:10.3} {avx2}", row.name, row.portable);
            }
        }
        ratios.push((cells, table));
    }
    print_ratios(&ratios);
    rate_dependence(&ratios);
    heap_layouts(budget, only.as_deref());
    head_mass(budget, only.as_deref());
    reference::compare(budget);
}

/// One row of the throughput table: the medians, and the paired ratios to the linear Maxwell
/// rod on the same kernel.
struct Row {
    name: String,
    portable: f64,
    avx2: Option<f64>,
    ratio_portable: f64,
    ratio_avx2: Option<f64>,
}

/// Every law at N = `cells` on both kernels, in rounds, each next to the linear Maxwell rod on
/// its kernel.
fn throughput(cells: u32, laws: &[(Material, Option<f64>)], budget: Budget) -> Vec<Row> {
    let steps = budget.steps(cells);
    let avx2 = Kernel::Avx2 <= Kernel::detect();
    let kernels: Vec<Kernel> = if avx2 {
        vec![Kernel::Portable, Kernel::Avx2]
    } else {
        vec![Kernel::Portable]
    };
    let mut cases: Vec<Case> = Vec::new();
    for &(material, exponent) in laws {
        for &kernel in &kernels {
            cases.push(rod_case(params(cells, material, exponent), kernel, steps));
        }
    }
    let per = kernels.len();
    let base = laws
        .iter()
        .position(|&(m, x)| m == Material::Maxwell && x.is_none())
        .expect("the Maxwell rod is measured");
    // Case `law * per + kernel` against the Maxwell rod on the same kernel.
    let bases: Vec<usize> = (0..cases.len()).map(|c| base * per + c % per).collect();
    let r = sample_rounds(&mut cases, &bases, budget.rounds);
    laws.iter()
        .enumerate()
        .map(|(i, &(material, exponent))| {
            let ratio = |k: usize| {
                let c = i * per + k;
                if bases[c] == c {
                    1.0
                } else {
                    r.ratio(c)
                }
            };
            Row {
                name: name(material, exponent),
                portable: median(r.of(i * per).iter().copied()),
                avx2: avx2.then(|| median(r.of(i * per + 1).iter().copied())),
                ratio_portable: ratio(0),
                ratio_avx2: avx2.then(|| ratio(1)),
            }
        })
        .collect()
}

/// Every law over the linear Maxwell rod, as paired ratios.
fn print_ratios(tables: &[(u32, Vec<Row>)]) {
    println!(
        "\n# Each law over the linear Maxwell rod, per cell update: the median of the ratios of \
         samples in the same round, each kernel against itself"
    );
    println!(
        "{:>7} {:>11} {:>9} {:>9} {:>6}",
        "N", "material", "portable", "avx2", "ratio"
    );
    for (cells, rows) in tables {
        for r in rows {
            let avx2 = r
                .ratio_avx2
                .map_or("n/a".to_string(), |a| format!("{a:.3}"));
            // The trailing word keeps the throughput table's parser off these rows.
            println!(
                "{cells:>7} {:>11} {:>9.3} {avx2:>9} {:>6}",
                r.name, r.ratio_portable, "ratio"
            );
        }
    }
}

/// The rate-dependent dashpot's paired ratios to the linear Maxwell rod at N = 100 and 1000,
/// with the targets (at most 3 times for the exponent 0.5, 10 times for the others).
fn rate_dependence(tables: &[(u32, Vec<Row>)]) {
    println!(
        "\n# The rate-dependent dashpot over the linear Maxwell rod, per cell update (paired, \
         as above)"
    );
    println!(
        "{:>7} {:>11} {:>9} {:>9} {:>7} {:>9}",
        "N", "material", "portable", "avx2", "target", "verdict"
    );
    for (cells, rows) in tables.iter().filter(|t| t.0 == 100 || t.0 == 1000) {
        for r in rows.iter().filter(|r| r.name.contains("Cross")) {
            let target = if r.name.ends_with("0.5") { 3.0 } else { 10.0 };
            // The verdict on the kernel the rod runs (AVX2 where the CPU has it).
            let ratio = r.ratio_avx2.unwrap_or(r.ratio_portable);
            let verdict = if ratio <= target { "met" } else { "not met" };
            let avx2 = r
                .ratio_avx2
                .map_or("n/a".to_string(), |a| format!("{a:.2}"));
            println!(
                "{cells:>7} {:>11} {:>9.2} {avx2:>9} {target:>7} {verdict:>9}",
                r.name, r.ratio_portable
            );
        }
    }
}

/// The cost per cell update over heap layouts: where the allocator puts the rod's 10 to 24
/// arrays decides how often a load and an earlier store a multiple of 4 KiB apart stall each
/// other (4K aliasing). Before each rod, a further set of allocations of a given count (kept
/// alive, so the shifts add up) moves its arrays; the eight rods of one law, all alive at once,
/// are sampled in rounds, each next to a linear Maxwell rod built first. The table gives the
/// smallest and the largest median over the layouts (AVX2 kernel; the spread includes the
/// sampling's own noise), and the paired ratios of those two layouts to that Maxwell rod.
fn heap_layouts(budget: Budget, only: Option<&str>) {
    let kernel = Kernel::Avx2.supported();
    println!(
        "\n# Heap layouts: {kernel:?} kernel, ns per cell update, smallest and largest median \
         over 8 layouts, in rounds"
    );
    println!(
        "{:>7} {:>11} {:>9} {:>9} {:>16}",
        "N", "material", "smallest", "largest", "/ Maxwell (sm-lg)"
    );
    let laws = [
        (Material::Maxwell, None),
        (Material::StandardLinearSolid, None),
        (Material::Maxwell, Some(0.5)),
        (Material::StandardLinearSolid, Some(0.5)),
    ];
    for cells in [100u32, 1000] {
        for (material, exponent) in laws {
            let law = name(material, exponent);
            if only.is_some_and(|o| o != law) {
                continue;
            }
            let steps = budget.steps(cells);
            let mut shifts = Vec::new();
            let mut cases: Vec<Case> = vec![rod_case(
                params(cells, Material::Maxwell, None),
                kernel,
                steps,
            )];
            for count in [0usize, 1, 8, 64, 100, 512, 1000, 4096] {
                shifts.push(
                    (0..count)
                        .map(|i| vec![0.0; 1 + i % 200])
                        .collect::<Vec<_>>(),
                );
                cases.push(rod_case(params(cells, material, exponent), kernel, steps));
            }
            let bases = vec![0; cases.len()];
            let r = sample_rounds(&mut cases, &bases, budget.rounds);
            black_box(shifts);
            let medians: Vec<f64> = (1..cases.len())
                .map(|k| median(r.of(k).iter().copied()))
                .collect();
            let lo = (0..medians.len())
                .min_by(|&a, &b| medians[a].total_cmp(&medians[b]))
                .unwrap_or(0);
            let hi = (0..medians.len())
                .max_by(|&a, &b| medians[a].total_cmp(&medians[b]))
                .unwrap_or(0);
            let ratio = |k: usize| r.ratio(1 + k);
            // The ratios with their " x", so that no parser of the other tables reads this row.
            println!(
                "{cells:>7} {law:>11} {:9.3} {:9.3} {:>16}",
                medians[lo],
                medians[hi],
                format!("{:.2}-{:.2} x", ratio(lo), ratio(hi))
            );
        }
    }
}

/// The cost of a head mass (its closure runs once per internal step): each material with and
/// without a 5 kg head, at N = 100 and 1000, AVX2 kernel, in rounds.
fn head_mass(budget: Budget, only: Option<&str>) {
    println!("\n# A 5 kg head mass, AVX2 kernel, ns per cell update (in rounds; paired ratio)");
    println!(
        "{:>7} {:>9} {:>10} {:>10} {:>8}",
        "N", "material", "free end", "5 kg head", "ratio"
    );
    let kernel = Kernel::Avx2.supported();
    for cells in [100u32, 1000] {
        for material in Material::ALL {
            let law = name(material, None);
            if only.is_some_and(|o| o != law) {
                continue;
            }
            let free = params(cells, material, None);
            let headed = RodParams {
                head_mass: 5.0,
                ..free
            };
            let steps = budget.steps(cells);
            let mut cases = vec![
                rod_case(free, kernel, steps),
                rod_case(headed, kernel, steps),
            ];
            let r = sample_rounds(&mut cases, &[0, 0], budget.rounds);
            let (a, b) = (
                median(r.of(0).iter().copied()),
                median(r.of(1).iter().copied()),
            );
            println!(
                "{cells:>7} {law:>9} {a:10.3} {b:10.3} {:>8}",
                format!("{:.2} x", r.ratio(1))
            );
        }
    }
}
