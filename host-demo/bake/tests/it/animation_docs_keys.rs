//! The animation file's key listing (the TOML block of `waveslice_bake::animation`'s module
//! docs, which the README points to) is a contract: every key the parser takes is listed once,
//! every value shown is the parser's default unless its comment says `(default: …)` in words,
//! every numeric range it states is where the validator starts refusing the key (and its closed
//! ends are accepted), and every `"a" | "b"` list is what the parser accepts.
//!
//! Each check can fail: `a_drifted_listing_is_caught` runs them on edited copies of the block.

use waveslice_bake::RangeError;
use waveslice_bake::animation::{AnimationError, AnimationSettings};

/// The module whose docs hold the listing.
const SOURCE: &str = include_str!("../../src/animation/mod.rs");

/// One documented key.
#[derive(Debug, Clone)]
struct Row {
    /// `table.key`.
    key: String,
    /// The value as the listing writes it (TOML).
    value: toml::Value,
    /// The comment after it.
    comment: String,
}

/// The lines of the module docs' ```toml block.
fn listing(source: &str) -> String {
    let docs: Vec<&str> =
        source.lines().take_while(|l| l.starts_with("//!")).map(|l| l.trim_start_matches("//!")).collect();
    let start = docs.iter().position(|l| l.trim() == "```toml").expect("a ```toml block");
    let end = start + 1 + docs[start + 1..].iter().position(|l| l.trim() == "```").expect("its end");
    docs[start + 1..end].iter().map(|l| l.strip_prefix(' ').unwrap_or(l)).collect::<Vec<_>>().join("\n")
}

/// Every `key = value  # comment` line under its `[table]`, commented-out lines included.
fn rows(listing: &str) -> Vec<Row> {
    let mut table = String::new();
    let mut out = Vec::new();
    for line in listing.lines() {
        let line = line.trim();
        if let Some(rest) = line.strip_prefix('[') {
            table = rest.split(']').next().expect("a table name").to_string();
            continue;
        }
        // A commented-out line is an alternative (another kind's key, the other unit).
        let line = line.strip_prefix("# ").unwrap_or(line);
        let Some((key, rest)) = line.split_once(" = ") else { continue };
        let (value, comment) = rest.split_once(" # ").unwrap_or((rest, ""));
        let value: toml::Table = toml::from_str(&format!("v = {}", value.trim())).expect("a TOML value");
        out.push(Row {
            key: format!("{table}.{}", key.trim()),
            value: value["v"].clone(),
            comment: comment.trim().to_string(),
        });
    }
    out
}

/// Parses `tables` (table name → keys) as an animation file.
fn parse(tables: &toml::Table) -> Result<AnimationSettings, AnimationError> {
    AnimationSettings::from_table(tables.clone(), "docs-listing")
}

/// A table of `pairs`.
fn table<const N: usize>(pairs: [(&str, toml::Value); N]) -> toml::Value {
    toml::Value::Table(pairs.into_iter().map(|(k, v)| (k.to_string(), v)).collect())
}

/// The other keys a key needs to be valid at all: its scene kind, `policy = "wrap"` for
/// `[loop]`.
fn base_for(key: &str, comment: &str) -> toml::Table {
    let mut base = toml::Table::new();
    let (table_name, _) = key.split_once('.').expect("table.key");
    for kind in ["ripple", "whirlpool"] {
        if comment.starts_with(&format!("{kind}:")) {
            base.insert("scene".into(), table([("kind", kind.into())]));
        }
    }
    if table_name == "loop" {
        base.insert("sampling".into(), table([("policy", "wrap".into())]));
        base.insert("loop".into(), table([]));
    }
    base
}

/// `base` with `key = value`.
fn with(base: &toml::Table, key: &str, value: toml::Value) -> toml::Table {
    let mut tables = base.clone();
    let (table, name) = key.split_once('.').expect("table.key");
    let entry = tables.entry(table.to_string()).or_insert_with(|| toml::Value::Table(toml::Table::new()));
    entry.as_table_mut().expect("a table").insert(name.to_string(), value);
    tables
}

