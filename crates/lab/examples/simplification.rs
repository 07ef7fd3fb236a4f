//! How much decimating a long route for a share link moves the results
//! (docs/share-links.md): `cargo run --release -p ecoroute-lab -p ecoroute-lab --example simplification`.

use ecoroute_io::route_csv;
use ecoroute_model::sim::{simulate, SimOptions};
use ecoroute_model::{presets, Route, Vehicle};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let root = std::path::PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."));
    let load = |p: &str| -> Result<_, Box<dyn std::error::Error>> {
        let text = std::fs::read_to_string(root.join(p)).map_err(|e| format!("{p}: {e}"))?;
        Ok(route_csv::parse(p, &text)?)
    };
    let udds = load("routes/cycles/udds.csv")?;
    let hwfet = load("routes/cycles/hwfet.csv")?;
    let us06 = load("routes/cycles/us06.csv")?;
    let long = Route::concat("UDDS+HWFET+US06 x3 (1 Hz, like a GPS trace)", &[&udds, &hwfet, &us06, &udds, &hwfet, &us06, &udds, &hwfet, &us06])?;
    println!("| route | kept | nodes | distance | time | vehicle | energy | change |");
    println!("|---|---|---:|---:|---:|---|---:|---:|");
    for k in [1usize, 2, 3, 5, 8] {
        let r = long.decimated(k);
        for id in ["camaro-bev", "camaro-conv", "camaro-phev"] {
            let v = Vehicle::from_spec(&presets::preset(id)?)?;
            let opts = SimOptions { record_trace: false, charge_balance: id == "camaro-phev", ..SimOptions::default() };
            let e0 = simulate(&v, &long, &opts)?.summary.energy_kj;
            let e = simulate(&v, &r, &opts)?.summary.energy_kj;
            println!("| {} | 1 in {k} | {} | {:.3} km | {:.0} s | {id} | {e:.0} kJ | {:+.2} % |", long.name, r.nodes.len(), r.total_distance_m() / 1000.0, r.total_time_s(), 100.0 * (e / e0 - 1.0));
        }
    }
    Ok(())
}
