//! The `ecoroute` command line: the same core as the page, for scripts and tests.
//! All reading of files happens here; the library only sees text.
//!
//! Each subcommand has its own arguments (`PresetsArgs`, `SimulateArgs`, ...,
//! parsed by [`parse`] with lexopt) and its own table of the flags it takes
//! (a [`Command`]): that table is what the parser accepts, what the
//! subcommand's `--help` lists and what a refused flag's message names, so a
//! flag a subcommand does not take is an error rather than ignored.

use std::process::ExitCode;

use ecoroute::diagnosis::{self, shown1, table};
use ecoroute::io::measured::{self, MeasuredTrip};
use ecoroute::io::route_csv;
use ecoroute::model::{Form, Model, ModelSpec};
use ecoroute::rank::{rank, Objective};
use ecoroute::sim::{simulate, SimOptions, SimResult, Summary};
use ecoroute::vehicle::{merge, parse_spec, Vehicle, VehicleSpec};
use ecoroute::{presets, Error, Route};

/// println! that ends quietly when stdout is closed (e.g. `| head`) instead of panicking.
macro_rules! say {
    ($($t:tt)*) => {{
        use std::io::Write;
        let _ = writeln!(std::io::stdout(), $($t)*);
    }};
}

/// Writes `parts` to stdout as they are, through one lock. A closed pipe
/// (`| head -1`) ends the output quietly with success, as `say!` does;
/// any other write error (a full disk) is an error naming stdout.
pub(crate) fn write_stdout(parts: &[&str]) -> Result<(), Failure> {
    use std::io::Write;
    let mut out = std::io::stdout().lock();
    let written = parts.iter().try_for_each(|p| out.write_all(p.as_bytes())).and_then(|()| out.flush());
    match written {
        Err(e) if e.kind() != std::io::ErrorKind::BrokenPipe => Err(Failure::Input(Error::input("stdout", e.to_string()))),
        _ => Ok(()),
    }
}

#[macro_use]
mod help;
mod args;
mod diagnose;
mod lab;
mod route;
mod simulate;

use args::*;
use diagnose::*;
use help::*;
use lab::*;
use route::*;
use simulate::*;

pub(crate) fn main() -> ExitCode {
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(Failure::Usage(m)) => {
            eprintln!("ecoroute: {m}\n\n{USAGE}");
            ExitCode::from(2)
        }
        Err(Failure::NotTaken(cmd, flag)) => {
            eprintln!("ecoroute: {} does not take {flag}; it takes {} (`ecoroute {} --help` says what each does)\n\nUSAGE:\n{}", cmd.name, cmd.flag_list(), cmd.name, cmd.synopsis);
            ExitCode::from(2)
        }
        Err(Failure::Input(e)) => {
            eprintln!("ecoroute: error: {e}");
            ExitCode::from(1)
        }
    }
}

