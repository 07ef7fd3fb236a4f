//! Unit constants. SI is the only unit inside the model; every other unit is
//! converted here, at the edges (file parsing, presets, reports).

/// Exact international mile.
pub const M_PER_MILE: f64 = 1609.344;
/// 1 mph in m/s (exact).
pub const MPS_PER_MPH: f64 = 0.44704;
/// 1 km/h in m/s.
pub const MPS_PER_KPH: f64 = 1.0 / 3.6;
/// 1 lbf in N.
pub const N_PER_LBF: f64 = 4.448_221_615_260_5;
/// 1 lb in kg (exact).
pub const KG_PER_LB: f64 = 0.453_592_37;
/// 1 US gallon in litres.
pub const L_PER_GAL: f64 = 3.785_411_784;
/// J per kWh.
pub const J_PER_KWH: f64 = 3.6e6;
/// J per Wh.
pub const J_PER_WH: f64 = 3600.0;
/// EPA gasoline-gallon equivalent: 33.705 kWh per gallon (used for mpgge).
pub const KWH_PER_GGE: f64 = 33.705;

/// rpm -> rad/s.
#[inline]
pub fn rad_per_s(rpm: f64) -> f64 {
    rpm * std::f64::consts::PI / 30.0
}

/// rad/s -> rpm.
#[inline]
pub fn rpm(rad_per_s: f64) -> f64 {
    rad_per_s * 30.0 / std::f64::consts::PI
}
/// 0 °C in kelvin.
pub const CELSIUS_TO_KELVIN: f64 = 273.15;

/// A road-load coefficient in lbf per mph (EPA's B) in N per m/s.
pub fn lbf_per_mph_to_si(x: f64) -> f64 {
    x * N_PER_LBF / MPS_PER_MPH
}

/// 1 ft in m (exact).
pub const M_PER_FT: f64 = 0.3048;
/// 1 lbf·ft in N·m.
pub const NM_PER_LBF_FT: f64 = N_PER_LBF * M_PER_FT;
/// s per h.
pub const S_PER_H: f64 = 3600.0;
/// cm³ per litre.
pub const CM3_PER_L: f64 = 1000.0;
