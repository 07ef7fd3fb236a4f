//! Driveline (3.3.2): drive axle, final drive and drive shaft. The thesis
//! form loses a constant torque at the drive shaft (Eq 3-26, 3-27); the
//! default form loses a share of the power transmitted at the gear meshes
//! (`model::DRIVELINE_MESH_EFFICIENCY`), the spin losses being in EPA's
//! coast-down coefficients already.

use crate::error::{Error, Result};
use crate::model::{Form, DRIVELINE_MESH_EFFICIENCY};
use crate::units::*;
use crate::error::check;
use ecoroute_spec::vehicle::DrivelineSpec;

#[derive(Debug, Clone, PartialEq)]
pub struct Driveline {
    pub wheel_radius_m: f64,
    pub final_drive: f64,
    /// Drive-shaft rpm per mph (Eq 3-25, with the mph conversion the printed
    /// equation omits: 60·FD/(2π·r_w) is rpm per m/s).
    pub n_per_v_rpm_per_mph: f64,
    /// T_DL,loss (Eq 3-26): 1.2 % of max motor torque (electrified) or 7 % of
    /// max engine torque (conventional).
    pub torque_loss_nm: f64,
    /// Loss per watt transmitted, either way (0 in the thesis form).
    pub mesh_loss_fraction: f64,
}

impl Driveline {
    pub fn from_spec(ctx: &str, s: &DrivelineSpec, motor_max_torque_nm: Option<f64>, engine_max_torque_nm: Option<f64>, form: Form) -> Result<Driveline> {
        let f = |name: &str, v: Option<f64>, lo: f64, hi: f64| -> Result<Option<f64>> {
            v.map(|x| check(ctx, &format!("driveline.{name}"), x, lo, hi)).transpose()
        };
        let r = f("wheel_radius_m", s.wheel_radius_m, 0.05, 2.0)?;
        let fd = f("final_drive", s.final_drive, 0.1, 30.0)?;
        let nv = f("n_per_v_rpm_per_mph", s.n_per_v_rpm_per_mph, 0.1, 1000.0)?;
        // shaft rpm per mph = FD / r_w · (m/s per mph) · (rpm per rad/s)
        let k = MPS_PER_MPH * 30.0 / std::f64::consts::PI;
        let (r, fd, nv) = match (r, fd, nv) {
            (Some(r), Some(fd), None) => (r, fd, fd / r * k),
            (Some(r), None, Some(nv)) => (r, nv * r / k, nv),
            (None, Some(fd), Some(nv)) => (fd * k / nv, fd, nv),
            (Some(r), Some(fd), Some(nv)) => {
                let implied = fd / r * k;
                if (implied - nv).abs() > 0.02 * nv {
                    return Err(Error::field(ctx, "driveline.n_per_v_rpm_per_mph", format!(
                        "{nv} disagrees with wheel_radius_m and final_drive, which give {implied:.2} rpm/mph; give only two of the three")));
                }
                (r, fd, nv)
            }
            _ => return Err(Error::field(ctx, "driveline", "give two of wheel_radius_m, final_drive and n_per_v_rpm_per_mph")),
        };
        let default_loss = match (form, motor_max_torque_nm, engine_max_torque_nm) {
            (Form::Default, _, _) => 0.0,
            (Form::Thesis, Some(tm), _) => 0.012 * tm,
            (Form::Thesis, None, Some(te)) => 0.07 * te,
            (Form::Thesis, None, None) => 0.0,
        };
        let torque_loss_nm = f("torque_loss_nm", s.torque_loss_nm, 0.0, 1000.0)?.unwrap_or(default_loss);
        let mesh_loss_fraction = match form {
            Form::Thesis => 0.0,
            Form::Default => 1.0 - DRIVELINE_MESH_EFFICIENCY,
        };
        Ok(Driveline { wheel_radius_m: r, final_drive: fd, n_per_v_rpm_per_mph: nv, torque_loss_nm, mesh_loss_fraction })
    }

    /// Drive-shaft speed from vehicle speed (Eq 3-22, 3-24), rad/s.
    #[inline]
    pub fn shaft_speed_rad_s(&self, v_mps: f64) -> f64 {
        self.final_drive * v_mps / self.wheel_radius_m
    }

    /// Power lost when `transmitted_w` (either sign, at the wheels' side) is
    /// transmitted at shaft speed `shaft_rad_s` (Eq 3-27 plus the mesh loss), W.
    #[inline]
    pub fn loss_w(&self, shaft_rad_s: f64, transmitted_w: f64) -> f64 {
        self.torque_loss_nm * shaft_rad_s + self.mesh_loss_fraction * transmitted_w.abs()
    }
}
