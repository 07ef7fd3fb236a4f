//! Glider model (thesis 3.2): the tractive force and power at the wheels for
//! one constant-acceleration segment, from mass, EPA road-load coefficients
//! and grade. Knows no powertrain.

use crate::error::Result;
use crate::units::*;
use crate::error::check;
use crate::units::lbf_per_mph_to_si;
use ecoroute_spec::vehicle::GliderSpec;

#[derive(Debug, Clone, PartialEq)]
pub struct Glider {
    pub mass_kg: f64,
    /// Mass in the rolling-resistance term (Eq 3-17), normally `mass_kg`.
    pub rolling_mass_kg: f64,
    /// m_i = m·k_inertia (Eq 3-10), k_inertia = 1.04 by default.
    pub inertial_mass_kg: f64,
    pub gravity_mps2: f64,
    pub air_density_kg_per_m3: f64,
    /// c_rr0 = A/(ETW·g) (Eq 3-14), dimensionless.
    pub crr0: f64,
    /// c_rr1 = B/(ETW·g) (Eq 3-15), s/m.
    pub crr1_s_per_m: f64,
    /// C_D·A_F = C/(½ρ) (Eq 3-16), m².
    pub cda_m2: f64,
    /// Constant headwind of the trip, m/s: zero in the thesis' model; the
    /// diagnosis' `headwind` candidate effect sets it.
    pub headwind_mps: f64,
    /// The ambient temperature the road load above is for (`at_ambient`), °C;
    /// None: the coefficients' own [`ROAD_LOAD_REFERENCE_C`], as the thesis.
    pub ambient_c: Option<f64>,
}

/// Ambient temperature the EPA road-load coefficients hold for (SAE J2263
/// reference conditions), °C.
pub const ROAD_LOAD_REFERENCE_C: f64 = 20.0;
/// Tyre rolling-resistance temperature coefficient, 1/°C (ISO 28580 and UN
/// R117 Annex 6, class C1 passenger-car tyres, referred to 25 °C).
pub const TYRE_K_PER_C: f64 = 0.008;
/// Ambient temperatures [`Glider::at_ambient`] corrects over, °C.
pub const AMBIENT_RANGE_C: (f64, f64) = (-20.0, 40.0);

/// (air density factor, rolling-resistance factor) at `ambient_c` relative
/// to [`ROAD_LOAD_REFERENCE_C`]; both 1 at the reference.
pub fn ambient_factors(ambient_c: f64) -> (f64, f64) {
    let t = if ambient_c.is_finite() { ambient_c.clamp(AMBIENT_RANGE_C.0, AMBIENT_RANGE_C.1) } else { ROAD_LOAD_REFERENCE_C };
    let rho = (CELSIUS_TO_KELVIN + ROAD_LOAD_REFERENCE_C) / (CELSIUS_TO_KELVIN + t);
    let rr = (1.0 + TYRE_K_PER_C * (ROAD_LOAD_REFERENCE_C - 25.0)) / (1.0 + TYRE_K_PER_C * (t - 25.0));
    (rho, rr)
}

/// The forces on one segment, N (positive opposes motion, except inertia
/// which is positive when accelerating).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Forces {
    pub inertia_n: f64,
    pub rolling_n: f64,
    pub aero_n: f64,
    pub grade_n: f64,
}

impl Forces {
    /// Road load = rolling resistance + aerodynamic drag (3.2.1.3).
    pub fn road_load_n(&self) -> f64 {
        self.rolling_n + self.aero_n
    }
    /// F_tr = F_inertia + F_rr + F_aero + F_grade (Eq 3-7).
    pub fn tractive_n(&self) -> f64 {
        self.inertia_n + self.rolling_n + self.aero_n + self.grade_n
    }
}

