//! `docs/mps.md`'s set-up tables (`[dam_break]`, `[hydrostatic]`, `[surging]`, `[wavemaker]`,
//! `[ripple]`) are a contract, as its `[simulation]` table is (`mps_docs_keys`): every key the
//! parser takes is listed once, `required` keys are required, every default (a number or a
//! formula of other keys: `2a`, `height + a`, `1.25 depth`) is the parser's, and every range
//! the table states at the start of its cell (`whole number ≥ 4 of spacings`, `≥ depth`,
//! `> 10 dt`, `(0, 10]`, `[0, depth)`, `0 or ≥ 2 spacings`) is where the validator starts
//! refusing the key, naming it.
//!
//! Each check can fail: `a_drifted_table_is_caught` runs them on edited copies of the docs.

use waveslice_mps::RangeError;

use crate::docs_table::rows_after;
use waveslice_mps::scene::{Scene, SceneError};

const DOCS: &str = include_str!("../../../../docs/mps.md");

/// Each set-up table with a valid small scene that has it.
const SETUPS: [(&str, &str); 5] = [
    ("dam_break", include_str!("../../../../scenes/dam-break-small.toml")),
    ("hydrostatic", include_str!("../../../../scenes/hydrostatic-small.toml")),
    ("surging", include_str!("../../../../scenes/surging-small.toml")),
    ("wavemaker", include_str!("../../../../scenes/wavemaker-small.toml")),
    ("ripple", include_str!("../../../../scenes/ripple-small.toml")),
];

/// One row of a set-up table.
#[derive(Debug, Clone)]
struct Row {
    key: String,
    default: String,
    range: String,
}

/// The rows of `### \`[setup]\``'s table in `docs`.
fn rows(docs: &str, setup: &str) -> Vec<Row> {
    rows_after(docs, &format!("### `[{setup}]`"))
        .into_iter()
        .map(|cells| Row {
            key: cells[0].trim_matches('`').into(),
            default: cells[1].clone(),
            range: cells[3].clone(),
        })
        .collect()
}

/// A scene file's text as tables.
fn tables(text: &str) -> toml::Table {
    toml::from_str(text).expect("the scene file is TOML")
}

fn parse(tables: &toml::Table) -> Result<Scene, SceneError> {
    Scene::from_toml_str(&toml::to_string(tables).expect("serialises"), "docs-setup-table")
}

/// `tables` with `setup.key` set to `value` (or removed with `None`).
fn with(tables: &toml::Table, setup: &str, key: &str, value: Option<toml::Value>) -> toml::Table {
    let mut out = tables.clone();
    let table = out.get_mut(setup).and_then(toml::Value::as_table_mut).expect("the set-up table");
    match value {
        Some(v) => table.insert(key.into(), v),
        None => table.remove(key),
    };
    out
}

/// A value of the scene: a key of the set-up table (given, or its documented default), or of
/// `[simulation]` (`dt`, `spacing`).
fn lookup(tables: &toml::Table, rows: &[Row], setup: &str, name: &str) -> f64 {
    let number = |v: &toml::Value| v.as_float().or_else(|| v.as_integer().map(|i| i as f64));
    if let Some(v) = tables[setup].get(name).and_then(number) {
        return v;
    }
    if let Some(v) = tables["simulation"].get(name).and_then(number) {
        return v;
    }
    let row = rows.iter().find(|r| r.key == name).unwrap_or_else(|| panic!("no value for {name}"));
    eval(&row.default, tables, rows, setup).unwrap_or_else(|| panic!("{name}'s default {}", row.default))
}

