//! The one CSV layer of the readers: separators, cells and quoting, the same
//! for route files and measured trips. A cell may be quoted with `"`, a
//! separator inside quotes is part of the cell, and `""` inside quotes is a
//! quote.

/// The separator of a header line: the most frequent of tab, `;` and `,`
/// outside quotes (ties in that order).
pub fn detect_separator(line: &str) -> Option<char> {
    let (mut tab, mut semi, mut comma, mut quoted) = (0usize, 0usize, 0usize, false);
    for c in line.chars() {
        match c {
            '"' => quoted = !quoted,
            '\t' if !quoted => tab += 1,
            ';' if !quoted => semi += 1,
            ',' if !quoted => comma += 1,
            _ => {}
        }
    }
    let best = tab.max(semi).max(comma);
    if best == 0 {
        None
    } else if tab == best {
        Some('\t')
    } else if semi == best {
        Some(';')
    } else {
        Some(',')
    }
}

/// Splits a line at `sep` outside double quotes, into `out` (raw cells).
pub fn split_cells<'a>(line: &'a str, sep: char, out: &mut Vec<&'a str>) {
    out.clear();
    let mut start = 0;
    let mut quoted = false;
    for (i, c) in line.char_indices() {
        if c == '"' {
            quoted = !quoted;
        } else if c == sep && !quoted {
            out.push(&line[start..i]);
            start = i + c.len_utf8();
        }
    }
    out.push(&line[start..]);
}

/// A cell without surrounding spaces and quotes (`""` inside becomes `"`).
pub fn unquote(cell: &str) -> String {
    let c = cell.trim();
    match c.strip_prefix('"').and_then(|c| c.strip_suffix('"')) {
        Some(inner) => inner.replace("\"\"", "\"").trim().to_string(),
        None => c.to_string(),
    }
}
