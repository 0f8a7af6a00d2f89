//! The plain C reference loops of the scheme (`loops.c`), compiled with gcc at run time into the
//! target directory and loaded with libloading, timed like the rod, and compared with it.

use super::{median, rod_case, sample_rounds, Budget, Case};
use std::ffi::c_double;
use std::hint::black_box;
use std::path::PathBuf;
use std::process::Command;
use std::time::Instant;
use viscoelastic_spine::rod::{Kernel, Material, RodParams};

/// A lattice as the C code sees it.
#[repr(C)]
struct Lattice {
    u: *mut f64,
    d: *mut f64,
    w: *mut f64,
    f: *mut f64,
}

/// The four arrays behind one lattice.
struct Fields([Vec<f64>; 4]);

impl Fields {
    fn new(len: usize, seed: f64) -> Fields {
        let field = |k: f64| {
            (0..len)
                .map(|i| 1e-3 * ((i as f64 + k) * seed).sin())
                .collect()
        };
        Fields([field(0.0), field(1.0), field(2.0), field(3.0)])
    }

    fn lattice(&mut self) -> Lattice {
        let [u, d, w, f] = &mut self.0;
        Lattice {
            u: u.as_mut_ptr(),
            d: d.as_mut_ptr(),
            w: w.as_mut_ptr(),
            f: f.as_mut_ptr(),
        }
    }
}

type Maxwell = unsafe extern "C" fn(
    *mut Lattice,
    *mut Lattice,
    usize,
    usize,
    c_double,
    c_double,
    c_double,
    c_double,
    c_double,
) -> c_double;
type Sls = unsafe extern "C" fn(
    *mut Lattice,
    *mut Lattice,
    usize,
    usize,
    *const c_double,
    c_double,
    c_double,
) -> c_double;

fn compile() -> Result<PathBuf, String> {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let target = std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| root.join("target"));
    let out = target.join("bench").join("libreference_loops.so");
    std::fs::create_dir_all(out.parent().ok_or("no parent")?).map_err(|e| e.to_string())?;
    let status = Command::new("gcc")
        .args([
            "-O3",
            "-mavx2",
            "-ffp-contract=off",
            "-shared",
            "-fPIC",
            "-o",
        ])
        .arg(&out)
        .arg(root.join("benches").join("reference").join("loops.c"))
        .status()
        .map_err(|e| format!("gcc: {e}"))?;
    if !status.success() {
        return Err(format!("gcc failed: {status}"));
    }
    Ok(out)
}

/// A C loop as a timed case: `run(steps)` takes `steps` internal steps of `nodes` nodes.
fn c_case<'a>(nodes: usize, steps: usize, mut run: impl FnMut(usize) -> f64 + 'a) -> Case<'a> {
    run(steps / 4);
    Box::new(move || {
        let start = Instant::now();
        black_box(run(steps));
        start.elapsed().as_nanos() as f64 / (steps * nodes) as f64
    })
}

/// The C loop of `material` over the four lattices `fields` as a timed case.
fn c_loop<'a>(
    lib: &'a libloading::Library,
    material: Material,
    fields: &'a mut [Fields],
    nodes: usize,
    steps: usize,
) -> Result<Case<'a>, String> {
    let (acc, vel) = fields.split_at_mut(2);
    let mut acc = [acc[0].lattice(), acc[1].lattice()];
    let mut vel = [vel[0].lattice(), vel[1].lattice()];
    if material == Material::Maxwell {
        // SAFETY: the symbol has the Maxwell signature (loops.c).
        let f = unsafe { lib.get::<Maxwell>(b"reference_maxwell") }.map_err(|e| e.to_string())?;
        // SAFETY: four lattices of `nodes` values in each field, alive as long as the case.
        return Ok(c_case(nodes, steps, move |s| unsafe {
            f(
                acc.as_mut_ptr(),
                vel.as_mut_ptr(),
                nodes,
                s,
                1.8e-3,
                9e-7,
                1.5e-7,
                44.1,
                1.3e-2,
            )
        }));
    }
    // SAFETY: the symbol has the SLS signature (loops.c).
    let f = unsafe { lib.get::<Sls>(b"reference_sls") }.map_err(|e| e.to_string())?;
    let c = [1.2e-3, 1.2e-3, 0.9992, 1.3e-4, 6.6e-5, 1.8e-2, 0.24];
    // SAFETY: as above, and `c` holds the seven coefficients.
    Ok(c_case(nodes, steps, move |s| unsafe {
        f(
            acc.as_mut_ptr(),
            vel.as_mut_ptr(),
            nodes,
            s,
            c.as_ptr(),
            44.1,
            1.3e-2,
        )
    }))
}

/// Times the C loops at N = 100 and 1000 beside the rod's AVX2 kernel, each rod next to its C
/// loop in rounds (`super::sample_rounds`), and prints the medians, the paired ratio to the C
/// loop and the ratio of the medians to the Maxwell rod.
pub fn compare(budget: Budget) {
    let path = match compile() {
        Ok(p) => p,
        Err(e) => {
            println!("# reference loops not built: {e}");
            return;
        }
    };
    // SAFETY: the library is the one just compiled from loops.c, whose two functions have the
    // signatures declared above; it stays loaded while they are called below.
    let lib = match unsafe { libloading::Library::new(&path) } {
        Ok(l) => l,
        Err(e) => {
            println!("# reference loops not loaded: {e}");
            return;
        }
    };
    println!(
        "\n# Plain C reference loops (gcc -O3 -mavx2 -ffp-contract=off), ns per cell update, \
         in rounds; rod / C paired, / Maxwell of the medians"
    );
    println!(
        "{:>7} {:>9} {:>10} {:>10} {:>12} {:>10}",
        "N", "material", "C loop", "rod avx2", "rod / C", "/ Maxwell"
    );
    let materials = [Material::Maxwell, Material::StandardLinearSolid];
    for cells in [100u32, 1000] {
        let nodes = cells as usize + 1;
        let steps = budget.steps(cells);
        let mut fields: Vec<Vec<Fields>> = materials
            .iter()
            .map(|_| {
                (0..4)
                    .map(|k| Fields::new(nodes, 0.37 + k as f64))
                    .collect()
            })
            .collect();
        let mut cases: Vec<Case> = Vec::new();
        for (&material, f) in materials.iter().zip(fields.iter_mut()) {
            match c_loop(&lib, material, f, nodes, steps as usize) {
                Ok(case) => cases.push(case),
                Err(e) => return println!("# {e}"),
            }
            let params = RodParams {
                cells,
                material,
                ..RodParams::default()
            };
            cases.push(rod_case(params, Kernel::Avx2.supported(), steps));
        }
        // Each rod against its C loop.
        let r = sample_rounds(&mut cases, &[0, 0, 2, 2], budget.rounds);
        let maxwell = median(r.of(1).iter().copied());
        for (k, material) in materials.iter().enumerate() {
            let (c, rod) = (r.of(2 * k), r.of(2 * k + 1));
            let name = match material {
                Material::StandardLinearSolid => "SLS".to_string(),
                m => format!("{m:?}"),
            };
            println!(
                "{cells:>7} {name:>9} {:10.3} {:10.3} {:12.2} {:10.2}",
                median(c.iter().copied()),
                median(rod.iter().copied()),
                r.ratio(2 * k + 1),
                median(rod.iter().copied()) / maxwell
            );
        }
    }
}
