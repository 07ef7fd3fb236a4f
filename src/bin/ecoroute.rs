//! The `ecoroute` command line: the same core as the page, for scripts and tests.
//! All reading of files happens here; the library only sees text.
//!
//! Each subcommand has its own arguments (`PresetsArgs`, `SimulateArgs`, ...,
//! parsed by [`parse`] with lexopt) and its own table of the flags it takes
//! (a [`Command`]): that table is what the parser accepts, what the
//! subcommand's `--help` lists and what a refused flag's message names, so a
//! flag a subcommand does not take is an error rather than ignored.

use std::process::ExitCode;

use ecoroute::diagnosis::{self, shown1, table, Adjusted};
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

// ---- help texts ----
//
// Pieces of the whole usage (`ecoroute --help`), each also in the help of
// the subcommand it is about (`ecoroute simulate --help`).

macro_rules! presets_synopsis {
    () => {
        "  ecoroute presets [--json]\n"
    };
}

macro_rules! simulate_synopsis {
    () => {
        concat!(
            "  ecoroute simulate --vehicle ID|FILE --route FILE [--soc PCT] [--charge-balance]\n",
            "                    [--model thesis|default] [--set KEY=VALUE]... [--trace] [--json]\n",
        )
    };
}

macro_rules! rank_synopsis {
    () => {
        concat!(
            "  ecoroute rank --vehicle ID|FILE --weight W [--objective energy|ghg|peu]\n",
            "                [--soc PCT] [--charge-balance] [--model thesis|default]\n",
            "                [--set KEY=VALUE]... [--json] ROUTE...\n",
        )
    };
}

macro_rules! routes_note {
    () => {
        concat!(
            "  ID is a preset id (see `ecoroute presets`), optionally with a variant\n",
            "  (e.g. leaf-2013:unscaled); FILE is a vehicle JSON file.\n",
            "  ROUTE/FILE is a route CSV: nodes (distance_m,speed_mps,grade_pct,idle_s) or\n",
            "  a drive cycle (time_s,speed_mps[,grade_pct]); or a GPX track; or a route\n",
            "  JSON file (format ecoroute-route, as the page exports it); or a logged\n",
            "  drive (a trip log as `diagnose` reads it, driven at 1 Hz).\n",
        )
    };
}

macro_rules! diagnose_synopsis {
    () => {
        concat!(
            "  ecoroute diagnose --vehicle ID|FILE --measured FILE [--track GPX]\n",
            "                    [--calibrate FILE... [--calibrate-track GPX...] | --calibration SAVED]\n",
            "                    [--save-calibration SAVED]\n",
            "                    [--validate FILE [--validate-track GPX] [--way-back]] [--model thesis|default]\n",
            "                    [--set KEY=VALUE]... [--json]\n",
        )
    };
}

macro_rules! diagnose_about {
    () => {
        concat!(
            "  diagnose compares a measured trip (CSV: time_s, speed, optional grade or\n",
            "  elevation, and battery power/voltage+current or fuel rate) with the model\n",
            "  driving the same trace, and finds which unmodelled effect explains the gap;\n",
            "  --calibrate first fits the vehicle on another trip of the same car (several\n",
            "  files, or the flag repeated: on those trips joined end to end);\n",
            "  --save-calibration writes what it fitted to SAVED (JSON; without --measured\n",
            "  it only calibrates), and --calibration SAVED uses it instead of fitting\n",
            "  again (for the vehicle it was fitted for);\n",
            "  --validate carries the fitted effect to a second trip; with --way-back that\n",
            "  trip is the same road driven the other way, and the two are also fitted\n",
            "  together (one tyre or drag factor for both, a headwind turning round),\n",
            "  which tells a headwind from tyres or drag. FILE may also be a\n",
            "  component measurement: CSV `route,quantity,measured` (kWh per Appendix A row,\n",
            "  routes as files relative to it). --track pairs the log with a GPX track of\n",
            "  the same trip (aligned by the log's absolute times, ISO 8601 or seconds\n",
            "  since 1970, or by matching the log's own speed to the track's, else from\n",
            "  the track's start): the track gives the elevation, and the speed when the\n",
            "  log has none.\n",
        )
    };
}

macro_rules! pair_synopsis {
    () => {
        concat!(
            "  ecoroute pair --measured LOG --track GPX\n",
            "                    writes the paired trip as the CSV that diagnose reads\n",
        )
    };
}

macro_rules! synth_synopsis {
    () => {
        concat!(
            "  ecoroute synth --vehicle ID --route FILE [--inject NAME=VALUE] [--noise LEVEL] [--torque]\n",
            "                 [--engine-speed] [--seed N]\n",
        )
    };
}

macro_rules! check_synopsis {
    () => {
        "  ecoroute diagnose-check [--quick] [--noise LEVEL] [--torque] [--engine-speed] [--way-back] [--ceiling] [--model thesis|default] [--json]\n"
    };
}

macro_rules! synth_about {
    () => {
        concat!(
            "  synth writes a synthetic measured trip (CSV) of a BEV or conventional preset\n",
            "  driving ROUTE, from an independent forward-facing 10 Hz simulation, with one\n",
            "  effect injected: accessory_power=W, mass=KG, headwind=MPS, regen_fraction=F,\n",
            "  rolling_resistance=FACTOR, aero_drag=FACTOR or cold_start=AMBIENT_C;\n",
            "  --set glider.ambient_c=C drives it on a day at C °C (default 24 °C for a BEV,\n",
            "  22 °C for a conventional car; the log's ambient_c column says it); --torque\n",
            "  adds a BEV's motor torque column (motor_torque_nm), --engine-speed a\n",
            "  conventional car's engine speed (engine_speed_rpm, as an OBD logger reads it).\n",
        )
    };
}

macro_rules! check_about {
    () => {
        concat!(
            "  diagnose-check runs the diagnosis over synthetic measured trips of the\n",
            "  i3-2014 and camry-2018 (an independent forward simulation with one effect\n",
            "  injected, or none, withheld from the diagnosis) and prints the confusion\n",
            "  matrix, magnitude errors and held-out gaps; with --torque the i3's logs also\n",
            "  have the motor torque (as the TU Munich logs do), so its diagnoses split the\n",
            "  gap at the motor shaft; with --engine-speed the Camry's logs also have the\n",
            "  engine speed, which the model's engine then runs at; with --way-back each\n",
            "  trip is also driven back (a headwind turned round) and the two are\n",
            "  diagnosed together; with --ceiling it also prints how many of the trips\n",
            "  any classifier could name right, seeing the same windows with the same\n",
            "  calibrated model and noise (docs/diagnosis.md, \"What any classifier could\n",
            "  reach\"; the standard logs only); with --model default its diagnoses\n",
            "  run on the default form (the thesis form otherwise).\n",
        )
    };
}

macro_rules! weight_note {
    () => {
        "  W: 0 ranks by time only, 1 by energy only.\n"
    };
}

macro_rules! set_note {
    () => {
        concat!(
            "  --set overrides a vehicle field by its JSON path, e.g. --set accessory_w=1500\n",
            "  or --set glider.mass_kg=2300.\n",
        )
    };
}

macro_rules! model_note {
    () => {
        concat!(
            "  --model picks the model's form (simulate, rank, diagnose): default (the\n",
            "  thesis' structure with physical sub-models that public measurements\n",
            "  support, docs/accuracy.md; what a vehicle without `model` runs, except in\n",
            "  diagnose) or thesis (exactly the thesis' sub-models, what\n",
            "  docs/validation.md checks; diagnose's own default, its effects were built\n",
            "  on it). One sub-model may be set apart from the form with\n",
            "  --set model.SUB=thesis|default (SUB: driveline, transmission, motor, regen,\n",
            "  overrun, charger).\n",
        )
    };
}