impl Glider {
    pub fn from_spec(ctx: &str, s: &GliderSpec) -> Result<Glider> {
        let mass_kg = check(ctx, "glider.mass_kg", s.mass_kg, 1.0, 100_000.0)?;
        let etw_kg = check(ctx, "glider.etw_lb", s.etw_lb, 1.0, 200_000.0)? * KG_PER_LB;
        let a_n = check(ctx, "glider.epa_a_lbf", s.epa_a_lbf, 0.0, 5_000.0)? * N_PER_LBF;
        // EPA B may be slightly negative in the Test Car List (e.g. Insight, Volt).
        let b = lbf_per_mph_to_si(check(ctx, "glider.epa_b_lbf_per_mph", s.epa_b_lbf_per_mph, -10.0, 50.0)?);
        let c = check(ctx, "glider.epa_c_lbf_per_mph2", s.epa_c_lbf_per_mph2, 0.0, 5.0)? * N_PER_LBF
            / (MPS_PER_MPH * MPS_PER_MPH);
        let k_inertia = check(ctx, "glider.k_inertia", s.k_inertia.unwrap_or(1.04), 1.0, 2.0)?;
        let g = check(ctx, "glider.gravity_mps2", s.gravity_mps2.unwrap_or(9.81), 1.0, 30.0)?;
        let rho = check(ctx, "glider.air_density_kg_per_m3", s.air_density_kg_per_m3.unwrap_or(1.2), 0.0, 5.0)?;
        let rolling_mass_kg = match s.rolling_resistance_mass_kg {
            Some(m) => check(ctx, "glider.rolling_resistance_mass_kg", m, 1.0, 100_000.0)?,
            None => mass_kg,
        };
        let glider = Glider {
            mass_kg,
            rolling_mass_kg,
            inertial_mass_kg: mass_kg * k_inertia,
            gravity_mps2: g,
            air_density_kg_per_m3: rho,
            crr0: a_n / (etw_kg * g),
            crr1_s_per_m: b / (etw_kg * g),
            cda_m2: if rho > 0.0 { c / (0.5 * rho) } else { 0.0 },
            headwind_mps: 0.0,
            ambient_c: None,
        };
        Ok(match s.ambient_c {
            Some(t) => glider.at_ambient(check(ctx, "glider.ambient_c", t, AMBIENT_RANGE_C.0, AMBIENT_RANGE_C.1)?),
            None => glider,
        })
    }

    /// The glider at an ambient temperature other than the one its road-load
    /// coefficients hold for. The thesis takes ρ_air and c_rr constant and
    /// notes they "may live update" (3.2.1.4); EPA A, B, C come from
    /// coast-downs corrected to [`ROAD_LOAD_REFERENCE_C`] (SAE J2263's 20 °C,
    /// 98.21 kPa). Air density scales as 1/T at equal pressure (ideal gas);
    /// the rolling resistance (A and B) by the tyre temperature correction of
    /// ISO 28580 / UN R117 Annex 6, F_r(t) = F_r25 / (1 + K_t·(t − 25 °C)),
    /// K_t = [`TYRE_K_PER_C`] for passenger-car tyres. Temperatures are
    /// clamped to [`AMBIENT_RANGE_C`]: the tyre law is measured at 20–30 °C
    /// and extrapolated beyond (× 1.5 at −20 °C). A glider already at another
    /// ambient is moved from it, not corrected twice.
    pub fn at_ambient(&self, ambient_c: f64) -> Glider {
        let (rho, rr) = ambient_factors(ambient_c);
        let (rho0, rr0) = self.ambient_c.map_or((1.0, 1.0), ambient_factors);
        let mut g = self.clone();
        g.air_density_kg_per_m3 *= rho / rho0;
        g.crr0 *= rr / rr0;
        g.crr1_s_per_m *= rr / rr0;
        g.ambient_c = Some(ambient_c);
        g
    }

