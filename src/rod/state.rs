//! The rod's state as bytes, for FMU states that outlive the process.
//!
//! Layout (little endian): the parameters, the scalar state, the outputs and their rates, the
//! four nodal arrays (the kernel's node variables `u, d` of the acceleration pair, then of the
//! velocity pair, caught up, so that a restored state continues bit for bit), then the remembered input corners in order of arrival (a count, then
//! `t`, jump, slope, next arrival and its count `j` each). The caller (the FMU instance) adds a
//! version and a checksum around it; here every read is bounds-checked and every decoded value
//! is validated before anything is changed, so a truncated or foreign byte string leaves the rod
//! untouched.

use super::kernel::Pair;
use super::{
    Corners, Grid, Kink, Material, Outputs, Rod, RodParams, Scalars, Segment, VelScalars, KINKS,
    STATIONS,
};
use std::cell::OnceCell;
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

    fn outputs(&mut self) -> Result<Outputs, StateError> {
        let mut o = Outputs {
            head_acceleration: self.f64()?,
            head_velocity: self.f64()?,
            compression: self.f64()?,
            ..Outputs::default()
        };
        for s in o.stress.iter_mut() {
            *s = self.f64()?;
        }
        Ok(o)
    }
}

fn put_f64(out: &mut Vec<u8>, x: f64) {
    out.extend_from_slice(&x.to_le_bytes());
}

fn put_outputs(out: &mut Vec<u8>, o: &Outputs) {
    for x in [o.head_acceleration, o.head_velocity, o.compression] {
        put_f64(out, x);
    }
    for &s in &o.stress {
        put_f64(out, s);
    }
}

/// Bytes of the encoded state of a rod with `nodes` nodes.
fn encoded_len(nodes: usize) -> usize {
    // params (5 f64 + material and cells as u64), scalars (1 u64 + 14 f64),
    // outputs and rates (2 x (3 + STATIONS)), lattice (4 x nodes).
    8 * (7 + 15 + 2 * (3 + STATIONS) + 4 * nodes)
}

impl Rod {
    /// Appends the whole state, parameters included, to `out`.
    pub fn encode_state(&self, out: &mut Vec<u8>) {
        out.reserve(encoded_len(self.grid.nodes));
        let p = &self.params;
        for x in [p.length, p.density, p.youngs_modulus, p.viscosity] {
            put_f64(out, x);
        }
        out.extend_from_slice(&(p.material as u64).to_le_bytes());
        out.extend_from_slice(&u64::from(p.cells).to_le_bytes());
        put_f64(out, 0.0); // reserved for the next materials' extra constant

        // The outputs first: they borrow the velocity pair themselves.
        let (outputs, rates) = *self.lazy_outputs();
        let vel = self.settled();
        let (s, v) = (&self.st, &vel.st);
        out.extend_from_slice(&s.step.to_le_bytes());
        for x in [
            s.time,
            s.seg.t0,
            s.seg.dv0,
            v.base_v,
            v.base_v_lo,
            s.seg.g0,
            s.seg.slope,
            v.compression,
            s.peak_head,
            s.peak_head_time,
            v.peak,
            v.peak_position,
            v.peak_time,
            v.max_abs_stress,
        ] {
            put_f64(out, x);
        }
        put_outputs(out, &outputs);
        put_outputs(out, &rates);
        let (acc, lat) = (&self.acc[self.cur], &vel.lats[vel.cur]);
        for arr in [&acc.u, &acc.d, &lat.u, &lat.d] {
            for &x in arr.iter() {
                put_f64(out, x);
            }
        }
        out.extend_from_slice(&(self.kinks.list.len() as u64).to_le_bytes());
        for k in &self.kinks.list {
            for x in [k.t, k.jump, k.slope, k.next, k.j] {
                put_f64(out, x);
            }
        }
    }

