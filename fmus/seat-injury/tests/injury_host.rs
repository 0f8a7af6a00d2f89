//! The packaged SeatInjuryCriteria FMUs (FMI 2.0 and 3.0) loaded through the `fmi` crate, as a
//! host loads them:
//! - a 10 g z step at random communication steps: maxDRz is the closed form to 1e-9 and the spine
//!   FMU's dynamicResponseIndex for the same input to 1e-12, and every output equals the core's
//!   (`Criteria`, fed the same steps) bit for bit;
//! - FMI 2.0 FMU states: get, set, serialize and deserialize into another instance, after which
//!   the runs are bit-identical;
//! - misuse: a step before initialization, a fixed parameter set after it, out-of-range and
//!   non-finite values, an unknown value reference: refused, with the values kept.
//!
//! The FMUs come from `cargo xtask fmu`; without them the tests say so and return (see
//! `fmus/common/host.rs`, the helpers these host tests share).

#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation as _, Common as _};
use fmi::fmi3::import::Fmi3Import;
use fmi::fmi3::{Common as _, Fmi3Model as _, GetSet as _};
use fmi::traits::FmiStatus as _;
use seat_injury::criteria::Criteria;
use seat_injury::response::G;

#[path = "../../common/host.rs"]
mod host;
use host::{do_step3, fmu, vr2, vr3, Lcg};

const OUTPUTS: [&str; 12] = [
    "DRx",
    "DRy",
    "DRz",
    "maxDRx",
    "minDRx",
    "maxDRy",
    "minDRy",
    "maxDRz",
    "minDRz",
    "beta",
    "peakBeta",
    "peakBetaTime",
];

fn expected(c: &Criteria) -> [f64; 12] {
    let (dr, max, min) = (c.dr(), c.max_dr(), c.min_dr());
    [
        dr[0],
        dr[1],
        dr[2],
        max[0],
        min[0],
        max[1],
        min[1],
        max[2],
        min[2],
        c.beta(),
        c.peak_beta(),
        c.peak_beta_time(),
    ]
}

/// Random communication steps from 10 us to 20 ms, past the first maximum of the z axis.
fn steps(seed: u64) -> Vec<f64> {
    let mut rng = Lcg::new(seed);
    let mut out = Vec::new();
    let mut t = 0.0;
    while t < 0.25 {
        let h = 1e-5 + 2e-2 * rng.next();
        out.push(h);
        t += h;
    }
    out
}

fn closed_form_z() -> f64 {
    let zeta: f64 = 0.224;
    10.0 * (1.0 + (-zeta * std::f64::consts::PI / (1.0 - zeta * zeta).sqrt()).exp())
}

/// Runs the random steps of `seed` through `step` (which sets the 10 g z input on the criteria
/// and the spine FMUs, steps both from `t` by `h` and gives the criteria's OUTPUTS) and checks
/// every output after every step against the core fed the same steps, bit for bit.
fn steps_as_the_core(seed: u64, mut step: impl FnMut(f64, f64) -> Vec<f64>) {
    let mut core = Criteria::default();
    let mut t = 0.0;
    for (k, h) in steps(seed).into_iter().enumerate() {
        let got = step(t, h);
        core.advance([0.0, 0.0, 10.0 * G], [0.0; 3], h).unwrap();
        t += h;
        for ((name, g), w) in OUTPUTS.iter().zip(&got).zip(expected(&core)) {
            assert_eq!(
                g.to_bits(),
                w.to_bits(),
                "{name} after step {k}: {g} vs {w}"
            );
        }
    }
}

/// maxDRz of the 10 g step: the closed form to 1e-9, the spine FMU's DRI to 1e-12.
fn is_the_closed_form_and_the_spine_dri(max_drz: f64, dri: f64) {
    assert!((max_drz - closed_form_z()).abs() < 1e-9, "{max_drz}");
    assert!((max_drz - dri).abs() < 1e-12, "{max_drz} vs {dri}");
}

