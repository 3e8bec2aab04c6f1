//! `docs/mps.md`'s `[simulation]` table is a contract: every key the parser takes is listed,
//! every default it states is the parser's, and every numeric range end it states is where the
//! validator starts refusing the key.

use waveslice_mps::RangeError;

use crate::docs_table::rows_after;
use waveslice_mps::scene::{REQUIRED_KEYS, Scene, SceneError};

const DOCS: &str = include_str!("../../../../docs/mps.md");

/// The required keys of the baseline scene.
const BASE: [(&str, &str); 3] = [("spacing", "0.01"), ("dt", "0.0005"), ("steps", "10")];

/// A valid scene without the required keys `drop`, with `extra` (`key = value`) in its
/// `[simulation]` table (replacing a required key of that name).
fn scene_without(drop: &str, extra: &str) -> Result<Scene, SceneError> {
    let extra_key = extra.split('=').next().unwrap_or("").trim();
    let base: Vec<String> = BASE
        .iter()
        .filter(|(k, _)| *k != drop && *k != extra_key)
        .map(|(k, v)| format!("{k} = {v}"))
        .collect();
    let text =
        format!("[simulation]\n{}\n{extra}\n[hydrostatic]\nwidth = 0.2\ndepth = 0.1\n", base.join("\n"));
    Scene::from_toml_str(&text, "docs-table")
}

/// A valid scene with `extra` in its `[simulation]` table.
fn scene_with(extra: &str) -> Result<Scene, SceneError> {
    scene_without("", extra)
}

/// `(key, default, range)` of every row of the `[simulation]` table.
fn simulation_rows() -> Vec<(String, String, String)> {
    rows_after(DOCS, "### `[simulation]`")
        .into_iter()
        .map(|cells| (cells[0].trim_matches('`').to_string(), cells[1].clone(), cells[3].clone()))
        .collect()
}

/// The keys the parser takes, from its own "expected one of" message.
fn parser_keys() -> Vec<String> {
    let Err(SceneError::UnknownKey { message, .. }) = scene_with("no_such_key = 1") else {
        panic!("an unknown key must be refused");
    };
    let expected = message.split("expected one of").nth(1).expect("serde lists the fields");
    expected.split(',').map(|k| k.trim().trim_matches('`').to_string()).collect()
}

#[test]
fn every_key_the_parser_takes_is_documented_once() {
    let mut documented: Vec<String> = simulation_rows().into_iter().map(|(k, _, _)| k).collect();
    let mut parsed = parser_keys();
    documented.sort();
    parsed.sort();
    assert!(parsed.len() >= 25, "{parsed:?}");
    assert_eq!(documented, parsed);
}

#[test]
fn the_documented_defaults_are_the_parsers() {
    let baseline = scene_with("").expect("the baseline scene is valid");
    let mut checked = 0;
    for (key, default, _) in simulation_rows() {
        if default == "required" {
            assert!(REQUIRED_KEYS.contains(&key.as_str()), "{key} is documented as required");
            match scene_without(&key, "") {
                Err(SceneError::MissingKey { key: missing, .. }) => assert_eq!(missing, key),
                other => panic!("without {key}: {other:?}"),
            }
            checked += 1;
            continue;
        }
        // "1 000 000" is written with thin spaces for reading; TOML takes the digits.
        let value = default.trim_matches('`').replace(' ', "");
        // Model-dependent defaults are documented in words (and tested with the models).
        let Ok(scene) = scene_with(&format!("{key} = {value}")) else {
            assert!(default.contains('('), "{key}: documented default {default} is refused");
            continue;
        };
        assert_eq!(scene.simulation, baseline.simulation, "{key}: documented default {default}");
        checked += 1;
    }
    assert!(checked >= 27, "{checked} rows checked");
}

/// A number of a range's end as the table writes it, if it is one.
fn number(text: &str) -> Option<f64> {
    text.trim().replace(' ', "").parse().ok()
}

#[test]
fn the_documented_numeric_range_ends_are_where_the_validator_refuses() {
    let mut ends = 0;
    for (key, default, range) in simulation_rows() {
        let range = range.split(", and").next().unwrap_or(&range).trim().to_string();
        // A count: an integer range, or an integer default ("1 000 000").
        let integer = range.contains("..=") || default.replace(' ', "").parse::<i64>().is_ok();
        let (low, high, low_open, high_open) = if let Some((low, high)) = range.split_once("..=") {
            (number(low), number(high.split(',').next().unwrap()), false, false)
        } else if let Some(low) = range.strip_prefix('≥') {
            (number(low), None, false, false)
        } else if range.starts_with(['(', '[']) && range.ends_with([')', ']']) {
            let (low, high) = range[1..range.len() - 1].split_once(',').unwrap();
            (number(low), number(high), range.starts_with('('), range.ends_with(')'))
        } else {
            continue;
        };
        let step = |v: f64| if integer { 1.0 } else { (v.abs() * 1e-3).max(1e-9) };
        let outside = [
            low.map(|v| if low_open { v } else { v - step(v) }),
            high.map(|v| if high_open { v } else { v + step(v) }),
        ];
        for value in outside.into_iter().flatten() {
            if integer && value < 0.0 {
                continue; // an unsigned key cannot be written below zero
            }
            let written = if integer { format!("{}", value as i64) } else { format!("{value:e}") };
            match scene_with(&format!("{key} = {written}")) {
                // The layer counts are refused with the walls' reason, naming the key.
                Err(
                    SceneError::OutOfRange(RangeError { key: refused, .. })
                    | SceneError::OpenWalls { key: refused, .. },
                ) => {
                    assert_eq!(refused, format!("simulation.{key}"), "{key} = {written}")
                }
                other => panic!("{key} = {written} (documented range {range}): {other:?}"),
            }
            ends += 1;
        }
    }
    assert!(ends >= 30, "{ends} range ends checked");
}