    /// Replaces the state with one encoded by [`Rod::encode_state`] of a rod with the same fixed
    /// parameters (length, density, modulus, material, cells); the viscosity, being tunable, is
    /// taken from the state. On error the rod is unchanged.
    pub fn decode_state(&mut self, bytes: &[u8]) -> Result<(), StateError> {
        let mut r = Reader { bytes };
        let length = r.f64()?;
        let density = r.f64()?;
        let youngs_modulus = r.f64()?;
        let viscosity = r.f64()?;
        let material_index = r.u64()?;
        let cells = r.u64()?;
        let _reserved = r.f64()?;
        let material = i64::try_from(material_index)
            .ok()
            .and_then(Material::from_index)
            .ok_or_else(|| {
                StateError(format!("rod state has unknown material {material_index}"))
            })?;
        let cells =
            u32::try_from(cells).map_err(|_| StateError(format!("rod state has {cells} cells")))?;
        let params = RodParams {
            length,
            density,
            youngs_modulus,
            viscosity,
            material,
            cells,
        };
        let p = &self.params;
        let fixed_same = params.length.to_bits() == p.length.to_bits()
            && params.density.to_bits() == p.density.to_bits()
            && params.youngs_modulus.to_bits() == p.youngs_modulus.to_bits()
            && params.material == p.material
            && params.cells == p.cells;
        if !fixed_same {
            return Err(StateError(format!(
                "rod state was saved with other fixed parameters ({params:?}) than this rod's ({p:?})"
            )));
        }
        params
            .validate()
            .map_err(|e| StateError(format!("rod state has invalid parameters: {e}")))?;
        let fixed = encoded_len(self.grid.nodes);
        let kinks = bytes
            .get(fixed..fixed + 8)
            .and_then(|b| <[u8; 8]>::try_from(b).ok())
            .map(u64::from_le_bytes)
            .unwrap_or(u64::MAX);
        if kinks > KINKS as u64 {
            return Err(StateError(format!(
                "rod state is {} bytes long or holds more than {KINKS} input corners",
                bytes.len()
            )));
        }
        let expected = fixed + 8 + 40 * kinks as usize;
        if bytes.len() != expected {
            return Err(StateError(format!(
                "rod state has {} bytes, expected {expected}",
                bytes.len()
            )));
        }

        let step = r.u64()?;
        let mut f = [0.0; 14];
        for x in f.iter_mut() {
            *x = r.f64()?;
        }
        let (acc_nodes, vel_nodes) = (
            Pair::at_rest(self.grid.nodes),
            Pair::at_rest(self.grid.nodes),
        );
        let st = Scalars {
            step,
            time: f[0],
            seg: Segment {
                t0: f[1],
                dv0: f[2],
                g0: f[5],
                slope: f[6],
            },
            peak_head: f[8],
            peak_head_time: f[9],
            bound: 0.0,
            bound_compression: f[7].abs(),
        };
        let vst = VelScalars {
            step,
            base_v: f[3],
            base_v_lo: f[4],
            compression: f[7],
            peak: f[10],
            peak_position: f[11],
            peak_time: f[12],
            max_abs_stress: f[13],
            folded: true,
        };
        let outputs = r.outputs()?;
        let rates = r.outputs()?;
        let (mut acc, mut lat) = (acc_nodes, vel_nodes);
        for arr in [&mut acc.u, &mut acc.d, &mut lat.u, &mut lat.d] {
            for x in arr.iter_mut() {
                *x = r.f64()?;
            }
        }
        let _count = r.u64()?;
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
        if !(f.iter().all(|x| x.is_finite()) && acc.is_finite() && lat.is_finite()) {
            return Err(StateError("rod state holds non-finite numbers".into()));
        }
        let grid = Grid::new(&params);
        if !(st.time >= 0.0 && (st.time - grid.grid_time(step)).abs() <= 1.01 * grid.dt) {
            return Err(StateError(format!(
                "rod state time {} s does not match its grid step {step}",
                st.time
            )));
        }

        self.params = params;
        self.grid = grid;
        let bound = acc.max_abs().max(lat.max_abs()).max(vst.base_v.abs());
        self.acc[self.cur] = acc;
        self.st = Scalars { bound, ..st };
        let vel = self.vel.get_mut();
        vel.lats[vel.cur] = lat;
        vel.st = vst;
        vel.runs.clear();
        vel.pending = 0;
        self.kinks = Corners { list: corners };
        self.theta = self.position(st.time).1;
        self.prov_dv = self.base_increment(self.grid.grid_time(st.step + 1));
        self.head = (outputs.head_acceleration, rates.head_acceleration);
        self.lazy = OnceCell::from((outputs, rates));
        Ok(())
    }
}
