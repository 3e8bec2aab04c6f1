//! The flash lever at the paper's size: bytes of blob against error, over bake stride and
//! x-weight bits.

use super::*;

/// Stored frames of the paper-sized flash study (12 s of simulation at 6 ms).
const PAPER_FRAMES: usize = 2000;

/// The flash lever at the paper's size: the synthetic wave stored as 2000 frames 6 ms apart
/// (12 s, the surging run's span; the waves travel at about 1.6 m/s, like the tank's shallow-water
/// speed √(g · 0.24 m) = 1.5 m/s), baked at 128 × 128, K = 256 with stride 1, 2, 4, 8 and x-weight
/// bits 8 and the most the frames allow. Error against the literal eq. (7) on all 2000 frames
/// (the stride-1 core's line frames). Bytes: the blob as baked (6 splash particles per frame) and
/// `blob_len` of the same header with no splash particle (the paper-sized MPS surging bake stores
/// 0 splash per frame). Returns the printed table and the CSV.
pub(crate) fn flash_study() -> Result<(String, String), Box<dyn std::error::Error>> {
    let wave = SyntheticWave { dt: 0.006, frames: PAPER_FRAMES, ..SyntheticWave::default() };
    let sequence = FrameSequence { scales: wave.scales(), frames: wave.frames() };
    let height = wave.wave_height();
    let paper_bytes = CoreVariant::PAPER.blob(&sequence);
    let paper = parse(&paper_bytes);
    let params = reference_params(paper.fields());
    let mut full = Core::new(paper)?;
    let mut field = vec![[0i16; N]; N];
    let clocks = accuracy_clocks();
    let expected: Vec<(Vec<usize>, Vec<f64>)> = clocks
        .iter()
        .map(|&tau| {
            let lines = full.frame(tau, &mut field);
            let heights = reference::heights_for_frames(&sequence.frames, &lines, &params).heights;
            (lines, heights)
        })
        .collect();

    let mut table = String::new();
    writeln!(
        table,
        "\nflash study: synthetic wave, {PAPER_FRAMES} frames 6 ms apart (12 s), 128 x 128, K = 256, H = {height} m"
    )?;
    writeln!(
        table,
        "| stride | q_x | frames | blob B (6 splash/frame) | blob B (0 splash) | MiB (0 splash) | max / H | p99.9 / H | RMS / H | fits 1 MiB at <= H/1000 (0 splash) |"
    )?;
    writeln!(table, "|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|")?;
    let mut csv = String::from(
        "stride,weight_bits_x,frames,blob_bytes,blob_bytes_no_splash,max_error_over_h,p999_error_over_h,rms_error_over_h\n",
    );
    for stride in [1usize, 2, 4, 8] {
        for max_bits in [14u32, 8] {
            let variant = CoreVariant { stride, max_weight_bits_x: max_bits, ..CoreVariant::PAPER };
            let bytes = variant.blob(&sequence);
            let blob = parse(&bytes);
            let f: HeaderFields = *blob.fields();
            let no_splash = blob_len(&HeaderFields { splash_total: 0, ..f })?;
            let mut core = Core::new(blob)?;
            let mut errors = Errors::default();
            for (&tau, (_, reference)) in clocks.iter().zip(&expected) {
                core.frame(tau, &mut field);
                errors.add(&core_heights_m(&field, f.rest_level, f.height_quantum), reference);
            }
            let (max, p999, rms) = (errors.max() / height, errors.p999() / height, errors.rms() / height);
            let fits = no_splash <= FLASH_BUDGET && max <= FLASH_ERROR;
            writeln!(
                table,
                "| {stride} | {} | {} | {} | {no_splash} | {:.3} | {max:.2e} | {p999:.2e} | {rms:.2e} | {} |",
                f.weight_bits_x,
                f.frames,
                bytes.len(),
                no_splash as f64 / FLASH_BUDGET as f64,
                if fits { "yes" } else { "no" }
            )?;
            writeln!(
                csv,
                "{stride},{},{},{},{no_splash},{max:e},{p999:e},{rms:e}",
                f.weight_bits_x,
                f.frames,
                bytes.len()
            )?;
        }
    }
    Ok((table, csv))
}
