//! Developer tool: how well any classifier could tell the withheld-effect
//! check's effects apart on its trips (`diagnosis::separability`), per car
//! and effect, against the 90 % target.
//! `cargo run --release --example separability -- [OFFSET] [NOISE] [ID ...]`
use ecoroute::diagnosis::separability;
use std::collections::BTreeMap;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let offset: u64 = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(0);
    let noise: f64 = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(1.0);
    let ids: Vec<&str> = if args.len() > 3 { args[3..].iter().map(String::as_str).collect() } else { vec!["i3-2014", "camry-2018"] };
    let cases = separability::run(&ids, noise, false, offset).expect("the check's trips generate and calibrate");
    // Per (vehicle, effect): trips, Σ ceiling, Σ independent, trips best fitted by their own candidate without noise.
    let mut per: BTreeMap<(String, String), (usize, f64, f64, usize)> = BTreeMap::new();
    for c in &cases {
        if std::env::var("CASES").is_ok() {
            println!(
                "case {:<10} {:<20} {:<44} s² {:>6.2} signal z {:>6.1} found {:.3} hardest {:<18} {:.3} ceiling {:.3} independent {:.3} noise-free best {}",
                c.vehicle,
                c.injected,
                c.route.chars().take(44).collect::<String>(),
                c.noise_scale2,
                c.signal_z,
                c.p_found,
                c.hardest_rival.as_deref().unwrap_or("-"),
                c.p_beats_hardest,
                c.ceiling,
                c.independent,
                c.noise_free_best.as_deref().unwrap_or("-")
            );
        }
        let e = per.entry((c.vehicle.clone(), c.injected.clone())).or_default();
        e.0 += 1;
        e.1 += c.ceiling;
        e.2 += c.independent;
        e.3 += usize::from(c.noise_free_best.as_deref() == Some(c.injected.as_str()));
    }
    println!("| vehicle | injected | trips | ceiling (expected identified) | independent rivals | best fit without noise |");
    println!("|---|---|---|---|---|---|");
    for ((v, inj), (n, ce, ind, nf)) in &per {
        println!("| {v} | {inj} | {n} | {:.1} ({:.0} %) | {:.1} ({:.0} %) | {nf} |", ce, 100.0 * ce / *n as f64, ind, 100.0 * ind / *n as f64);
    }
    for v in &ids {
        let mine: Vec<_> = cases.iter().filter(|c| c.vehicle == *v).collect();
        let ce: f64 = mine.iter().map(|c| c.ceiling).sum();
        let nf = mine.iter().filter(|c| c.noise_free_best.as_deref() == Some(c.injected.as_str())).count();
        println!("{v}: {} trips, ceiling {:.1} ({:.1} %), best fit without noise {nf}", mine.len(), ce, 100.0 * ce / mine.len().max(1) as f64);
    }
    let n = cases.len() as f64;
    let ce: f64 = cases.iter().map(|c| c.ceiling).sum();
    let ind: f64 = cases.iter().map(|c| c.independent).sum();
    let nf = cases.iter().filter(|c| c.noise_free_best.as_deref() == Some(c.injected.as_str())).count();
    println!("all {} trips with an effect (offset {offset}, noise {noise}): ceiling {:.1} %, independent rivals {:.1} %, best fit without noise {nf}", cases.len(), 100.0 * ce / n, 100.0 * ind / n);
}
