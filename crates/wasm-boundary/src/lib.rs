//! What both WebAssembly modules share at the JavaScript boundary: JSON in
//! and out with readable errors, and the panic hook that records a trap's
//! message for `last_panic()`.

use std::cell::RefCell;

use serde::Serialize;
use wasm_bindgen::prelude::*;

thread_local! {
    static LAST_PANIC: RefCell<Option<String>> = const { RefCell::new(None) };
}

/// Installs the hook that records a panic's message (the module's `start`).
pub fn record_panics() {
    std::panic::set_hook(Box::new(|info| {
        let what = info.payload_as_str().unwrap_or("panic");
        let msg = match info.location() {
            Some(l) => format!("internal error in the model: {what} (at {}:{})", l.file(), l.line()),
            None => format!("internal error in the model: {what}"),
        };
        LAST_PANIC.with(|p| *p.borrow_mut() = Some(msg));
    }));
}

/// The message of the last panic, if the module trapped.
pub fn last_panic() -> Option<String> {
    LAST_PANIC.with(|p| p.borrow().clone())
}

pub fn to_json<T: Serialize>(v: &T) -> Result<String, JsError> {
    // Every figure is finite (the model refuses NaN), so this cannot fail in
    // practice; if it did, the message says what.
    serde_json::to_string(v).map_err(|e| JsError::new(&format!("internal error in the model: result not representable as JSON ({e})")))
}

pub fn from_json<T: serde::de::DeserializeOwned>(what: &str, text: &str) -> Result<T, JsError> {
    serde_json::from_str(text).map_err(|e| JsError::new(&format!("{what}: {e}")))
}

pub fn err(e: ecoroute_spec::Error) -> JsError {
    JsError::new(&e.to_string())
}