const USAGE: &str = concat!(
    "ecoroute: route energy with the Tamaro backward-facing powertrain model\n\nUSAGE:\n",
    presets_synopsis!(),
    simulate_synopsis!(),
    rank_synopsis!(),
    "\n",
    routes_note!(),
    diagnose_synopsis!(),
    "\n",
    diagnose_about!(),
    pair_synopsis!(),
    synth_synopsis!(),
    check_synopsis!(),
    "\n",
    synth_about!(),
    check_about!(),
    weight_note!(),
    set_note!(),
    model_note!(),
);

/// One flag of a subcommand: its name without `--`, its value's placeholder
/// (empty for a switch) and one line or two of what it does.
struct Flag {
    name: &'static str,
    value: &'static str,
    help: &'static str,
}

/// One subcommand: the flags it takes (what [`parse`] accepts), the values it
/// takes standing alone, if any, and its help.
struct Command {
    name: &'static str,
    /// What the subcommand does, one line.
    summary: &'static str,
    synopsis: &'static str,
    flags: &'static [Flag],
    /// Values standing alone (rank's ROUTE...): placeholder and help.
    operands: Option<(&'static str, &'static str)>,
    /// The usage's notes on the subcommand.
    notes: &'static str,
}

impl Command {
    fn takes(&self, flag: &str) -> bool {
        self.flags.iter().any(|f| f.name == flag)
    }

    /// Its flags as a list in words: `--a, --b and --c` (with its operands).
    fn flag_list(&self) -> String {
        let mut all: Vec<String> = self.flags.iter().map(|f| format!("--{}", f.name)).collect();
        all.extend(self.operands.map(|(o, _)| o.to_string()));
        match all.split_last() {
            Some((last, rest)) if !rest.is_empty() => format!("{} and {last}", rest.join(", ")),
            _ => all.join(""),
        }
    }

    /// `ecoroute NAME --help`: the synopsis, each flag with what it does, and the notes.
    fn help(&self) -> String {
        let mut rows: Vec<(String, &str)> = self.flags.iter().map(|f| (if f.value.is_empty() { format!("--{}", f.name) } else { format!("--{} {}", f.name, f.value) }, f.help)).collect();
        rows.extend(self.operands.map(|(o, h)| (o.to_string(), h)));
        rows.push(("--help, -h".to_string(), "this help"));
        let width = rows.iter().map(|(k, _)| k.len()).max().unwrap_or(0) + 2;
        let mut out = format!("ecoroute {}: {}\n\nUSAGE:\n{}\nFLAGS:\n", self.name, self.summary, self.synopsis);
        for (k, h) in rows {
            let h = h.replace('\n', &format!("\n  {:width$}", ""));
            out += &format!("  {k:<width$}{h}\n");
        }
        if !self.notes.is_empty() {
            out += "\n";
            out += self.notes;
        }
        out
    }
}

// Flags more than one subcommand takes.
const VEHICLE: Flag = Flag { name: "vehicle", value: "ID|FILE", help: "the vehicle: a preset id (`ecoroute presets`), optionally with a variant\n(e.g. leaf-2013:unscaled), or a vehicle JSON file" };
const SET: Flag = Flag { name: "set", value: "KEY=VALUE", help: "override a vehicle field by its JSON path (e.g. accessory_w=1500,\nglider.mass_kg=2300, model.motor=thesis); repeatable" };
const MODEL: Flag = Flag { name: "model", value: "thesis|default", help: "the model's form (without it: the vehicle file's, else default)" };
const SOC: Flag = Flag { name: "soc", value: "PCT", help: "the battery's state of charge at the start, %" };
const CHARGE_BALANCE: Flag = Flag { name: "charge-balance", value: "", help: "(PHEV) start at the SOC the route ends at" };
const JSON: Flag = Flag { name: "json", value: "", help: "print JSON instead of text" };

const PRESETS: Command = Command {
    name: "presets",
    summary: "the bundled vehicles: id, powertrain, name and variants",
    synopsis: presets_synopsis!(),
    flags: &[Flag { name: "json", value: "", help: "print them as JSON (id, name, powertrain, variants)" }],
    operands: None,
    notes: "",
};

const SIMULATE: Command = Command {
    name: "simulate",
    summary: "one vehicle on one route: time, energy, fuel, SOC and the energy balance",
    synopsis: simulate_synopsis!(),
    flags: &[
        VEHICLE,
        Flag { name: "route", value: "FILE", help: "the route (see below)" },
        SOC,
        CHARGE_BALANCE,
        MODEL,
        SET,
        Flag { name: "trace", value: "", help: "add the per-node series (to --json's output)" },
        JSON,
    ],
    operands: None,
    notes: concat!(routes_note!(), set_note!(), model_note!()),
};

const RANK: Command = Command {
    name: "rank",
    summary: "routes ranked for one vehicle, from fastest to least energy",
    synopsis: rank_synopsis!(),
    flags: &[
        VEHICLE,
        Flag { name: "weight", value: "W", help: "0 ranks by time only, 1 by energy only (required)" },
        Flag { name: "objective", value: "energy|ghg|peu", help: "what energy is: the energy (default), well-to-wheel GHG or petroleum use" },
        SOC,
        CHARGE_BALANCE,
        MODEL,
        SET,
        JSON,
        Flag { name: "route", value: "FILE", help: "a route to rank, as ROUTE; repeatable" },
    ],
    operands: Some(("ROUTE...", "the routes to rank (see below)")),
    notes: concat!(routes_note!(), weight_note!(), set_note!(), model_note!()),
};

const DIAGNOSE: Command = Command {
    name: "diagnose",
    summary: "where a measured trip and the model disagree, and which unmodelled effect explains it",
    synopsis: diagnose_synopsis!(),
    flags: &[
        VEHICLE,
        Flag { name: "measured", value: "FILE", help: "the measured trip (a log), or a component measurement (route,quantity,measured)" },
        Flag { name: "track", value: "GPX", help: "a GPX track of the measured trip, paired with its log" },
        Flag { name: "calibrate", value: "FILE...", help: "fit the vehicle first on other trips of the same car (joined end to end);\nrepeatable" },
        Flag { name: "calibrate-track", value: "GPX...", help: "a GPX track for each --calibrate log, in order; repeatable" },
        Flag { name: "calibration", value: "SAVED", help: "use a calibration --save-calibration saved instead of fitting (not with --calibrate)" },
        Flag { name: "save-calibration", value: "SAVED", help: "write what --calibrate fitted (JSON); without --measured, only calibrate" },
        Flag { name: "validate", value: "FILE", help: "a second trip to carry the fitted effect to" },
        Flag { name: "validate-track", value: "GPX", help: "a GPX track of the --validate trip, paired with its log" },
        Flag { name: "way-back", value: "", help: "the --validate trip is the same road driven the other way: fit both together" },
        Flag { name: "model", value: "thesis|default", help: "the model's form (without it: the vehicle file's, else thesis)" },
        SET,
        JSON,
    ],
    operands: None,
    notes: concat!(diagnose_about!(), set_note!(), model_note!()),
};

const PAIR: Command = Command {
    name: "pair",
    summary: "a trip log paired with a GPX track, as the measured-trip CSV that diagnose reads",
    synopsis: pair_synopsis!(),
    flags: &[
        Flag { name: "measured", value: "LOG", help: "the trip log (required)" },
        Flag { name: "track", value: "GPX", help: "the GPX track of the same trip (required)" },
    ],
    operands: None,
    notes: "",
};

