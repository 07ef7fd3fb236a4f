//! Sign conventions of logged channels (battery power or current, motor
//! torque), told from the samples that accelerate.

/// The sign of the battery current is judged on samples accelerating harder
/// than this, m/s², ...
const SIGN_ACCEL_MPS2: f64 = 0.3;
/// ... above this speed, m/s, ...
const SIGN_SPEED_MPS: f64 = 2.0;
/// ... when there are at least this many of them with a non-zero product ...
const SIGN_MIN_SAMPLES: usize = 10;
/// ... and one sign outnumbers the other by this factor.
const SIGN_MAJORITY: usize = 2;
/// Acceleration for the sign check is the speed change over ± this, s.
const SIGN_HALF_WINDOW_S: f64 = 0.5;

/// A motor torque logged negative while driving is turned round, with a
/// note: accelerating takes driving torque whatever the road's grade, so
/// the sign of Σ T·a over the moving samples tells the convention.
pub(crate) fn orient_motor_torque(time_s: &[f64], speed_mps: &[f64], tq: &mut [f64], header: &str, notes: &mut Vec<String>) {
    let mut s = 0.0;
    for k in 1..time_s.len().min(speed_mps.len()).min(tq.len()) {
        let dt = time_s[k] - time_s[k - 1];
        if dt > 0.0 && speed_mps[k] > 1.0 {
            s += tq[k] * (speed_mps[k] - speed_mps[k - 1]) / dt;
        }
    }
    if s < 0.0 {
        tq.iter_mut().for_each(|x| *x = -*x);
        notes.push(format!("column `{header}` is negative while accelerating: the motor torque is taken with the opposite sign (positive = driving)"));
    }
}

/// A battery power column that is negative while accelerating is probably
/// logged as positive = charge: said in a note (the column is used as it is).
pub(crate) fn check_battery_sign(time_s: &[f64], speed_mps: &[f64], p: &[f64], header: &str, notes: &mut Vec<String>) {
    let (pos, neg) = signs_while(p, &accelerating(time_s, speed_mps));
    if pos + neg >= SIGN_MIN_SAMPLES && neg > SIGN_MAJORITY * pos {
        notes.push(format!(
            "column `{header}` is negative on {neg} of {} accelerating samples; battery power is taken as positive = discharge: check the logger's sign convention",
            pos + neg
        ));
    }
}

/// Battery voltage × current: the current's sign convention is taken from
/// the samples accelerating hard (the battery discharges there), `p`
/// flipped when it says negative = discharge, and said in a note.
pub(crate) fn orient_battery_current(time_s: &[f64], speed_mps: &[f64], p: &mut [f64], notes: &mut Vec<String>) {
    let (pos, neg) = signs_while(p, &accelerating(time_s, speed_mps));
    if pos + neg < SIGN_MIN_SAMPLES {
        notes.push(format!("too few accelerating samples ({}) to tell the sign convention of the battery current: taken as positive = discharge", pos + neg));
    } else if neg > SIGN_MAJORITY * pos {
        for x in p.iter_mut() {
            *x = -*x;
        }
        notes.push(format!("battery current is negative while accelerating: taken as negative = discharge ({neg} of {} accelerating samples)", pos + neg));
    } else if pos > SIGN_MAJORITY * neg {
        notes.push(format!("battery current is positive while accelerating: taken as positive = discharge ({pos} of {} accelerating samples)", pos + neg));
    } else {
        notes.push(format!("the sign convention of the battery current is unclear (positive on {pos} of {} accelerating samples): taken as positive = discharge", pos + neg));
    }
}

/// Whether each sample accelerates (speed change over about ±0.5 s, or over
/// the neighbours on coarser logs) harder than 0.3 m/s² above 2 m/s.
pub(super) fn accelerating(t: &[f64], v: &[f64]) -> Vec<bool> {
    let n = t.len().min(v.len());
    let mut out = vec![false; n];
    let (mut lo, mut hi) = (0usize, 0usize);
    for k in 0..n {
        while lo < k && t[k] - t[lo] > SIGN_HALF_WINDOW_S {
            lo += 1;
        }
        hi = hi.max(k);
        while hi + 1 < n && t[hi + 1] - t[k] <= SIGN_HALF_WINDOW_S {
            hi += 1;
        }
        let a = if lo == k { k.saturating_sub(1) } else { lo };
        let b = if hi == k { (k + 1).min(n - 1) } else { hi };
        if b > a && t[b] > t[a] {
            let acc = (v[b] - v[a]) / (t[b] - t[a]);
            out[k] = acc > SIGN_ACCEL_MPS2 && v[k] > SIGN_SPEED_MPS;
        }
    }
    out
}

/// How many accelerating samples have a positive and a negative value.
fn signs_while(p: &[f64], accel: &[bool]) -> (usize, usize) {
    let (mut pos, mut neg) = (0, 0);
    for (x, a) in p.iter().zip(accel) {
        if *a {
            if *x > 0.0 {
                pos += 1;
            } else if *x < 0.0 {
                neg += 1;
            }
        }
    }
    (pos, neg)
}
