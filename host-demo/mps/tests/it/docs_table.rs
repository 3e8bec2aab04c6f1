//! The rows of a table in `docs/mps.md`, for the tests that hold the docs to the parser.

/// The cells (trimmed, the outer `|` dropped) of every row of the first table after
/// `heading` in `docs`, without its header and separator lines.
pub(crate) fn rows_after(docs: &str, heading: &str) -> Vec<Vec<String>> {
    let start = docs.find(heading).unwrap_or_else(|| panic!("docs/mps.md has {heading}"));
    docs[start..]
        .lines()
        .skip_while(|line| !line.starts_with("| key |"))
        .skip(2)
        .take_while(|line| line.starts_with('|'))
        .map(|line| {
            let cells: Vec<&str> = line.split('|').map(str::trim).collect();
            cells[1..cells.len() - 1].iter().map(|c| c.to_string()).collect()
        })
        .collect()
}
