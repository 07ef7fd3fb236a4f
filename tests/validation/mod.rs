//! Validation against the thesis' own tables (tests/golden/*.csv, transcribed
//! as printed) and against an independent hand calculation of the glider.
//!
//! Shared by `tests/golden.rs` (which asserts) and `examples/validation.rs`
//! (which writes docs/validation.md). Every comparison carries its tolerance;
//! a comparison either meets it (asserted), or is listed by itself in
//! tests/golden/recorded.csv with the model value recorded when it was
//! reviewed and the id of its reason in `EXPLAINED`, and the model must
//! keep giving that value (a regression record, not a golden value).

#![allow(dead_code)]

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use ecoroute::io::route_csv;
use ecoroute::model::Form;
use ecoroute::presets;
use ecoroute::sim::{simulate, SimOptions, SimResult};
use ecoroute::vehicle::{merge, Vehicle, VehicleSpec};
use ecoroute::Route;

pub fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The tables the report covers, in report order, with a one-line subject.
pub const TABLES: &[(&str, &str)] = &[
    ("A-1", "BEV Camaro, UDDS energy balance"),
    ("A-2", "Conventional Camaro, UDDS energy balance"),
    ("A-3", "PHEV Camaro, UDDS energy balance to the torque node"),
    ("A-4", "PHEV Camaro, UDDS energy balance, conventional side"),
    ("A-5", "PHEV Camaro, UDDS energy balance, electric side"),
    ("4-1", "2013 Leaf, UDDS component energies"),
    ("4-2", "2013 Leaf, HWFET component energies"),
    ("4-6", "Time in each gear (Fusion, Sonata)"),
    ("D-5", "Time in each gear (Fusion, Sonata, Chrysler 300)"),
    ("4-7", "Share of fuel by drive case"),
    ("4-8", "Conventional vehicles: fuel, efficiency, engine speed, shifts"),
    ("4-10", "2010 Insight (as parallel PHEV)"),
    ("4-11", "2012 Volt (as parallel PHEV)"),
    ("4-12", "EPA parallel PHEV check"),
    ("5-1", "Mass sensitivity (US06 City/Highway x2)"),
    ("5-2", "Engine displacement sensitivity"),
    ("5-3", "Battery capacity sensitivity"),
    ("5-4", "PHEV mode time delay sensitivity"),
    ("5-5", "PHEV engine extra torque sensitivity"),
    ("5-6", "PHEV engine minimum torque sensitivity"),
    ("5-7", "Cruise velocity sensitivity (routes A-C)"),
    ("5-8", "Distance between stops (routes E, H, K)"),
    ("5-9", "Acceleration sensitivity (routes V-X)"),
    ("5-10", "Deceleration sensitivity (routes AH-AJ)"),
    ("5-11", "Grade sensitivity (routes H, N, Q)"),
    ("5-12", "Driver aggressiveness (routes Y-AA)"),
    ("5-13", "Example route selection, first iteration"),
    ("5-14", "Example route selection, second iteration"),
    ("G-2", "Example route selection results"),
];

