//! Reading a blob on the host: its header as words, its memory budget, and the float64 view
//! of its settings that the reference needs.

use std::fmt::Write as _;

use waveslice_core::Blob;
use waveslice_core::blob::HeaderFields;
use waveslice_core::fixed_point::{from_q14, from_q15, from_q16};
use waveslice_core::limits::CLOCK_AND_SPEED_LIMIT;
use waveslice_core::noise::NoiseLookup;

use crate::fbm::NoiseTable;
use crate::reference::ReferenceParams;

/// The end of the clock range that shows new simulation frames: the clock, in noise rows, at
/// which slice 0's centre frame reaches the last stored frame `S − 1` at the blob's speed `A`
/// (frames per noise row), `(S − 1) / A`, within the clock's range. Later clocks only show
/// what the frame policy does past the end of the sequence.
#[must_use]
pub fn last_frame_clock<T: AsRef<[u8]>>(blob: &Blob<T>) -> f64 {
    let f = blob.fields();
    let clock_max = f64::from(CLOCK_AND_SPEED_LIMIT - 1);
    ((f64::from(f.frames) - 1.0) / from_q16(f.speed_q16)).clamp(0.0, clock_max)
}

/// The float64 reference's parameters for a blob's settings (the dyadic fixed-point values
/// are exact in f64, so both paths see the same F, A, σ and windows).
pub fn reference_params(fields: &HeaderFields) -> ReferenceParams {
    ReferenceParams {
        columns: fields.columns as usize,
        rows: fields.rows as usize,
        slices: fields.slices as usize,
        inserted: fields.inserted,
        length_x: fields.length_x,
        length_z: fields.length_z,
        sigma: from_q16(fields.sigma_q16),
        window_x: from_q16(fields.window_x_q16),
        window_z: from_q16(fields.window_z_q16),
        fluctuation: from_q14(fields.fluctuation_q14.into()),
        speed: from_q16(fields.speed_q16),
        policy: fields.policy,
        rest_level: fields.rest_level,
    }
}

/// The blob's stored (Q1.14) noise table as float64.
pub fn noise_table<T: AsRef<[u8]>>(blob: &Blob<T>) -> NoiseTable {
    let f = blob.fields();
    NoiseTable {
        rows: f.noise_rows as usize,
        slices: f.slices as usize,
        values: blob.noise_values().iter().map(|v| from_q14(v.get().into())).collect(),
    }
}

/// Bytes of RAM the core's animator takes for `(N, K)`: its accumulators (`12 N`), line
/// frames (`4 K`), z kernel and bookkeeping. Matches `size_of::<Animator<N, M, K>>()` for
/// the sizes the host instantiates (checked by a test).
pub fn animator_ram_bytes(columns: usize, slices: usize) -> usize {
    let fixed = std::mem::size_of::<waveslice_core::Animator<'static, 1, 1, 1>>() - 12 - 4;
    fixed + 12 * columns + 4 * slices
}

/// A human-readable description of a blob's header and memory budget.
pub fn describe<T: AsRef<[u8]>>(blob: &Blob<T>) -> String {
    let f = blob.fields();
    let mut s = String::new();
    let _ = writeln!(s, "waveslice blob, format version {}", waveslice_core::blob::FORMAT_VERSION);
    let _ = writeln!(
        s,
        "  mesh            N x M = {} x {} over {} m x {} m",
        f.columns, f.rows, f.length_x, f.length_z
    );
    let _ = writeln!(
        s,
        "  slices          K = {} ({} inserted slices)",
        f.slices,
        if f.inserted { f.slices - 1 } else { 0 }
    );
    let _ = writeln!(
        s,
        "  frames          S = {} every {} s ({} s of simulation)",
        f.frames,
        f.frame_dt,
        f.frames as f64 * f.frame_dt
    );
    let _ = writeln!(s, "  splashes        {} particles", f.splash_total);
    let _ = writeln!(
        s,
        "  rest level      {} m, height quantum {:.3e} m, x-weight bits {}",
        f.rest_level, f.height_quantum, f.weight_bits_x
    );
    let filter = f.noise_filter.name();
    let _ = writeln!(
        s,
        "  noise           T x K = {} x {}, beta {}, gamma {}, cutoff {} ({filter}), seed {}",
        f.noise_rows, f.slices, f.noise_beta, f.noise_gamma, f.noise_cutoff, f.noise_seed
    );
    let _ = writeln!(
        s,
        "  filter          sigma {} cells, window {} x {} cells",
        from_q16(f.sigma_q16),
        from_q16(f.window_x_q16),
        from_q16(f.window_z_q16)
    );
    let speed = from_q16(f.speed_q16);
    let _ = writeln!(
        s,
        "  sampling        F = {}, A = {} frames per noise row, policy {:?}",
        from_q14(f.fluctuation_q14.into()),
        speed,
        f.policy
    );
    if let Some(lookup) = NoiseLookup::new(blob.noise_values(), f.noise_rows, f.slices) {
        let m = lookup.monotonicity(f.fluctuation_q14);
        let _ = writeln!(
            s,
            "  monotonicity    max drop {:.4}, F * max drop = {:.4}: frames {}",
            from_q15(m.max_drop_q15),
            from_q14(f.fluctuation_q14.into()) * from_q15(m.max_drop_q15),
            if m.monotone { "never go backwards" } else { "can go backwards (F * max drop > 1)" }
        );
    }
    let end = last_frame_clock(blob);
    let _ = writeln!(s, "  playback        the last frame is reached at tau = {end:.2} noise rows");
    let _ = writeln!(s, "memory budget");
    let _ = writeln!(s, "  flash (blob)    {} bytes", blob.as_bytes().len());
    let _ = writeln!(
        s,
        "  RAM (animator)  {} bytes, plus the caller's row buffer of {} bytes (or {} bytes for a whole field)",
        animator_ram_bytes(f.columns as usize, f.slices as usize),
        2 * f.columns as usize,
        2 * f.columns as usize * f.rows as usize
    );
    s
}
