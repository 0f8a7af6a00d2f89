//! The rod's state as bytes, for FMU states that outlive the process.
//!
//! Layout (little endian), declared once in `layout!` below, which writes both the encoder
//! and the decoder of the fixed part: the parameters, the scalar state, the outputs and their
//! rates; then the nodal arrays (the kernel's node variables `u, d` and, for the laws with a
//! memory, `w`, of the acceleration pair and then of the velocity pair, caught up, so that a
//! restored state continues bit for bit); then the remembered input corners in order of
//! arrival (a count, then `t`, jump, slope, next arrival and its count `j` each). The fixed part
//! ends with the tracked fronts of the input jumps (`front`). The caller
//! (the FMU instance) adds a version and a checksum around it; here every read is
//! bounds-checked and every decoded value is validated before anything is changed (the
//! parameters as on a set, finiteness, the lattices below the value bound's limit), so a
//! truncated, foreign or edited byte string leaves the rod untouched.

use super::front::{Front, Phase, FRONTS};
use super::kernel::Pair;
use super::{
    Corners, Grid, Kink, Material, Outputs, Rod, RodParams, Scalars, Segment, VelScalars, KINKS,
    LIMIT, STATIONS,
};
use std::collections::VecDeque;
use std::fmt;

/// A byte string that is not a state of this rod.
#[derive(Clone, Debug, PartialEq)]
pub struct StateError(String);

impl fmt::Display for StateError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for StateError {}

struct Reader<'a> {
    bytes: &'a [u8],
}

impl Reader<'_> {
    fn take<const K: usize>(&mut self) -> Result<[u8; K], StateError> {
        match self.bytes.split_first_chunk::<K>() {
            Some((head, rest)) => {
                self.bytes = rest;
                Ok(*head)
            }
            None => Err(StateError(format!(
                "rod state is truncated: {} bytes left where {K} were expected",
                self.bytes.len()
            ))),
        }
    }

    fn f64(&mut self) -> Result<f64, StateError> {
        Ok(f64::from_le_bytes(self.take::<8>()?))
    }

    fn u64(&mut self) -> Result<u64, StateError> {
        Ok(u64::from_le_bytes(self.take::<8>()?))
    }
}

