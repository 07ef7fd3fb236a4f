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
/// `sep` is ASCII (tab, `;` or `,`); the line is cut by bytes, which is
/// safe because UTF-8 never uses an ASCII byte inside a multi-byte character.
pub fn split_cells<'a>(line: &'a str, sep: char, out: &mut Vec<&'a str>) {
    debug_assert!(sep.is_ascii());
    out.clear();
    let (s, bytes, mut start, mut quoted) = (sep as u8, line.as_bytes(), 0, false);
    for (i, &b) in bytes.iter().enumerate() {
        if b == b'"' {
            quoted = !quoted;
        } else if b == s && !quoted {
            out.push(&line[start..i]);
            start = i + 1;
        }
    }
    out.push(&line[start..]);
}

/// The lines of `text` as [`str::lines`] gives them (split at `\n`, a
/// trailing `\r` removed, no empty last line), found with `memchr`.
pub fn lines(text: &str) -> impl Iterator<Item = &str> {
    let mut start = 0;
    let ends = memchr::memchr_iter(b'\n', text.as_bytes()).map(Some).chain(std::iter::once(None));
    ends.filter_map(move |end| {
        let line = match end {
            Some(e) => &text[start..e],
            None if start < text.len() => &text[start..],
            None => return None,
        };
        start = end.map_or(text.len(), |e| e + 1);
        Some(line.strip_suffix('\r').unwrap_or(line))
    })
}

/// [`str::trim`], with a fast path for the common cell that starts and
/// ends with a printable ASCII character (nothing to trim).
pub fn trim(s: &str) -> &str {
    match (s.as_bytes().first(), s.as_bytes().last()) {
        (Some(&a), Some(&b)) if a.is_ascii_graphic() && b.is_ascii_graphic() => s,
        _ => s.trim(),
    }
}

/// A cell without surrounding spaces and quotes (`""` inside becomes `"`);
/// borrowed unless it had a doubled quote (a number cell never allocates).
pub fn unquote(cell: &str) -> std::borrow::Cow<'_, str> {
    let c = trim(cell);
    match c.strip_prefix('"').and_then(|c| c.strip_suffix('"')) {
        Some(inner) if inner.contains("\"\"") => inner.replace("\"\"", "\"").trim().to_string().into(),
        Some(inner) => inner.trim().into(),
        None => c.into(),
    }
}
