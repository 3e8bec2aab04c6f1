//! The Cortex-M4 instruction counts are measured in one place, `tests/firmware/m4_counts.csv`
//! (written by `tests/firmware/run.sh`); the copies that quote them must say the same: the
//! table `waveslice inspect` prints (`blob_info::CORTEX_M4_INSTRUCTIONS`) and the README's
//! measured table. When the firmware's counts change, run.sh rewrites the file and these tests
//! name every copy to update.

use waveslice_bake::blob_info::CORTEX_M4_INSTRUCTIONS;
use waveslice_goldens::support::Grouped;

const COUNTS: &str = include_str!("../../firmware/m4_counts.csv");
const README: &str = include_str!("../../../README.md");

/// `(name, instructions)` of every row of `m4_counts.csv`, its header checked.
fn counts() -> Vec<(&'static str, u64)> {
    let mut lines = COUNTS.lines();
    assert_eq!(lines.next(), Some("name,instructions"), "m4_counts.csv: unexpected header");
    lines
        .map(|line| {
            let (name, value) =
                line.split_once(',').unwrap_or_else(|| panic!("m4_counts.csv: bad row {line:?}"));
            (name, value.parse().unwrap_or_else(|e| panic!("m4_counts.csv: {name}: {e}")))
        })
        .collect()
}

/// `n` with its digits grouped by spaces as the README writes them (`1 027 040`).
pub(crate) fn grouped(n: u64) -> String {
    Grouped(n).to_string()
}

/// `x` rounded to three significant digits and grouped (`38 912.4` → `38 900`), as the README
/// quotes an error ratio.
pub(crate) fn three_digits(x: f64) -> String {
    let scale = 10f64.powi(x.log10().floor() as i32 - 2);
    grouped(((x / scale).round() * scale).round() as u64)
}

#[test]
fn grouped_writes_the_readmes_digit_groups() {
    assert_eq!(three_digits(38_912.4), "38 900");
    assert_eq!(three_digits(26_549.0), "26 500");
    assert_eq!(grouped(0), "0");
    assert_eq!(grouped(999), "999");
    assert_eq!(grouped(1_414), "1 414");
    assert_eq!(grouped(1_027_040), "1 027 040");
}

#[test]
fn blob_info_quotes_the_measured_counts() {
    let counts = counts();
    for &(name, _, _, _, _, quoted) in &CORTEX_M4_INSTRUCTIONS {
        let measured = counts
            .iter()
            .find(|&&(n, _)| n == name)
            .unwrap_or_else(|| panic!("blob_info::CORTEX_M4_INSTRUCTIONS has {name}, m4_counts.csv does not"))
            .1;
        assert_eq!(
            quoted, measured,
            "blob_info::CORTEX_M4_INSTRUCTIONS says {name} = {quoted}, tests/firmware/m4_counts.csv {measured}"
        );
    }
}

#[test]
fn the_readme_quotes_every_measured_count() {
    for (name, measured) in counts() {
        let figure = grouped(measured);
        assert!(
            README.contains(&figure),
            "README.md does not quote {name} = {figure} (tests/firmware/m4_counts.csv)"
        );
    }
}
