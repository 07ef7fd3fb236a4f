//! Fuel properties (Tables 3-11, 3-12, 3-13): energy content, density and the
//! well-to-wheel GHG and petroleum-energy-use factors; grid electricity is
//! treated as a fuel (3.5.3).

use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Fuel {
    Gasoline,
    E10,
    E85,
    B20,
}

/// Table 3-11 / 3-12 values for one fuel.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FuelProperties {
    pub lhv_kwh_per_kg: f64,
    pub density_kg_per_gal: f64,
    pub energy_kwh_per_gal: f64,
    pub ghg_wtw_g_per_kwh: f64,
    pub peu_wtw_kwh_per_kwh: f64,
}

/// Grid electricity, Table 3-12 row "Electricity".
pub const ELECTRICITY_GHG_WTW_G_PER_KWH: f64 = 489.0;
pub const ELECTRICITY_PEU_WTW_KWH_PER_KWH: f64 = 0.033;

impl Fuel {
    pub fn properties(self) -> FuelProperties {
        match self {
            // Table 3-12 gives no WTW factors for plain gasoline; US pump
            // gasoline is E10, so E10's factors are used (decision, documented
            // in docs/validation.md).
            Fuel::Gasoline => FuelProperties {
                lhv_kwh_per_kg: 11.73,
                density_kg_per_gal: 2.87,
                energy_kwh_per_gal: 33.67,
                ghg_wtw_g_per_kwh: 334.0,
                peu_wtw_kwh_per_kwh: 1.009,
            },
            Fuel::E10 => FuelProperties {
                lhv_kwh_per_kg: 11.44,
                density_kg_per_gal: 2.82,
                energy_kwh_per_gal: 32.31,
                ghg_wtw_g_per_kwh: 334.0,
                peu_wtw_kwh_per_kwh: 1.009,
            },
            // Table 3-13 rounds E85 to LHV 8.0 kWh/kg and 23.7 kWh/gal; Table
            // 3-11's unrounded values are used here.
            Fuel::E85 => FuelProperties {
                lhv_kwh_per_kg: 7.96,
                density_kg_per_gal: 2.98,
                energy_kwh_per_gal: 23.72,
                ghg_wtw_g_per_kwh: 244.0,
                peu_wtw_kwh_per_kwh: 0.274,
            },
            Fuel::B20 => FuelProperties {
                lhv_kwh_per_kg: 11.55,
                density_kg_per_gal: 3.24,
                energy_kwh_per_gal: 37.39,
                ghg_wtw_g_per_kwh: 299.0,
                peu_wtw_kwh_per_kwh: 0.887,
            },
        }
    }

    /// Fuel mass rate, g/s, from fuel power (Eq 3-76).
    pub fn rate_g_per_s(self, fuel_power_w: f64) -> f64 {
        fuel_power_w / (self.properties().lhv_kwh_per_kg * 3.6e6) * 1000.0
    }
}
