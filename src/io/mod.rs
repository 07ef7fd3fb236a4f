//! Parsers and writers. The library does no I/O: these take and return text,
//! so the same code runs natively, in tests and in the browser.

pub mod gpx;
pub mod measured;
pub mod route_csv;
pub mod route_json;
pub mod track;

/// A route name from a file path when the file names none: the file name
/// without its directory and without `.ext` (any case), e.g. `udds`.
pub fn route_name_from_file(file: &str, ext: &str) -> String {
    let base = file.rsplit(['/', '\\']).next().unwrap_or(file);
    let cut = base.len().saturating_sub(ext.len() + 1);
    match base.get(cut..) {
        Some(tail) if cut > 0 && tail.eq_ignore_ascii_case(&format!(".{ext}")) => base[..cut].to_string(),
        _ => base.to_string(),
    }
}