/// A formula of the tables: sums of products of numbers and `` `names` ``, `/ n` dividing,
/// `spacings` meaning `spacing`: `2a`, `height + a`, `1.25 depth`, `tank_length / 4`, `10 dt`.
fn eval(text: &str, tables: &toml::Table, rows: &[Row], setup: &str) -> Option<f64> {
    let mut sum = 0.0;
    for term in text.replace('`', " ").split(" + ") {
        let mut product = 1.0;
        let mut divide = false;
        let mut factors = 0;
        for word in term.split_whitespace() {
            if word == "/" {
                divide = true;
                continue;
            }
            // `2a`: a number glued to a name.
            let split =
                word.find(|c: char| !(c.is_ascii_digit() || c == '.' || c == '-')).unwrap_or(word.len());
            let (digits, name) = word.split_at(split);
            let mut factor = 1.0;
            if !digits.is_empty() {
                factor *= digits.parse::<f64>().ok()?;
            }
            match name {
                "" => {}
                "spacings" | "spacing" => factor *= lookup(tables, rows, setup, "spacing"),
                _ if name.chars().all(|c| c.is_ascii_lowercase() || c == '_') => {
                    factor *= lookup(tables, rows, setup, name)
                }
                _ => return None,
            }
            product = if divide { product / factor } else { product * factor };
            divide = false;
            factors += 1;
        }
        if factors == 0 {
            return None;
        }
        sum += product;
    }
    Some(sum)
}

/// The keys the parser takes for `setup`, from its own "unknown field …, expected …" message.
fn parser_keys(base: &toml::Table, setup: &str) -> Vec<String> {
    let refused = parse(&with(base, setup, "no_such_key", Some(1.into())));
    let Err(SceneError::UnknownKey { message, .. }) = refused else {
        panic!("[{setup}]: an unknown key must be refused: {refused:?}");
    };
    let list = message.split("expected").nth(1).expect("serde lists the fields");
    list.lines().next().unwrap_or("").split('`').skip(1).step_by(2).map(str::to_string).collect()
}

fn check_keys(docs: &str) -> Result<usize, String> {
    let mut keys = 0;
    for (setup, text) in SETUPS {
        let mut documented: Vec<String> = rows(docs, setup).into_iter().map(|r| r.key).collect();
        let mut parsed = parser_keys(&tables(text), setup);
        documented.sort();
        parsed.sort();
        if documented != parsed {
            return Err(format!("[{setup}]: documented {documented:?}, parsed {parsed:?}"));
        }
        keys += parsed.len();
    }
    Ok(keys)
}

fn check_defaults(docs: &str) -> Result<usize, String> {
    let mut checked = 0;
    for (setup, text) in SETUPS {
        let rows = rows(docs, setup);
        let base = tables(text);
        for row in &rows {
            let without = with(&base, setup, &row.key, None);
            if row.default == "required" {
                match parse(&without) {
                    Err(SceneError::MissingKey { key, .. }) if key == row.key => {}
                    other => return Err(format!("[{setup}] without {}: {other:?}", row.key)),
                }
                checked += 1;
                continue;
            }
            let Some(value) = eval(&row.default, &without, &rows, setup) else {
                return Err(format!("[{setup}] {}: default {} is no formula", row.key, row.default));
            };
            // Integers stay integers (`seed`).
            let value = if value.fract() == 0.0 && !row.default.contains('`') {
                toml::Value::Integer(value as i64)
            } else {
                toml::Value::Float(value)
            };
            let absent = parse(&without).map_err(|e| format!("[{setup}] without {}: {e}", row.key))?;
            let given = parse(&with(&base, setup, &row.key, Some(value.clone())))
                .map_err(|e| format!("[{setup}] {} = {value}: {e}", row.key))?;
            if absent.setup != given.setup {
                return Err(format!(
                    "[{setup}] {}: documented default {} = {value} is not the parser's",
                    row.key, row.default
                ));
            }
            checked += 1;
        }
    }
    Ok(checked)
}

