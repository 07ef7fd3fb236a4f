//! The help texts and each subcommand's table of flags ([`Command`]):
//! what the parser accepts, what `--help` lists and what a refusal names.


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

macro_rules! route_synopsis {
    () => {
        concat!(
            "  ecoroute route --network FILE|--compass DIR --from LON,LAT|VERTEX --to LON,LAT|VERTEX\n",
            "                 --vehicle ID|FILE [--weight W] [--objective energy|ghg|peu] [--pareto]\n",
            "                 [--max-labels N] [--model thesis|default] [--set KEY=VALUE]... [--json]\n",
            "                 [--export DIR]\n",
            "  ecoroute route --network FILE|--compass DIR --pairs FILE --vehicle ID|FILE [--weight W] ...\n",
        )
    };
}

macro_rules! route_note {
    () => {
        concat!(
            "  route finds, on a road network, the fastest route, the least-energy route\n",
            "  (or least GHG or PEU, --objective) and the best by --weight (default 0.5),\n",
            "  each simulated whole with its energy balance beside the search's own\n",
            "  estimate (docs/routing.md). --network takes the project's network JSON\n",
            "  (routes/networks/denver.json), --compass a RouteE Compass dataset folder. A\n",
            "  point LON,LAT snaps to the nearest vertex; it is refused when the nearest\n",
            "  road is more than 500 m away. Map data:\n",
            "  (c) OpenStreetMap contributors.\n",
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
            "                    [--calibrate FILE... [--calibrate-track GPX...]] [--calibration SAVED]\n",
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
            "  again (for the vehicle it was fitted for; given with --calibrate, the trips\n",
            "  are calibrated on for another vehicle);\n",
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

pub(crate) const USAGE: &str = concat!(
    "ecoroute: route energy with the Tamaro backward-facing powertrain model\n\nUSAGE:\n",
    presets_synopsis!(),
    simulate_synopsis!(),
    rank_synopsis!(),
    "\n",
    routes_note!(),
    route_synopsis!(),
    "\n",
    route_note!(),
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
pub(crate) struct Flag {
    pub(crate) name: &'static str,
    pub(crate) value: &'static str,
    pub(crate) help: &'static str,
}

/// One subcommand: the flags it takes (what [`parse`] accepts), the values it
/// takes standing alone, if any, and its help.
pub(crate) struct Command {
    pub(crate) name: &'static str,
    /// What the subcommand does, one line.
    pub(crate) summary: &'static str,
    pub(crate) synopsis: &'static str,
    pub(crate) flags: &'static [Flag],
    /// Values standing alone (rank's ROUTE...): placeholder and help.
    pub(crate) operands: Option<(&'static str, &'static str)>,
    /// The usage's notes on the subcommand.
    pub(crate) notes: &'static str,
}

impl Command {
    pub(crate) fn takes(&self, flag: &str) -> bool {
        self.flags.iter().any(|f| f.name == flag)
    }

    /// Its flags as a list in words: `--a, --b and --c` (with its operands).
    pub(crate) fn flag_list(&self) -> String {
        let mut all: Vec<String> = self.flags.iter().map(|f| format!("--{}", f.name)).collect();
        all.extend(self.operands.map(|(o, _)| o.to_string()));
        match all.split_last() {
            Some((last, rest)) if !rest.is_empty() => format!("{} and {last}", rest.join(", ")),
            _ => all.join(""),
        }
    }

    /// `ecoroute NAME --help`: the synopsis, each flag with what it does, and the notes.
    pub(crate) fn help(&self) -> String {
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
pub(crate) const VEHICLE: Flag = Flag { name: "vehicle", value: "ID|FILE", help: "the vehicle: a preset id (`ecoroute presets`), optionally with a variant\n(e.g. leaf-2013:unscaled), or a vehicle JSON file" };
pub(crate) const SET: Flag = Flag { name: "set", value: "KEY=VALUE", help: "override a vehicle field by its JSON path (e.g. accessory_w=1500,\nglider.mass_kg=2300, model.motor=thesis); repeatable" };
pub(crate) const MODEL: Flag = Flag { name: "model", value: "thesis|default", help: "the model's form (without it: the vehicle file's, else default)" };
pub(crate) const SOC: Flag = Flag { name: "soc", value: "PCT", help: "the battery's state of charge at the start, %" };
pub(crate) const CHARGE_BALANCE: Flag = Flag { name: "charge-balance", value: "", help: "(PHEV) start at the SOC the route ends at" };
pub(crate) const JSON: Flag = Flag { name: "json", value: "", help: "print JSON instead of text" };

pub(crate) const PRESETS: Command = Command {
    name: "presets",
    summary: "the bundled vehicles: id, powertrain, name and variants",
    synopsis: presets_synopsis!(),
    flags: &[Flag { name: "json", value: "", help: "print them as JSON (id, name, powertrain, variants)" }],
    operands: None,
    notes: "",
};

pub(crate) const SIMULATE: Command = Command {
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

pub(crate) const RANK: Command = Command {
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

pub(crate) const ROUTE: Command = Command {
    name: "route",
    summary: "the fastest, least-energy and weighted routes between two points of a road network",
    synopsis: route_synopsis!(),
    flags: &[
        Flag { name: "network", value: "FILE", help: "the road network (ecoroute-network/1 JSON, e.g. routes/networks/denver.json)" },
        Flag { name: "compass", value: "DIR", help: "a RouteE Compass dataset folder instead of --network" },
        Flag { name: "from", value: "LON,LAT|VERTEX", help: "the origin: a point (snapped to the nearest road within 500 m, then to its nearer end vertex) or a vertex id" },
        Flag { name: "to", value: "LON,LAT|VERTEX", help: "the destination, as --from" },
        VEHICLE,
        Flag { name: "weight", value: "W", help: "the weighted route: 0 is the fastest, 1 the least energy (default 0.5)" },
        Flag { name: "objective", value: "energy|ghg|peu", help: "what energy is: the energy (default), well-to-wheel GHG or petroleum use" },
        Flag { name: "pareto", value: "", help: "also every route no other beats in both time and energy" },
        Flag { name: "max-labels", value: "N", help: "the Pareto search's cap on labels (default 2000000)" },
        Flag { name: "export", value: "DIR", help: "write each found route into DIR as a route CSV that `simulate` reads\n(fastest.csv, least-energy.csv, weighted.csv, pareto-N.csv)" },
        Flag { name: "pairs", value: "FILE", help: "route every line of a CSV from_lon,from_lat,to_lon,to_lat instead of --from/--to:\none JSON object a line (label, time_s, distance_m, energy_kj, search_energy_kj,\nedges, coordinates of each route; query_ms)" },
        MODEL,
        SET,
        JSON,
    ],
    operands: None,
    notes: concat!(route_note!(), weight_note!(), set_note!(), model_note!()),
};

pub(crate) const DIAGNOSE: Command = Command {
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

pub(crate) const PAIR: Command = Command {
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

pub(crate) const SYNTH: Command = Command {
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

pub(crate) const DIAGNOSE_CHECK: Command = Command {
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
pub(crate) const COMMANDS: [&Command; 8] = [&PRESETS, &SIMULATE, &RANK, &ROUTE, &DIAGNOSE, &PAIR, &SYNTH, &DIAGNOSE_CHECK];
