//! Development tools, never in the page's WebAssembly or the library's API:
//! the diagnosis' withheld-effect check on synthetic trips (`check`), its
//! separability ceiling (`separability`), and the research probes in
//! `examples/`. The generator it drives (`ecoroute-synth`) cannot use the
//! model: that crate depends on the spec alone.

pub mod check;
pub mod real_check;
pub mod separability;

use ecoroute_io as io;
use ecoroute_model::{error, model, presets, route, vehicle};
use ecoroute_synth as synth;
