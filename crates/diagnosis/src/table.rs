//! Component-level measurements: measured energy per Appendix A row (as in
//! Tables 4-1/4-2, ANL's instrumented Leaf) or per cycle (Table 4-8's fuel
//! consumption), compared with the model row by row. The same candidate
//! effects are fitted to the rows; the folds are the routes (fit on UDDS,
//! score on HWFET and the other way round), or the rows themselves when
//! there is only one route.

use serde::Serialize;

use super::effects::EffectKind;
use super::fit::Observer;
use super::{effect_reports, gap_pct, select, Adjusted, EffectReport};
use crate::effects::Verdict;
use crate::error::{Error, Result};
use crate::route::Route;
use crate::sim::{simulate, SimOptions, SimResult};
use crate::units::L_PER_GAL;
use crate::vehicle::Vehicle;

/// The quantities a component measurement may give, and the Appendix A row
/// (and case) of the model each one is compared with. Energies in kWh;
/// brake-phase rows as positive magnitudes, as Table 4-1 prints them.
pub const QUANTITIES: &[(&str, &str)] = &[
    ("inertia_propel", "inertia, propel"),
    ("inertia_brake", "−inertia, brake"),
    ("road_load_propel", "road_load, propel"),
    ("road_load_brake", "road_load, brake"),
    ("tractive_propel", "tractive, propel"),
    ("tractive_brake", "−tractive, brake"),
    ("motor_loss_propel", "motor_loss, propel"),
    ("motor_loss_brake", "motor_loss, brake"),
    ("accessory_load", "accessory_load, net"),
    ("regen_braking", "−driveline_out, brake"),
    ("battery_net", "battery_terminal, net"),
    ("fuel", "fuel, net"),
    ("fuel_l_per_100km", "fuel, net, as L/100 km"),
];

/// One measured value.
#[derive(Debug, Clone, PartialEq)]
pub struct RowMeasurement {
    /// Index into the routes.
    pub route: usize,
    pub quantity: String,
    /// In the quantity's unit (kWh, or L/100 km).
    pub value: f64,
    pub line: usize,
}

fn row(r: &SimResult, name: &str) -> Option<(f64, f64, f64)> {
    r.balance.iter().find(|b| b.row == name).map(|b| (b.propel_kj * 1e3, b.brake_kj * 1e3, b.net_kj * 1e3))
}

/// The model's value of a quantity, J (L/100 km converted to fuel energy).
fn model_j(r: &SimResult, q: &str) -> Option<f64> {
    Some(match q {
        "inertia_propel" => row(r, "inertia")?.0,
        "inertia_brake" => -row(r, "inertia")?.1,
        "road_load_propel" => row(r, "road_load")?.0,
        "road_load_brake" => row(r, "road_load")?.1,
        "tractive_propel" => row(r, "tractive")?.0,
        "tractive_brake" => -row(r, "tractive")?.1,
        "motor_loss_propel" => row(r, "motor_loss")?.0,
        "motor_loss_brake" => row(r, "motor_loss")?.1,
        "accessory_load" => row(r, "accessory_load")?.2,
        "regen_braking" => -row(r, "driveline_out")?.1,
        "battery_net" => row(r, "battery_terminal")?.2,
        "fuel" | "fuel_l_per_100km" => row(r, "fuel")?.2,
        _ => return None,
    })
}

/// A measured value as J (L/100 km needs the distance and the fuel).
fn measured_j(v: &Vehicle, route: &Route, q: &str, value: f64) -> Option<f64> {
    if q == "fuel_l_per_100km" {
        let p = v.fuel()?.properties();
        let litres = value * route.total_distance_m() / 100_000.0;
        Some(litres / L_PER_GAL * p.density_kg_per_gal * p.lhv_kwh_per_kg * 3.6e6)
    } else {
        Some(value * 3.6e6)
    }
}

pub struct TableData {
    pub routes: Vec<Route>,
    pub rows: Vec<RowMeasurement>,
    measured: Vec<f64>,
    fold: Vec<usize>,
    weight: Vec<f64>,
    n_folds: usize,
}