/// Reasons why a value may differ from the thesis: (id, table prefix, case
/// substring, "quantity column" substring, explanation). A pattern only
/// *proposes* its reason: no value is exempt because it matches. A value
/// outside its tolerance passes only if it is listed, by itself, in
/// `tests/golden/recorded.csv` with the model value recorded when it was
/// reviewed and the id of its reason (whose pattern must match that value);
/// the golden test checks the model against the recorded value to
/// `RECORD_REL`/`RECORD_ABS`. The first pattern that matches proposes.
pub const EXPLAINED: &[(&str, &str, &str, &str, &str)] = &[
    // Appendix A. Specific entries first: the first match wins.
    ("a2-idle-decel-fuel-engine", "A-2", "", "engine", "Idle/decel fuel: the thesis' 15.35 kW idle and 19.44 kW decel fuel (4.8.3) do not follow from Eq 3-75 with Table 3-9 (model-notes item 4); this model uses Table 3-9's units (rad/s), which gives less idle and decel fuel."),
    ("a2-idle-decel-fuel", "A-2", "", "fuel", "Idle/decel fuel: the thesis' 15.35 kW idle and 19.44 kW decel fuel (4.8.3) do not follow from Eq 3-75 with Table 3-9 (model-notes item 4); this model uses Table 3-9's units (rad/s), which gives less idle and decel fuel."),
    ("a2-driveline", "A-2", "", "driveline", "Driveline loss: Eq 3-26 gives 7 % x 506 N·m = 35.4 N·m for a conventional vehicle; Table A-2's 1006 kJ corresponds to about 12 N·m, so the thesis' conventional Camaro used another value. The model follows Eq 3-26 (and every row downstream of the driveline inherits the difference)."),
    ("a2-downstream", "A-2", "", "transmission", "Downstream of the driveline: inherits the Eq 3-26 driveline-loss difference and the road-load difference of item 3."),
    ("a3-phev", "A-3", "", "", "PHEV: the energy split depends on the control strategy's mode sequence, which the thesis gives only as a description of Fig 3-24, and on the initial SOC, which Appendix A does not state (the run is charge balanced); A-3's road load (3167 kJ) also differs from A-1/A-2's (3567 kJ) for the same vehicle and cycle."),
    ("a4-phev", "A-4", "", "", "PHEV: the engine-side split depends on the mode sequence (Fig 3-24 exists only as a description) and on the unstated initial SOC."),
    ("a5-phev", "A-5", "", "", "PHEV: the electric-side split depends on the mode sequence and the unstated initial SOC; A-5's charging-loss and grid rows do not add up across their own columns."),
    ("appendix-a-glider", "A-", "", "", "Appendix A is not reproduced by its own stated inputs (model-notes item 3): with Table 3-1's 2120 kg the UDDS road load is 4048 kJ (hand calculation, asserted within 0.5 % above) where A-1/A-2 print 3567 kJ, and A-1, A-2 and A-3 print three different inertia energies (4517, 3920, 4212 kJ) for one vehicle on one cycle; the tables also contain sums that do not close (tests/golden/README.md). Downstream rows inherit these differences. A-1/A-2 are run with the 200 W accessory load they print (model-notes item 5)."),
    // Leaf.
    ("leaf-inertia", "4-", "leaf", "inertia", "Inertia: the thesis' value equals this model's divided by k_inertia = 1.04 (UDDS 0.962/1.04 = 0.925 exactly), i.e. the spreadsheet's inertia row used the plain mass, contrary to Eq 3-10/3-11, which this model follows."),
    ("leaf-brake-phase", "4-", "leaf", "brake", "Brake-phase energies: the D3 road-load coefficients the thesis used for the Leaf are not given; the preset uses the EPA Test Car List's Leaf S row, which moves energy between the propel and brake phases."),
    ("leaf-driveline-unmeasured", "4-", "leaf", "driveline_loss measured", "ANL's 0.000 means the driveline loss was not measured (4.7: 'the data published by ANL ... does not include driveline losses'); the model, like the thesis', has one."),
    ("leaf-regen-counting", "4-", "leaf", "regen", "Regen captured is counted here as the power the driveline receives from the wheels; the thesis does not say where it counts it."),
    // Conventional vehicles.
    ("gear-time-4-6", "4-6", "", "", "Time in gear depends on gear ratios the thesis does not list for the Fusion and Sonata (the presets' ratios are documented estimates, presets/README.md), on the reconstructed WOT curve (throttle %) and on the engine speed limits."),
    ("gear-time-d-5", "D-5", "", "", "Time in gear depends on gear ratios the thesis does not list (preset estimates), the reconstructed WOT curve and the engine limits."),
    ("shift-counts", "4-8", "", "shifts", "Shift counts: this model shifts as Eq 3-59..3-63 say, evaluated once per 1 s node with the throttle of the gear considered (not of the two previous nodes: that hunted, see crates/model/src/components/transmission.rs), and kicks down beyond WOT; the thesis' spreadsheet counted differently (its own counts are 2-8x ANL's) and the gear ratios are estimates."),
    ("engine-speed", "4-8", "", "avg_engine_speed", "Engine speed depends on the estimated gear ratios and final drives of the presets (the thesis does not list them) and on the idle-speed floor below the torque converter's range."),
    ("net-vehicle-eff", "4-8", "", "net_vehicle_eff", "Net vehicle efficiency (Eq 4-2) divides the propel tractive energy by the fuel energy, so it inherits the road-load mass (the presets use ETW as test mass) and the estimated gear ratios."),
    ("fusion-anl", "4-8", "fusion", "measured", "Fusion against ANL: the thesis' own model misses ANL by 7-12 %; this model's Fusion uses estimated 6F35 ratios and the 3.0 L V6 row (the D3 vehicle is not identified), and misses in the same direction by a little more."),
    // PHEV validation vehicles.
    ("insight-parallel", "4-10", "", "", "The Insight is modelled, as in the thesis, as a pure parallel PHEV with the Fusion's 6-speed; its motor position, wheel radius and the control details of Fig 3-24 are not stated, and the 0.58 kWh battery makes the result very sensitive to the mode sequence. The initial SOC is fitted as the thesis did (4.9.2; the SOC table above the values): where the model's battery energy can match the target at no SOC in 0–100 % (a jump in the mode sequence, or the target beyond the model's range), that table says so, and the values are compared at the closest SOC."),
    ("volt-parallel", "4-11", "", "", "The Volt is modelled as a pure parallel PHEV with the Fusion's 6-speed (as in the thesis); the motor position, final drive and engine torque are not stated (preset estimates), so when the engine must start in CD mode differs. The initial SOC is fitted as the thesis did (4.9.2; the SOC table above the values): where the model's battery energy can match the target at no SOC in 0–100 % (a jump in the mode sequence, or the target beyond the model's range), that table says so, and the values are compared at the closest SOC."),
    ("epa-phev", "4-12", "", "", "EPA check of the Insight/Volt: the same unstated parameters as Tables 4-10/4-11. The initial SOC is fitted as the thesis did (4.9.2; the SOC table above the values): where the model's battery energy can match the target at no SOC in 0–100 % (a jump in the mode sequence, or the target beyond the model's range), that table says so, and the values are compared at the closest SOC."),
    // Chapter 5 and Appendix G.
    ("phev-town2-no-balance", "", "camaro-phev@town2", "", "PHEV Town 2 (measured, thesis form, routes/thesis/alt/town2-g1.csv): charge balancing does not converge. SOC_final − SOC_i jumps from +3.0 to −3.9 points between SOC_i 25.28 % and 25.30 % (the engine-loading mode's last episode ends: 10 s → 5 s), and there is no other sign change on 0–100 %, so the run used is the nearest side of the jump, SOC_i 25.28 %, which ends 3.0 points higher (1369 kJ charged). That run burns 32903 kJ of fuel, 28796 kJ after the k_SOC = 3 correction: the +39.6 %. The correction is not the whole story. At the thesis' printed SOC_i 30.3 % the model ends 6.1 points lower, with 19562 kJ of fuel and 27878 kJ corrected (+35 %). The best-balanced run in a scan of SOC_i 20–34 % (31 %: ΔSOC −0.8 points, against the thesis' −0.2) gives 25774 kJ corrected (+25 %, about +16 % with rolling resistance at ETW). The model's engine runs 179 s against G-1's 115 s. So the model's mode sequence on this route differs from the thesis' (the Fig 3-24 strategy is reconstructed from its description), and the rest of the gap is the systematic road-load difference. The comparison itself is right: the thesis' run is charge balanced (ΔSOC −0.2), and so is the model's, as far as it can be."),
    ("decel-study", "5-10", "", "", "Deceleration study: only the deceleration portion is reported, and its reconstruction (launch, no cruise, 14 s decelerations; routes/README.md) is an assumption; the thesis' conventional fuel is the same 149 kJ for all three rates, which no decel-power model of 3.3.7.4 gives for decelerations of different speeds."),
    ("distance-route-e", "5-8", "", "time_s", "Distance study: the thesis' own distance, time and average speed disagree for route E (routes/README.md); the rebuilt route is 1 s shorter."),
    ("phev-sensitivity", "5-", "camaro-phev", "", "PHEV: sensitivity runs depend on the control-strategy details (Fig 3-24 exists only as a description) and on charge balancing."),
    ("systematic-road-load", "5-", "", "", "Systematic: the Camaro's road load follows Eq 3-17 with the actual mass (2120 kg) while the thesis' results match rolling resistance at ETW (1701 kg) far better (model-notes item 3); the column 'at ETW' shows the same model with that one change, and tests/golden.rs asserts that it brings these values within tolerance. Reported, not tuned away."),
    ("g2-phev", "G-2", "camaro-phev", "", "PHEV: depends on the control-strategy details and charge balancing; the thesis' 'Total Grid Energy' of a charge-balanced hybrid (1294 kJ) is not defined."),
    ("g2-systematic", "G-2", "", "", "Systematic road-load difference, as for Tables 5-13/5-14 (see 'at ETW')."),
];

/// Tolerance of one comparison.
#[derive(Debug, Clone, Copy)]
pub enum Tol {
    /// Relative, with an absolute floor in the value's unit.
    Rel { pct: f64, floor: f64 },
    /// Absolute, in the value's unit (e.g. percentage points).
    Abs(f64),
}

impl Tol {
    pub fn allows(&self, thesis: f64, model: f64) -> bool {
        let d = (model - thesis).abs();
        match *self {
            Tol::Rel { pct, floor } => d <= (pct / 100.0 * thesis.abs()).max(floor),
            Tol::Abs(a) => d <= a,
        }
    }
    pub fn describe(&self) -> String {
        match *self {
            Tol::Rel { pct, floor } => format!("±{pct} % (≥ {floor})"),
            Tol::Abs(a) => format!("±{a}"),
        }
    }
}