pub(crate) enum Failure {
    Usage(String),
    /// A flag (as given: `--calibrate`, `-x`) the subcommand does not take.
    NotTaken(&'static Command, String),
    Input(Error),
}

impl From<Error> for Failure {
    fn from(e: Error) -> Self {
        Failure::Input(e)
    }
}

impl From<lexopt::Error> for Failure {
    fn from(e: lexopt::Error) -> Self {
        Failure::Usage(e.to_string())
    }
}

pub(crate) fn run() -> Result<(), Failure> {
    use lexopt::prelude::*;
    let mut p = lexopt::Parser::from_env();
    let cmd = match p.next()? {
        Some(Value(v)) => text(v),
        Some(Long("help")) | Some(Short('h')) => {
            say!("{USAGE}");
            return Ok(());
        }
        Some(other) => return Err(Failure::Usage(format!("expected a command first, got {}", other.unexpected()))),
        None => return Err(Failure::Usage("no command given".into())),
    };
    match cmd.as_str() {
        "presets" => go(&mut p, cmd_presets),
        "simulate" => go(&mut p, cmd_simulate),
        "rank" => go(&mut p, cmd_rank),
        "route" => go(&mut p, cmd_route),
        "diagnose" => go(&mut p, cmd_diagnose),
        "pair" => go(&mut p, cmd_pair),
        "diagnose-check" => go(&mut p, cmd_diagnose_check),
        "synth" => go(&mut p, cmd_synth),
        other => Err(Failure::Usage(format!("unknown command `{other}`"))),
    }
}

pub(crate) fn read(path: &str) -> Result<String, Failure> {
    let bytes = std::fs::read(path).map_err(|e| Error::input(path, format!("cannot read file: {e}")))?;
    if bytes.len() > route_csv::MAX_FILE_BYTES {
        return Err(Error::input(path, format!("file is {} bytes; the limit is {}", bytes.len(), route_csv::MAX_FILE_BYTES)).into());
    }
    String::from_utf8(bytes).map_err(|e| Error::input(path, format!("not UTF-8 text (byte {}): is this a CSV/JSON file?", e.utf8_error().valid_up_to())).into())
}

pub(crate) fn vehicle_spec(a: &VehicleArgs) -> Result<VehicleSpec, Failure> {
    let id = a.vehicle.as_deref().ok_or_else(|| Failure::Usage("--vehicle is required".into()))?;
    let mut spec = if id.ends_with(".json") || std::path::Path::new(id).is_file() {
        parse_spec(id, &read(id)?)?
    } else {
        presets::preset(id)?
    };
    if !a.sets.is_empty() {
        let mut v = serde_json::to_value(&spec).map_err(|e| Error::input("--set", e.to_string()))?;
        for s in &a.sets {
            let (path, value) = s.split_once('=').ok_or_else(|| Failure::Usage(format!("--set {s}: expected KEY=VALUE")))?;
            let value: serde_json::Value = serde_json::from_str(value).unwrap_or_else(|_| serde_json::Value::String(value.to_string()));
            let mut patch = value;
            for key in path.rsplit('.') {
                let mut m = serde_json::Map::new();
                m.insert(key.to_string(), patch);
                patch = serde_json::Value::Object(m);
            }
            merge(&mut v, &patch);
        }
        spec = serde_json::from_value(v).map_err(|e| Error::input("--set", e.to_string()))?;
    }
    // After --set: `--model` sets the form only, so a sub-model set apart
    // (`--set model.motor=thesis`, or the vehicle file's) stays as set.
    if let Some(form) = a.model {
        spec.model.get_or_insert_with(ModelSpec::default).form = Some(form);
    }
    Ok(spec)
}

/// The vehicle of `--vehicle` with its `--set` overrides, validated; errors
/// about a vehicle file name the file.
pub(crate) fn vehicle(a: &VehicleArgs) -> Result<Vehicle, Failure> {
    vehicle_with(a, |s| s.clone())
}

/// [`vehicle`] with the spec passed through `f` first.
pub(crate) fn vehicle_with(a: &VehicleArgs, f: impl Fn(&VehicleSpec) -> VehicleSpec) -> Result<Vehicle, Failure> {
    let spec = f(&vehicle_spec(a)?);
    Vehicle::from_spec(&spec).map_err(|e| {
        let id = a.vehicle.as_deref().unwrap_or("");
        if id.ends_with(".json") || std::path::Path::new(id).is_file() {
            Failure::Input(Error::input(id, e.to_string()))
        } else {
            Failure::Input(e)
        }
    })
}

/// A route file: CSV (nodes or drive cycle), GPX track or route JSON.
pub(crate) fn load_route(path: &str) -> Result<Route, Failure> {
    // Bytes, not text: a logged drive may be Latin-1 (each parser checks its own size limit).
    let bytes = read_file(path)?;
    if bytes.len() > measured::MAX_FILE_BYTES {
        return Err(Error::input(path, format!("file is {} bytes; the limit is {}", bytes.len(), measured::MAX_FILE_BYTES)).into());
    }
    Ok(ecoroute::api::parse_route_bytes(path, &bytes)?.route)
}