/// Settings as they act: the scene and the loop resolved (an explicit default and an absent
/// key give the same animation).
fn acts_as(s: &AnimationSettings) -> String {
    format!(
        "{:?} {:?} {:?} γ={} {:?} {:?} {:?} {:?}",
        s.mesh,
        s.slices,
        s.noise.beta,
        s.gamma(),
        (s.noise.cutoff, s.noise.filter, s.noise.seed, s.noise.rows),
        (s.sampling, s.filter),
        s.scene.scene(),
        s.looping.map(|l| l.overlap()),
    )
}

/// As [`with`], and `scene.directions = d` comes with `d` angles (else the angles' count
/// is refused first).
fn with_ranged(base: &toml::Table, key: &str, value: toml::Value) -> toml::Table {
    let mut tables = base.clone();
    if let (Some(d), "scene.directions") = (value.as_integer(), key)
        && (0..=64).contains(&d)
    {
        let angles = toml::Value::Array(vec![toml::Value::Float(0.0); d as usize]);
        tables.insert("scene".into(), table([("kind", "ripple".into()), ("angles_deg", angles)]));
    }
    with(&tables, key, value)
}

/// The keys the parser takes, from its own "unknown field …, expected …" messages.
fn parser_keys() -> Vec<String> {
    let expected = |tables: toml::Table| -> Vec<String> {
        let Err(AnimationError::Parse { message, .. }) = parse(&tables) else {
            panic!("an unknown key must be refused");
        };
        let list = message.split("expected").nth(1).expect("serde lists the fields");
        let list = list.lines().next().unwrap_or("");
        list.split('`').skip(1).step_by(2).map(str::to_string).collect()
    };
    let unknown = || table([("no_such_key", 1.into())]);
    let mut keys = Vec::new();
    let mut top = toml::Table::new();
    top.insert("no_such_table".into(), 1.into());
    for name in expected(top) {
        let mut tables = toml::Table::new();
        tables.insert(name.clone(), unknown());
        keys.extend(expected(tables).into_iter().map(|k| format!("{name}.{k}")));
    }
    keys
}

fn check_keys(rows: &[Row]) -> Result<(), String> {
    let mut documented: Vec<String> = rows.iter().map(|r| r.key.clone()).collect();
    let mut parsed = parser_keys();
    documented.sort();
    parsed.sort();
    if parsed.len() < 25 {
        return Err(format!("too few parser keys: {parsed:?}"));
    }
    if documented != parsed {
        Err(format!("documented {documented:?}\nparsed     {parsed:?}"))
    } else {
        Ok(())
    }
}

/// The value a comment gives as the default in TOML (`default "surge"`, `(default 0.5)`), or
/// `Some(None)` when it says it in words (`(default: beta)`, `(default: none; …)`).
fn stated_default(comment: &str) -> Option<Option<toml::Value>> {
    let (_, after) = comment.split_once("default")?;
    let text = after.trim_start_matches(':').split([')', ',', ';']).next().unwrap_or("").trim();
    let parsed: Result<toml::Table, _> = toml::from_str(&format!("v = {text}"));
    Some(parsed.ok().map(|t| t["v"].clone()))
}

fn check_defaults(rows: &[Row]) -> Result<usize, String> {
    let mut checked = 0;
    for row in rows {
        let value = match stated_default(&row.comment) {
            None => row.value.clone(),
            Some(Some(v)) => v,
            // Said in words: depends on the frames or another key.
            Some(None) => continue,
        };
        let base = base_for(&row.key, &row.comment);
        let plain = parse(&base).map_err(|e| format!("{}: base refused: {e}", row.key))?;
        let given = parse(&with(&base, &row.key, value.clone()))
            .map_err(|e| format!("{} = {value}: the documented default is refused: {e}", row.key))?;
        if acts_as(&given) != acts_as(&plain) {
            return Err(format!("{} = {value} is documented as the default but is not", row.key));
        }
        checked += 1;
    }
    Ok(checked)
}