#[derive(Debug, Clone)]
pub struct Comparison {
    pub table: String,
    pub case: String,
    pub quantity: String,
    pub column: String,
    pub unit: String,
    pub thesis_line: String,
    pub reference: f64,
    pub model: f64,
    /// The same with rolling resistance at ETW (what-if for the report).
    pub model_etw: Option<f64>,
    pub tol: Tol,
    pub passes: bool,
    /// The reason a pattern of EXPLAINED proposes (id, text); informative only.
    pub explanation: Option<(&'static str, &'static str)>,
    /// The reviewed record of this value, if any.
    pub recorded: Option<Recorded>,
}

#[derive(Debug, Clone)]
pub struct Skipped {
    pub table: String,
    pub case: String,
    pub quantity: String,
    pub reason: String,
}

pub struct GoldenRow {
    pub case: String,
    pub quantity: String,
    pub column: String,
    pub value: f64,
    pub unit: String,
    pub line: String,
}

fn split_csv(line: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut cur = String::new();
    let mut quoted = false;
    let mut chars = line.chars().peekable();
    while let Some(c) = chars.next() {
        match c {
            '"' if quoted && chars.peek() == Some(&'"') => {
                cur.push('"');
                chars.next();
            }
            '"' => quoted = !quoted,
            ',' if !quoted => out.push(std::mem::take(&mut cur)),
            _ => cur.push(c),
        }
    }
    out.push(cur);
    out
}

pub fn golden(table: &str) -> Vec<GoldenRow> {
    let path = root().join(format!("tests/golden/table_{table}.csv"));
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    text.lines()
        .filter(|l| !l.starts_with('#') && !l.trim().is_empty())
        .skip(1)
        .filter_map(|l| {
            let f = split_csv(l);
            let value = f.get(3)?.trim().parse::<f64>().ok()?;
            Some(GoldenRow { case: f[0].clone(), quantity: f[1].clone(), column: f[2].clone(), value, unit: f[4].clone(), line: f[5].clone() })
        })
        .collect()
}

/// A parsed `vehicle[params]@route` case.
#[derive(Debug, Clone)]
pub struct Case {
    pub vehicle: String,
    pub params: Vec<(String, String)>,
    pub route: String,
}

pub fn parse_case(s: &str) -> Case {
    let (v, route) = s.split_once('@').unwrap_or((s, ""));
    let (vehicle, params) = match v.split_once('[') {
        Some((veh, rest)) => {
            let inner = rest.trim_end_matches(']');
            let params = inner.split(';').filter(|p| !p.is_empty()).map(|p| {
                let (k, v) = p.split_once('=').unwrap_or((p, ""));
                (k.to_string(), v.to_string())
            }).collect();
            (veh.to_string(), params)
        }
        None => (v.to_string(), Vec::new()),
    };
    Case { vehicle, params, route: route.to_string() }
}

impl Case {
    pub fn param(&self, k: &str) -> Option<&str> {
        self.params.iter().find(|(a, _)| a == k).map(|(_, v)| v.as_str())
    }
}

pub fn load_route(name: &str) -> Route {
    let file = |p: &str| -> Route {
        let path = root().join(p);
        let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        route_csv::parse(p, &text).unwrap_or_else(|e| panic!("{e}"))
    };
    match name {
        "udds" | "hwfet" | "us06" | "us06-hwy" => file(&format!("routes/cycles/{name}.csv")),
        // The thesis' US06 City is both city parts (1.77 mi per run, see routes/README.md).
        "us06-city" => {
            let a = file("routes/cycles/us06-city.csv");
            let b = file("routes/cycles/us06-city-2.csv");
            Route::concat("US06 City (parts 1 and 2)", &[&a, &b]).unwrap()
        }
        "town1" | "bypass1" | "bypass2" => file(&format!("routes/thesis/{name}.csv")),
        // The text's Town 2 takes 701 s; Table G-1 says 669 s. The variant that
        // reproduces every Table G-1 column is used (routes/README.md).
        "town2" => file("routes/thesis/alt/town2-g1.csv"),
        letters => file(&format!("routes/thesis/sensitivity/{letters}.csv")),
    }
}

/// The window of a sensitivity route the thesis reports, if any (metres).
pub fn route_window(name: &str) -> Option<(f64, f64)> {
    let path = root().join(format!("routes/thesis/sensitivity/{name}.csv"));
    let text = std::fs::read_to_string(path).ok()?;
    let line = text.lines().find(|l| l.starts_with("# thesis_window_m:"))?;
    let v = line.trim_start_matches("# thesis_window_m:").split("--").next()?.trim();
    let (a, b) = v.split_once(',')?;
    Some((a.trim().parse().ok()?, b.trim().parse().ok()?))
}

/// The vehicle spec of a case (preset + the case's parameters + table-wide conditions).
pub fn case_spec(table: &str, c: &Case) -> VehicleSpec {
    let id = match c.param("coeffs") {
        Some(set) => format!("{}:{set}", c.vehicle),
        None => c.vehicle.clone(),
    };
    // The thesis' tables are compared with the thesis form of the model.
    let spec = presets::preset(&id).unwrap_or_else(|e| panic!("{e}")).in_form(Form::Thesis);
    let mut v = serde_json::to_value(&spec).unwrap();
    let mut set = |path: &[&str], val: serde_json::Value| {
        let mut patch = val;
        for k in path.iter().rev() {
            let mut m = serde_json::Map::new();
            m.insert(k.to_string(), patch);
            patch = serde_json::Value::Object(m);
        }
        merge(&mut v, &patch);
    };
    // Tables print a 200 W accessory load (model-notes item 5).
    if table == "A-1" || table == "A-2" {
        set(&["accessory_w"], 200.0.into());
    }
    for (k, val) in &c.params {
        let x: f64 = match val.parse() {
            Ok(x) => x,
            Err(_) => continue,
        };
        match k.as_str() {
            "acc" => set(&["accessory_w"], x.into()),
            "mass" => set(&["glider", "mass_kg"], x.into()),
            // Displacement study: max torque scales with displacement (1200 kPa BMEP).
            "vdisp" => {
                set(&["engine", "displacement_l"], x.into());
                set(&["engine", "max_torque_nm"], serde_json::Value::Null);
            }
            "ecap" => set(&["battery", "capacity_kwh"], x.into()),
            "t_delay" => set(&["control", "t_delay_s"], x.into()),
            "teng_extra" => set(&["control", "t_eng_extra_nm"], x.into()),
            "teng_min" => set(&["control", "t_eng_min_nm"], x.into()),
            _ => {}
        }
    }
    serde_json::from_value(v).unwrap()
}

pub struct Runner {
    cache: HashMap<String, SimResult>,
    /// What-if for the report: rolling resistance at ETW instead of the
    /// actual mass (the thesis' tables look like that; model-notes item 3).
    pub rolling_at_etw: bool,
    /// The initial SOC found for each case of Tables 4-10..4-12, in run order.
    pub soc_fits: Vec<SocFit>,
}

