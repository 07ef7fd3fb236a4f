//! Glider model (thesis 3.2): the tractive force and power at the wheels for
//! one constant-acceleration segment, from mass, EPA road-load coefficients
//! and grade. Knows no powertrain.

use crate::error::Result;
use crate::units::*;
use crate::vehicle::{check, lbf_per_mph_to_si, GliderSpec};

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
        Ok(Glider {
            mass_kg,
            rolling_mass_kg,
            inertial_mass_kg: mass_kg * k_inertia,
            gravity_mps2: g,
            air_density_kg_per_m3: rho,
            crr0: a_n / (etw_kg * g),
            crr1_s_per_m: b / (etw_kg * g),
            cda_m2: if rho > 0.0 { c / (0.5 * rho) } else { 0.0 },
            headwind_mps: 0.0,
        })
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
