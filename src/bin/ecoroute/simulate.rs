//! `presets`, `simulate` and `rank`.

use super::*;

pub(crate) fn cmd_presets(a: &PresetsArgs) -> Result<(), Failure> {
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

pub(crate) fn cmd_simulate(a: &SimulateArgs) -> Result<(), Failure> {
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
pub(crate) fn to_json(model: &Model, res: &SimResult) -> String {
    serde_json::to_string_pretty(&to_value(model, res)).expect("serializable")
}

/// [`to_json`]'s object as a value.
pub(crate) fn to_value(model: &Model, res: &SimResult) -> serde_json::Value {
    let mut v = serde_json::to_value(&res.summary).expect("serializable");
    let m = v.as_object_mut().expect("summary is an object");
    m.insert("model".into(), model.describe().into());
    m.insert("balance".into(), serde_json::to_value(&res.balance).expect("serializable"));
    m.insert("closure".into(), serde_json::to_value(&res.closure).expect("serializable"));
    m.insert("warnings".into(), serde_json::to_value(&res.warnings).expect("serializable"));
    if !res.trace.is_empty() {
        m.insert("trace".into(), serde_json::to_value(&res.trace).expect("serializable"));
    }
    v
}

/// Charge balancing that ended without converging (`charge_balanced ==
/// Some(false)`), said in words: the route then starts and ends at different
/// SOCs, and the energy ranked carries that difference (grid energy when the
/// battery was depleted, the SOC-corrected fuel when it was charged).
pub(crate) fn unbalanced(s: &Summary) -> Option<String> {
    s.unbalanced.map(|u| {
        let how = match u {
            ecoroute::sim::Unbalanced::GridRecharge => "the grid energy to recharge the difference",
            ecoroute::sim::Unbalanced::SocCorrection => "the SOC correction",
        };
        format!("charge balancing did not converge: SOC {:.2} % -> {:.2} %; the energy includes {how}", s.soc_initial_pct, s.soc_final_pct)
    })
}

pub(crate) fn print_human(v: &Vehicle, res: &SimResult) {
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

pub(crate) fn cmd_rank(a: &RankArgs) -> Result<(), Failure> {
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
            .map(|r| {
                let mut o = serde_json::json!({ "route": r.route, "rank": r.rank, "score": r.score, "time_s": r.time_s, "energy_kj": r.energy_kj, "objective_value": r.objective_value, "file": a.routes[r.index] });
                // Only for a route the model cannot drive (rank null): drivable routes' objects are unchanged.
                if let Some(nd) = &summaries[r.index].not_drivable {
                    o["not_drivable"] = nd.reason.clone().into();
                }
                o
            })
            .collect();
        say!("{}", serde_json::to_string_pretty(&serde_json::json!({ "vehicle": v.id, "model": v.model.describe(), "weight": w, "objective": a.objective, "ranking": list })).expect("serializable"));
    } else {
        say!("{} (weight {w}, objective {}, model: {})", v.name, serde_json::to_value(a.objective).expect("serializable").as_str().unwrap_or(""), v.model.describe());
        for r in &ranked {
            match (r.rank, &summaries[r.index].not_drivable) {
                (Some(k), _) => say!("  {}. {:<28} score {:.4}  time {:.0} s  energy {:.0} kJ", k, r.route, r.score, r.time_s, r.energy_kj),
                (None, nd) => say!("  -. {:<28} not drivable: {}", r.route, nd.as_ref().map_or("", |n| n.reason.as_str())),
            }
            if let Some(note) = unbalanced(&summaries[r.index]) {
                say!("     {note}");
            }
        }
    }
    Ok(())
}