impl Default for Runner {
    fn default() -> Self {
        Runner { cache: HashMap::new(), rolling_at_etw: false, soc_fits: Vec::new() }
    }
}

/// Tables 4-10..4-12 the thesis' way: the initial SOC tuned until the
/// battery's net energy matches a target (4.9.2.1: "the initial SOC is
/// adjusted such that the battery net energy consumption is equivalent to
/// that of the experimental data and no SOC correction factor is applied").
#[derive(Debug, Clone)]
pub struct SocFit {
    pub table: String,
    pub case: String,
    /// What is matched, in words, and the target in its unit.
    pub what: &'static str,
    pub unit: &'static str,
    pub target: f64,
    /// The SOC the thesis printed for its model run.
    pub printed_soc: f64,
    /// The SOC found (the closest end or side of a jump when nothing matches).
    pub soc: f64,
    /// The matched quantity at `soc`, and whether it is within `SOC_FIT_MATCH`.
    pub value: f64,
    pub matched: bool,
    /// Why nothing matched, when so.
    pub note: String,
    /// At the printed SOC, for comparison: the matched quantity and the fuel economy.
    pub value_at_printed: f64,
    pub mpg_at_printed: Option<f64>,
    pub mpg: Option<f64>,
}

/// Bisection on the initial SOC stops when the bracket is this narrow (points).
pub const SOC_FIT_TOL_PCT: f64 = 0.01;
/// The matched quantity counts as matched within max(this share of the target, `SOC_FIT_MATCH_ABS`).
pub const SOC_FIT_MATCH: f64 = 0.01;
/// DC Wh (4-10/4-11) or kJ (4-12).
pub const SOC_FIT_MATCH_ABS: f64 = 0.5;

/// The target of a case of Tables 4-10..4-12 (what, unit, value), if any.
/// 4-10/4-11 compare the battery net energy in DC Wh (battery terminal,
/// per run): its ANL value is the target. 4-12 has no measured battery
/// energy; its model column is ΔE_batint (kJ, internal) and the text says
/// the runs were charge balanced ("Charge balancing the US06 proved
/// difficult", 4.9.2.3), so the target is ΔE_batint = 0.
fn soc_target(table: &str, case: &str) -> Option<(&'static str, &'static str, f64)> {
    match table {
        "4-10" | "4-11" => golden(table)
            .into_iter()
            .find(|g| g.case == case && g.quantity == "battery_net_energy_wh" && g.column == "measured_anl")
            .map(|g| ("battery net energy (terminal) = ANL's", "DC Wh", g.value)),
        "4-12" => Some(("ΔE_batint = 0 (charge balanced)", "kJ", 0.0)),
        _ => None,
    }
}

fn match_tol(target: f64) -> f64 {
    (SOC_FIT_MATCH * target.abs()).max(SOC_FIT_MATCH_ABS)
}

/// The initial SOC at which `f` (model − target) is zero: `f` on a 1-point
/// grid over 0–100 %, then bisection to `SOC_FIT_TOL_PCT` in every bracket
/// with a sign change. `f` need not be monotonic and can jump where the
/// mode sequence changes, so: of the brackets holding a real root, the one
/// nearest the printed SOC; else the jump whose nearer side is closest to
/// the target; else (no sign change) the grid SOC closest to the target,
/// the one nearest the printed SOC among equally close ones (f can be flat,
/// e.g. when the battery never reaches its lower SOC limit). Returns the
/// SOC and, when no SOC matches, why; when several match, which.
pub fn fit_soc(f: impl Fn(f64) -> f64, printed: f64, target: f64, unit: &str) -> (f64, String) {
    let tol = match_tol(target);
    let grid: Vec<(f64, f64)> = (0..=100).map(|k| k as f64).map(|s| (s, f(s))).collect();
    let mut roots = Vec::new(); // (soc, |residual|, lo, hi, f(lo), f(hi))
    for w in grid.windows(2) {
        let ((mut lo, mut flo), (mut hi, mut fhi)) = (w[0], w[1]);
        if flo.signum() == fhi.signum() {
            continue;
        }
        while hi - lo > SOC_FIT_TOL_PCT {
            let m = 0.5 * (lo + hi);
            let fm = f(m);
            if fm.signum() == flo.signum() {
                lo = m;
                flo = fm;
            } else {
                hi = m;
                fhi = fm;
            }
        }
        let (s, r) = if flo.abs() <= fhi.abs() { (lo, flo.abs()) } else { (hi, fhi.abs()) };
        roots.push((s, r, lo, hi, flo, fhi));
    }
    let near = |a: &f64, b: &f64| (a - printed).abs().total_cmp(&(b - printed).abs());
    let real: Vec<_> = roots.iter().filter(|r| r.1 <= tol).collect();
    if let Some(best) = real.iter().min_by(|a, b| near(&a.0, &b.0)) {
        let note = if real.len() > 1 {
            format!("{} SOCs match ({}); the one nearest the printed SOC is used", real.len(), real.iter().map(|r| format!("{:.2} %", r.0)).collect::<Vec<_>>().join(", "))
        } else {
            String::new()
        };
        return (best.0, note);
    }
    if let Some(j) = roots.iter().min_by(|a, b| a.1.total_cmp(&b.1).then(near(&a.0, &b.0))) {
        return (j.0, format!("no SOC matches: the model's value jumps from {:+.2} to {:+.2} {unit} between SOC_i {:.3} % and {:.3} % (a change of mode sequence; target {target:+.2}){}", j.4 + target, j.5 + target, j.2, j.3, if roots.len() > 1 { format!(", the closest of {} such jumps", roots.len()) } else { String::new() }));
    }
    let min = grid.iter().map(|g| g.1.abs()).fold(f64::INFINITY, f64::min);
    let (s, r) = grid.iter().filter(|g| g.1.abs() <= min + tol).min_by(|a, b| near(&a.0, &b.0)).copied().unwrap();
    let (lo, hi) = (grid.iter().map(|g| g.1).fold(f64::INFINITY, f64::min) + target, grid.iter().map(|g| g.1).fold(f64::NEG_INFINITY, f64::max) + target);
    (s, format!("no initial SOC in 0–100 % matches: the model gives {lo:+.2} to {hi:+.2} {unit} over 0–100 % (target {target:+.2}); closest at SOC_i {s:.0} % ({:+.2} {unit} off)", r))
}

fn soc_fit_quantity(table: &str, r: &SimResult, runs: f64) -> f64 {
    if table == "4-12" {
        r.summary.battery_internal_net_kj / runs
    } else {
        row_value(r, "battery_terminal", "net").unwrap_or(f64::NAN) / 3.6 / runs
    }
}

impl Runner {
    pub fn rolling_at_etw() -> Self {
        Runner { rolling_at_etw: true, ..Runner::default() }
    }
    pub fn spec(&self, table: &str, c: &Case) -> VehicleSpec {
        let mut spec = case_spec(table, c);
        if self.rolling_at_etw {
            spec.glider.rolling_resistance_mass_kg = Some(spec.glider.etw_lb * 0.453_592_37);
        }
        spec
    }
}