const SYNTH: Command = Command {
    name: "synth",
    summary: "a synthetic measured trip (CSV) of a preset, with one effect injected",
    synopsis: synth_synopsis!(),
    flags: &[
        Flag { name: "vehicle", value: "ID", help: "a BEV or conventional preset id (or a vehicle JSON file)" },
        Flag { name: "route", value: "FILE", help: "the route it drives (as simulate's --route)" },
        Flag { name: "inject", value: "NAME=VALUE", help: "the effect injected (below), or none (the default)" },
        Flag { name: "noise", value: "LEVEL", help: "the sensors' noise level, 0 for perfect sensors (default 1)" },
        Flag { name: "torque", value: "", help: "a BEV's log has its motor torque (motor_torque_nm)" },
        Flag { name: "engine-speed", value: "", help: "a conventional car's log has its engine speed (engine_speed_rpm)" },
        Flag { name: "seed", value: "N", help: "the noise's seed (default 1)" },
        Flag { name: "set", value: "KEY=VALUE", help: "override a vehicle field by its JSON path (e.g. glider.ambient_c=5); repeatable" },
    ],
    operands: None,
    notes: synth_about!(),
};

const DIAGNOSE_CHECK: Command = Command {
    name: "diagnose-check",
    summary: "the diagnosis run over synthetic trips with a withheld effect: how often it names it",
    synopsis: check_synopsis!(),
    flags: &[
        Flag { name: "quick", value: "", help: "UDDS, HWFET and hilly UDDS at the middle magnitudes only" },
        Flag { name: "noise", value: "LEVEL", help: "the sensors' noise level, 0 (perfect sensors) to 10 (default 1)" },
        Flag { name: "torque", value: "", help: "the i3's logs have its motor torque" },
        Flag { name: "engine-speed", value: "", help: "the Camry's logs have its engine speed" },
        Flag { name: "way-back", value: "", help: "each trip also driven back, the two diagnosed together" },
        Flag { name: "ceiling", value: "", help: "also how many trips any classifier could name right (standard logs only)" },
        Flag { name: "model", value: "thesis|default", help: "the form its diagnoses run on (default thesis)" },
        Flag { name: "json", value: "", help: "print JSON instead of text (every trip)" },
    ],
    operands: None,
    notes: check_about!(),
};

/// Every subcommand, as `run` dispatches them.
#[cfg(test)]
const COMMANDS: [&Command; 7] = [&PRESETS, &SIMULATE, &RANK, &DIAGNOSE, &PAIR, &SYNTH, &DIAGNOSE_CHECK];

