//! Two processes fed the same scripted inputs agree bit for bit (docs/netcode.md).
//!
//! ```sh
//! cargo run --release -p waveslice-tests --example netcode            # 600 ticks, seed 1
//! cargo run --release -p waveslice-tests --example netcode -- 2000 7  # ticks, seed
//! ```
//!
//! The parent writes one input script (the golden script of `waveslice_goldens` followed by
//! seeded random impulses and movers, some of them out of range) and starts two peers of
//! itself (`--peer A` and `--peer B`), giving each the script on its standard input as text
//! lines `tick kind fields…`. Each peer plays the tiny fixture disturbed (`Disturbed` over
//! `Surge<16, 16, 32>`), applies each tick's inputs in order after that tick's step, and prints
//! one line per tick: `tick digest`, the FNV-1a digest so far of the disturbed rows, the inputs'
//! reports and the motion queries ([`waveslice_tests::hash_tick`]). Peer B also makes extra
//! queries between ticks (heights, velocities, footprints, the baked field at future ticks),
//! which must change nothing. The parent compares the two outputs line by line and exits 1 at
//! the first difference; over the golden script's ticks the digest must also be the host
//! test's `GOLDEN_DISTURBANCE` (checked at its last tick).

use std::io::{BufRead, Write};
use std::process::{Command, ExitCode, Stdio};

use waveslice_core::HeightField;
use waveslice_core::disturbance::Mover;
use waveslice_core::rng::SplitMix64;
use waveslice_tests::{
    DISTURB_SCRIPT, DISTURB_TICKS, DisturbInput, FNV_OFFSET, GOLDEN_DISTURBANCE, apply, fnv1a64, hash_tick,
    tiny_disturbed,
};

const FIXTURE: &[u8] = include_bytes!("../fixtures/tiny.wsb");

fn line(tick: u64, input: DisturbInput) -> String {
    match input {
        DisturbInput::Impulse { x_q16, z_q16, radius_q16, strength } => {
            format!("{tick} impulse {x_q16} {z_q16} {radius_q16} {strength}")
        }
        DisturbInput::Mover { slot, mover: None } => format!("{tick} stop {slot}"),
        DisturbInput::Mover { slot, mover: Some(m) } => format!(
            "{tick} mover {slot} {} {} {} {} {} {}",
            m.x_q16, m.z_q16, m.vx_q16, m.vz_q16, m.radius_q16, m.strength
        ),
    }
}

fn parse(text: &str) -> Result<(u64, DisturbInput), String> {
    let words: Vec<&str> = text.split_whitespace().collect();
    let int = |i: usize| -> Result<i64, String> {
        words
            .get(i)
            .ok_or(format!("line {text:?}: field {i} missing"))?
            .parse::<i64>()
            .map_err(|e| format!("line {text:?}: field {i}: {e}"))
    };
    let tick = int(0)? as u64;
    let input = match words.get(1).copied() {
        Some("impulse") => DisturbInput::Impulse {
            x_q16: int(2)? as i32,
            z_q16: int(3)? as i32,
            radius_q16: int(4)? as i32,
            strength: int(5)? as i32,
        },
        Some("stop") => DisturbInput::Mover { slot: int(2)? as usize, mover: None },
        Some("mover") => DisturbInput::Mover {
            slot: int(2)? as usize,
            mover: Some(Mover {
                x_q16: int(3)? as i32,
                z_q16: int(4)? as i32,
                vx_q16: int(5)? as i32,
                vz_q16: int(6)? as i32,
                radius_q16: int(7)? as i32,
                strength: int(8)? as i32,
            }),
        },
        other => return Err(format!("line {text:?}: unknown input {other:?}")),
    };
    Ok((tick, input))
}

/// The script: the golden one, then random inputs every few ticks up to `ticks`.
fn script(ticks: u64, seed: u64) -> Vec<(u64, DisturbInput)> {
    let mut inputs = DISTURB_SCRIPT.to_vec();
    let mut rng = SplitMix64::new(seed);
    let mut uniform = |lo: i64, hi: i64| lo + (rng.next_u64() % (hi - lo + 1) as u64) as i64;
    let mut tick = DISTURB_TICKS + 1;
    while tick <= ticks {
        let x = uniform(-(1 << 16), 17 << 16) as i32;
        let z = uniform(-(1 << 16), 17 << 16) as i32;
        let radius = uniform(1 << 16, 9 << 16) as i32;
        let strength = uniform(-17_000, 17_000) as i32;
        let input = if uniform(0, 3) == 0 {
            let (vx, vz) = (uniform(-(3 << 15), 3 << 15) as i32, uniform(-(3 << 15), 3 << 15) as i32);
            let mover = Mover {
                x_q16: x,
                z_q16: z,
                vx_q16: vx,
                vz_q16: vz,
                radius_q16: radius,
                strength: strength / 40,
            };
            DisturbInput::Mover { slot: uniform(0, 4) as usize, mover: Some(mover) }
        } else {
            DisturbInput::Impulse { x_q16: x, z_q16: z, radius_q16: radius, strength }
        };
        inputs.push((tick, input));
        tick += uniform(1, 12) as u64;
    }
    inputs
}