impl Runner {
    pub fn run(&mut self, table: &str, case: &str) -> &SimResult {
        let fit_target = soc_target(table, case);
        let key = match (table, fit_target.is_some()) {
            ("A-1" | "A-2", _) => format!("A12|{case}"),
            (t, true) => format!("{t}|{case}"),
            _ => format!("|{case}"),
        };
        if !self.cache.contains_key(&key) {
            let c = parse_case(case);
            let spec = self.spec(table, &c);
            let v = Vehicle::from_spec(&spec).unwrap_or_else(|e| panic!("{case}: {e}"));
            let mut route = load_route(&c.route);
            if let Some(n) = c.param("repeat").and_then(|r| r.parse::<usize>().ok()) {
                route = route.repeat(n).unwrap();
            }
            let soc = c.param("soc_i").and_then(|s| s.parse::<f64>().ok());
            let phev = v.kind == ecoroute::vehicle::PowertrainKind::Phev;
            let r = match (fit_target, soc) {
                (Some((what, unit, target)), Some(printed)) => {
                    let runs = if c.param("avg").is_some() { c.param("repeat").and_then(|r| r.parse::<f64>().ok()).unwrap_or(1.0) } else { 1.0 };
                    let sim = |s: f64, trace: bool| simulate(&v, &route, &SimOptions { soc_initial_pct: Some(s), charge_balance: false, record_trace: trace }).unwrap_or_else(|e| panic!("{case}: {e}"));
                    let f = |s: f64| soc_fit_quantity(table, &sim(s, false), runs) - target;
                    let (soc_found, note) = fit_soc(f, printed, target, unit);
                    let r = sim(soc_found, true);
                    let value = soc_fit_quantity(table, &r, runs);
                    let matched = (value - target).abs() <= match_tol(target);
                    let at_printed = sim(printed, false);
                    self.soc_fits.push(SocFit {
                        table: table.to_string(),
                        case: case.to_string(),
                        what,
                        unit,
                        target,
                        printed_soc: printed,
                        soc: soc_found,
                        value,
                        matched,
                        note: if matched { String::new() } else { note },
                        value_at_printed: soc_fit_quantity(table, &at_printed, runs),
                        mpg_at_printed: at_printed.summary.mpg,
                        mpg: r.summary.mpg,
                    });
                    r
                }
                _ => {
                    let opts = SimOptions { soc_initial_pct: soc, charge_balance: phev && soc.is_none(), record_trace: true };
                    simulate(&v, &route, &opts).unwrap_or_else(|e| panic!("{case}: {e}"))
                }
            };
            self.cache.insert(key.clone(), r);
        }
        &self.cache[&key]
    }
}

/// Energy-type values of a run restricted to a distance window (for the
/// velocity and deceleration studies, which report only part of a route).
struct Window {
    distance_m: f64,
    grid_j: f64,
    fuel_j: f64,
    e_int_j: f64,
}

fn window(r: &SimResult, v: &Vehicle, from_m: f64, to_m: f64) -> Window {
    let eta = v.battery.as_ref().map_or(1.0, |b| b.charger_efficiency);
    let mut w = Window { distance_m: 0.0, grid_j: 0.0, fuel_j: 0.0, e_int_j: 0.0 };
    let mut prev_x = 0.0;
    for s in &r.trace {
        let x0 = prev_x;
        prev_x = s.distance_m;
        if s.distance_m <= from_m + 1e-6 || x0 >= to_m - 1e-6 {
            continue;
        }
        w.distance_m += s.distance_m - x0;
        w.e_int_j += s.battery_internal_w * s.dt_s;
        w.grid_j += s.battery_internal_w * s.dt_s / eta;
        w.fuel_j += s.fuel_w * s.dt_s;
    }
    w
}

const MI: f64 = 1609.344;
const KWH_PER_GAL: f64 = 33.7; // the thesis' mpgge (Town 1: 27286 kJ over 6 mi = 26.7 mpgge)

fn row_value(r: &SimResult, name: &str, col: &str) -> Option<f64> {
    let b = r.balance.iter().find(|b| b.row == name)?;
    Some(match col {
        "propel" => b.propel_kj,
        "brake" => b.brake_kj,
        "idle" => b.idle_kj,
        "net" => b.net_kj,
        _ => return None,
    })
}

