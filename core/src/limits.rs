//! Every size and range limit of the format and the animator, in one place.
//!
//! The blob header check, the animator's const-generic sizes and the host's animation settings
//! and baker all test against these constants and quote the matching `*_RANGE` text in their
//! errors, so a limit and its message cannot drift apart. Each range text is built from the
//! same literal as its constant (by `range_limit!`), not typed twice.

/// Defines `pub const $max: $ty = $value` and, for each `$range`, the text
/// `"1..=$value"` followed by that range's suffix (its unit, as the message shows it).
macro_rules! range_limit {
    ($(#[$doc:meta])* $max:ident: $ty:ty = 1..=$value:literal; $($range:ident $(+ $suffix:literal)?),+) => {
        $(#[$doc])*
        pub const $max: $ty = $value;
        $(
            #[doc = concat!(
                "[`", stringify!($max), "`] as an allowed range in error messages: `1..=",
                stringify!($value), $($suffix,)? "`."
            )]
            pub const $range: &str = concat!("1..=", stringify!($value) $(, $suffix)?);
        )+
    };
    // The same for a limit whose range starts at zero.
    ($(#[$doc:meta])* $max:ident: $ty:ty = 0..=$value:literal; $($range:ident $(+ $suffix:literal)?),+) => {
        $(#[$doc])*
        pub const $max: $ty = $value;
        $(
            #[doc = concat!(
                "[`", stringify!($max), "`] as an allowed range in error messages: `0..=",
                stringify!($value), $($suffix,)? "`."
            )]
            pub const $range: &str = concat!("0..=", stringify!($value) $(, $suffix)?);
        )+
    };
}

range_limit!(
    /// Mesh columns N (along x): the header field `columns` and the animator's `N`.
    MAX_COLUMNS: u16 = 1..=4096; COLUMNS_RANGE
);
range_limit!(
    /// Mesh rows M (along z): the header field `rows` and the animator's `M`.
    MAX_ROWS: u16 = 1..=4096; ROWS_RANGE
);
range_limit!(
    /// Real slices K: the header field `slices` and the animator's `K`.
    MAX_SLICES: u16 = 1..=8192; SLICES_RANGE
);
range_limit!(
    /// Noise table rows T (time).
    MAX_NOISE_ROWS: u16 = 1..=4096; NOISE_ROWS_RANGE
);
range_limit!(
    /// Stored frames S: each slice line holds its frame index as a `u16`.
    MAX_FRAMES: u32 = 1..=65535; FRAMES_RANGE
);
range_limit!(
    /// Fractional bits of a Gaussian weight (x and z): a weight then fits 15 bits.
    MAX_WEIGHT_BITS: u32 = 1..=14; WEIGHT_BITS_RANGE
);
range_limit!(
    /// Full window width along x or z, in cells (stored Q16.16).
    MAX_WINDOW_CELLS: u32 = 1..=64; WINDOW_CELLS_RANGE + " cells", WINDOW_Q16_RANGE + " cells (Q16.16)"
);

range_limit!(
    /// Ripple directions D a blob may hold (each has its own noise table and rotated grid).
    MAX_DIRECTIONS: usize = 1..=8; DIRECTIONS_RANGE
);

/// Smallest output side a ripple's rotations may leave, relative to the local grids' side
/// ([`crate::blob::ripple_scale`]): below it most of each reconstruction would be thrown away.
pub const MIN_RIPPLE_SCALE: f64 = 0.5;

/// Upper bound, exclusive, of every unsigned Q16.16 quantity: the clock τ in noise rows, the
/// speed A in frames per noise row and σ in cells all have 16 integer bits.
pub const CLOCK_AND_SPEED_LIMIT: u32 = 1 << 16;

/// Largest weight sum of one row window (the z weights): with `Den <= MAX_COLUMN_WEIGHT` it
/// keeps a row sum `S_den` below 2^29, where the mean's remainder fits 32 bits
/// ([`crate::fixed_point::mean_from_row_sums`]).
pub const MAX_WEIGHT_SUM: u32 = (1 << 14) - 1;

/// Largest x-weight sum `Den` of one profile column: 15 bits, so that `Den` multiplies as a
/// signed 16-bit half of its column record (format version 3) and `w_z · Den < 2^30`.
pub const MAX_COLUMN_WEIGHT: u32 = i16::MAX as u32;