impl TableData {
    pub fn new(file: &str, v: &Vehicle, routes: Vec<Route>, rows: Vec<RowMeasurement>) -> Result<TableData> {
        if rows.len() < 2 {
            return Err(Error::input(file, "a component measurement needs at least 2 measured values"));
        }
        let base = simulate(v, &routes[0], &SimOptions { record_trace: false, ..Default::default() })?;
        let mut measured = Vec::with_capacity(rows.len());
        for r in &rows {
            if !QUANTITIES.iter().any(|(q, _)| *q == r.quantity) {
                let known: Vec<&str> = QUANTITIES.iter().map(|q| q.0).collect();
                return Err(Error::line(file, r.line, format!("unknown quantity `{}`; expected one of {}", r.quantity, known.join(", "))));
            }
            if model_j(&base, &r.quantity).is_none() {
                return Err(Error::line(file, r.line, format!("vehicle `{}` has no `{}` (wrong powertrain?)", v.id, r.quantity)));
            }
            measured.push(measured_j(v, &routes[r.route], &r.quantity, r.value).ok_or_else(|| Error::line(file, r.line, "L/100 km needs a vehicle with fuel"))?);
        }
        let (fold, n_folds) = if routes.len() >= 2 { (rows.iter().map(|r| r.route).collect(), routes.len()) } else { ((0..rows.len()).collect(), rows.len()) };
        // Rows range from tens of Wh to kWh: each is weighted by its relative
        // error (5 % of itself, at least 10 Wh).
        let weight = measured.iter().map(|m: &f64| 1.0 / (0.05 * m.abs()).max(36e3).powi(2)).collect();
        Ok(TableData { routes, rows, measured, fold, weight, n_folds })
    }
}