#[test]
fn fmi2_10g_step_is_the_closed_form_the_spine_dri_and_the_core() {
    let (Some(path), Some(spine_path)) = (
        fmu("2.0", "SeatInjuryCriteria"),
        fmu("2.0", "ViscoelasticSpine"),
    ) else {
        return;
    };
    let import: Fmi2Import = fmi::import::from_path(&path).unwrap();
    let spine_import: Fmi2Import = fmi::import::from_path(&spine_path).unwrap();
    let vrs: Vec<u32> = OUTPUTS.iter().map(|n| vr2(&import, n)).collect();
    let input = vr2(&import, "seatAccelerationZ");
    let (base, dri_vr) = (
        vr2(&spine_import, "baseAcceleration"),
        vr2(&spine_import, "dynamicResponseIndex"),
    );
    let mut inst = import.instantiate_cs("injury2", false, false).unwrap();
    let mut spine = spine_import.instantiate_cs("spine2", false, false).unwrap();
    for i in [&mut inst, &mut spine] {
        i.setup_experiment(None, 0.0, None).unwrap();
        i.enter_initialization_mode().unwrap();
        i.exit_initialization_mode().unwrap();
    }
    steps_as_the_core(3, |t, h| {
        inst.set_real(&[input], &[10.0 * G]).unwrap();
        spine.set_real(&[base], &[10.0 * G]).unwrap();
        inst.do_step(t, h, true).unwrap();
        spine.do_step(t, h, true).unwrap();
        let mut got = vec![0.0; vrs.len()];
        inst.get_real(&vrs, &mut got).unwrap();
        got
    });
    let mut out = [0.0; 1];
    inst.get_real(&[vr2(&import, "maxDRz")], &mut out).unwrap();
    let mut dri = [0.0; 1];
    spine.get_real(&[dri_vr], &mut dri).unwrap();
    is_the_closed_form_and_the_spine_dri(out[0], dri[0]);
}

#[test]
fn fmi3_10g_step_is_the_closed_form_the_spine_dri_and_the_core() {
    let (Some(path), Some(spine_path)) = (
        fmu("3.0", "SeatInjuryCriteria"),
        fmu("3.0", "ViscoelasticSpine"),
    ) else {
        return;
    };
    let import: Fmi3Import = fmi::import::from_path(&path).unwrap();
    let spine_import: Fmi3Import = fmi::import::from_path(&spine_path).unwrap();
    let vrs: Vec<u32> = OUTPUTS.iter().map(|n| vr3(&import, n)).collect();
    let input = vr3(&import, "seatAccelerationZ");
    let (base, dri_vr) = (
        vr3(&spine_import, "baseAcceleration"),
        vr3(&spine_import, "dynamicResponseIndex"),
    );
    let mut inst = import
        .instantiate_cs("injury3", false, false, false, false, &[])
        .unwrap();
    let mut spine = spine_import
        .instantiate_cs("spine3", false, false, false, false, &[])
        .unwrap();
    inst.enter_initialization_mode(None, 0.0, None).unwrap();
    inst.exit_initialization_mode().unwrap();
    spine.enter_initialization_mode(None, 0.0, None).unwrap();
    spine.exit_initialization_mode().unwrap();
    steps_as_the_core(4, |t, h| {
        inst.set_float64(&[input], &[10.0 * G]).unwrap();
        spine.set_float64(&[base], &[10.0 * G]).unwrap();
        do_step3(&mut inst, t, h).unwrap();
        do_step3(&mut spine, t, h).unwrap();
        let mut got = vec![0.0; vrs.len()];
        inst.get_float64(&vrs, &mut got).unwrap();
        got
    });
    let mut out = [0.0; 1];
    inst.get_float64(&[vr3(&import, "maxDRz")], &mut out)
        .unwrap();
    let mut dri = [0.0; 1];
    spine.get_float64(&[dri_vr], &mut dri).unwrap();
    is_the_closed_form_and_the_spine_dri(out[0], dri[0]);
}

/// A three-axis input that changes at every step.
fn input_at(k: usize) -> [f64; 3] {
    let s = k as f64;
    [
        40.0 * (0.3 * s).sin(),
        -25.0 * (0.17 * s).cos(),
        90.0 + 30.0 * (0.05 * s).sin(),
    ]
}

