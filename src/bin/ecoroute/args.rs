//! One struct of arguments per subcommand, parsed with lexopt against its
//! table of flags; a flag the subcommand does not take is an error.

use super::*;

// ---- arguments: one struct per subcommand ----

/// A subcommand's arguments, filled one flag at a time by [`parse`].
pub(crate) trait Parse: Default {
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
pub(crate) fn parse<A: Parse>(p: &mut lexopt::Parser) -> Result<Option<A>, Failure> {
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
pub(crate) fn go<A: Parse>(p: &mut lexopt::Parser, run: fn(&A) -> Result<(), Failure>) -> Result<(), Failure> {
    match parse::<A>(p)? {
        Some(a) => run(&a),
        None => Ok(()),
    }
}

pub(crate) fn text(v: std::ffi::OsString) -> String {
    v.to_string_lossy().to_string()
}

pub(crate) fn number(flag: &str, v: std::ffi::OsString) -> Result<f64, Failure> {
    let s = text(v);
    s.parse::<f64>().ok().filter(|x| x.is_finite()).ok_or_else(|| Failure::Usage(format!("{flag}: expected a number, got `{s}`")))
}

/// synth's `--noise`: a sensor noise level of at least 0 (the generator
/// scales every sensor's noise by it and would take a negative one as 0).
pub(crate) fn noise_level(v: std::ffi::OsString) -> Result<f64, Failure> {
    let x = number("--noise", v)?;
    if x < 0.0 {
        return Err(Failure::Usage(format!("--noise: expected a level of 0 (perfect sensors) or more, got {x}")));
    }
    Ok(x)
}

/// `--model`'s value: the model's form.
pub(crate) fn form(p: &mut lexopt::Parser) -> Result<Form, Failure> {
    let s = text(p.value()?);
    Form::parse(&s).ok_or_else(|| Failure::Usage(format!("--model: expected thesis or default, got `{s}`")))
}

/// The vehicle: `--vehicle`, its `--set` overrides and `--model` (the form,
/// set on the spec after `--set`); synth takes no `--model`.
#[derive(Default)]
pub(crate) struct VehicleArgs {
    pub(crate) vehicle: Option<String>,
    pub(crate) sets: Vec<String>,
    pub(crate) model: Option<Form>,
}

impl VehicleArgs {
    pub(crate) fn flag(&mut self, name: &str, p: &mut lexopt::Parser) -> Result<bool, Failure> {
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
pub(crate) struct DriveArgs {
    pub(crate) soc: Option<f64>,
    pub(crate) charge_balance: bool,
}

impl DriveArgs {
    pub(crate) fn flag(&mut self, name: &str, p: &mut lexopt::Parser) -> Result<bool, Failure> {
        match name {
            "soc" => self.soc = Some(number("--soc", p.value()?)?),
            "charge-balance" => self.charge_balance = true,
            _ => return Ok(false),
        }
        Ok(true)
    }

    pub(crate) fn options(&self, record_trace: bool) -> SimOptions {
        SimOptions { soc_initial_pct: self.soc, charge_balance: self.charge_balance, record_trace }
    }
}

#[derive(Default)]
pub(crate) struct PresetsArgs {
    pub(crate) json: bool,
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
pub(crate) struct SimulateArgs {
    pub(crate) vehicle: VehicleArgs,
    pub(crate) drive: DriveArgs,
    /// Every `--route` given (simulate takes exactly one: said when run).
    pub(crate) routes: Vec<String>,
    pub(crate) trace: bool,
    pub(crate) json: bool,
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
pub(crate) struct RankArgs {
    pub(crate) vehicle: VehicleArgs,
    pub(crate) drive: DriveArgs,
    pub(crate) weight: Option<f64>,
    pub(crate) objective: Objective,
    /// The routes, standing alone or each after `--route`, in order.
    pub(crate) routes: Vec<String>,
    pub(crate) json: bool,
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
pub(crate) struct RouteArgs {
    pub(crate) vehicle: VehicleArgs,
    pub(crate) network: Option<String>,
    pub(crate) compass: Option<String>,
    pub(crate) from: Option<String>,
    pub(crate) to: Option<String>,
    pub(crate) weight: Option<f64>,
    pub(crate) objective: Objective,
    pub(crate) pareto: bool,
    pub(crate) max_labels: Option<f64>,
    pub(crate) json: bool,
    /// A CSV of point pairs to route in one run.
    pub(crate) pairs: Option<String>,
    /// A folder to write each found route into as a route CSV.
    pub(crate) export: Option<String>,
}

impl Parse for RouteArgs {
    const COMMAND: &'static Command = &ROUTE;
    fn flag(&mut self, name: &str, p: &mut lexopt::Parser) -> Result<bool, Failure> {
        match name {
            "network" => self.network = Some(text(p.value()?)),
            "compass" => self.compass = Some(text(p.value()?)),
            "from" => self.from = Some(text(p.value()?)),
            "to" => self.to = Some(text(p.value()?)),
            "weight" => self.weight = Some(number("--weight", p.value()?)?),
            "objective" => self.objective = Objective::parse(&p.value()?.to_string_lossy())?,
            "pareto" => self.pareto = true,
            "max-labels" => self.max_labels = Some(number("--max-labels", p.value()?)?),
            "json" => self.json = true,
            "pairs" => self.pairs = Some(text(p.value()?)),
            "export" => self.export = Some(text(p.value()?)),
            _ => return self.vehicle.flag(name, p),
        }
        Ok(true)
    }
}

#[derive(Default)]
pub(crate) struct DiagnoseArgs {
    pub(crate) vehicle: VehicleArgs,
    pub(crate) measured: Option<String>,
    pub(crate) validate: Option<String>,
    /// Calibration trips (several are joined end to end).
    pub(crate) calibrate: Vec<String>,
    /// A saved calibration (JSON of `CalibratedState`) to use, and where to save one.
    pub(crate) calibration: Option<String>,
    pub(crate) save_calibration: Option<String>,
    /// GPX tracks paired with the measured, calibration and validation logs.
    pub(crate) track: Option<String>,
    pub(crate) calibrate_track: Vec<String>,
    pub(crate) validate_track: Option<String>,
    /// The --validate trip is the same road driven the other way.
    pub(crate) way_back: bool,
    pub(crate) json: bool,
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
pub(crate) struct PairArgs {
    pub(crate) measured: Option<String>,
    pub(crate) track: Option<String>,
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
pub(crate) struct SynthArgs {
    /// `--vehicle` and `--set` (synth's table has no `--model`: its generator has no form).
    pub(crate) vehicle: VehicleArgs,
    /// Every `--route` given (synth takes exactly one: said when run).
    pub(crate) routes: Vec<String>,
    pub(crate) inject: Option<String>,
    pub(crate) noise: Option<f64>,
    pub(crate) torque: bool,
    pub(crate) engine_speed: bool,
    pub(crate) seed: Option<f64>,
}

impl Parse for SynthArgs {
    const COMMAND: &'static Command = &SYNTH;
    fn flag(&mut self, name: &str, p: &mut lexopt::Parser) -> Result<bool, Failure> {
        match name {
            "route" => self.routes.push(text(p.value()?)),
            "inject" => self.inject = Some(text(p.value()?)),
            "noise" => self.noise = Some(noise_level(p.value()?)?),
            "torque" => self.torque = true,
            "engine-speed" => self.engine_speed = true,
            "seed" => self.seed = Some(number("--seed", p.value()?)?),
            _ => return self.vehicle.flag(name, p),
        }
        Ok(true)
    }
}

#[derive(Default)]
pub(crate) struct DiagnoseCheckArgs {
    pub(crate) quick: bool,
    pub(crate) noise: Option<f64>,
    pub(crate) torque: bool,
    pub(crate) engine_speed: bool,
    pub(crate) way_back: bool,
    /// Also print the ceiling any classifier has on the check's trips.
    pub(crate) ceiling: bool,
    pub(crate) model: Option<Form>,
    pub(crate) json: bool,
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
        takes_its_flags_only::<RouteArgs>();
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