fn main() -> ExitCode {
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

enum Failure {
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

// ---- arguments: one struct per subcommand ----

/// A subcommand's arguments, filled one flag at a time by [`parse`].
trait Parse: Default {
    const COMMAND: &'static Command;
    /// Takes `--name`, one of `COMMAND`'s flags, with its value from `p` if it
    /// has one; false if it is not parsed here (a mistake in this file).
    fn flag(&mut self, name: &str, p: &mut lexopt::Parser) -> Result<bool, Failure>;
    /// Takes a value standing alone; false if the subcommand takes none.
    fn operand(&mut self, _value: &std::ffi::OsStr) -> bool {
        false
    }
}

/// A subcommand's arguments from the rest of the command line, or `None`
/// when `--help` was asked (its help is printed). A flag not in the
/// subcommand's table is refused, naming it.
fn parse<A: Parse>(p: &mut lexopt::Parser) -> Result<Option<A>, Failure> {
    use lexopt::prelude::*;
    let cmd = A::COMMAND;
    let mut a = A::default();
    while let Some(arg) = p.next()? {
        match arg {
            Long("help") | Short('h') => {
                say!("{}", cmd.help());
                return Ok(None);
            }
            Long(name) if cmd.takes(name) => {
                let name = name.to_string();
                assert!(a.flag(&name, p)?, "--{name} is one of {}'s flags but is not parsed", cmd.name);
            }
            Long(name) => return Err(Failure::NotTaken(cmd, format!("--{name}"))),
            Short(c) => return Err(Failure::NotTaken(cmd, format!("-{c}"))),
            Value(v) => {
                if !a.operand(&v) {
                    return Err(Value(v).unexpected().into());
                }
            }
        }
    }
    Ok(Some(a))
}

/// Parses the subcommand's arguments and runs it (or prints its help).
fn go<A: Parse>(p: &mut lexopt::Parser, run: fn(&A) -> Result<(), Failure>) -> Result<(), Failure> {
    match parse::<A>(p)? {
        Some(a) => run(&a),
        None => Ok(()),
    }
}

fn text(v: std::ffi::OsString) -> String {
    v.to_string_lossy().to_string()
}

fn number(flag: &str, v: std::ffi::OsString) -> Result<f64, Failure> {
    let s = text(v);
    s.parse::<f64>().ok().filter(|x| x.is_finite()).ok_or_else(|| Failure::Usage(format!("{flag}: expected a number, got `{s}`")))
}

/// `--model`'s value: the model's form.
fn form(p: &mut lexopt::Parser) -> Result<Form, Failure> {
    let s = text(p.value()?);
    Form::parse(&s).ok_or_else(|| Failure::Usage(format!("--model: expected thesis or default, got `{s}`")))
}

/// The vehicle: `--vehicle`, its `--set` overrides and `--model` (the form,
/// set on the spec after `--set`); synth takes no `--model`.
#[derive(Default)]
struct VehicleArgs {
    vehicle: Option<String>,
    sets: Vec<String>,
    model: Option<Form>,
}

impl VehicleArgs {
    fn flag(&mut self, name: &str, p: &mut lexopt::Parser) -> Result<bool, Failure> {
        match name {
            "vehicle" => self.vehicle = Some(text(p.value()?)),
            "set" => self.sets.push(text(p.value()?)),
            "model" => self.model = Some(form(p)?),
            _ => return Ok(false),
        }
        Ok(true)
    }
}

/// How a route is driven: `--soc` and `--charge-balance` (simulate, rank).
#[derive(Default)]
struct DriveArgs {
    soc: Option<f64>,
    charge_balance: bool,
}

impl DriveArgs {
    fn flag(&mut self, name: &str, p: &mut lexopt::Parser) -> Result<bool, Failure> {
        match name {
            "soc" => self.soc = Some(number("--soc", p.value()?)?),
            "charge-balance" => self.charge_balance = true,
            _ => return Ok(false),
        }
        Ok(true)
    }

    fn options(&self, record_trace: bool) -> SimOptions {
        SimOptions { soc_initial_pct: self.soc, charge_balance: self.charge_balance, record_trace }
    }
}

#[derive(Default)]
struct PresetsArgs {
    json: bool,
}

impl Parse for PresetsArgs {
    const COMMAND: &'static Command = &PRESETS;
    fn flag(&mut self, name: &str, _p: &mut lexopt::Parser) -> Result<bool, Failure> {
        match name {
            "json" => self.json = true,
            _ => return Ok(false),
        }
        Ok(true)
    }
}

#[derive(Default)]
struct SimulateArgs {
    vehicle: VehicleArgs,
    drive: DriveArgs,
    /// Every `--route` given (simulate takes exactly one: said when run).
    routes: Vec<String>,
    trace: bool,
    json: bool,
}

impl Parse for SimulateArgs {
    const COMMAND: &'static Command = &SIMULATE;
    fn flag(&mut self, name: &str, p: &mut lexopt::Parser) -> Result<bool, Failure> {
        match name {
            "route" => self.routes.push(text(p.value()?)),
            "trace" => self.trace = true,
            "json" => self.json = true,
            _ => return Ok(self.vehicle.flag(name, p)? || self.drive.flag(name, p)?),
        }
        Ok(true)
    }
}

#[derive(Default)]
struct RankArgs {
    vehicle: VehicleArgs,
    drive: DriveArgs,
    weight: Option<f64>,
    objective: Objective,
    /// The routes, standing alone or each after `--route`, in order.
    routes: Vec<String>,
    json: bool,
}

impl Parse for RankArgs {
    const COMMAND: &'static Command = &RANK;
    fn flag(&mut self, name: &str, p: &mut lexopt::Parser) -> Result<bool, Failure> {
        match name {
            "weight" => self.weight = Some(number("--weight", p.value()?)?),
            "objective" => self.objective = Objective::parse(&p.value()?.to_string_lossy())?,
            "route" => self.routes.push(text(p.value()?)),
            "json" => self.json = true,
            _ => return Ok(self.vehicle.flag(name, p)? || self.drive.flag(name, p)?),
        }
        Ok(true)
    }
    fn operand(&mut self, value: &std::ffi::OsStr) -> bool {
        self.routes.push(value.to_string_lossy().to_string());
        true
    }
}

#[derive(Default)]
struct DiagnoseArgs {
    vehicle: VehicleArgs,
    measured: Option<String>,
    validate: Option<String>,
    /// Calibration trips (several are joined end to end).
    calibrate: Vec<String>,
    /// A saved calibration (JSON of `CalibratedState`) to use, and where to save one.
    calibration: Option<String>,
    save_calibration: Option<String>,
    /// GPX tracks paired with the measured, calibration and validation logs.
    track: Option<String>,
    calibrate_track: Vec<String>,
    validate_track: Option<String>,
    /// The --validate trip is the same road driven the other way.
    way_back: bool,
    json: bool,
}

impl Parse for DiagnoseArgs {
    const COMMAND: &'static Command = &DIAGNOSE;
    fn flag(&mut self, name: &str, p: &mut lexopt::Parser) -> Result<bool, Failure> {
        match name {
            "measured" => self.measured = Some(text(p.value()?)),
            "validate" => self.validate = Some(text(p.value()?)),
            // One or more files (`--calibrate A.csv B.csv`, a shell glob), or the flag repeated.
            "calibrate" => self.calibrate.extend(p.values()?.map(text)),
            "calibration" => self.calibration = Some(text(p.value()?)),
            "save-calibration" => self.save_calibration = Some(text(p.value()?)),
            "track" => self.track = Some(text(p.value()?)),
            "calibrate-track" => self.calibrate_track.extend(p.values()?.map(text)),
            "validate-track" => self.validate_track = Some(text(p.value()?)),
            "way-back" => self.way_back = true,
            "json" => self.json = true,
            _ => return self.vehicle.flag(name, p),
        }
        Ok(true)
    }
}

#[derive(Default)]
struct PairArgs {
    measured: Option<String>,
    track: Option<String>,
}

impl Parse for PairArgs {
    const COMMAND: &'static Command = &PAIR;
    fn flag(&mut self, name: &str, p: &mut lexopt::Parser) -> Result<bool, Failure> {
        match name {
            "measured" => self.measured = Some(text(p.value()?)),
            "track" => self.track = Some(text(p.value()?)),
            _ => return Ok(false),
        }
        Ok(true)
    }
}

#[derive(Default)]
struct SynthArgs {
    /// `--vehicle` and `--set` (synth's table has no `--model`: its generator has no form).
    vehicle: VehicleArgs,
    /// Every `--route` given (synth takes exactly one: said when run).
    routes: Vec<String>,
    inject: Option<String>,
    noise: Option<f64>,
    torque: bool,
    engine_speed: bool,
    seed: Option<f64>,
}

impl Parse for SynthArgs {
    const COMMAND: &'static Command = &SYNTH;
    fn flag(&mut self, name: &str, p: &mut lexopt::Parser) -> Result<bool, Failure> {
        match name {
            "route" => self.routes.push(text(p.value()?)),
            "inject" => self.inject = Some(text(p.value()?)),
            "noise" => self.noise = Some(number("--noise", p.value()?)?),
            "torque" => self.torque = true,
            "engine-speed" => self.engine_speed = true,
            "seed" => self.seed = Some(number("--seed", p.value()?)?),
            _ => return self.vehicle.flag(name, p),
        }
        Ok(true)
    }
}

#[derive(Default)]
struct DiagnoseCheckArgs {
    quick: bool,
    noise: Option<f64>,
    torque: bool,
    engine_speed: bool,
    way_back: bool,
    /// Also print the ceiling any classifier has on the check's trips.
    ceiling: bool,
    model: Option<Form>,
    json: bool,
}

impl Parse for DiagnoseCheckArgs {
    const COMMAND: &'static Command = &DIAGNOSE_CHECK;
    fn flag(&mut self, name: &str, p: &mut lexopt::Parser) -> Result<bool, Failure> {
        match name {
            "quick" => self.quick = true,
            "noise" => self.noise = Some(number("--noise", p.value()?)?),
            "torque" => self.torque = true,
            "engine-speed" => self.engine_speed = true,
            "way-back" => self.way_back = true,
            "ceiling" => self.ceiling = true,
            "model" => self.model = Some(form(p)?),
            "json" => self.json = true,
            _ => return Ok(false),
        }
        Ok(true)
    }
}

fn run() -> Result<(), Failure> {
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
        "diagnose" => go(&mut p, cmd_diagnose),
        "pair" => go(&mut p, cmd_pair),
        "diagnose-check" => go(&mut p, cmd_diagnose_check),
        "synth" => go(&mut p, cmd_synth),
        other => Err(Failure::Usage(format!("unknown command `{other}`"))),
    }
}

fn read(path: &str) -> Result<String, Failure> {
    let bytes = std::fs::read(path).map_err(|e| Error::input(path, format!("cannot read file: {e}")))?;
    if bytes.len() > route_csv::MAX_FILE_BYTES {
        return Err(Error::input(path, format!("file is {} bytes; the limit is {}", bytes.len(), route_csv::MAX_FILE_BYTES)).into());
    }
    String::from_utf8(bytes).map_err(|e| Error::input(path, format!("not UTF-8 text (byte {}): is this a CSV/JSON file?", e.utf8_error().valid_up_to())).into())
}

fn vehicle_spec(a: &VehicleArgs) -> Result<VehicleSpec, Failure> {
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
fn vehicle(a: &VehicleArgs) -> Result<Vehicle, Failure> {
    vehicle_with(a, |s| s.clone())
}

/// [`vehicle`] with the spec passed through `f` first.
fn vehicle_with(a: &VehicleArgs, f: impl Fn(&VehicleSpec) -> VehicleSpec) -> Result<Vehicle, Failure> {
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
fn load_route(path: &str) -> Result<Route, Failure> {
    // Bytes, not text: a logged drive may be Latin-1 (each parser checks its own size limit).
    let bytes = read_file(path)?;
    if bytes.len() > measured::MAX_FILE_BYTES {
        return Err(Error::input(path, format!("file is {} bytes; the limit is {}", bytes.len(), measured::MAX_FILE_BYTES)).into());
    }
    Ok(ecoroute::api::parse_route_bytes(path, &bytes)?.route)
}

fn cmd_presets(a: &PresetsArgs) -> Result<(), Failure> {
    let all = presets::all()?;
    if a.json {
        let list: Vec<serde_json::Value> = all
            .iter()
            .map(|s| {
                let variants: Vec<&String> = s.variants.as_ref().map(|v| v.keys().collect()).unwrap_or_default();
                serde_json::json!({ "id": s.id, "name": s.name, "powertrain": s.powertrain, "variants": variants })
            })
            .collect();
        say!("{}", serde_json::to_string_pretty(&list).expect("serializable"));
        return Ok(());
    }
    for s in &all {
        Vehicle::from_spec(s)?;
        let kind = serde_json::to_value(s.powertrain).expect("serializable");
        let variants = s.variants.as_ref().map(|v| v.keys().map(|k| format!("{}:{k}", s.id)).collect::<Vec<_>>().join(", ")).unwrap_or_default();
        say!("{:<18} {:<13} {}{}", s.id, kind.as_str().unwrap_or(""), s.name, if variants.is_empty() { String::new() } else { format!("  [variants: {variants}]") });
    }
    Ok(())
}

fn cmd_simulate(a: &SimulateArgs) -> Result<(), Failure> {
    let v = vehicle(&a.vehicle)?;
    let [route] = a.routes.as_slice() else {
        return Err(Failure::Usage("simulate needs exactly one --route FILE".into()));
    };
    let r = load_route(route)?;
    let res = simulate(&v, &r, &a.drive.options(a.trace))?;
    if a.json {
        say!("{}", to_json(&v.model, &res));
    } else {
        print_human(&v, &res);
    }
    Ok(())
}

/// The `simulate --json` object: the summary's fields and `model` (the
/// form, [`Model::describe`]) at the top level, then `balance`, `closure`,
/// `warnings` (and `trace` with --trace).
fn to_json(model: &Model, res: &SimResult) -> String {
    let mut v = serde_json::to_value(&res.summary).expect("serializable");
    let m = v.as_object_mut().expect("summary is an object");
    m.insert("model".into(), model.describe().into());
    m.insert("balance".into(), serde_json::to_value(&res.balance).expect("serializable"));
    m.insert("closure".into(), serde_json::to_value(&res.closure).expect("serializable"));
    m.insert("warnings".into(), serde_json::to_value(&res.warnings).expect("serializable"));
    if !res.trace.is_empty() {
        m.insert("trace".into(), serde_json::to_value(&res.trace).expect("serializable"));
    }
    serde_json::to_string_pretty(&v).expect("serializable")
}

/// Charge balancing that ended without converging (`charge_balanced ==
/// Some(false)`), said in words: the route then starts and ends at different
/// SOCs, and the energy ranked carries that difference (grid energy when the
/// battery was depleted, the SOC-corrected fuel when it was charged).
fn unbalanced(s: &Summary) -> Option<String> {
    (s.charge_balanced == Some(false)).then(|| {
        let how = if s.battery_internal_net_kj >= 0.0 { "the grid energy to recharge the difference" } else { "the SOC correction" };
        format!("charge balancing did not converge: SOC {:.2} % -> {:.2} %; the energy includes {how}", s.soc_initial_pct, s.soc_final_pct)
    })
}

fn print_human(v: &Vehicle, res: &SimResult) {
    let s = &res.summary;
    say!("{} on {}, model: {}", v.name, s.route, v.model.describe());
    say!("  time {:.0} s, distance {:.3} km ({:.3} mi), idle {:.0} s", s.time_s, s.distance_m / 1000.0, s.distance_m / 1609.344, s.idle_time_s);
    if s.fuel_kj > 0.0 {
        say!("  fuel {:.0} kJ ({:.3} L), {:.1} mpg", s.fuel_kj, s.fuel_l, s.mpg.unwrap_or(0.0));
    }
    if v.battery.is_some() {
        say!("  grid {:.0} kJ, SOC {:.2} % -> {:.2} %, SOC-corrected fuel {:.0} kJ", s.grid_kj, s.soc_initial_pct, s.soc_final_pct, s.soc_corrected_fuel_kj);
    }
    say!("  energy {:.0} kJ ({:.0} Wh/km, {:.1} mpgge), GHG {:.0} g, PEU {:.3} kWh", s.energy_kj, s.wh_per_km, s.mpgge.unwrap_or(0.0), s.ghg_g, s.peu_kwh);
    if let Some(note) = unbalanced(s) {
        say!("  {note}");
    }
    say!("\n  {:<22} {:>11} {:>11} {:>11} {:>11}", "energy balance (kJ)", "propel", "brake", "idle", "net");
    for b in &res.balance {
        say!("  {:<22} {:>11.1} {:>11.1} {:>11.1} {:>11.1}", b.row, b.propel_kj, b.brake_kj, b.idle_kj, b.net_kj);
    }
    for w in &res.warnings {
        say!("\n  warning: {} at {:.0} m ({:.0} s), {} steps, worst {:.1}", w.message, w.first_distance_m, w.first_time_s, w.steps, w.worst);
    }
}

fn cmd_rank(a: &RankArgs) -> Result<(), Failure> {
    let v = vehicle(&a.vehicle)?;
    let w = a.weight.ok_or_else(|| Failure::Usage("--weight W is required (0 fastest ... 1 least energy)".into()))?;
    if a.routes.is_empty() {
        return Err(Failure::Usage("rank needs at least one ROUTE file".into()));
    }
    let mut summaries = Vec::new();
    for path in &a.routes {
        let r = load_route(path)?;
        summaries.push(simulate(&v, &r, &a.drive.options(false))?.summary);
    }
    let ranked = rank(&summaries, w, a.objective)?;
    if a.json {
        let list: Vec<serde_json::Value> = ranked
            .iter()
            .map(|r| serde_json::json!({ "route": r.route, "rank": r.rank, "score": r.score, "time_s": r.time_s, "energy_kj": r.energy_kj, "objective_value": r.objective_value, "file": a.routes[r.index] }))
            .collect();
        say!("{}", serde_json::to_string_pretty(&serde_json::json!({ "vehicle": v.id, "model": v.model.describe(), "weight": w, "objective": a.objective, "ranking": list })).expect("serializable"));
    } else {
        say!("{} (weight {w}, objective {}, model: {})", v.name, serde_json::to_value(a.objective).expect("serializable").as_str().unwrap_or(""), v.model.describe());
        for r in &ranked {
            say!("  {}. {:<28} score {:.4}  time {:.0} s  energy {:.0} kJ", r.rank, r.route, r.score, r.time_s, r.energy_kj);
            if let Some(note) = unbalanced(&summaries[r.index]) {
                say!("     {note}");
            }
        }
    }
    Ok(())
}

/// A measured file as text: UTF-8, or Latin-1 (as the TU Munich logs are);
/// with a GPX track of the same trip, the pair (`ecoroute::io::track`).
fn read_measured(path: &str, track: Option<&str>) -> Result<MeasuredTrip, Failure> {
    measured_from(path, &read_file(path)?, track)
}

fn read_file(path: &str) -> Result<Vec<u8>, Failure> {
    std::fs::read(path).map_err(|e| Failure::from(Error::input(path, format!("cannot read file: {e}"))))
}

/// [`read_measured`] with the log's bytes already read.
fn measured_from(path: &str, bytes: &[u8], track: Option<&str>) -> Result<MeasuredTrip, Failure> {
    match track {
        Some(t) => Ok(ecoroute::io::track::pair_files(path, bytes, t, &read_file(t)?)?),
        None => Ok(measured::parse_bytes(path, bytes)?),
    }
}

fn cmd_diagnose(a: &DiagnoseArgs) -> Result<(), Failure> {
    // The thesis form unless --model or the spec chooses one (diagnosis_spec).
    let v = vehicle_with(&a.vehicle, ecoroute::diagnosis::diagnosis_spec)?;
    let d = match diagnose_files(&v, a)? {
        Diagnosed::Calibrated(c) => {
            say!("calibrated {} on {}: gap {:+.1} % -> {:+.1} %", v.name, c.trip, shown1(c.gap_before_pct), shown1(c.gap_after_pct));
            return Ok(());
        }
        Diagnosed::Table(d) => {
            print_table(a, &v, &d);
            return Ok(());
        }
        Diagnosed::Trip(d) => *d,
    };
    if a.json {
        say!("{}", with_model(&v.model, &d));
        return Ok(());
    }
    // The trip's own name may itself say "X on Y" (a generated log does), so
    // the vehicle is on a line of its own rather than joined to it by "on".
    say!("trip {} ({:.1} km, {:.0} min), {}", d.trip, d.distance_m / 1000.0, d.duration_s / 60.0, d.channel.name());
    say!("  vehicle {}, model: {}", v.name, v.model.describe());
    if let Some(c) = &d.calibration {
        // Stages apply in turn: an effect fitted again acts on top of its first fit.
        let list: Vec<String> = c.effects.iter().enumerate().map(|(i, p)| format!("{} {} {}{}{}", p.name, diagnosis::magnitude_text(p.magnitude), p.unit, if p.at_bound { " (at bound)" } else { "" }, if c.effects[..i].iter().any(|q| q.name == p.name) { " on top of the first" } else { "" })).collect();
        let closing = c.closing_w.map_or(String::new(), |w| format!(", its mean power error kept as {w:+.0} W"));
        say!("  calibrated on {}: {}{closing} (gap {:+.1} % -> {:+.1} %)", c.trip, if list.is_empty() { "no change".to_string() } else { list.join(", ") }, shown1(c.gap_before_pct), shown1(c.gap_after_pct));
        if let Some(sh) = &c.shaft_effects {
            let list: Vec<String> = sh.iter().map(|p| format!("{} {} {}", p.name, diagnosis::magnitude_text(p.magnitude), p.unit)).collect();
            say!("  for the split at the motor shaft (its torque): {}", list.join(", "));
        }
        for n in &c.notes {
            say!("    calibration trip: {n}");
        }
    }
    say!("  measured {:.0} kJ, model {:.0} kJ: gap {:+.1} % (measured − model)/measured", d.measured_kj, d.simulated_kj, shown1(d.gap_before_pct));
    say!("\n  where the gap is (share of it, %):");
    let mut last = String::new();
    for s in &d.where_ {
        if s.group != last {
            say!("   {}:", s.group);
            last = s.group.clone();
        }
        say!("     {:<24} {:>7.0} s  measured {:>9.1} kJ  model {:>9.1} kJ  share {:>+7.1} %  gap {:>+8.1} -> {:>+8.1} kJ held out", s.regime, s.time_s, s.measured_kj, s.simulated_kj, s.gap_share_pct, s.residual_kj, s.residual_after_heldout_kj);
    }
    if let Some(s) = &d.shaft {
        say!("\n  split at the motor shaft (the log's motor torque):");
        say!("   road side, {}: measured {:.0} kJ, model {:.0} kJ, gap {:+.1} % -> {:+.1} % held out; {}: {}", s.road.compared, s.road.measured_kj, s.road.simulated_kj, shown1(s.road.gap_before_pct), shown1(s.road.gap_after_pct), s.road.verdict, s.road.verdict_reason);
        say!("   powertrain side, {} on the measured shaft power: measured {:.0} kJ, model {:.0} kJ, gap {:+.1} % -> {:+.1} % held out; {}: {}", s.powertrain.compared, s.powertrain.measured_kj, s.powertrain.simulated_kj, shown1(s.powertrain.gap_before_pct), shown1(s.powertrain.gap_after_pct), s.powertrain.verdict, s.powertrain.verdict_reason);
        say!("   of the battery gap: road side {:+.0} kJ, powertrain side {:+.0} kJ", s.road_part_kj, s.powertrain_part_kj);
    }
    print_verdict(&d.verdict, &d.verdict_reason, &d.effects);
    if let Some(h) = &d.verdict_hint {
        say!("  to tell them apart: {h}{}", if d.verdict_hint_way_back { " (--validate FILE --way-back)" } else { "" });
    }
    if !d.verdict_params.is_empty() {
        say!("  fitted: {}", d.verdict_params.iter().map(|p| format!("{} {}", p.name, p.text())).collect::<Vec<_>>().join(", "));
    }
    say!("  gap on held-out windows: {:+.1} % -> {:+.1} %", shown1(d.gap_before_pct), shown1(d.gap_after_pct));
    if let Some(val) = &d.validation {
        say!("  on {}: gap {:+.1} % -> {:+.1} % with the fitted effect", val.trip, shown1(val.gap_before_pct), shown1(val.gap_after_pct));
        say!("     {}", val.carry_text);
        if let Some(j) = &val.out_and_back {
            say!("     {}", j.text);
        }
        if let Some(j) = &val.out_and_back_at_shaft {
            say!("     at the motor shaft (the logged torque against the model's road side), {}", j.text);
        }
        for s in &val.by_regime {
            say!("     {:<24} {:>7.0} s  gap {:>+8.1} -> {:>+8.1} kJ", s.regime, s.time_s, s.residual_kj, s.residual_after_kj);
        }
    }
    for n in &d.notes {
        say!("  note: {n}");
    }
    Ok(())
}

fn print_table(a: &DiagnoseArgs, v: &Vehicle, d: &table::TableDiagnosis) {
    let path = a.measured.as_deref().unwrap_or_default();
    if a.json {
        say!("{}", with_model(&v.model, d));
        return;
    }
    say!("table {}: {} values, {} folds", path, d.rows.len(), d.n_folds);
    say!("  vehicle {}, model: {}", v.name, v.model.describe());
    say!("  {:<24} {:<20} {:>9} {:>10} {:>10} {:>8} {:>10} {:>8}", "route", "quantity", "unit", "measured", "model", "gap %", "corrected", "gap %");
    for r in &d.rows {
        say!("  {:<24} {:<20} {:>9} {:>10.3} {:>10.3} {:>+8.1} {:>10.3} {:>+8.1}", r.route.chars().take(24).collect::<String>(), r.quantity, r.unit, r.measured, r.simulated, r.gap_pct, r.corrected, r.gap_after_pct);
    }
    print_verdict(&d.verdict, &d.verdict_reason, &d.effects);
    if a.validate.is_some() {
        say!("  note: a component table is diagnosed on its own rows: the --validate trip is not used");
    }
}

// ==== The CLI's diagnosis: every rule of `diagnose`, in this one place ====
//
// The page's `ecoroute::api::diagnose` does not fit the CLI as it is: it
// takes one calibration trip as bytes (the CLI joins several, each maybe
// paired with a GPX track), no GPX track for any trip, a component table's
// routes as texts given with the request (the CLI reads them next to the
// table), always a trip to diagnose (the CLI may calibrate and save only),
// and it makes each trip's 1 Hz copy for a share link, which the CLI has no
// use for. It also has another rule for a saved calibration given with a
// calibration trip: it uses the saved one when it was fitted for this
// vehicle and fits the trip again otherwise, where this refuses the two
// together. Until the library exposes the diagnosis of already-read trips
// for both to call, the CLI's rules are here and only here; `cmd_diagnose`
// prints what this returns.

/// What `diagnose` found.
enum Diagnosed {
    /// `--calibrate FILE... --save-calibration SAVED` without `--measured`:
    /// the calibration only (saved).
    Calibrated(diagnosis::Calibration),
    /// `--measured` was a component measurement (`route,quantity,measured`).
    Table(Box<table::TableDiagnosis>),
    /// `--measured` was a trip log.
    Trip(Box<diagnosis::Diagnosis>),
}

/// The diagnosis `diagnose`'s arguments ask for, on the vehicle `v`
/// (`diagnosis_spec` applied): the arguments checked together, the
/// calibration fitted (and saved) or read, then the measured file read and
/// diagnosed as a component table or as a trip.
fn diagnose_files(v: &Vehicle, a: &DiagnoseArgs) -> Result<Diagnosed, Failure> {
    if a.measured.is_none() && (a.save_calibration.is_none() || a.calibrate.is_empty()) {
        return Err(Failure::Usage("diagnose needs --measured FILE (or --calibrate FILE... with --save-calibration SAVED, to calibrate only)".into()));
    }
    if a.calibration.is_some() && !a.calibrate.is_empty() {
        return Err(Failure::Usage("--calibration SAVED is a calibration already fitted: give it or --calibrate FILE..., not both".into()));
    }
    if a.save_calibration.is_some() && a.calibrate.is_empty() {
        return Err(Failure::Usage("--save-calibration SAVED writes what --calibrate FILE... fits: give --calibrate too".into()));
    }
    let mut adj = Adjusted::new(v);
    let mut calibration = None;
    if a.validate_track.is_some() && a.validate.is_none() {
        return Err(Failure::Usage("--validate-track pairs a GPX track with the --validate log: give --validate FILE too".into()));
    }
    if a.way_back && a.validate.is_none() {
        return Err(Failure::Usage("--way-back says the --validate trip is the same road driven the other way: give --validate FILE too".into()));
    }
    if !a.calibrate_track.is_empty() && a.calibrate_track.len() != a.calibrate.len() {
        return Err(Failure::Usage(format!(
            "--calibrate-track pairs a GPX track with each --calibrate log, in order: {} for {}; give one --calibrate FILE per --calibrate-track",
            ecoroute::io::plural(a.calibrate_track.len(), "track", "tracks"),
            ecoroute::io::plural(a.calibrate.len(), "log", "logs")
        )));
    }
    if !a.calibrate.is_empty() {
        let trips = a.calibrate.iter().enumerate().map(|(k, c)| read_measured(c, a.calibrate_track.get(k).map(String::as_str))).collect::<Result<Vec<_>, _>>()?;
        let (cal_adj, cal) = diagnosis::calibrate(v, &diagnosis::trip::join_for_calibration(&trips)?)?;
        if let Some(out) = &a.save_calibration {
            let state = diagnosis::calibrated::CalibratedState::of(v, &cal_adj, &cal);
            std::fs::write(out, serde_json::to_string_pretty(&state).expect("serializable") + "\n").map_err(|e| Error::input(out, format!("cannot write the calibration: {e}")))?;
            // On stderr: with --json, stdout is the diagnosis alone.
            eprintln!("ecoroute: calibration on {} saved to {out} (for {})", cal.trip, v.name);
        }
        adj = cal_adj;
        calibration = Some(cal);
    }
    if let Some(saved) = &a.calibration {
        let text = read(saved)?;
        let state: diagnosis::calibrated::CalibratedState = serde_json::from_str(&text).map_err(|e| Error::line(saved, e.line(), format!("not a saved calibration (as --save-calibration writes it): {e}")))?;
        adj = state.rebuild(v, saved)?;
        calibration = Some(state.report);
    }
    let Some(path) = a.measured.as_deref() else {
        return Ok(Diagnosed::Calibrated(calibration.expect("calibrated above")));
    };
    let bytes = read_file(path)?;
    let text = measured::text_from_bytes(&bytes).0;
    if a.track.is_none() && table::looks_like_table(&text) {
        // The table's routes are files next to it; the --validate trip is not read.
        let dir = std::path::Path::new(path).parent().map(|d| d.to_path_buf()).unwrap_or_default();
        let mut resolve = |name: &str| -> ecoroute::Result<Route> {
            let p = dir.join(name);
            let p = p.to_string_lossy().to_string();
            let t = std::fs::read_to_string(&p).map_err(|e| Error::input(&p, format!("cannot read file: {e}")))?;
            Ok(ecoroute::api::parse_route_file(&p, &t)?.route)
        };
        let (routes, rows) = table::parse_table(path, &text, &mut resolve)?;
        let data = table::TableData::new(path, &adj.vehicle, routes, rows)?;
        return Ok(Diagnosed::Table(Box::new(table::diagnose_table(path, &adj, &data))));
    }
    let trip = measured_from(path, &bytes, a.track.as_deref())?;
    let other = a.validate.as_deref().map(|p| read_measured(p, a.validate_track.as_deref())).transpose()?;
    let mut d = diagnosis::diagnose_with(&adj, &trip, other.as_ref(), a.way_back)?;
    d.calibration = calibration;
    Ok(Diagnosed::Trip(Box::new(d)))
}

// ==== end of the CLI's diagnosis ====

/// A diagnosis report as pretty JSON with a top-level `model` (the form it
/// was diagnosed in, [`Model::describe`]) next to its own keys.
fn with_model(model: &Model, report: &impl serde::Serialize) -> String {
    let mut v = serde_json::to_value(report).expect("serializable");
    if let Some(m) = v.as_object_mut() {
        m.insert("model".into(), model.describe().into());
    }
    serde_json::to_string_pretty(&v).expect("serializable")
}

/// Writes the measured-trip CSV a log + GPX track pair makes (what
/// `diagnose --measured LOG --track GPX` diagnoses), to inspect or keep.
fn cmd_pair(a: &PairArgs) -> Result<(), Failure> {
    let (Some(log), Some(_)) = (&a.measured, &a.track) else {
        return Err(Failure::Usage("pair needs --measured LOG and --track GPX".into()));
    };
    let trip = read_measured(log, a.track.as_deref())?;
    print!("{}", trip.to_csv(&trip.notes));
    Ok(())
}

fn print_verdict(verdict: &str, reason: &str, effects: &[diagnosis::EffectReport]) {
    say!("\n  candidates (best first):");
    // Each parameter with its own unit: a pair's second one has another.
    say!("   {:<38} {:>10} {:>12} {:>8}  {}", "effect", "held-out", "gap after %", "z", "magnitude");
    for e in effects.iter().take(8) {
        let mag: Vec<String> = e.params.iter().map(|p| p.text()).collect();
        let flag = if e.at_bound { " (at bound)" } else { "" };
        let z = e.heldout_z.map_or("–".to_string(), |z| format!("{z:.1}"));
        say!("   {:<38} {:>9.0}% {:>+12.1} {z:>8}  {}", format!("{}{flag}", e.name), e.fit_improvement_pct, e.heldout_gap_after_pct, mag.join("; "));
    }
    say!("\n  verdict: {verdict}: {reason}");
}

fn cmd_diagnose_check(a: &DiagnoseCheckArgs) -> Result<(), Failure> {
    let noise = a.noise.unwrap_or(1.0);
    if !(0.0..=10.0).contains(&noise) {
        return Err(Failure::Usage(format!("--noise: expected a level from 0 to 10, got {noise}")));
    }
    // A developer's seed offset (other trips than the reported set), if set.
    const SEED_OFFSET: &str = "ECOROUTE_CHECK_SEED_OFFSET";
    let offset = match std::env::var(SEED_OFFSET) {
        Err(_) => 0,
        Ok(s) => s.trim().parse().map_err(|_| Error::input(SEED_OFFSET, format!("expected a whole number of at least 0, got `{s}`")))?,
    };
    let logs = diagnosis::check::Logs { motor_torque: a.torque, engine_speed: a.engine_speed, way_back: a.way_back, model: a.model };
    if a.ceiling && (diagnosis::check::Logs { model: None, ..logs }) != diagnosis::check::Logs::default() {
        return Err(Failure::Usage("--ceiling is computed on the check's standard logs: leave out --torque, --engine-speed and --way-back".into()));
    }
    if a.ceiling && a.model.is_some_and(|m| m != Form::Thesis) {
        return Err(Failure::Usage("--ceiling is computed on the thesis form: leave out --model default".into()));
    }
    const CARS: [&str; 2] = ["i3-2014", "camry-2018"];
    let r = diagnosis::check::run_with(&CARS, noise, a.quick, offset, logs)?;
    let ceiling = if a.ceiling { Some(diagnosis::separability::run(&CARS, noise, a.quick, offset)?) } else { None };
    if a.json {
        match &ceiling {
            Some(c) => say!("{}", serde_json::to_string_pretty(&serde_json::json!({ "check": r, "ceiling": c })).expect("serializable")),
            None => say!("{}", serde_json::to_string_pretty(&r).expect("serializable")),
        }
        return Ok(());
    }
    for c in &r.calibrations {
        let list: Vec<String> = c.effects.iter().map(|p| format!("{} {}", p.name, diagnosis::magnitude_text(p.magnitude))).collect();
        say!("calibration on {}: {} (gap {:+.1} % -> {:+.1} %)", c.trip, list.join(", "), shown1(c.gap_before_pct), shown1(c.gap_after_pct));
    }
    say!("\n{} trips at noise level {noise}{}\n", r.cases.len(), if a.way_back { ", each with its way back, the two fitted together" } else { "" });
    say!("{}", r.confusion_markdown());
    say!("identified: {:.1} % of trips with an effect (target >= 90 %)", r.identification_pct);
    say!("  of them larger than their noise band: {} trips, {:.1} % identified", r.above_band_n, r.above_band_identification_pct);
    say!("  the effect is the verdict or a candidate it cannot be told apart from on the trip: {:.1} %", r.identified_or_tied_pct);
    say!("none: {:.1} % of trips without (target >= 90 %)", r.none_pct);
    say!("median magnitude error: {:.1} % (target <= 20 %)", r.median_magnitude_error_pct);
    say!("median held-out gap: {:.2} % before, {:.2} % after; median ratio after/before {:.2} (target <= 0.33)", r.median_gap_before_pct, r.median_gap_after_pct, r.median_gap_ratio);
    if let Some(c) = &ceiling {
        say!("\nthe ceiling: how many of these trips any classifier could name right, seeing the same windows with the same calibrated model and noise\n");
        say!("{}", diagnosis::separability::markdown(c, &r.cases));
    }
    Ok(())
}

fn cmd_synth(a: &SynthArgs) -> Result<(), Failure> {
    use ecoroute::synth::{self, Injection, Noise, SynthCar, Target};
    let spec = vehicle_spec(&a.vehicle)?;
    let car = SynthCar { log_motor_torque: a.torque, log_engine_speed: a.engine_speed, ..SynthCar::from_spec(&spec)? };
    let [route] = a.routes.as_slice() else {
        return Err(Failure::Usage("synth needs exactly one --route FILE".into()));
    };
    let target = Target::from_route(&load_route(route)?);
    let injection = match a.inject.as_deref() {
        None | Some("none") => Injection::None,
        Some(s) => {
            let (name, value) = s.split_once('=').ok_or_else(|| Failure::Usage(format!("--inject {s}: expected NAME=VALUE")))?;
            let x: f64 = value.parse().ok().filter(|x: &f64| x.is_finite()).ok_or_else(|| Failure::Usage(format!("--inject {s}: expected a number after `=`")))?;
            match name {
                "accessory_power" => Injection::AccessoryPower { watts: x },
                "mass" => Injection::Mass { kg: x },
                "headwind" => Injection::Headwind { mps: x },
                "regen_fraction" => Injection::RegenFraction { fraction: x },
                "rolling_resistance" => Injection::RollingResistance { factor: x },
                "aero_drag" => Injection::AeroDrag { factor: x },
                "cold_start" => Injection::ColdStart { ambient_c: x },
                other => return Err(Failure::Usage(format!("--inject: unknown effect `{other}`"))),
            }
        }
    };
    let noise = Noise { level: a.noise.unwrap_or(1.0) };
    let seed = a.seed.unwrap_or(1.0).max(0.0) as u64;
    let t = synth::try_generate(&car, &target, injection, noise, seed)?;
    print!("# name: {}\n# synthetic: ecoroute synth, injected {} (truth {}), energy {:.0} kJ ({:.0} kJ without)\n{}", t.name, t.injection.name(), t.truth_magnitude.map_or("-".to_string(), |m| format!("{m:.4}")), t.energy_j / 1000.0, t.energy_without_j / 1000.0, t.csv);
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parsed<A: Parse>(args: &[&str]) -> Result<Option<A>, Failure> {
        parse::<A>(&mut lexopt::Parser::from_args(args.iter().copied()))
    }

    /// Every flag in the subcommand's table is parsed (none reaches the
    /// assert in `parse`), and every other subcommand's flag is refused by name.
    fn takes_its_flags_only<A: Parse>() {
        let cmd = A::COMMAND;
        for f in cmd.flags {
            let flag = format!("--{}", f.name);
            let value = if f.value.contains("thesis") { "thesis" } else if f.value.contains("energy") { "energy" } else { "1" };
            let args: Vec<&str> = if f.value.is_empty() { vec![&flag] } else { vec![&flag, value] };
            assert!(matches!(parsed::<A>(&args), Ok(Some(_))), "{} {flag} {value}", cmd.name);
            assert_eq!(cmd.flags.iter().filter(|g| g.name == f.name).count(), 1, "{} lists {flag} twice", cmd.name);
        }
        for other in COMMANDS.iter().flat_map(|c| c.flags.iter()).filter(|f| !cmd.takes(f.name)) {
            let flag = format!("--{}", other.name);
            match parsed::<A>(&[&flag, "1"]) {
                Err(Failure::NotTaken(c, f)) => assert!(c.name == cmd.name && f == flag, "{} {f}", c.name),
                _ => panic!("{} takes {flag}, not in its table", cmd.name),
            }
        }
        assert_eq!(cmd.operands.is_some(), A::default().operand(std::ffi::OsStr::new("x")), "{}: operands", cmd.name);
    }

    #[test]
    fn each_subcommand_takes_the_flags_of_its_table_and_no_other() {
        takes_its_flags_only::<PresetsArgs>();
        takes_its_flags_only::<SimulateArgs>();
        takes_its_flags_only::<RankArgs>();
        takes_its_flags_only::<DiagnoseArgs>();
        takes_its_flags_only::<PairArgs>();
        takes_its_flags_only::<SynthArgs>();
        takes_its_flags_only::<DiagnoseCheckArgs>();
    }

    /// A subcommand's help lists each of its flags once, and no other
    /// subcommand's; the whole usage has each subcommand's synopsis.
    #[test]
    fn each_help_lists_its_own_flags() {
        for cmd in COMMANDS {
            let help = cmd.help();
            let flags = help.lines().skip_while(|l| *l != "FLAGS:").skip(1).take_while(|l| !l.is_empty());
            let listed: Vec<&str> = flags.filter_map(|l| l.strip_prefix("  --")).map(|l| l.split([' ', ',']).next().unwrap()).collect();
            let mut want: Vec<&str> = cmd.flags.iter().map(|f| f.name).collect();
            want.push("help");
            assert_eq!(listed, want, "{}:\n{help}", cmd.name);
            assert!(USAGE.contains(cmd.synopsis), "{}", cmd.name);
        }
    }
}
