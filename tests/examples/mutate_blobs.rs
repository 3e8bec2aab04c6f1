//! Mutated blobs through the CLI (issue 13's target: zero panics and zero failures without a
//! message over 10 000 mutated blobs through `inspect`, `heights` and `render`).
//!
//! ```sh
//! cargo build --release -p waveslice
//! cargo run --release -p waveslice-tests --example mutate_blobs -- 10000 1
//! ```
//!
//! Each case takes one of the committed fixtures (surge, ripple, whirlpool) and flips random
//! bits, overwrites a random field-sized run, truncates or extends it; half the cases then
//! recompute the CRC, so that the checks behind the checksum (ranges, counts, the scene block,
//! the whirlpool map, the profiles) are reached too. Every command must exit 0, or exit 1
//! with a message on stderr; a panic (exit 101, "panicked"), a signal or a silent failure is
//! counted and printed, and the run exits 1 if there is any.

use std::path::Path;
use std::process::Command;

use waveslice_core::blob::crc32;
use waveslice_core::rng::SplitMix64;

const FIXTURES: [&[u8]; 3] = [
    include_bytes!("../fixtures/tiny.wsb"),
    include_bytes!("../fixtures/tiny-ripple.wsb"),
    include_bytes!("../fixtures/tiny-whirlpool.wsb"),
];

fn mutate(rng: &mut SplitMix64, original: &[u8]) -> Vec<u8> {
    let mut bytes = original.to_vec();
    let pick = |rng: &mut SplitMix64, n: usize| (rng.next_u64() % n.max(1) as u64) as usize;
    match rng.next_u64() % 4 {
        0 => {
            for _ in 0..1 + pick(rng, 4) {
                let at = pick(rng, bytes.len());
                bytes[at] ^= 1 << pick(rng, 8);
            }
        }
        1 => {
            // A header or scene-block field overwritten with random bytes.
            let at = pick(rng, 216.min(bytes.len()));
            for b in bytes.iter_mut().skip(at).take(1 + pick(rng, 8)) {
                *b = rng.next_u64() as u8;
            }
        }
        2 => bytes.truncate(pick(rng, bytes.len())),
        _ => bytes.extend((0..1 + pick(rng, 64)).map(|_| rng.next_u64() as u8)),
    }
    if rng.next_u64().is_multiple_of(2) && bytes.len() >= 4 {
        let at = bytes.len() - 4;
        let crc = crc32(&bytes[..at]);
        bytes[at..].copy_from_slice(&crc.to_le_bytes());
    }
    bytes
}

#[derive(Default)]
struct Tally {
    ok: usize,
    refused: usize,
    bad: Vec<String>,
}

fn main() {
    let mut args = std::env::args().skip(1);
    let count: usize = args.next().and_then(|a| a.parse().ok()).unwrap_or(10_000);
    let seed: u64 = args.next().and_then(|a| a.parse().ok()).unwrap_or(1);
    let cli = Path::new(env!("CARGO_MANIFEST_DIR")).join("../target/release/waveslice");
    assert!(cli.is_file(), "build the CLI first: cargo build --release -p waveslice ({})", cli.display());
    let dir = tempfile::tempdir().expect("a temporary directory");
    let blob = dir.path().join("mutated.wsb");
    let (csv, frames) = (dir.path().join("h.csv"), dir.path().join("frames"));
    let mut rng = SplitMix64::new(seed);
    let mut tally = Tally::default();
    let started = std::time::Instant::now();
    for case in 0..count {
        let fixture = FIXTURES[case % FIXTURES.len()];
        std::fs::write(&blob, mutate(&mut rng, fixture)).expect("write the mutated blob");
        let b = blob.to_str().expect("a UTF-8 path");
        let commands: [Vec<&str>; 3] = [
            vec!["inspect", b],
            vec!["heights", b, "--tau", "0.5", "-o", csv.to_str().expect("path")],
            vec!["render", b, "-o", frames.to_str().expect("path"), "--frames", "1", "--size", "32x18"],
        ];
        for args in commands {
            let _ = std::fs::remove_dir_all(&frames);
            let out = Command::new(&cli).args(&args).output().expect("run the CLI");
            let stderr = String::from_utf8_lossy(&out.stderr);
            match out.status.code() {
                Some(0) => tally.ok += 1,
                Some(1) if !stderr.trim().is_empty() && !stderr.contains("panicked") => tally.refused += 1,
                code => {
                    tally.bad.push(format!("case {case} `{}`: exit {code:?}: {}", args[0], stderr.trim()))
                }
            }
        }
    }
    println!(
        "{count} mutated blobs (seed {seed}), {} commands in {:.0} s: {} succeeded, {} refused with a message, {} bad",
        3 * count,
        started.elapsed().as_secs_f64(),
        tally.ok,
        tally.refused,
        tally.bad.len()
    );
    for line in tally.bad.iter().take(20) {
        println!("  {line}");
    }
    if !tally.bad.is_empty() {
        std::process::exit(1);
    }
}