#[test]
fn fmi2_states_round_trip_and_serialize() {
    let Some(path) = fmu("2.0", "SeatInjuryCriteria") else {
        return;
    };
    let import: Fmi2Import = fmi::import::from_path(&path).unwrap();
    let vrs: Vec<u32> = OUTPUTS.iter().map(|n| vr2(&import, n)).collect();
    let inputs = [
        "seatAccelerationX",
        "seatAccelerationY",
        "seatAccelerationZ",
    ]
    .map(|n| vr2(&import, n));
    let start = |name: &str| {
        let mut i = import.instantiate_cs(name, false, false).unwrap();
        i.setup_experiment(None, 0.0, None).unwrap();
        i.enter_initialization_mode().unwrap();
        i.exit_initialization_mode().unwrap();
        i
    };
    let mut a = start("a");
    let h = 2e-3;
    let run = |inst: &mut fmi::fmi2::instance::InstanceCS, from: usize, n: usize| {
        let mut rows = Vec::new();
        for k in from..from + n {
            inst.set_real(&inputs, &input_at(k)).unwrap();
            inst.do_step(k as f64 * h, h, true).unwrap();
            let mut got = vec![0.0; vrs.len()];
            inst.get_real(&vrs, &mut got).unwrap();
            rows.push(got.iter().map(|x| x.to_bits()).collect::<Vec<_>>());
        }
        rows
    };
    run(&mut a, 0, 30);
    let saved = a.get_fmu_state().unwrap();
    let bytes = a.serialize_fmu_state(&saved).unwrap();
    let first = run(&mut a, 30, 40);
    assert!(
        first.iter().any(|r| r[10] != first[0][10]),
        "the peak moves"
    );
    // Back to the saved state: the same 40 steps again.
    a.set_fmu_state(&saved).ok().unwrap();
    assert_eq!(run(&mut a, 30, 40), first);
    // Into a fresh instance from the bytes.
    let mut b = start("b");
    let restored = b.deserialize_fmu_state(&bytes).unwrap();
    b.set_fmu_state(&restored).ok().unwrap();
    assert_eq!(run(&mut b, 30, 40), first);
    // A mutilated state is refused.
    let mut c = start("c");
    assert!(c.deserialize_fmu_state(&bytes[..bytes.len() - 1]).is_err());
}

#[test]
fn fmi2_misuse_is_refused() {
    let Some(path) = fmu("2.0", "SeatInjuryCriteria") else {
        return;
    };
    let import: Fmi2Import = fmi::import::from_path(&path).unwrap();
    let zeta = vr2(&import, "dampingRatioZ");
    let omega = vr2(&import, "naturalFrequencyX");
    let dr = vr2(&import, "DRx");
    // A step before initialization.
    let mut i = import.instantiate_cs("early", false, false).unwrap();
    i.setup_experiment(None, 0.0, None).unwrap();
    assert!(i.do_step(0.0, 1e-3, true).is_err());
    // Out-of-range and non-finite parameters, and setting an output.
    for (vr, value) in [
        (zeta, 1.0),
        (zeta, -0.1),
        (omega, 0.0),
        (omega, f64::NAN),
        (dr, 1.0),
        (999, 1.0),
    ] {
        let mut i = import.instantiate_cs("bad", false, false).unwrap();
        i.setup_experiment(None, 0.0, None).unwrap();
        i.enter_initialization_mode().unwrap();
        assert!(i.set_real(&[vr], &[value]).is_err(), "{vr} = {value}");
        let mut out = [0.0];
        if vr == zeta {
            i.get_real(&[zeta], &mut out).unwrap();
            assert_eq!(out[0], 0.224, "the old value is kept");
        }
    }
    // A fixed parameter after initialization.
    let mut i = import.instantiate_cs("late", false, false).unwrap();
    i.setup_experiment(None, 0.0, None).unwrap();
    i.enter_initialization_mode().unwrap();
    i.set_real(&[zeta], &[0.3]).unwrap();
    i.exit_initialization_mode().unwrap();
    assert!(i.set_real(&[zeta], &[0.2]).is_err());
    // A step that starts at the wrong time.
    let mut i = import.instantiate_cs("time", false, false).unwrap();
    i.setup_experiment(None, 0.0, None).unwrap();
    i.enter_initialization_mode().unwrap();
    i.exit_initialization_mode().unwrap();
    assert!(i.do_step(0.5, 1e-3, true).is_err());
}

#[test]
fn fmi3_misuse_is_refused() {
    let Some(path) = fmu("3.0", "SeatInjuryCriteria") else {
        return;
    };
    let import: Fmi3Import = fmi::import::from_path(&path).unwrap();
    let zeta = vr3(&import, "dampingRatioY");
    let limit = vr3(&import, "limitNegativeZ");
    let new = || {
        import
            .instantiate_cs("misuse3", false, false, false, false, &[])
            .unwrap()
    };
    let mut i = new();
    assert!(do_step3(&mut i, 0.0, 1e-3).is_err());
    for (vr, value) in [(zeta, 1.2), (limit, -9.0), (limit, 0.0)] {
        let mut i = new();
        i.enter_initialization_mode(None, 0.0, None).unwrap();
        assert!(i.set_float64(&[vr], &[value]).is_err(), "{vr} = {value}");
    }
    // The stricter z limit of another table is a valid setting.
    let mut i = new();
    i.enter_initialization_mode(None, 0.0, None).unwrap();
    i.set_float64(&[limit], &[9.0]).unwrap();
    i.exit_initialization_mode().unwrap();
    assert!(i.set_float64(&[limit], &[13.4]).is_err());
}