/// A range the comment states: `a..=b`, `[a, b]`, and at the start of a clause `> a`,
/// `>= a`, `< b` (`and < b` continues one).
#[derive(Debug, Clone, Copy, PartialEq)]
enum Bound {
    /// Refused below `v` (`v` accepted).
    AtLeast(f64),
    /// Refused at and below `v`.
    Above(f64),
    /// Refused above `v` (`v` accepted).
    AtMost(f64),
    /// Refused at and above `v`.
    Below(f64),
}

fn bounds(comment_with_notes: &str) -> Vec<Bound> {
    let number = |t: &str| t.trim().trim_end_matches(|c: char| !c.is_ascii_digit()).parse::<f64>().ok();
    let mut out = Vec::new();
    // Without the parentheses: "(default 0.5)", "(constraint 6)" are not ranges.
    let mut comment = String::new();
    let mut depth = 0;
    for c in comment_with_notes.chars() {
        match c {
            '(' => depth += 1,
            ')' => depth -= 1,
            _ if depth == 0 => comment.push(c),
            _ => {}
        }
    }
    for clause in comment.split([',', ';']) {
        for part in clause.split(" and ") {
            let part = part.trim();
            let words: Vec<&str> = part.split_whitespace().collect();
            // `[a, b]` was split at the comma: rejoin it from the whole comment.
            if let Some(open) = part.find('[') {
                let rest = &comment[comment.find(&part[open..]).unwrap_or(0)..];
                if let Some((low, high)) = rest[1..].split_once(']').and_then(|(r, _)| r.split_once(',')) {
                    out.extend(number(low).map(Bound::AtLeast));
                    out.extend(number(high).map(Bound::AtMost));
                }
                continue;
            }
            if let Some(range) = words.iter().find(|w| w.contains("..=")) {
                let (low, high) = range.split_once("..=").expect("a ..= range");
                out.extend(number(low).map(Bound::AtLeast));
                out.extend(number(high).map(Bound::AtMost));
                continue;
            }
            // A comparison opens the clause or follows its "and": "F·max|N| <= 1" compares
            // another quantity.
            let first = words.first().copied();
            let value = words.get(1).and_then(|w| number(w));
            match (first, value) {
                (Some(">"), Some(v)) => out.push(Bound::Above(v)),
                (Some(">="), Some(v)) => out.push(Bound::AtLeast(v)),
                (Some("<"), Some(v)) => out.push(Bound::Below(v)),
                (Some("<="), Some(v)) => out.push(Bound::AtMost(v)),
                _ => {}
            }
        }
    }
    out
}

/// `value` written as the documented value's type (the first element for a list).
fn written(row: &Row, value: f64) -> toml::Value {
    match &row.value {
        toml::Value::Integer(_) => toml::Value::Integer(value as i64),
        toml::Value::Array(items) => {
            let mut items = items.clone();
            items[0] = toml::Value::Float(value);
            toml::Value::Array(items)
        }
        _ => toml::Value::Float(value),
    }
}

fn check_ranges(rows: &[Row]) -> Result<usize, String> {
    let mut ends = 0;
    for row in rows {
        let integer = row.value.is_integer();
        let step = |v: f64| if integer { 1.0 } else { (v.abs() * 1e-3).max(1e-3) };
        let base = base_for(&row.key, &row.comment);
        for bound in bounds(&row.comment) {
            let (refused, accepted) = match bound {
                Bound::AtLeast(v) => (v - step(v), Some(v)),
                Bound::Above(v) => (v, Some(v + step(v))),
                Bound::AtMost(v) => (v + step(v), Some(v)),
                Bound::Below(v) => (v, Some(v - step(v))),
            };
            let value = written(row, refused);
            match parse(&with_ranged(&base, &row.key, value.clone())) {
                Err(AnimationError::OutOfRange(RangeError { key, .. })) if key == row.key => {}
                other => {
                    return Err(format!("{} = {value} ({bound:?} documented): {other:?}", row.key));
                }
            }
            if let Some(inside) = accepted {
                let value = written(row, inside);
                parse(&with_ranged(&base, &row.key, value.clone())).map_err(|e| {
                    format!(
                        "{} = {value} is inside the documented range ({bound:?}) but refused: {e}",
                        row.key
                    )
                })?;
            }
            ends += 1;
        }
    }
    Ok(ends)
}