/// Where a documented range starts refusing: the values just outside it.
fn outside(row: &Row, base: &toml::Table, rows: &[Row], setup: &str) -> Vec<f64> {
    let spacing = lookup(base, rows, setup, "spacing");
    let below = |v: f64| v - (v.abs() * 1e-3).max(1e-9);
    let above = |v: f64| v + (v.abs() * 1e-3).max(1e-9);
    let value = |text: &str| eval(text.trim(), base, rows, setup);
    let range = row.range.as_str();
    let mut out = Vec::new();
    // An interval opens the cell: `(0, 10]`, `[0, depth)`, `[0, tank_length / 4], …`.
    if range.starts_with(['(', '['])
        && let Some(end) = range.find([']', ')'])
        && let Some((low, high)) = range[1..end].split_once(',')
    {
        if let Some(low) = value(low) {
            out.push(if range.starts_with('(') { low } else { below(low) });
        }
        if let Some(high) = value(high) {
            out.push(if range[end..].starts_with(')') { high } else { above(high) });
        }
        return out;
    }
    let first = range.split([',', '(']).next().unwrap_or("").trim();
    let first = first.strip_prefix("0 or ").unwrap_or(first);
    if let Some(rest) = first.strip_prefix("a whole number").or_else(|| first.strip_prefix("whole number")) {
        // Not a whole number of spacings, and (`≥ n of spacings`) too few of them.
        out.push(lookup(base, rows, setup, &row.key) + 0.5 * spacing);
        if let Some(n) = rest.trim().strip_prefix('≥').and_then(|r| r.trim().split(' ').next())
            && let Ok(n) = n.parse::<f64>()
        {
            out.push((n - 1.0) * spacing);
        }
        // `whole number of spacings, > a`: the comparison after the comma.
        if let Some(after) = range.split(", ").nth(1)
            && let Some(low) = after.strip_prefix('>').and_then(value)
        {
            out.push(low);
        }
    } else if let Some(low) = first.strip_prefix('≥').and_then(value) {
        out.push(below(low));
    } else if let Some(low) = first.strip_prefix('>').and_then(value) {
        out.push(low);
    }
    out
}

fn check_ranges(docs: &str) -> Result<usize, String> {
    let mut ends = 0;
    for (setup, text) in SETUPS {
        let rows = rows(docs, setup);
        let base = tables(text);
        for row in &rows {
            let key = format!("{setup}.{}", row.key);
            for value in outside(row, &base, &rows, setup) {
                match parse(&with(&base, setup, &row.key, Some(toml::Value::Float(value)))) {
                    Err(
                        SceneError::OutOfRange(RangeError { key: refused, .. })
                        | SceneError::SpacingDoesNotFill { key: refused, .. }
                        | SceneError::OpenWalls { key: refused, .. },
                    ) if refused == key => {}
                    other => return Err(format!("{key} = {value} (documented {}): {other:?}", row.range)),
                }
                ends += 1;
            }
        }
    }
    Ok(ends)
}

#[test]
fn every_set_up_key_the_parser_takes_is_documented_once() {
    let keys = check_keys(DOCS).unwrap();
    assert!(keys >= 25, "{keys} keys");
}

#[test]
fn the_documented_set_up_defaults_are_the_parsers() {
    let checked = check_defaults(DOCS).unwrap();
    assert!(checked >= 25, "{checked} defaults checked");
}

#[test]
fn the_documented_set_up_ranges_are_where_the_validator_refuses() {
    let ends = check_ranges(DOCS).unwrap();
    assert!(ends >= 30, "{ends} range ends checked");
}

/// Each check above fails on a table that drifted from the code.
#[test]
fn a_drifted_table_is_caught() {
    let edited = |from: &str, to: &str| {
        let start = DOCS.find("### `[dam_break]`").expect("the set-up tables");
        assert!(DOCS[start..].contains(from), "{from}");
        format!("{}{}", &DOCS[..start], DOCS[start..].replacen(from, to, 1))
    };
    // A key dropped or misspelt.
    assert!(check_keys(&edited("| `seed` | 1 |", "| `sed` | 1 |")).is_err());
    // A default that is not the parser's: a number, a formula, a required key made optional.
    assert!(check_defaults(&edited("| `ramp_periods` | 2 |", "| `ramp_periods` | 3 |")).is_err());
    assert!(check_defaults(&edited("| `height` | `2a` |", "| `height` | `3a` |")).is_err());
    assert!(
        check_defaults(&edited("| `wall_height` | `1.25 depth` |", "| `wall_height` | `1.5 depth` |"))
            .is_err()
    );
    assert!(check_defaults(&edited("| `inflow_speed` | required |", "| `inflow_speed` | 0.2 |")).is_err());
    // A range narrower than the validator's: its documented refusals are accepted.
    assert!(
        check_ranges(&edited(
            "| `inflow_speed` | required | m/s | (0, 10] |",
            "| `inflow_speed` | required | m/s | (0, 1] |"
        ))
        .is_err()
    );
    assert!(check_ranges(&edited("whole number ≥ 16 of spacings", "whole number ≥ 20 of spacings")).is_err());
    assert!(check_ranges(&edited("| [0, 20], the amplitude", "| [0, 10], the amplitude")).is_err());
}
