//! Developer tool: the withheld-effect check for one preset on a seed offset,
//! with per-effect counts (`cargo run --release -p ecoroute-lab -p ecoroute-lab --example check_one -- camry-2018 50000`).
use ecoroute_lab::check;
use std::collections::BTreeMap;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let id = args.get(1).map(String::as_str).unwrap_or("camry-2018");
    let offset: u64 = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(50_000);
    let noise: f64 = args.get(3).and_then(|s| s.parse().ok()).unwrap_or(1.0);
    // `ENGINE_SPEED=1`: the conventional car's logs also have the engine speed.
    // `WAY_BACK=1`: each trip with its way back, the two fitted together.
    let logs = check::Logs { motor_torque: false, engine_speed: std::env::var("ENGINE_SPEED").is_ok(), way_back: std::env::var("WAY_BACK").is_ok(), model: None };
    let r = check::run_with(&[id], noise, false, offset, logs)?;
    let mut per: BTreeMap<String, (usize, usize)> = BTreeMap::new();
    for c in &r.cases {
        let e = per.entry(c.injected.to_string()).or_default();
        e.1 += 1;
        if c.identified == c.injected {
            e.0 += 1;
        }
    }
    for c in &r.calibrations {
        let list: Vec<String> = c.effects.iter().map(|p| format!("{} {:.3}", p.name, p.magnitude)).collect();
        println!("calibration: {} (gap {:+.1} % -> {:+.1} %, band ±{:.1} %)", list.join(", "), c.gap_before_pct, c.gap_after_pct, c.noise_gap_pct);
    }
    println!("{}", r.confusion_markdown());
    if std::env::var("CASES").is_ok() {
        for c in &r.cases {
            println!("case {:<20} {:<60} truth {:>8} -> {:<20} fit {:>9} gap {:+6.1} -> {:+6.1} band {:.1} effect {:+.1} ties {:?} best {:?} z {:?}", c.injected, c.route.chars().take(60).collect::<String>(), c.truth_magnitude.map_or("-".into(), |m| format!("{m:.1}")), c.identified, c.fitted_magnitude.map_or("-".into(), |m| format!("{m:.1}")), c.gap_before_pct, c.gap_after_pct, c.band_pct, c.effect_pct.unwrap_or(0.0), c.ties, c.best_candidate, c.best_z.map(|z| (z * 10.0).round() / 10.0));
            if std::env::var("CASES").as_deref() == Ok("2") {
                let list: Vec<String> = c.candidates.iter().take(6).map(|(n, m, s)| format!("{n} {m:.2} ({s:.2})")).collect();
                println!("      candidates: {}", list.join(", "));
            }
        }
    }
    let (ok, n): (usize, usize) = per.iter().filter(|(k, _)| *k != "none").fold((0, 0), |a, (_, v)| (a.0 + v.0, a.1 + v.1));
    println!("{id} offset {offset}: identified {ok}/{n}, none {}/{}, median mag err {:.1} %, ratio {:.3}", per.get("none").map_or(0, |v| v.0), per.get("none").map_or(0, |v| v.1), r.median_magnitude_error_pct, r.median_gap_ratio);
    Ok(())
}