/// A peer: reads the script from stdin, prints `tick digest` per tick.
fn peer(name: &str, ticks: u64) -> Result<(), String> {
    let mut inputs = Vec::new();
    for text in std::io::stdin().lock().lines() {
        inputs.push(parse(&text.map_err(|e| format!("stdin: {e}"))?)?);
    }
    let mut field = tiny_disturbed(FIXTURE)?;
    let mut out = std::io::BufWriter::new(std::io::stdout().lock());
    let mut h = FNV_OFFSET;
    let mut next = 0;
    for tick in 0..=ticks {
        if tick > 0 {
            let r = field.step().map_err(|e| e.to_string())?;
            h = fnv1a64(h, &r.saturated.to_le_bytes());
            h = fnv1a64(h, &r.movers_left.to_le_bytes());
        }
        while let Some(&(t, input)) = inputs.get(next).filter(|(t, _)| *t == tick) {
            let _ = t;
            for word in apply(&mut field, input) {
                h = fnv1a64(h, &word.to_le_bytes());
            }
            next += 1;
        }
        if name == "B" {
            // Observations between ticks: they must not change the state.
            let mut row = [0i16; 16];
            for m in (0..16).rev() {
                field.row(m, &mut row).map_err(|e| e.to_string())?;
            }
            let _ = field.velocity_at((tick % 17) as i32 * 61_000, 3 << 16);
            let _ = field.footprint_height(8 << 16, 8 << 16, 7 << 16, 2 << 16);
            let future = field.clock().tau(tick + 1000).map_err(|e| e.to_string())?;
            field.set_clock(future);
            let _ = field.height_at(5 << 16, 5 << 16);
            field.set_clock(field.clock().tau(tick).map_err(|e| e.to_string())?);
        }
        h = hash_tick(&mut field, h);
        writeln!(out, "{tick} {h:#018x}").map_err(|e| e.to_string())?;
    }
    Ok(())
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().collect();
    let number = |i: usize, default: u64| args.get(i).and_then(|a| a.parse().ok()).unwrap_or(default);
    if args.get(1).map(String::as_str) == Some("--peer") {
        let name = args.get(2).cloned().unwrap_or_default();
        return match peer(&name, number(3, 600)) {
            Ok(()) => ExitCode::SUCCESS,
            Err(e) => {
                eprintln!("peer {name}: {e}");
                ExitCode::FAILURE
            }
        };
    }
    let (ticks, seed) = (number(1, 600).max(DISTURB_TICKS), number(2, 1));
    let text: String = script(ticks, seed).into_iter().map(|(t, i)| line(t, i) + "\n").collect();
    let run = |name: &str| -> Result<String, String> {
        let exe = std::env::current_exe().map_err(|e| e.to_string())?;
        let mut child = Command::new(exe)
            .args(["--peer", name, &ticks.to_string()])
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .spawn()
            .map_err(|e| format!("cannot start peer {name}: {e}"))?;
        child.stdin.take().ok_or("no stdin")?.write_all(text.as_bytes()).map_err(|e| e.to_string())?;
        let output = child.wait_with_output().map_err(|e| e.to_string())?;
        if !output.status.success() {
            return Err(format!("peer {name} failed: {}", output.status));
        }
        String::from_utf8(output.stdout).map_err(|e| e.to_string())
    };
    let (a, b) = match (run("A"), run("B")) {
        (Ok(a), Ok(b)) => (a, b),
        (Err(e), _) | (_, Err(e)) => {
            eprintln!("netcode: {e}");
            return ExitCode::FAILURE;
        }
    };
    let (lines_a, lines_b): (Vec<&str>, Vec<&str>) = (a.lines().collect(), b.lines().collect());
    if lines_a.len() != ticks as usize + 1 || lines_b.len() != lines_a.len() {
        eprintln!("netcode: FAIL: {} and {} lines for {} ticks", lines_a.len(), lines_b.len(), ticks + 1);
        return ExitCode::FAILURE;
    }
    if let Some((la, lb)) = lines_a.iter().zip(&lines_b).find(|(la, lb)| la != lb) {
        eprintln!("netcode: FAIL: the peers disagree: A {la:?}, B {lb:?}");
        return ExitCode::FAILURE;
    }
    let golden = format!("{DISTURB_TICKS} {GOLDEN_DISTURBANCE:#018x}");
    if lines_a.get(DISTURB_TICKS as usize) != Some(&golden.as_str()) {
        eprintln!(
            "netcode: FAIL: tick {DISTURB_TICKS} is {:?}, the golden script gives {golden:?}",
            lines_a.get(DISTURB_TICKS as usize)
        );
        return ExitCode::FAILURE;
    }
    let inputs = text.lines().count();
    println!(
        "netcode: OK: peers A and B agree bit for bit on all {} ticks ({inputs} inputs, seed {seed}); tick {DISTURB_TICKS} is the golden {GOLDEN_DISTURBANCE:#018x}; last {}",
        ticks + 1,
        lines_a.last().unwrap_or(&"")
    );
    ExitCode::SUCCESS
}
