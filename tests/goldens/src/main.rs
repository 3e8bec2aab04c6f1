//! Prints every golden of `waveslice_goldens` as `NAME=value` lines (digests as `0x` and 16
//! lower-case hex digits, clocks comma-separated), for the shell scripts that check what the
//! firmware and the browser printed.
use waveslice_goldens as g;

fn main() {
    for (name, value) in [
        ("GOLDEN_HEIGHTS", g::GOLDEN_HEIGHTS),
        ("GOLDEN_HEIGHT_AT", g::GOLDEN_HEIGHT_AT),
        ("GOLDEN_SPLASHES", g::GOLDEN_SPLASHES),
        ("GOLDEN_RIPPLE", g::GOLDEN_RIPPLE),
        ("GOLDEN_WHIRLPOOL", g::GOLDEN_WHIRLPOOL),
        ("GOLDEN_PAPER_SURGE", g::GOLDEN_PAPER_SURGE),
        ("GOLDEN_PAPER_RIPPLE", g::GOLDEN_PAPER_RIPPLE),
        ("GOLDEN_PAPER_WHIRLPOOL", g::GOLDEN_PAPER_WHIRLPOOL),
        ("GOLDEN_PAPER_SURGE_FAST", g::GOLDEN_PAPER_SURGE_FAST),
        ("GOLDEN_NORMALS", g::GOLDEN_NORMALS),
        ("GOLDEN_PAPER_HEIGHT_AT", g::GOLDEN_PAPER_HEIGHT_AT),
    ] {
        println!("{name}={value:#018x}");
    }
    println!("GOLDEN_BLOB_LEN={}", g::GOLDEN_BLOB_LEN);
    println!("GOLDEN_BLOB_SHA256={}", g::GOLDEN_BLOB_SHA256);
    let clocks: Vec<String> = g::DIGEST_CLOCKS.iter().map(u32::to_string).collect();
    println!("DIGEST_CLOCKS={}", clocks.join(","));
}