/// The model's value for a golden quantity; `Err(reason)` when it has none.
pub fn model_value(table: &str, g: &GoldenRow, r: &SimResult, v: &Vehicle, c: &Case) -> Result<f64, String> {
    let s = &r.summary;
    let mut miles = s.distance_m / MI;
    let (mut grid_j, mut fuel_j, mut corr_j) = (s.grid_kj * 1e3, s.fuel_kj * 1e3, s.soc_corrected_fuel_kj * 1e3);
    if let Some((a, b)) = route_window(&c.route).filter(|_| table.starts_with("5-")) {
        let w = window(r, v, a, b);
        miles = w.distance_m / MI;
        grid_j = w.grid_j;
        fuel_j = w.fuel_j;
        corr_j = w.fuel_j + v.k_soc * w.e_int_j;
    }
    let kwh = |j: f64| j / 3.6e6;
    let q = g.quantity.as_str();
    // `avg`: the thesis prints the average of the repeated runs.
    let runs = if c.param("avg").is_some() { c.param("repeat").and_then(|r| r.parse::<f64>().ok()).unwrap_or(1.0) } else { 1.0 };
    if table.starts_with("A-") {
        let name = match q {
            "fuel" => "fuel",
            "motor_mech" | "road_load" | "inertia" | "tractive" | "friction_brake_loss" | "driveline_out" | "driveline_loss"
            | "transmission_out" | "transmission_loss" | "transmission_in" | "motor_loss" | "motor_electric" | "accessory_load"
            | "battery_terminal" | "battery_loss" | "battery_internal" | "charging_loss" | "grid_electric" | "engine_idle_loss"
            | "engine_decel_loss" | "engine_out" | "engine_loss" | "engine_start_loss" => q,
            _ => return Err(format!("`{q}` is a subtotal line of the printed table")),
        };
        return row_value(r, name, &g.column).ok_or_else(|| format!("no `{name}` row for this powertrain"));
    }
    let kwh_row = |name: &str, col: &str| row_value(r, name, col).map(|x| x / 3600.0).ok_or_else(|| format!("no {name}"));
    Ok(match q {
        "inertia_propel" => kwh_row("inertia", "propel")?,
        "inertia_brake" => -kwh_row("inertia", "brake")?,
        "road_load_propel" => kwh_row("road_load", "propel")?,
        "road_load_brake" => kwh_row("road_load", "brake")?,
        "tractive_propel" => kwh_row("tractive", "propel")?,
        "tractive_brake" => -kwh_row("tractive", "brake")?,
        "motor_loss_propel" => kwh_row("motor_loss", "propel")?,
        "motor_loss_brake" => kwh_row("motor_loss", "brake")?,
        "accessory_load" => kwh_row("accessory_load", "net")?,
        "regen_braking" => -kwh_row("driveline_out", "brake")?,
        "driveline_loss" => kwh_row("driveline_loss", "net")?,
        "battery_net" => kwh_row("battery_terminal", "net")?,
        "battery_net_energy_wh" => row_value(r, "battery_terminal", "net").ok_or("no battery")? / 3.6 / runs,
        "battery_net_energy_wh_per_mi" => row_value(r, "battery_terminal", "net").ok_or("no battery")? / 3.6 / miles,
        "fuel_consumption_gal" => s.fuel_gal / runs,
        "fuel_economy_mpg" => s.mpg.ok_or("no fuel used")?,
        "fc_l_per_100km" => s.l_per_100km.ok_or("no fuel used")?,
        "net_vehicle_eff_pct" => s.vehicle_efficiency_pct,
        "avg_engine_speed_moving_rpm" => s.mean_engine_speed_moving_rpm.ok_or("engine never on")?,
        "shifts_per_cycle" => s.gear_shifts as f64,
        "delta_e_batint_kj" => s.battery_internal_net_kj / runs,
        "accel_fuel_pct" => s.fuel_share_pct.ok_or("no fuel")?.acceleration,
        "cruise_fuel_pct" => s.fuel_share_pct.ok_or("no fuel")?.cruise,
        "decel_fuel_pct" => s.fuel_share_pct.ok_or("no fuel")?.deceleration,
        "idle_fuel_pct" => s.fuel_share_pct.ok_or("no fuel")?.idle,
        q if q.starts_with("gear_") && q.ends_with("_pct") => {
            let n: usize = q[5..q.len() - 4].parse().map_err(|_| "bad gear")?;
            match s.time_in_gear.get(n - 1) {
                Some(t) => t.pct,
                None => 0.0,
            }
        }
        "soc_init_pct" if soc_target(table, &g.case).is_some() => s.soc_initial_pct,
        "time_s" => s.time_s,
        "distance_mi" => miles,
        "total_grid_kj" => grid_j / 1e3,
        "total_fuel_kj" => fuel_j / 1e3,
        "soc_corr_fuel_kj" => corr_j / 1e3,
        "grid_electric_ac_wh_per_mi" | "grid_energy_ac_wh_per_mi" => grid_j / 3600.0 / miles,
        "grid_electric_economy_mpgge" | "electric_economy_mpgge" => miles / (kwh(grid_j) / KWH_PER_GAL),
        "soc_corr_fuel_wh_per_mi" => corr_j / 3600.0 / miles,
        "soc_corr_fuel_economy_mpgge" | "soc_corr_fuel_econ_mpgge" => miles / (kwh(corr_j) / KWH_PER_GAL),
        "ghg_g" => s.ghg_g,
        "peu_pe_wh" => s.peu_kwh * 1000.0,
        _ => return Err(format!("quantity `{q}` has no model counterpart")),
    })
}

/// Tolerance for a quantity (explicit, by kind of quantity).
pub fn tolerance(q: &str, unit: &str) -> Tol {
    if q.starts_with("gear_") || q.ends_with("_fuel_pct") {
        return Tol::Abs(5.0); // percentage points
    }
    match q {
        "time_s" | "distance_mi" => Tol::Rel { pct: 1.0, floor: 0.0 },
        "shifts_per_cycle" => Tol::Rel { pct: 30.0, floor: 5.0 },
        // The initial SOC found (Tables 4-10..4-12) against the thesis' own.
        "soc_init_pct" => Tol::Abs(5.0),
        "net_vehicle_eff_pct" => Tol::Abs(2.0),
        _ => {
            let floor = match unit {
                "kJ" => 20.0,
                "kWh" => 0.01,
                u if u.contains("Wh") => 2.0,
                "gal" => 0.005,
                _ => 0.0,
            };
            Tol::Rel { pct: 10.0, floor }
        }
    }
}

/// Whether the pattern of explanation `e` matches one value.
pub fn pattern_matches(e: &(&str, &str, &str, &str, &str), table: &str, case: &str, q: &str, column: &str) -> bool {
    let key = format!("{q} {column}");
    table.starts_with(e.1) && case.contains(e.2) && key.contains(e.3)
}

/// The explanation a value's pattern proposes (the first that matches): `(id, text)`.
pub fn explanation(table: &str, case: &str, q: &str, column: &str) -> Option<(&'static str, &'static str)> {
    EXPLAINED.iter().find(|e| pattern_matches(e, table, case, q, column)).map(|e| (e.0, e.4))
}

/// The explanation with this id.
pub fn explanation_by_id(id: &str) -> Option<&'static (&'static str, &'static str, &'static str, &'static str, &'static str)> {
    EXPLAINED.iter().find(|e| e.0 == id)
}

/// A value outside its tolerance, reviewed: the model value when it was
/// recorded and the id of the reason (tests/golden/recorded.csv).
#[derive(Debug, Clone)]
pub struct Recorded {
    pub table: String,
    pub case: String,
    pub quantity: String,
    pub column: String,
    pub model: f64,
    pub explanation_id: String,
}

/// How close the model must stay to a recorded value.
pub const RECORD_REL: f64 = 1e-6;
pub const RECORD_ABS: f64 = 1e-9;

pub fn record_holds(recorded: f64, model: f64) -> bool {
    (model - recorded).abs() <= (RECORD_REL * recorded.abs()).max(RECORD_ABS)
}

pub const RECORDED_FILE: &str = "tests/golden/recorded.csv";

pub fn recorded_key(table: &str, case: &str, q: &str, column: &str) -> String {
    format!("{table}|{case}|{q}|{column}")
}

/// The recorded values (empty if the file does not exist).
pub fn load_recorded() -> Vec<Recorded> {
    let text = std::fs::read_to_string(root().join(RECORDED_FILE)).unwrap_or_default();
    text.lines()
        .filter(|l| !l.starts_with('#') && !l.trim().is_empty())
        .skip(1)
        .map(|l| {
            let f = split_csv(l);
            assert_eq!(f.len(), 6, "{RECORDED_FILE}: bad line `{l}`");
            Recorded {
                table: f[0].clone(),
                case: f[1].clone(),
                quantity: f[2].clone(),
                column: f[3].clone(),
                model: f[4].parse().unwrap_or_else(|_| panic!("{RECORDED_FILE}: bad value in `{l}`")),
                explanation_id: f[5].clone(),
            }
        })
        .collect()
}

