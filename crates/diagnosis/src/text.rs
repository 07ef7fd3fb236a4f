//! The diagnosis' words and numbers: how a magnitude is rounded and shown,
//! how a validation reads, which effects a verdict and its ties name.

use crate::effects::{EffectKind, Verdict};

/// Decimals for a magnitude of uncertainty `unc` (two significant digits of
/// it; of the magnitude itself when the uncertainty is unknown), 0 to 4.
pub fn digits_for(magnitude: f64, unc: f64) -> usize {
    let r = if unc.is_finite() && unc > 0.0 { unc } else { magnitude.abs() };
    if !(r > 0.0 && r.is_finite()) {
        return 2;
    }
    (1.0 - r.log10().floor()).clamp(0.0, 4.0) as usize
}

/// A number to `d` decimals without a "-0" when it rounds to zero.
pub fn fixed(x: f64, d: usize) -> String {
    let t = format!("{x:.d$}");
    if t.starts_with('-') && t[1..].chars().all(|c| c == '0' || c == '.') {
        t[1..].to_string()
    } else {
        t
    }
}

/// A magnitude without an uncertainty for text (a calibration's constants):
/// three significant digits, no more than 3 decimals.
pub fn magnitude_text(x: f64) -> String {
    let d = if x.abs() >= 100.0 { 0 } else if x.abs() >= 10.0 { 1 } else if x.abs() >= 1.0 { 2 } else { 3 };
    fixed(x, d)
}



/// A percentage as text shows it to 0.1: rounded, and a value that rounds
/// to zero as +0.0, not "−0.0" (a sign the figure does not have).
pub fn shown1(x: f64) -> f64 {
    (x * 10.0).round() / 10.0 + 0.0
}

/// The verdict and its ties as effects (`none` and `unexplained` are none).
pub(crate) fn named_effects(verdict: Verdict, ties: &[EffectKind]) -> Vec<EffectKind> {
    verdict.effect().into_iter().chain(ties.iter().copied()).collect()
}

/// What kind of trip would tell the verdict from its ties, and whether it
/// is the same road driven back (`--validate FILE --way-back`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TieHint {
    pub text: &'static str,
    /// The drive alone, for a driver's sentence ("… would tell them apart").
    pub short: &'static str,
    pub way_back: bool,
}

/// What would tell the chosen effect from its ties (None without ties).
/// Each tie is two effects whose signatures this trip cannot separate; what
/// separates them is physics of another kind of driving:
/// - a headwind against extra rolling resistance or aero drag on steady
///   driving, each nearly a constant extra force there (and the elevation's
///   drift, as slow as what separates them, hides the difference,
///   docs/diagnosis.md): wind turns with the direction of travel, tyres and
///   drag do not;
/// - rolling resistance against aero drag: a force the same at every speed
///   against one growing with its square (Eq 3-1's terms);
/// - mass against the rest: a payload costs energy only while accelerating
///   and climbing (Eq 3-1's inertial and grade terms), and returns part of
///   it downhill and under braking;
/// - an accessory load against the rest: it draws per second, at a
///   standstill too, not per metre;
/// - otherwise (driveline, motor, regen, battery, cold start, fuel
///   cut-off against each other): a trip with other speeds, loads and stops.
pub fn tie_hint(verdict: Verdict, ties: &[EffectKind]) -> Option<TieHint> {
    if ties.is_empty() {
        return None;
    }
    let named = named_effects(verdict, ties);
    let has = |e: EffectKind| named.contains(&e);
    let (wind, tyres, drag) = (has(EffectKind::Headwind), has(EffectKind::RollingResistance), has(EffectKind::AeroDrag));
    let hint = |text: &'static str, short: &'static str| Some(TieHint { text, short, way_back: false });
    if wind && (tyres || drag) {
        return Some(TieHint {
            text: "a log of the same road driven the other way, given as the second trip and marked as the way back, tells them apart: tyres and drag are the same on both, but a headwind becomes a tailwind there, and the two trips fitted together then name the one that fits both",
            short: "the same road driven the other way",
            way_back: true,
        });
    }
    if tyres && drag {
        return hint("a trip at other speeds tells them apart (town and motorway in one log): rolling resistance is the same force at every speed, aero drag grows with the square of the speed", "a drive at other speeds (town and motorway)");
    }
    if has(EffectKind::Mass) {
        return hint("a trip with more starts, hard accelerations or climbs tells them apart: a payload costs energy only while the car speeds up or climbs, and gives part of it back under braking and downhill", "a drive with more starts and climbs");
    }
    if has(EffectKind::AccessoryPower) {
        return hint("a trip with long stops or a slower pace tells them apart: an accessory load draws per second, at a standstill too, not per metre driven", "a drive with long stops");
    }
    hint("a trip with more varied speeds, loads and stops would tell them apart", "a drive with more varied speeds and stops")
}


