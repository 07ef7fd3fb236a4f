//! Developer tool: one case of the withheld-effect check with its whole
//! candidate table (`cargo run --release -p ecoroute-lab -p ecoroute-lab --example one_case -- camry-2018
//! OFFSET ROUTE_INDEX INJECTION_INDEX`; indices as `check::targets(false)`
//! and `check::injections`; seeds as `check_one` draws them).
use ecoroute_diagnosis::{self as diagnosis};
use ecoroute_lab::check;
use ecoroute_io::measured;
use ecoroute_synth::{self as synth, Injection, Noise, SynthCar};
use ecoroute_model::vehicle::Vehicle;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let id = args.get(1).map(String::as_str).unwrap_or("camry-2018");
    let offset: u64 = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(0);
    let route_i: usize = args.get(3).and_then(|s| s.parse().ok()).unwrap_or(3);
    let inj_i: usize = args.get(4).and_then(|s| s.parse().ok()).unwrap_or(0);
    let spec = ecoroute_model::presets::preset(id)?;
    let v = Vehicle::from_spec(&ecoroute_diagnosis::diagnosis_spec(&spec))?;
    let car = SynthCar::from_spec(&spec)?;
    let bev = v.engine.is_none();
    let noise = Noise { level: 1.0 };
    let cal = synth::generate(&car, &check::calibration_target(), Injection::None, noise, offset + 1000);
    let (adj, _) = diagnosis::calibrate(&v, &measured::parse(&cal.name, &cal.csv)?)?;
    let injections = check::injections(bev, false);
    let seed = check::case_seed(offset, 0, route_i * injections.len() + inj_i);
    let target = &check::targets(false)[route_i];
    let inj = injections[inj_i];
    let c = check::case_car(&car, bev, inj);
    let st = synth::generate(&c, target, inj, noise, seed);
    let d = diagnosis::diagnose(&adj, &measured::parse(&st.name, &st.csv)?, None)?;
    println!("{} {} {:?} seed {seed}: verdict {} ({}), gap {:+.2} % band", id, target.name, inj, d.verdict, d.verdict_reason, d.gap_before_pct);
    for e in &d.effects {
        let p: Vec<String> = e.params.iter().map(|p| format!("{} {:.3}", p.name, p.magnitude)).collect();
        println!("  {:<34} score {:.4} improve {:6.1} % after {:+6.2} % z {:?} bound {} [{}]", e.name, e.score_rel, e.fit_improvement_pct, e.heldout_gap_after_pct, e.heldout_z.map(|z| (z * 10.0).round() / 10.0), e.at_bound, p.join(", "));
    }
    Ok(())
}