/// The recorded file's text for these comparisons: every value outside its
/// tolerance, with the model's current value and its reason (the id already
/// recorded for it if any, else the one its pattern proposes).
/// `Err` lists the misses no explanation proposes a reason for.
pub fn recorded_text(cmp: &[Comparison]) -> Result<String, String> {
    let mut s = String::new();
    s.push_str("# Values of the thesis' tables the model (thesis form) does not meet within tolerance, each reviewed and explained.\n");
    s.push_str("# Not golden values: the model's own output when recorded, which tests/golden.rs checks to 1e-6 relative (1e-9 absolute), so any drift fails.\n");
    s.push_str("# explanation_id names an entry of EXPLAINED in tests/validation/mod.rs (its pattern must match the value). Regenerate with\n");
    s.push_str("# `cargo run --release --example validation -- --record` after reviewing a change, then regenerate docs/validation.md.\n");
    s.push_str("table,case,quantity,column,recorded_model,explanation_id\n");
    let mut missing = Vec::new();
    for c in cmp.iter().filter(|c| !c.passes) {
        let id = c.recorded.as_ref().map(|r| r.explanation_id.clone()).or_else(|| c.explanation.map(|e| e.0.to_string()));
        match id {
            Some(id) => s.push_str(&format!("{},{},{},{},{:?},{id}\n", c.table, c.case, c.quantity, c.column, c.model)),
            None => missing.push(format!("Table {} {} {} [{}]: thesis {} vs model {}", c.table, c.case, c.quantity, c.column, c.reference, c.model)),
        }
    }
    if missing.is_empty() { Ok(s) } else { Err(missing.join("\n")) }
}

/// Status of one comparison.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Status {
    /// Within tolerance (asserted).
    Within,
    /// Outside tolerance, recorded, and the model still gives the recorded value.
    Recorded,
    /// Outside tolerance and recorded, but the model has drifted from the record.
    Drifted,
    /// Outside tolerance and not recorded.
    Unrecorded,
}

impl Comparison {
    pub fn status(&self) -> Status {
        match (&self.recorded, self.passes) {
            (_, true) => Status::Within,
            (Some(r), false) if record_holds(r.model, self.model) => Status::Recorded,
            (Some(_), false) => Status::Drifted,
            (None, false) => Status::Unrecorded,
        }
    }
}

/// Every comparison of the covered tables, plus what was skipped and why.
pub fn compare_tables(runner: &mut Runner, mut alt: Option<&mut Runner>) -> (Vec<Comparison>, Vec<Skipped>) {
    let recorded: HashMap<String, Recorded> = load_recorded().into_iter().map(|r| (recorded_key(&r.table, &r.case, &r.quantity, &r.column), r)).collect();
    let mut out = Vec::new();
    let mut skipped = Vec::new();
    for (table, _) in TABLES {
        let rows = golden(table);
        // Thesis-model values by (case, quantity), to judge measured columns.
        let base = |case: &str| { let c = parse_case(case); format!("{}@{}", c.vehicle, c.route) };
        let mut thesis_of: HashMap<(String, String), f64> = HashMap::new();
        for g in rows.iter().filter(|g| g.column == "thesis_model") {
            thesis_of.entry((g.case.clone(), g.quantity.clone())).or_insert(g.value);
            // The first thesis-model column of a vehicle and route (e.g. the
            // Leaf's standard coefficients) stands for cases without parameters.
            thesis_of.entry((base(&g.case), g.quantity.clone())).or_insert(g.value);
        }
        for g in &rows {
            if g.column == "input" || g.case == "input" {
                continue;
            }
            let c = parse_case(&g.case);
            let r = runner.run(table, &g.case).clone();
            let v = Vehicle::from_spec(&runner.spec(table, &c)).unwrap();
            let model = match model_value(table, g, &r, &v, &c) {
                Ok(m) => m,
                Err(reason) => {
                    skipped.push(Skipped { table: table.to_string(), case: g.case.clone(), quantity: g.quantity.clone(), reason });
                    continue;
                }
            };
            let model_etw = alt.as_deref_mut().and_then(|a| {
                let ra = a.run(table, &g.case).clone();
                let va = Vehicle::from_spec(&a.spec(table, &c)).unwrap();
                model_value(table, g, &ra, &va, &c).ok()
            });
            let mut tol = tolerance(&g.quantity, &g.unit);
            if g.column.starts_with("measured") {
                // A measurement: the model may miss it by as much as the thesis'
                // own model did, plus 5 % of the measured value.
                if let Some(t) = thesis_of.get(&(g.case.clone(), g.quantity.clone())).or_else(|| thesis_of.get(&(base(&g.case), g.quantity.clone()))) {
                    let own = (t - g.value).abs();
                    tol = match tol {
                        Tol::Abs(a) => Tol::Abs(own + a),
                        Tol::Rel { floor, .. } if g.value.abs() < 1e-12 => Tol::Abs(own + floor),
                        Tol::Rel { floor, .. } => Tol::Rel { pct: 100.0 * (own / g.value.abs()) + 5.0, floor },
                    };
                }
            }
            let passes = model.is_finite() && tol.allows(g.value, model);
            out.push(Comparison {
                table: table.to_string(),
                case: g.case.clone(),
                quantity: g.quantity.clone(),
                column: g.column.clone(),
                unit: g.unit.clone(),
                thesis_line: g.line.clone(),
                reference: g.value,
                model,
                model_etw,
                tol,
                passes,
                explanation: explanation(table, &g.case, &g.quantity, &g.column),
                recorded: recorded.get(&recorded_key(table, &g.case, &g.quantity, &g.column)).cloned(),
            });
        }
    }
    (out, skipped)
}

/// Independent hand calculation of the glider for a 1 Hz time–speed cycle,
/// written directly from Eq 3-7..3-19 without the model's route or glider
/// code: per 1 s step, constant acceleration, mean speed for rolling
/// resistance, v_rms for aero; split by the sign of the step's tractive power.
pub struct HandGlider {
    pub rolling_kj: f64,
    pub aero_kj: f64,
    pub inertia_accel_kj: f64,
    pub tractive_propel_kj: f64,
    pub tractive_brake_kj: f64,
}

pub fn hand_glider(cycle_csv: &Path, mass_kg: f64, etw_lb: f64, a_lbf: f64, b_lbf_mph: f64, c_lbf_mph2: f64) -> HandGlider {
    let text = std::fs::read_to_string(cycle_csv).unwrap();
    let pts: Vec<(f64, f64)> = text.lines().filter(|l| !l.starts_with('#') && !l.starts_with("time")).map(|l| {
        let mut it = l.split(',');
        (it.next().unwrap().parse().unwrap(), it.next().unwrap().parse().unwrap())
    }).collect();
    let (g, rho, k) = (9.81, 1.2, 1.04);
    let lbf = 4.448_221_615_260_5;
    let mph = 0.44704;
    let etw = etw_lb * 0.453_592_37;
    let crr0 = a_lbf * lbf / (etw * g);
    let crr1 = b_lbf_mph * lbf / mph / (etw * g);
    let cda = c_lbf_mph2 * lbf / (mph * mph) / (0.5 * rho);
    let mut h = HandGlider { rolling_kj: 0.0, aero_kj: 0.0, inertia_accel_kj: 0.0, tractive_propel_kj: 0.0, tractive_brake_kj: 0.0 };
    for w in pts.windows(2) {
        let ((t0, v0), (t1, v1)) = (w[0], w[1]);
        let dt = t1 - t0;
        let dx = 0.5 * (v0 + v1) * dt;
        if dx == 0.0 {
            continue;
        }
        let a = (v1 - v0) / dt;
        let vbar = 0.5 * (v0 + v1);
        let vrms2 = 0.5 * (v0 * v0 + v1 * v1);
        let f_rr = mass_kg * g * (crr0 + crr1 * vbar);
        let f_aero = 0.5 * rho * cda * vrms2;
        let f_i = mass_kg * k * a;
        h.rolling_kj += f_rr * dx / 1e3;
        h.aero_kj += f_aero * dx / 1e3;
        if a > 0.0 {
            h.inertia_accel_kj += f_i * dx / 1e3;
        }
        let e = (f_rr + f_aero + f_i) * dx / 1e3;
        if e >= 0.0 {
            h.tractive_propel_kj += e;
        } else {
            h.tractive_brake_kj += e;
        }
    }
    h
}