/// `"a" | "b" | "c"` comments: each accepted, another word refused by the parser.
fn check_choices(rows: &[Row]) -> Result<usize, String> {
    let mut lists = 0;
    for row in rows.iter().filter(|r| r.comment.contains("\" | \"")) {
        let list = row.comment.split(" past ").next().unwrap_or(&row.comment);
        let list = list.split(" (").next().unwrap_or(list);
        let base = base_for(&row.key, &row.comment);
        for choice in list.split('|').map(|c| c.trim().trim_matches('"')) {
            parse(&with(&base, &row.key, toml::Value::String(choice.into())))
                .map_err(|e| format!("{} = \"{choice}\" is documented but refused: {e}", row.key))?;
        }
        match parse(&with(&base, &row.key, toml::Value::String("no-such-choice".into()))) {
            Err(AnimationError::Parse { message, .. }) if message.contains("no-such-choice") => {}
            other => return Err(format!("{} = \"no-such-choice\": {other:?}", row.key)),
        }
        lists += 1;
    }
    Ok(lists)
}

fn documented() -> Vec<Row> {
    rows(&listing(SOURCE))
}

#[test]
fn every_key_the_parser_takes_is_listed_once() {
    check_keys(&documented()).unwrap();
}

#[test]
fn the_listed_defaults_are_the_parsers() {
    let checked = check_defaults(&documented()).unwrap();
    assert!(checked >= 20, "{checked} defaults checked");
}

#[test]
fn the_listed_ranges_are_where_the_validator_refuses() {
    let ends = check_ranges(&documented()).unwrap();
    assert!(ends >= 25, "{ends} range ends checked");
}

#[test]
fn the_listed_choices_are_the_parsers() {
    let lists = check_choices(&documented()).unwrap();
    assert_eq!(lists, 3, "filter, policy and kind");
}

/// Each check above fails on a listing that drifted from the code.
#[test]
fn a_drifted_listing_is_caught() {
    let edited = |from: &str, to: &str| {
        let text = listing(SOURCE);
        assert!(text.contains(from), "{from}");
        rows(&text.replacen(from, to, 1))
    };
    // A key dropped, and one the parser does not have.
    assert!(check_keys(&edited("seed = 1 ", "")).is_err());
    assert!(check_keys(&edited("seed = 1 ", "sed = 1 ")).is_err());
    // A default that is not the parser's.
    assert!(check_defaults(&edited("columns = 128", "columns = 64")).is_err());
    // A range wider or narrower than the validator's.
    assert!(check_ranges(&edited("1..=64", "1..=65")).is_err());
    assert!(check_ranges(&edited("1..=64", "1..=63")).is_err());
    assert!(check_ranges(&edited("0..=1", "0..=2")).is_err());
    assert!(check_ranges(&edited("[-90, 90]", "[-80, 80]")).is_err());
    assert!(check_ranges(&edited("> 0 and < 65536 (Q16.16;", "> 0 and < 70000 (Q16.16;")).is_err());
    assert!(check_defaults(&edited("spiral_a = 0.1171875", "spiral_a = 0.125")).is_err());
    assert!(check_defaults(&edited("(default 0.5)", "(default 0.25)")).is_err());
    // A choice the parser does not take.
    assert!(check_choices(&edited("\"lpf\" | \"hpf\"", "\"lpf\" | \"bpf\"")).is_err());
}
