//! The wasm boundary in headless Chromium (wasm-bindgen-test): JSON text and Float64Arrays
//! cross, and errors arrive as exceptions with readable messages.
#![cfg(target_arch = "wasm32")]

mod wasm_cases;
use wasm_bindgen_test::*;

wasm_bindgen_test_configure!(run_in_browser);

#[wasm_bindgen_test]
fn presets_cross_as_json() {
    wasm_cases::presets_cross_as_json()
}

#[wasm_bindgen_test]
fn evaluate_and_rerank() {
    wasm_cases::evaluate_and_rerank()
}

#[wasm_bindgen_test]
fn errors_are_exceptions_with_messages() {
    wasm_cases::errors_are_exceptions_with_messages()
}

#[wasm_bindgen_test]
fn overrides_and_forms() {
    wasm_cases::overrides_and_forms()
}