/// Inertia energy over accelerating steps, from a run's trace, kJ.
pub fn inertia_accel_kj(r: &SimResult, v: &Vehicle) -> f64 {
    r.trace.iter().filter(|s| s.accel_mps2 > 0.0).map(|s| v.glider.inertial_mass_kg * s.accel_mps2 * 0.5 * (s.speed_start_mps + s.speed_end_mps) * s.dt_s / 1e3).sum()
}

pub struct GliderCheck {
    pub what: String,
    pub reference_kj: f64,
    pub source: &'static str,
    pub model_kj: f64,
}

/// Glider checks: model vs the independent hand calculation (target 0.5 %),
/// and vs the hand-calculated numbers of model-notes item 3.
pub fn glider_checks(runner: &mut Runner) -> Vec<GliderCheck> {
    let mut out = Vec::new();
    // model-notes item 3 (Camaro, UDDS, Table 3-1 inputs).
    let r = runner.run("", "camaro-bev@udds").clone();
    let v = Vehicle::from_spec(&presets::preset("camaro-bev").unwrap().in_form(Form::Thesis)).unwrap();
    let rl = row_value(&r, "road_load", "net").unwrap();
    out.push(GliderCheck { what: "camaro@udds road load net".into(), reference_kj: 4048.0, source: "model-notes item 3", model_kj: rl });
    out.push(GliderCheck { what: "camaro@udds inertia over accelerating segments".into(), reference_kj: 4627.0, source: "model-notes item 3", model_kj: inertia_accel_kj(&r, &v) });
    for (id, cycles) in [("camaro-bev", ["udds", "hwfet", "us06"]), ("leaf-2013", ["udds", "hwfet", "us06"])] {
        let spec = presets::preset(id).unwrap().in_form(Form::Thesis);
        let veh = Vehicle::from_spec(&spec).unwrap();
        let gl = &spec.glider;
        for cyc in cycles {
            let r = runner.run("", &format!("{id}@{cyc}")).clone();
            let h = hand_glider(&root().join(format!("routes/cycles/{cyc}.csv")), gl.mass_kg, gl.etw_lb, gl.epa_a_lbf, gl.epa_b_lbf_per_mph, gl.epa_c_lbf_per_mph2);
            let src = "independent hand calculation (tests/validation)";
            out.push(GliderCheck { what: format!("{id}@{cyc} road load net"), reference_kj: h.rolling_kj + h.aero_kj, source: src, model_kj: row_value(&r, "road_load", "net").unwrap() });
            out.push(GliderCheck { what: format!("{id}@{cyc} inertia over accelerating segments"), reference_kj: h.inertia_accel_kj, source: src, model_kj: inertia_accel_kj(&r, &veh) });
            out.push(GliderCheck { what: format!("{id}@{cyc} tractive propel"), reference_kj: h.tractive_propel_kj, source: src, model_kj: row_value(&r, "tractive", "propel").unwrap() });
            out.push(GliderCheck { what: format!("{id}@{cyc} tractive brake"), reference_kj: h.tractive_brake_kj, source: src, model_kj: row_value(&r, "tractive", "brake").unwrap() });
        }
    }
    out
}

pub const GLIDER_TOL_PCT: f64 = 0.5;

/// Route orders the thesis reports: (description, vehicle case prefix, routes lower→higher energy).
pub fn order_checks(runner: &mut Runner) -> Vec<(String, bool, String)> {
    let mut out = Vec::new();
    let energy = |runner: &mut Runner, case: &str| runner.run("", case).summary.energy_kj;
    // Section 5.3: the town route needs less energy than the bypass, for all three powertrains, both iterations.
    for v in ["camaro-bev", "camaro-conv", "camaro-phev"] {
        for (t, b) in [("town1", "bypass1"), ("town2", "bypass2")] {
            let (et, eb) = (energy(runner, &format!("{v}@{t}")), energy(runner, &format!("{v}@{b}")));
            out.push((format!("{v}: {t} < {b} (Tables 5-13/5-14)"), et < eb, format!("{et:.0} kJ vs {eb:.0} kJ")));
        }
    }
    // 4.7: the Leaf uses more grid energy on the HWFET than the UDDS (47 % more in the thesis' model).
    for set in ["standard", "scaled", "unscaled"] {
        let u = energy(runner, &format!("leaf-2013[coeffs={set}]@udds"));
        let h = energy(runner, &format!("leaf-2013[coeffs={set}]@hwfet"));
        out.push((format!("leaf-2013:{set}: udds < hwfet (4.7)"), u < h, format!("{u:.0} kJ vs {h:.0} kJ (+{:.0} %)", 100.0 * (h / u - 1.0))));
    }
    // 4.8.4 / Table 4-8: the order of UDDS, HWFET and US06 by fuel consumption,
    // as the thesis' model has it (ties in the thesis accept either order).
    let t48 = golden("4-8");
    for v in ["fusion-2012", "sonata-2013", "chrysler300-2012"] {
        let cycles = ["udds", "hwfet", "us06"];
        let fc: Vec<f64> = cycles.iter().map(|c| runner.run("", &format!("{v}@{c}")).summary.l_per_100km.unwrap()).collect();
        let th: Vec<f64> = cycles.iter().map(|c| t48.iter().find(|g| g.case == format!("{v}@{c}") && g.quantity == "fc_l_per_100km" && g.column == "thesis_model").unwrap().value).collect();
        let mut ok = true;
        for a in 0..3 {
            for b in 0..3 {
                if th[a] < th[b] && fc[a] >= fc[b] {
                    ok = false;
                }
            }
        }
        out.push((format!("{v}: order of L/100 km over UDDS/HWFET/US06 (Table 4-8, thesis model)"), ok, format!("model {:.2}/{:.2}/{:.2}, thesis {:.2}/{:.2}/{:.2}", fc[0], fc[1], fc[2], th[0], th[1], th[2])));
    }
    out.sort_by(|a, b| a.0.cmp(&b.0));
    out
}