/// Largest `|height|` in quanta from the rest level a particle or a reconstructed cell may have.
pub const MAX_HEIGHT_QUANTA: i32 = i16::MAX as i32;

/// Defines `pub const $max: f64 = $value` and the range text `$range` quoted by the header
/// check, built from the same literal: `(0, $value] unit` for a positive scale, or
/// `[-$value, $value] unit` for a signed one.
macro_rules! scale_limit {
    ($(#[$doc:meta])* $max:ident = $value:literal; positive $range:ident + $unit:literal) => {
        $(#[$doc])*
        pub const $max: f64 = $value;
        #[doc = concat!("[`", stringify!($max), "`] as an allowed range in error messages.")]
        pub const $range: &str = concat!("(0, ", stringify!($value), "] ", $unit);
    };
    ($(#[$doc:meta])* $max:ident = $value:literal; signed $range:ident + $unit:literal) => {
        $(#[$doc])*
        pub const $max: f64 = $value;
        #[doc = concat!("[`", stringify!($max), "`] as an allowed range in error messages.")]
        pub const $range: &str = concat!("[-", stringify!($value), ", ", stringify!($value), "] ", $unit);
    };
}

scale_limit!(
    /// Largest domain length along x or z a blob may state, metres (100 km: far beyond any tank
    /// or bay the method animates). With [`MAX_LEVEL_M`] and [`MAX_HEIGHT_QUANTUM_M`] it bounds
    /// every coordinate a host forms from a header (`rest_level + quantum · height`, camera
    /// distances of a few lengths) well inside f64, so no product of header values overflows or
    /// loses all precision.
    MAX_LENGTH_M = 1e5; positive LENGTH_RANGE + "m"
);
scale_limit!(
    /// Largest `|rest_level|` a blob may state, metres.
    MAX_LEVEL_M = 1e5; signed LEVEL_RANGE + "m"
);
scale_limit!(
    /// Largest height quantum a blob may state, metres: the whole `i16` range then spans
    /// ±32.8 km. A real surface is quantised in micrometres to millimetres; a quantum near this
    /// bound means the baker met an outlier particle, not water.
    MAX_HEIGHT_QUANTUM_M = 1.0; positive HEIGHT_QUANTUM_RANGE + "m"
);
scale_limit!(
    /// Largest time between stored frames a blob may state, seconds (one hour).
    MAX_FRAME_DT_S = 3600.0; positive FRAME_DT_RANGE + "s"
);

range_limit!(
    /// Spawn radius of artificial splashes, height quanta (2^20): an offset, a real particle's
    /// coordinate plus it, and the squared distance stay far inside `i32`/`i64`.
    MAX_SPLASH_RADIUS: u32 = 0..=1048576; SPLASH_RADIUS_RANGE + " height quanta"
);
range_limit!(
    /// Velocity jitter of artificial splashes, height quanta per second (2^30), so a real
    /// velocity plus the jitter saturates rather than wraps.
    MAX_SPLASH_JITTER: u32 = 0..=1073741824; SPLASH_JITTER_RANGE + " height quanta per second"
);
range_limit!(
    /// Steepest foam threshold, a slope of 256 (rise over run, Q16.16: 2^24), so that its
    /// square and the squared slopes of a row stay far inside `u64`.
    MAX_FOAM_SLOPE_Q16: u32 = 1..=16777216; FOAM_SLOPE_RANGE + " (Q16.16 slope)"
);

/// Largest splash radius of the foam grid, coarse cells: a splash foams at most 17 × 17 cells.
pub const MAX_FOAM_SPLASH_RADIUS: u8 = 8;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn range_texts_quote_their_constants() {
        assert_eq!(COLUMNS_RANGE, "1..=4096");
        assert_eq!(MAX_COLUMNS, 4096);
        assert_eq!(FRAMES_RANGE, "1..=65535");
        assert_eq!(WINDOW_CELLS_RANGE, "1..=64 cells");
        assert_eq!(WINDOW_Q16_RANGE, "1..=64 cells (Q16.16)");
        assert_eq!(MAX_FRAMES, u16::MAX as u32);
        assert_eq!(LENGTH_RANGE, "(0, 1e5] m");
        assert_eq!(LEVEL_RANGE, "[-1e5, 1e5] m");
        assert_eq!(MAX_LENGTH_M, 1e5);
    }
}