impl Observer for TableData {
    fn measured(&self) -> &[f64] {
        &self.measured
    }
    fn fold(&self) -> &[usize] {
        &self.fold
    }
    fn n_folds(&self) -> usize {
        self.n_folds
    }
    fn weight(&self) -> &[f64] {
        &self.weight
    }
    fn simulate(&self, v: &Vehicle, post: &[(EffectKind, f64)]) -> Vec<f64> {
        let sims: Vec<Option<SimResult>> = self.routes.iter().map(|r| simulate(v, r, &SimOptions { record_trace: false, ..Default::default() }).ok()).collect();
        self.rows
            .iter()
            .map(|m| {
                let Some(r) = &sims[m.route] else { return 0.0 };
                let mut x = model_j(r, &m.quantity).unwrap_or(0.0);
                if m.quantity.starts_with("fuel") {
                    for &(e, val) in post {
                        match e {
                            // Split equally over the routes (a table has one fuel row per route).
                            EffectKind::ColdStart => x += val * 1000.0 / self.routes.len() as f64,
                            EffectKind::FuelCutoff => x -= val * row(r, "fuel").map_or(0.0, |f| f.1),
                            _ => {}
                        }
                    }
                }
                x
            })
            .collect()
    }
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RowReport {
    pub route: String,
    pub quantity: String,
    /// Unit of the three values: kWh, or L/100 km for `fuel_l_per_100km`.
    pub unit: String,
    pub measured: f64,
    pub simulated: f64,
    pub corrected: f64,
    pub gap_pct: f64,
    pub gap_after_pct: f64,
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TableDiagnosis {
    /// The diagnosis in one sentence a driver understands (`words::say`).
    pub headline: String,
    pub file: String,
    pub vehicle: String,
    /// Sum over the energy rows (battery_net, fuel), kJ.
    pub measured_kj: f64,
    pub simulated_kj: f64,
    pub gap_before_pct: f64,
    pub gap_after_pct: f64,
    pub verdict: Verdict,
    /// The verdict in a driver's words (`Verdict::words`).
    pub verdict_words: &'static str,
    pub verdict_effects: Vec<EffectKind>,
    pub verdict_reason: String,
    /// Single candidates the rows cannot tell apart from the verdict.
    pub verdict_ties: Vec<EffectKind>,
    pub rows: Vec<RowReport>,
    pub effects: Vec<EffectReport>,
    pub n_folds: usize,
}

/// Diagnoses a component-level measurement.
pub fn diagnose_table(file: &str, adj: &Adjusted, data: &TableData) -> TableDiagnosis {
    let fuel_kj: f64 = data.rows.iter().zip(&data.measured).filter(|(r, _)| r.quantity.starts_with("fuel")).map(|(_, m)| m / 1000.0).sum();
    let sel = select(data, adj, fuel_kj);
    let reports = effect_reports(&sel, data);
    let corrected = sel.chosen.map_or_else(|| sel.baseline.full_sim.clone(), |i| sel.ranked[i].full_sim.clone());
    // Back to the quantity's unit: kWh, or L/100 km (the inverse of `measured_j`).
    let l100_per_j = |r: &RowMeasurement| -> f64 {
        let one = measured_j(&adj.vehicle, &data.routes[r.route], &r.quantity, 1.0).unwrap_or(f64::NAN);
        1.0 / one
    };
    let to_unit = |r: &RowMeasurement, j: f64| if r.quantity == "fuel_l_per_100km" { j * l100_per_j(r) } else { j / 3.6e6 };
    let rows: Vec<RowReport> = data
        .rows
        .iter()
        .enumerate()
        .map(|(i, r)| RowReport {
            route: data.routes[r.route].name.clone(),
            quantity: r.quantity.clone(),
            unit: if r.quantity == "fuel_l_per_100km" { "L/100 km".into() } else { "kWh".into() },
            measured: to_unit(r, data.measured[i]),
            simulated: to_unit(r, sel.baseline.full_sim[i]),
            corrected: to_unit(r, corrected[i]),
            gap_pct: gap_pct(data.measured[i], sel.baseline.full_sim[i]),
            gap_after_pct: gap_pct(data.measured[i], corrected[i]),
        })
        .collect();
    let energy = |v: &[f64]| -> f64 { data.rows.iter().zip(v).filter(|(r, _)| r.quantity == "battery_net" || r.quantity.starts_with("fuel")).map(|(_, x)| x).sum() };
    let heldout = sel.chosen.map_or_else(|| sel.baseline.full_sim.clone(), |i| sel.ranked[i].heldout_sim.clone());
    let (m, s, a) = (energy(&data.measured), energy(&sel.baseline.full_sim), energy(&heldout));
    let params = sel.chosen.map(|i| reports[i].params.clone()).unwrap_or_default();
    let headline = crate::words::say(&crate::words::Said {
        car: crate::words::car_short_name(&adj.vehicle.id),
        measured_kj: m / 1000.0,
        simulated_kj: s / 1000.0,
        noise_band_pct: Some(sel.band_pct),
        mean_ambient_c: None,
        verdict: sel.verdict,
        params: &params,
        ties: &sel.ties,
        candidates: &reports,
    });
    TableDiagnosis {
        headline,
        file: file.to_string(),
        vehicle: adj.vehicle.id.clone(),
        measured_kj: m / 1000.0,
        simulated_kj: s / 1000.0,
        gap_before_pct: gap_pct(m, s),
        gap_after_pct: gap_pct(m, a),
        verdict: sel.verdict,
        verdict_words: sel.verdict.words(),
        verdict_effects: super::chosen_effects(&sel).iter().map(|(e, _)| *e).collect(),
        verdict_reason: sel.reason.clone(),
        verdict_ties: sel.ties.clone(),
        rows,
        effects: reports,
        n_folds: data.n_folds,
    }
}

/// Parses a component measurement: CSV `route,quantity,measured` (header
/// required; `measured` in kWh, or L/100 km for `fuel_l_per_100km`). Route
/// names are resolved by the caller (`resolve` returns the route for a name).
pub fn parse_table(file: &str, text: &str, resolve: &mut dyn FnMut(&str) -> Result<Route>) -> Result<(Vec<Route>, Vec<RowMeasurement>)> {
    let mut routes: Vec<Route> = Vec::new();
    let mut names: Vec<String> = Vec::new();
    let mut rows = Vec::new();
    let mut header_seen = false;
    for (i, raw) in text.lines().enumerate() {
        let line = i + 1;
        let l = raw.trim();
        if l.is_empty() || l.starts_with('#') {
            continue;
        }
        let cells: Vec<&str> = l.split(',').map(|c| c.trim()).collect();
        if !header_seen {
            if cells.len() < 3 || cells[0] != "route" || cells[1] != "quantity" || !cells[2].starts_with("measured") {
                return Err(Error::line(file, line, format!("expected the header `route,quantity,measured`, got `{l}`")));
            }
            header_seen = true;
            continue;
        }
        if cells.len() < 3 {
            return Err(Error::line(file, line, format!("expected 3 cells (route, quantity, measured), got {}", cells.len())));
        }
        let value: f64 = cells[2].parse().ok().filter(|x: &f64| x.is_finite()).ok_or_else(|| Error::line(file, line, format!("column `measured`: expected a number, got \"{}\"", cells[2])))?;
        let idx = match names.iter().position(|n| n == cells[0]) {
            Some(k) => k,
            None => {
                routes.push(resolve(cells[0]).map_err(|e| Error::line(file, line, format!("route `{}`: {e}", cells[0])))?);
                names.push(cells[0].to_string());
                routes.len() - 1
            }
        };
        rows.push(RowMeasurement { route: idx, quantity: cells[1].to_string(), value, line });
    }
    if !header_seen {
        return Err(Error::input(file, "empty: expected the header `route,quantity,measured` and rows"));
    }
    Ok((routes, rows))
}

/// Is this text a component measurement (rather than a trip log)?
pub fn looks_like_table(text: &str) -> bool {
    text.lines().map(str::trim).find(|l| !l.is_empty() && !l.starts_with('#')).is_some_and(|l| l.replace(' ', "").starts_with("route,quantity,measured"))
}