/// A value of the fixed part of the layout.
trait Field: Sized {
    const BYTES: usize;
    fn put(&self, out: &mut Vec<u8>);
    fn get(r: &mut Reader<'_>) -> Result<Self, StateError>;
}

impl Field for f64 {
    const BYTES: usize = 8;
    fn put(&self, out: &mut Vec<u8>) {
        out.extend_from_slice(&self.to_le_bytes());
    }
    fn get(r: &mut Reader<'_>) -> Result<f64, StateError> {
        r.f64()
    }
}

impl Field for u64 {
    const BYTES: usize = 8;
    fn put(&self, out: &mut Vec<u8>) {
        out.extend_from_slice(&self.to_le_bytes());
    }
    fn get(r: &mut Reader<'_>) -> Result<u64, StateError> {
        r.u64()
    }
}

impl Field for Outputs {
    const BYTES: usize = 8 * (3 + STATIONS);
    fn put(&self, out: &mut Vec<u8>) {
        for x in [self.head_acceleration, self.head_velocity, self.compression] {
            x.put(out);
        }
        for x in &self.stress {
            x.put(out);
        }
    }
    fn get(r: &mut Reader<'_>) -> Result<Outputs, StateError> {
        let mut o = Outputs {
            head_acceleration: r.f64()?,
            head_velocity: r.f64()?,
            compression: r.f64()?,
            ..Outputs::default()
        };
        for s in o.stress.iter_mut() {
            *s = r.f64()?;
        }
        Ok(o)
    }
}

/// The tracked fronts of the input jumps (`front`): a count, then [`FRONTS`] records of the launch step, the current leg and
/// step in the leg, the launch's fraction, the jump and the current amplitude (the unused ones
/// zero), so that the part has one size.
#[derive(Clone, Copy, Debug)]
struct FrontRecords {
    len: u64,
    list: [Front; FRONTS],
    phase: Phase,
}

impl Field for FrontRecords {
    const BYTES: usize = 8 + 48 * FRONTS;
    fn put(&self, out: &mut Vec<u8>) {
        self.len.put(out);
        for (k, f) in self.list.iter().enumerate() {
            // The slots past the count may hold dropped fronts (a compaction moves the kept
            // ones down and leaves the rest): written as zeros, so that a state has one encoding.
            let used = (k as u64) < self.len;
            let (ints, floats) = if used {
                (
                    [f.m, self.phase.leg[k], self.phase.j[k]],
                    [f.f, f.jump, self.phase.amp[k]],
                )
            } else {
                ([0; 3], [0.0; 3])
            };
            for x in ints {
                x.put(out);
            }
            for x in floats {
                x.put(out);
            }
        }
    }
    fn get(r: &mut Reader<'_>) -> Result<FrontRecords, StateError> {
        let mut fr = FrontRecords {
            len: r.u64()?,
            list: [Front::default(); FRONTS],
            phase: Phase {
                amp: [0.0; FRONTS],
                leg: [0; FRONTS],
                j: [0; FRONTS],
            },
        };
        for (k, f) in fr.list.iter_mut().enumerate() {
            (f.m, fr.phase.leg[k], fr.phase.j[k]) = (r.u64()?, r.u64()?, r.u64()?);
            (f.f, f.jump, fr.phase.amp[k]) = (r.f64()?, r.f64()?, r.f64()?);
        }
        Ok(fr)
    }
}

impl Numbers for FrontRecords {
    fn collect(&self, all: &mut Vec<f64>) {
        for (k, f) in self.list.iter().enumerate() {
            all.extend([f.f, f.jump, self.phase.amp[k]]);
        }
    }
}

/// Declares the fixed part of the layout: the struct, its size, its encoder and its decoder,
/// from one list of named fields in the order of the bytes.
macro_rules! layout {
    ($(#[$doc:meta])* struct $name:ident { $($field:ident: $ty:ty,)* }) => {
        $(#[$doc])*
        #[derive(Clone, Copy, Debug)]
        struct $name {
            $($field: $ty,)*
        }

        impl $name {
            const BYTES: usize = 0 $(+ <$ty as Field>::BYTES)*;

            fn put(&self, out: &mut Vec<u8>) {
                $(self.$field.put(out);)*
            }

            fn get(r: &mut Reader<'_>) -> Result<$name, StateError> {
                Ok($name {
                    $($field: <$ty as Field>::get(r)?,)*
                })
            }

            /// The floating-point fields, for the finiteness check.
            fn numbers(&self) -> Vec<f64> {
                let mut all = Vec::new();
                $(Numbers::collect(&self.$field, &mut all);)*
                all
            }
        }
    };
}

/// The floating-point numbers in a field.
trait Numbers {
    fn collect(&self, all: &mut Vec<f64>);
}

impl Numbers for f64 {
    fn collect(&self, all: &mut Vec<f64>) {
        all.push(*self);
    }
}

impl Numbers for u64 {
    fn collect(&self, _: &mut Vec<f64>) {}
}

impl Numbers for Outputs {
    fn collect(&self, all: &mut Vec<f64>) {
        all.extend([self.head_acceleration, self.head_velocity, self.compression]);
        all.extend(self.stress);
    }
}

layout! {
    /// The fixed part of the rod's state.
    struct Fixed {
        length: f64,
        density: f64,
        youngs_modulus: f64,
        viscosity: f64,
        equilibrium_modulus: f64,
        material: u64,
        cells: u64,
        cross_section_area: f64,
        head_mass: f64,
        gravity_preload: u64,
        rate_dependent_viscosity: u64,
        half_viscosity_strain_rate: f64,
        viscosity_rate_exponent: f64,
        step: u64,
        time: f64,
        seg_t0: f64,
        seg_dv0: f64,
        seg_g0: f64,
        seg_slope: f64,
        peak_head: f64,
        peak_head_time: f64,
        base_v: f64,
        base_v_lo: f64,
        compression: f64,
        peak: f64,
        peak_position: f64,
        peak_time: f64,
        peak_strain: f64,
        peak_strain_position: f64,
        peak_strain_time: f64,
        peak_strain_node: u64,
        peak_hip: f64,
        peak_rate_power: f64,
        outputs: Outputs,
        rates: Outputs,
        fronts: FrontRecords,
    }
}

/// Bytes of one input corner.
const CORNER_BYTES: usize = 40;

impl Fixed {
    fn params(&self) -> Result<RodParams, StateError> {
        let material = i64::try_from(self.material)
            .ok()
            .and_then(Material::from_number)
            .ok_or_else(|| {
                StateError(format!("rod state has unknown material {}", self.material))
            })?;
        let cells = u32::try_from(self.cells)
            .map_err(|_| StateError(format!("rod state has {} cells", self.cells)))?;
        Ok(RodParams {
            length: self.length,
            density: self.density,
            youngs_modulus: self.youngs_modulus,
            viscosity: self.viscosity,
            equilibrium_modulus: self.equilibrium_modulus,
            material,
            cells,
            cross_section_area: self.cross_section_area,
            head_mass: self.head_mass,
            gravity_preload: match self.gravity_preload {
                0 => false,
                1 => true,
                other => {
                    return Err(StateError(format!(
                        "rod state has a bad gravity preload flag {other}"
                    )))
                }
            },
            rate_dependent_viscosity: match self.rate_dependent_viscosity {
                0 => false,
                1 => true,
                other => {
                    return Err(StateError(format!(
                        "rod state has a bad rate-dependent viscosity flag {other}"
                    )))
                }
            },
            half_viscosity_strain_rate: self.half_viscosity_strain_rate,
            viscosity_rate_exponent: self.viscosity_rate_exponent,
        })
    }
}

impl Rod {
    /// Appends the whole state, parameters included, to `out`.
    pub fn encode_state(&self, out: &mut Vec<u8>) {
        // The outputs first: they borrow the velocity pair themselves.
        let (outputs, rates) = *self.lazy_outputs();
        let vel = self.settled();
        let (p, s, v) = (&self.params, &self.st, &vel.st);
        let fixed = Fixed {
            length: p.length,
            density: p.density,
            youngs_modulus: p.youngs_modulus,
            viscosity: p.viscosity,
            equilibrium_modulus: p.equilibrium_modulus,
            material: p.material.number() as u64,
            cells: u64::from(p.cells),
            cross_section_area: p.cross_section_area,
            head_mass: p.head_mass,
            gravity_preload: u64::from(p.gravity_preload),
            rate_dependent_viscosity: u64::from(p.rate_dependent_viscosity),
            half_viscosity_strain_rate: p.half_viscosity_strain_rate,
            viscosity_rate_exponent: p.viscosity_rate_exponent,
            step: s.step,
            time: s.time,
            seg_t0: s.seg.t0,
            seg_dv0: s.seg.dv0,
            seg_g0: s.seg.g0,
            seg_slope: s.seg.slope,
            peak_head: s.peak_head,
            peak_head_time: s.peak_head_time,
            base_v: v.base_v,
            base_v_lo: v.base_v_lo,
            compression: v.compression,
            peak: v.peak,
            peak_position: v.peak_position,
            peak_time: v.peak_time,
            peak_strain: v.peak_strain,
            peak_strain_position: v.peak_strain_position,
            peak_strain_time: v.peak_strain_time,
            peak_strain_node: v.peak_strain_node,
            peak_hip: v.peak_hip,
            peak_rate_power: v.peak_rate_power,
            outputs,
            rates,
            fronts: FrontRecords {
                len: self.fronts.len as u64,
                list: self.fronts.list,
                phase: self.fronts.phase,
            },
        };
        let (acc, lat) = (&self.acc[self.cur], &vel.lats[vel.cur]);
        out.reserve(Fixed::BYTES + 8 * 7 * self.grid.nodes + 8 + CORNER_BYTES * KINKS);
        fixed.put(out);
        for arr in acc.fields().into_iter().chain(lat.fields()) {
            for x in arr {
                x.put(out);
            }
        }
        (self.kinks.list.len() as u64).put(out);
        for k in &self.kinks.list {
            for x in [k.t, k.jump, k.slope, k.next, k.j] {
                x.put(out);
            }
        }
    }

    /// Replaces the state with one encoded by [`Rod::encode_state`] of a rod with the same fixed
    /// parameters (length, density, moduli, material, cells); the viscosity, being tunable, is
    /// taken from the state. On error the rod is unchanged.
    pub fn decode_state(&mut self, bytes: &[u8]) -> Result<(), StateError> {
        let mut r = Reader { bytes };
        let f = Fixed::get(&mut r)?;
        let params = f.params()?;
        if !params.same_fixed(&self.params) {
            return Err(StateError(format!(
                "rod state was saved with other fixed parameters ({params:?}) than this rod's ({:?})",
                self.params
            )));
        }
        params
            .validate()
            .map_err(|e| StateError(format!("rod state has invalid parameters: {e}")))?;
        let (memory, viscous) = self.grid.fields();
        let arm = self.grid.arm();
        let arrays = 4 + 2 * usize::from(memory) + usize::from(viscous) + usize::from(arm);
        let lattice = 8 * arrays * self.grid.nodes;
        let kinks = r
            .bytes
            .get(lattice..lattice + 8)
            .and_then(|b| <[u8; 8]>::try_from(b).ok())
            .map(u64::from_le_bytes)
            .unwrap_or(u64::MAX);
        if kinks > KINKS as u64 {
            return Err(StateError(format!(
                "rod state is {} bytes long or holds more than {KINKS} input corners",
                bytes.len()
            )));
        }
        let expected = Fixed::BYTES + lattice + 8 + CORNER_BYTES * kinks as usize;
        if bytes.len() != expected {
            return Err(StateError(format!(
                "rod state has {} bytes, expected {expected}",
                bytes.len()
            )));
        }
        let (mut acc, mut lat) = (
            Pair::at_rest(self.grid.nodes, memory, arm),
            Pair::at_rest(self.grid.nodes, memory, viscous),
        );
        for arr in acc.fields_mut().into_iter().chain(lat.fields_mut()) {
            for x in arr.iter_mut() {
                *x = r.f64()?;
            }
        }
        let _count = r.u64()?;
        let corners = read_corners(&mut r, kinks, &params)?;

        if !(f.numbers().iter().all(|x| x.is_finite()) && acc.is_finite() && lat.is_finite()) {
            return Err(StateError("rod state holds non-finite numbers".into()));
        }
        let grid = Grid::new(&params);
        let mut fronts = grid.fronts(&params);
        fronts.wanted = self.fronts.wanted;
        let count = usize::try_from(f.fronts.len).unwrap_or(usize::MAX);
        if !(count <= FRONTS
            && (0..count).all(|k| {
                let (x, ph) = (f.fronts.list[k], &f.fronts.phase);
                x.m <= f.step && fronts.restore(x, (ph.amp[k], ph.leg[k], ph.j[k]))
            }))
        {
            return Err(StateError(
                "rod state holds input-jump fronts that do not fit its grid".into(),
            ));
        }
        let bound = acc.max_abs().max(lat.max_abs()).max(f.base_v.abs());
        if !(bound * (1.0 + grid.coeffs.beta) <= LIMIT && f.compression.abs() <= LIMIT) {
            return Err(StateError(format!(
                "rod state holds node values up to {bound:e}, beyond what a step can take"
            )));
        }
        if !(f.time >= 0.0 && (f.time - grid.grid_time(f.step)).abs() <= 1.01 * grid.dt) {
            return Err(StateError(format!(
                "rod state time {} s does not match its grid step {}",
                f.time, f.step
            )));
        }
        self.fronts = fronts;
        self.install(f, params, grid, (acc, lat), corners);
        Ok(())
    }

    /// Takes a decoded and checked state.
    fn install(
        &mut self,
        f: Fixed,
        params: RodParams,
        grid: Grid,
        (acc, lat): (Pair, Pair),
        corners: VecDeque<Kink>,
    ) {
        let bound = acc.max_abs().max(lat.max_abs()).max(f.base_v.abs());
        self.params = params;
        self.grid = grid;
        self.acc[self.cur] = acc;
        self.st = Scalars {
            step: f.step,
            time: f.time,
            seg: Segment {
                t0: f.seg_t0,
                dv0: f.seg_dv0,
                g0: f.seg_g0,
                slope: f.seg_slope,
            },
            peak_head: f.peak_head,
            peak_head_time: f.peak_head_time,
            bound,
            bound_compression: f.compression.abs(),
        };
        let vel = self.vel.get_mut();
        vel.lats[vel.cur] = lat;
        vel.st = VelScalars {
            step: f.step,
            base_v: f.base_v,
            base_v_lo: f.base_v_lo,
            compression: f.compression,
            peak: f.peak,
            peak_position: f.peak_position,
            peak_time: f.peak_time,
            peak_strain: f.peak_strain,
            peak_strain_position: f.peak_strain_position,
            peak_strain_time: f.peak_strain_time,
            peak_strain_node: f.peak_strain_node,
            peak_hip: f.peak_hip,
            peak_rate_power: f.peak_rate_power,
            folded: true,
        };
        vel.runs.clear();
        vel.pending = 0;
        self.kinks = Corners { list: corners };
        // The outputs follow from the lattices, the input and the corners: computed again rather
        // than taken from the bytes (the same bits for a state this rod wrote; an edited output
        // has no effect).
        self.update_outputs();
    }
}

/// The input corners of a state, checked.
fn read_corners(
    r: &mut Reader<'_>,
    kinks: u64,
    params: &RodParams,
) -> Result<VecDeque<Kink>, StateError> {
    let mut corners = VecDeque::with_capacity(KINKS);
    for _ in 0..kinks {
        let (t, jump, slope) = (r.f64()?, r.f64()?, r.f64()?);
        let (next, j) = (r.f64()?, r.f64()?);
        let mut k = Kink::new(t, jump, slope, params.wave_travel_time());
        (k.next, k.j) = (next, j);
        let numbers = [k.t, k.jump, k.slope, k.next, k.j];
        if !numbers.iter().all(|x| x.is_finite()) {
            return Err(StateError(
                "rod state holds non-finite input corners".into(),
            ));
        }
        let ordered = corners.back().map_or(true, |b: &Kink| b.next <= k.next);
        if !(k.j >= 0.0 && k.j == k.j.floor() && k.j < 9.0e15 && ordered) {
            return Err(StateError(
                "rod state holds input corners out of order or with a bad arrival count".into(),
            ));
        }
        corners.push_back(k);
    }
    Ok(corners)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_state_with_too_many_fronts_is_refused_and_changes_nothing() {
        let p = RodParams::default();
        let mut rod = Rod::new(p).unwrap();
        rod.set_input(98.0, 0.0).unwrap();
        rod.advance(0.0101).unwrap();
        assert!(rod.fronts.active());
        let mut bytes = Vec::new();
        rod.encode_state(&mut bytes);
        let mut other = Rod::new(p).unwrap();
        other.decode_state(&bytes).unwrap();
        let (a, b) = (&other.fronts, &rod.fronts);
        assert_eq!((a.list, a.phase, a.len), (b.list, b.phase, b.len));
        let at = Fixed::BYTES - FrontRecords::BYTES;
        assert_eq!(bytes[at..at + 8], 1u64.to_le_bytes());
        let mut fresh = Rod::new(p).unwrap();
        for bad in [FRONTS as u64 + 1, u64::MAX] {
            let mut b = bytes.clone();
            b[at..at + 8].copy_from_slice(&bad.to_le_bytes());
            assert!(fresh.decode_state(&b).is_err());
            assert_eq!(fresh.time(), 0.0);
            assert!(!fresh.fronts.active());
        }
    }
}
