//! Errors. Every error names where the problem is (file, line, field) and what
//! was expected; nothing in the library panics on bad input.

use thiserror::Error;

#[derive(Debug, Error, Clone, PartialEq)]
pub enum Error {
    /// A problem in an input file at a known line (1-based).
    #[error("{file}: line {line}: {message}")]
    Line { file: String, line: usize, message: String },
    /// A problem with a named field of a vehicle or route description.
    #[error("{context}: field `{field}`: {message}")]
    Field { context: String, field: String, message: String },
    /// Anything else about an input as a whole (empty file, unknown preset...).
    #[error("{context}: {message}")]
    Input { context: String, message: String },
}

impl Error {
    pub fn line(file: &str, line: usize, message: impl Into<String>) -> Self {
        Error::Line { file: file.to_string(), line, message: message.into() }
    }
    pub fn field(context: &str, field: &str, message: impl Into<String>) -> Self {
        Error::Field { context: context.to_string(), field: field.to_string(), message: message.into() }
    }
    pub fn input(context: &str, message: impl Into<String>) -> Self {
        Error::Input { context: context.to_string(), message: message.into() }
    }
}

pub type Result<T> = std::result::Result<T, Error>;

/// A number for a message: plain when ordinary, scientific when huge or tiny.
pub fn show(x: f64) -> String {
    let a = x.abs();
    if x != 0.0 && !(1e-3..1e6).contains(&a) {
        format!("{x:e}")
    } else {
        format!("{x}")
    }
}

/// Checks that a number is finite and within `[lo, hi]`.
pub fn check(ctx: &str, field: &str, v: f64, lo: f64, hi: f64) -> Result<f64> {
    if !v.is_finite() {
        return Err(Error::field(ctx, field, format!("expected a finite number, got {}", show(v))));
    }
    if v < lo || v > hi {
        return Err(Error::field(ctx, field, format!("expected a value from {} to {}, got {}", show(lo), show(hi), show(v))));
    }
    Ok(v)
}