    /// Forces on a segment from its start and end speeds, acceleration and grade.
    ///
    /// Rolling resistance uses the mean speed (Eq 3-17) and the actual mass
    /// with c_rr from ETW, as the thesis does (no cos α factor: Eq 3-17 has
    /// none). Aero uses v_rms (Eq 3-18, 3-19). Grade via atan (Eq 3-12, 3-13).
    /// `headwind_mps` is zero in the thesis' model; it exists for the
    /// diagnosis' candidate effects.
    #[inline]
    pub fn forces(&self, va_mps: f64, vb_mps: f64, accel_mps2: f64, grade_pct: f64, headwind_mps: f64) -> Forces {
        let v_mean = 0.5 * (va_mps + vb_mps);
        let v_rms_sq = 0.5 * (va_mps * va_mps + vb_mps * vb_mps);
        let aero_sq = if headwind_mps == 0.0 {
            v_rms_sq
        } else {
            // Mean of (v + w)² over the segment: v_rms² + 2·v̄·w + w².
            v_rms_sq + 2.0 * v_mean * headwind_mps + headwind_mps * headwind_mps
        };
        let mg = self.mass_kg * self.gravity_mps2;
        Forces {
            inertia_n: self.inertial_mass_kg * accel_mps2,
            rolling_n: self.rolling_mass_kg * self.gravity_mps2 * (self.crr0 + self.crr1_s_per_m * v_mean),
            aero_n: 0.5 * self.air_density_kg_per_m3 * self.cda_m2 * aero_sq,
            // sin(atan(g)) = g/√(1 + g²): Eq 3-12 with 3-13, without the trigonometry.
            grade_n: if grade_pct == 0.0 { 0.0 } else { let g = grade_pct / 100.0; mg * g / (1.0 + g * g).sqrt() },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ambient_correction_follows_the_ideal_gas_and_iso_28580() {
        // At the coast-down's reference nothing changes; without a number neither.
        assert_eq!(ambient_factors(ROAD_LOAD_REFERENCE_C), (1.0, 1.0));
        assert_eq!(ambient_factors(f64::NAN), (1.0, 1.0));
        // 0 °C: ρ × 293.15/273.15; F_r × (1 − 5·0.008)/(1 − 25·0.008) = 0.96/0.80.
        let (rho, rr) = ambient_factors(0.0);
        assert!((rho - 293.15 / 273.15).abs() < 1e-12 && (rr - 1.2).abs() < 1e-12, "{rho} {rr}");
        // Warmer than the reference: less of both.
        let (rho, rr) = ambient_factors(35.0);
        assert!(rho < 1.0 && rr < 1.0);
        // Clamped to the range it is believed over.
        assert_eq!(ambient_factors(-60.0), ambient_factors(AMBIENT_RANGE_C.0));
        assert_eq!(ambient_factors(80.0), ambient_factors(AMBIENT_RANGE_C.1));
        // On the forces: aero and rolling scale, inertia and grade do not.
        let g = Glider { mass_kg: 1500.0, rolling_mass_kg: 1500.0, inertial_mass_kg: 1560.0, gravity_mps2: 9.81, air_density_kg_per_m3: 1.2, crr0: 0.008, crr1_s_per_m: 1e-4, cda_m2: 0.7, headwind_mps: 0.0, ambient_c: None };
        let (f20, f0) = (g.forces(20.0, 22.0, 0.2, 3.0, 0.0), g.at_ambient(0.0).forces(20.0, 22.0, 0.2, 3.0, 0.0));
        assert!((f0.aero_n / f20.aero_n - 293.15 / 273.15).abs() < 1e-12);
        assert!((f0.rolling_n / f20.rolling_n - 1.2).abs() < 1e-12);
        assert_eq!((f0.inertia_n, f0.grade_n), (f20.inertia_n, f20.grade_n));
        // Moved from one ambient to another, not corrected twice: 0 °C then 20 °C is the original.
        let back = g.at_ambient(0.0).at_ambient(ROAD_LOAD_REFERENCE_C);
        assert!((back.crr0 - g.crr0).abs() < 1e-15 && (back.air_density_kg_per_m3 - g.air_density_kg_per_m3).abs() < 1e-12);
        assert!((g.at_ambient(-10.0).at_ambient(0.0).crr0 - g.at_ambient(0.0).crr0).abs() < 1e-15);
    }
}
