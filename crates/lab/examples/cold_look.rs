//! Developer tool: the shape of the synthetic car's warm-up fuel against
//! the diagnosis' cold-start signature (`cargo run --release --example
//! cold_look -- ROUTE_INDEX AMBIENT_C`).
use ecoroute_lab::check;
use ecoroute_synth::{self as synth, Injection, SynthCar};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let route_i: usize = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(0);
    let amb: f64 = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(-7.0);
    let spec = ecoroute_model::presets::preset("camry-2018")?;
    let car = SynthCar::from_spec(&spec)?;
    let target = &check::targets(false)[route_i];
    let cold = synth::simulate_truth(&car, target, Injection::ColdStart { ambient_c: amb }, 7)?;
    let warm = synth::simulate_truth(&SynthCar { ambient_c: Some(amb), ..car.clone() }, target, Injection::None, 7)?;
    let bin = 60.0;
    let nb = (cold.samples.last().unwrap().t_s / bin) as usize + 1;
    let mut ex = vec![0.0; nb];
    let mut fw = vec![0.0; nb];
    let mut rpm = vec![0.0; nb];
    let mut tc = vec![0.0; nb];
    let mut cnt = vec![0.0; nb];
    for (c, w) in cold.samples.iter().zip(&warm.samples) {
        let b = (c.t_s / bin) as usize;
        ex[b] += (c.fuel_ccps - w.fuel_ccps) * 0.1;
        fw[b] += w.fuel_ccps * 0.1;
        rpm[b] += w.engine_rpm;
        tc[b] += c.coolant_c;
        cnt[b] += 1.0;
    }
    let tot: f64 = ex.iter().sum();
    let fuel_exp: Vec<f64> = (0..nb).map(|b| fw[b] * (-(b as f64 + 0.5) * bin / 200.0).exp()).collect();
    let fe: f64 = fuel_exp.iter().sum();
    println!("{} at {amb} °C: extra fuel {:.1} cm³ of {:.1}", target.name, tot, fw.iter().sum::<f64>());
    let mut cum = 0.0;
    for b in 0..nb.min(30) {
        cum += ex[b];
        println!("{:5.0} s  extra {:6.2} cm³ ({:5.1} % cum {:5.1} %)  exp-shape {:5.1} %  warm fuel {:6.1}  rpm {:5.0}  coolant {:5.1}", b as f64 * bin, ex[b], 100.0 * ex[b] / tot, 100.0 * cum / tot, 100.0 * fuel_exp[b] / fe, fw[b], rpm[b] / cnt[b], tc[b] / cnt[b]);
    }
    Ok(())
}
