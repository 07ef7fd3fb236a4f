//! The diagnosis on the shared real i3 trips, cross-validated
//! (`ecoroute_lab::real_check`): `cargo run --release -p ecoroute-lab
//! --example real_check [-- --battery-only | --no-torque]`. `--battery-only`:
//! the added road effects leave the logged torque as it was; `--no-torque`:
//! every log without its torque.
use ecoroute_lab::real_check::{self, RealCase};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let has = |flag: &str| std::env::args().any(|a| a == flag);
    let torque = if has("--battery-only") { real_check::Torque::Unchanged } else if has("--no-torque") { real_check::Torque::Absent } else { real_check::Torque::Moves };
    let cases = real_check::run(&real_check::default_dir(), torque)?;
    for c in &cases {
        println!(
            "{:<5} {:<8} cal {:<24} truth {:<18} {:>8} -> {:<18} {:>8} ties {:<30} gap {:+6.1} -> {:+6.1} band {:4.1} {}",
            c.kind,
            c.trip,
            c.calibrated_on.join("+").replace("Trip", ""),
            c.truth,
            c.truth_size.map_or("-".into(), |x| format!("{x:.2}")),
            c.verdict,
            c.fitted_size.map_or("-".into(), |x| format!("{x:.2}")),
            c.ties.join(","),
            c.gap_before_pct,
            c.gap_after_pct,
            c.band_pct,
            if c.identified() { "ok" } else if c.tied() { "tie" } else { "MISS" }
        );
        if std::env::var("VERBOSE").is_ok() {
            println!("      {}", c.reason);
            for (n, m, after, score) in &c.candidates {
                println!("      {n:<40} {m:<24} after {after:+6.1} score {score:.3}");
            }
        }
    }
    for kind in ["none", "added", "hvac"] {
        let of = || cases.iter().filter(|c| c.kind == kind);
        let t = real_check::tally(of());
        println!("{kind}: identified {}/{} ({:.0} %), tied {}, none {}, unexplained {}, median size error {}", t.identified, t.n, 100.0 * t.identified as f64 / t.n.max(1) as f64, t.tied, t.none, t.unexplained, real_check::median_size_error_pct(of().filter(|c| c.identified() || RealCase::size_error_pct(c).is_some())).map_or("-".into(), |e| format!("{e:.1} %")));
    }
    println!("\n{}", real_check::confusion_markdown(&cases));
    Ok(())
}
