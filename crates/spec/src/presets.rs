//! The bundled vehicle presets (data in `presets/*.json`). The CLI compiles
//! them in; the page fetches the same files (listed in
//! `web/presets/index.json`, in this order) and checks each with
//! `api::preset_info`, so its WebAssembly does not carry them.

use crate::error::{Error, Result};
use crate::vehicle::{apply_variant, parse_spec, VehicleSpec};

/// (id, JSON text) of every preset.
pub const PRESETS: &[(&str, &str)] = &[
    ("camaro-phev", include_str!("../../../presets/camaro-phev.json")),
    ("camaro-bev", include_str!("../../../presets/camaro-bev.json")),
    ("camaro-conv", include_str!("../../../presets/camaro-conv.json")),
    ("leaf-2013", include_str!("../../../presets/leaf-2013.json")),
    ("fusion-2012", include_str!("../../../presets/fusion-2012.json")),
    ("chrysler300-2012", include_str!("../../../presets/chrysler300-2012.json")),
    ("sonata-2013", include_str!("../../../presets/sonata-2013.json")),
    ("insight-2010", include_str!("../../../presets/insight-2010.json")),
    ("volt-2012", include_str!("../../../presets/volt-2012.json")),
    ("i3-2014", include_str!("../../../presets/i3-2014.json")),
    ("camry-2018", include_str!("../../../presets/camry-2018.json")),
];

/// A preset by id, or `id:variant` for a named variant (e.g. `leaf-2013:unscaled`).
pub fn preset(id: &str) -> Result<VehicleSpec> {
    let (base, variant) = match id.split_once(':') {
        Some((b, v)) => (b, Some(v)),
        None => (id, None),
    };
    let (_, text) = PRESETS.iter().find(|(k, _)| *k == base).ok_or_else(|| {
        let ids: Vec<&str> = PRESETS.iter().map(|(k, _)| *k).collect();
        Error::input("vehicle", format!("unknown preset `{base}`; presets: {}", ids.join(", ")))
    })?;
    let spec = parse_spec(&format!("presets/{base}.json"), text)?;
    match variant {
        Some(v) => apply_variant(&spec, v),
        None => Ok(spec),
    }
}

/// Every preset, parsed.
pub fn all() -> Result<Vec<VehicleSpec>> {
    PRESETS.iter().map(|(id, _)| preset(id)).collect()
}

#[cfg(test)]
mod tests {
    /// The page's list (web/presets/index.json) is this list, in this order.
    #[test]
    fn the_page_lists_the_same_presets() {
        let index: serde_json::Value = serde_json::from_str(include_str!("../../../web/presets/index.json")).unwrap();
        let files: Vec<&str> = index["presets"].as_array().unwrap().iter().map(|f| f.as_str().unwrap()).collect();
        let ids: Vec<String> = super::PRESETS.iter().map(|(id, _)| format!("{id}.json")).collect();
        assert_eq!(files, ids);
    }
}
