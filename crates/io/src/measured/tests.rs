use super::*;
use crate::units::{MPS_PER_MPH, NM_PER_LBF_FT};

fn err(file: &str, text: &str) -> String {
    parse(file, text).unwrap_err().to_string()
}

fn approx(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol
}

/// A 1 Hz trip: accelerate at 0.5 m/s² for 20 s, cruise, brake; the power
/// follows the acceleration (plus a base load), so its sign is known.
fn synthetic(sep: char, current_sign: f64) -> String {
    let mut s = format!("time_s{sep}speed_mps{sep}battery_voltage_v{sep}battery_current_a\n");
    for k in 0..60 {
        let v = if k <= 20 { 0.5 * k as f64 } else if k <= 40 { 10.0 } else { 10.0 - 0.5 * (k - 40) as f64 };
        let a = if (1..=20).contains(&k) { 0.5 } else if k > 40 { -0.5 } else { 0.0 };
        let p = 1500.0 * a * v + 500.0; // W
        let i = current_sign * p / 350.0;
        s.push_str(&format!("{k}{sep}{v}{sep}350{sep}{i}\n"));
    }
    s
}

#[test]
fn plain_headers_and_units() {
    let t = parse("runs/trip1.csv", "time_s,speed_kmh,grade_pct,ambient_c,battery_power_kw,soc_pct\n0,0,1,20,1,90\n1,36,2,21,-2,89.5\n").unwrap();
    assert_eq!(t.name, "trip1");
    assert!(approx(t.speed_mps[1], 10.0, 1e-12));
    assert_eq!(t.grade_pct, Some(vec![1.0, 2.0]));
    assert_eq!(t.ambient_c, Some(vec![20.0, 21.0]));
    assert_eq!(t.battery_power_w, Some(vec![1000.0, -2000.0]));
    assert_eq!(t.soc_pct, Some(vec![90.0, 89.5]));
    assert!(t.ignored.is_empty());
    assert_eq!(t.columns[1], Column { header: "speed_kmh".into(), quantity: "speed".into(), unit: "km/h".into() });

    let t = parse("x.csv", "time_s,speed_kph,battery_power_w\n0,0,5\n1,18,5\n").unwrap();
    assert!(approx(t.speed_mps[1], 5.0, 1e-12));
    assert_eq!(t.battery_power_w, Some(vec![5.0, 5.0]));

    let t = parse("x.csv", "time_s,speed_mph,elevation_ft,ambient_f,fuel_rate_gps\n0,0,0,32,1\n1,10,100,212,2\n").unwrap();
    assert!(approx(t.speed_mps[1], 4.4704, 1e-12));
    assert!(approx(t.elevation_m.as_ref().unwrap()[1], 30.48, 1e-12));
    let amb = t.ambient_c.as_ref().unwrap();
    assert!(approx(amb[0], 0.0, 1e-12) && approx(amb[1], 100.0, 1e-12), "{amb:?}");
    assert_eq!(t.fuel, Some(FuelChannel::MassGps(vec![1.0, 2.0])));

    let t = parse("x.csv", "time_s,speed_mps,elevation_m,fuel_rate_ccps\n0,1,500,0.5\n1,2,501,0.7\n").unwrap();
    assert_eq!(t.fuel, Some(FuelChannel::VolumeCcps(vec![0.5, 0.7])));
    assert_eq!(t.elevation_m, Some(vec![500.0, 501.0]));
    let t = parse("x.csv", "time_s,speed_mps,fuel_flow_ccps\n0,1,0.5\n1,2,0.7\n").unwrap();
    assert_eq!(t.fuel, Some(FuelChannel::VolumeCcps(vec![0.5, 0.7])));
    let t = parse("x.csv", "time_s,speed_mps,fuel_power_kw\n0,1,20\n1,2,30\n").unwrap();
    assert_eq!(t.fuel, Some(FuelChannel::PowerW(vec![20e3, 30e3])));
    let t = parse("x.csv", "time_s,speed_mps,battery_voltage_v,battery_current_a\n0,1,300,10\n1,2,300,10\n").unwrap();
    assert_eq!(t.battery_power_w, Some(vec![3000.0, 3000.0]));
}

#[test]
fn bracketed_headers_and_aliases() {
    let text = "Time [s],Velocity [km/h],Altitude [m],Outside Temp [°F],Battery SOC [%],Batt Pwr [kW]\n0,0,10,50,80,1\n1,72,11,59,79,2\n";
    let t = parse("b.csv", text).unwrap();
    assert!(approx(t.speed_mps[1], 20.0, 1e-12));
    assert_eq!(t.elevation_m, Some(vec![10.0, 11.0]));
    let amb = t.ambient_c.unwrap();
    assert!(approx(amb[0], 10.0, 1e-12) && approx(amb[1], 15.0, 1e-12));
    assert_eq!(t.soc_pct, Some(vec![80.0, 79.0]));
    assert_eq!(t.battery_power_w, Some(vec![1000.0, 2000.0]));

    let t = parse("d.txt", "Time[s],Eng_FuelFlow_Direct_DI[ccps],Dyno_Spd[mph]\n-0.0,0.0,0.0\n1.0,0.004,1.0\n").unwrap();
    assert_eq!(t.name, "d");
    assert_eq!(t.fuel, Some(FuelChannel::VolumeCcps(vec![0.0, 0.004])));
    assert!(approx(t.speed_mps[1], MPS_PER_MPH, 1e-15));
    assert_eq!(t.time_s, vec![0.0, 1.0]);

    // Other spellings: spd, vehicle speed in m/s, elevation, ambient in K, camelCase compounds.
    let t = parse("c.csv", "t [ms],VehSpd [m/s],GPS Elevation [ft],AmbTemp [K],FuelRate [g/s]\n0,1,0,273.15,1\n500,2,10,283.15,1\n").unwrap();
    assert_eq!(t.time_s, vec![0.0, 0.5]);
    assert_eq!(t.speed_mps, vec![1.0, 2.0]);
    assert!(approx(t.elevation_m.as_ref().unwrap()[1], 3.048, 1e-12));
    assert!(approx(t.ambient_c.as_ref().unwrap()[1], 10.0, 1e-9));
    let t = parse("c.csv", "elapsed_time_min,speed_km_h,slope_pct,temperature_degc,fuel_rate_l_h\n0,0,1,20,3.6\n1,36,1,20,3.6\n").unwrap();
    assert_eq!(t.time_s, vec![0.0, 60.0]);
    assert!(approx(t.speed_mps[1], 10.0, 1e-12));
    assert_eq!(t.grade_pct, Some(vec![1.0, 1.0]));
    assert_eq!(t.ambient_c, Some(vec![20.0, 20.0]));
    assert!(t.fuel.as_ref().unwrap().values().iter().all(|&f| approx(f, 1.0, 1e-12)));
    // A bare `speed` is m/s, with a note.
    let t = parse("c.csv", "time,speed,battery_power_w\n0,0,1\n1,3,1\n").unwrap();
    assert_eq!(t.speed_mps, vec![0.0, 3.0]);
    assert!(t.notes.iter().any(|n| n.contains("`speed` gives no unit") && n.contains("m/s")), "{:?}", t.notes);
}

#[test]
fn degree_sign_in_any_encoding() {
    for deg in ["°", "Â°", "º", "\u{fffd}", "deg", " deg ", "˚"] {
        let text = format!("Time [s];Velocity [km/h];Ambient Temperature [{deg}C];Battery Power [kW]\n0;0;21.5;1\n1;10;22;1\n");
        let t = parse("a.csv", &text).unwrap();
        assert_eq!(t.ambient_c, Some(vec![21.5, 22.0]), "{deg}");
        assert_eq!(t.columns[2].unit, "°C");
    }
    // Latin-1 bytes: 0xB0 is the degree sign.
    let mut bytes = b"Time [s];Velocity [km/h];Ambient Temperature [".to_vec();
    bytes.push(0xB0);
    bytes.extend_from_slice(b"C];Battery Power [W]\n0;0;5;1\n1;1;6;1\n");
    let (text, latin1) = text_from_bytes(&bytes);
    assert!(latin1 && text.contains("[°C]"));
    let t = parse_bytes("a.csv", &bytes).unwrap();
    assert_eq!(t.ambient_c, Some(vec![5.0, 6.0]));
    // Read correctly: a quiet fact, not a note.
    assert_eq!(t.facts, [LATIN1_FACT], "{:?}", t.facts);
    assert!(!t.notes.iter().any(|n| n.contains("Latin-1") || n.contains("UTF-8")), "{:?}", t.notes);
    assert!(parse_bytes("a.csv", "time_s,speed_mps,battery_power_w\n0,0,1\n1,1,1\n".as_bytes()).unwrap().facts.is_empty());
    let (text, latin1) = text_from_bytes("\u{feff}a,b".as_bytes());
    assert!(!latin1 && text == "a,b");
}

#[test]
fn tum_headers_are_not_mistaken() {
    let head = "Time [s];Velocity [km/h];Elevation [m];Throttle [%];Motor Torque [Nm];Longitudinal Acceleration [m/s^2];Regenerative Braking Signal ;Battery Voltage [V];Battery Current [A];Battery Temperature [°C];max. Battery Temperature [°C];SoC [%];displayed SoC [%];min. SoC [%];max. SoC [%);Heating Power CAN [kW];Heating Power LIN [W];Requested Heating Power [W];AirCon Power [kW];Heater Signal;Heater Voltage [V];Heater Current [A];Ambient Temperature [°C];Ambient Temperature Sensor [°C];Coolant Volume Flow +500 [l/h];Cabin Temperature Sensor [°C];Temperature Vent right [°C] ";
    let n = head.split(';').count();
    let row = |t: f64, v: f64, i: f64| {
        let mut cells = vec!["1".to_string(); n];
        cells[0] = t.to_string();
        cells[1] = v.to_string();
        cells[7] = "380".into();
        cells[8] = i.to_string();
        cells[11] = "63.4".into();
        cells[12] = "72".into();
        cells[22] = "30".into();
        cells[23] = "31".into();
        cells.join(";")
    };
    let mut text = format!("{head}\n");
    for k in 0..30 {
        text.push_str(&row(k as f64 * 0.1, 10.0 + 3.6 * k as f64 * 0.1, -20.0));
        text.push('\n');
    }
    let t = parse("TripX.csv", &text).unwrap();
    let used: Vec<(&str, &str)> = t.columns.iter().map(|c| (c.header.as_str(), c.quantity.as_str())).collect();
    assert_eq!(
        used,
        vec![
            ("Time [s]", "time"),
            ("Velocity [km/h]", "speed"),
            ("Elevation [m]", "elevation"),
            ("Motor Torque [Nm]", "motor_torque"),
            ("Battery Voltage [V]", "battery_voltage"),
            ("Battery Current [A]", "battery_current"),
            ("SoC [%]", "soc"),
            ("Ambient Temperature [°C]", "ambient"),
        ]
    );
    for h in ["displayed SoC [%]", "Ambient Temperature Sensor [°C]", "Heating Power CAN [kW]", "AirCon Power [kW]", "Requested Heating Power [W]", "Heater Voltage [V]", "Heater Current [A]", "min. SoC [%]", "Battery Temperature [°C]", "Regenerative Braking Signal"] {
        assert!(t.ignored.iter().any(|i| i == h), "{h} not in {:?}", t.ignored);
    }
    assert_eq!(t.ignored.len(), n - 8);
    assert_eq!(t.soc_pct.as_ref().unwrap()[0], 63.4);
    assert_eq!(t.ambient_c.as_ref().unwrap()[0], 30.0);
    // Current negative while accelerating: flipped.
    assert!(t.battery_power_w.as_ref().unwrap().iter().all(|&p| approx(p, 7600.0, 1e-9)));
    assert!(t.notes.iter().any(|n| n.starts_with("battery current is negative while accelerating: taken as negative = discharge")), "{:?}", t.notes);
}

#[test]
fn separators_and_decimal_commas() {
    for sep in [',', ';', '\t'] {
        let t = parse("s.csv", &synthetic(sep, 1.0)).unwrap();
        assert_eq!(t.len(), 60, "{sep:?}");
        assert!(t.notes.iter().all(|n| !n.contains("decimal")));
    }
    let t = parse("s.csv", "\"Time [s]\";\"Speed [km/h]\";\"Battery Power [kW]\"\n0;0,0;1,5\n0,5;3,6;-2\n").unwrap();
    assert_eq!(t.time_s, vec![0.0, 0.5]);
    assert!(approx(t.speed_mps[1], 1.0, 1e-12));
    assert_eq!(t.battery_power_w, Some(vec![1500.0, -2000.0]));
    assert!(t.notes.iter().any(|n| n.contains("decimal commas")), "{:?}", t.notes);
    let t = parse("s.csv", "time_s\tspeed_mps\tbattery_power_w\n0\t0,5\t1\n1\t1,5\t1\n").unwrap();
    assert_eq!(t.speed_mps, vec![0.5, 1.5]);
    // Quoted cells may hold the separator.
    let t = parse("s.csv", "time_s,speed_mps,note,battery_power_w\n0,0,\"a, b\",1\n1,1,\"c\",2\n").unwrap();
    assert_eq!(t.battery_power_w, Some(vec![1.0, 2.0]));
    assert_eq!(t.ignored, vec!["note".to_string()]);
    // With `,` a decimal comma is a cell count problem, not a number.
    let e = err("s.csv", "time_s,speed_mps,battery_power_w\n0,0,1\n1,1,5,2\n");
    assert!(e.contains("line 3") && e.contains("expected 3 values"), "{e}");
}

#[test]
fn comments_names_blank_lines_duplicates() {
    let text = "# logged by X\n# name: Morning run\n\ntime_s,speed_mps,speed_kmh,fuel_rate_gps,fuel_rate_ccps,Gear\n# a comment between rows\n0,0,0,1,2,D\n\n1,1,3.6,1,2,D\n,,,,,\n";
    let t = parse("dir\\f.csv", text).unwrap();
    assert_eq!(t.name, "Morning run");
    assert_eq!(t.len(), 2);
    assert_eq!(t.ignored, vec!["speed_kmh".to_string(), "fuel_rate_ccps".to_string(), "Gear".to_string()]);
    assert_eq!(t.fuel, Some(FuelChannel::MassGps(vec![1.0, 1.0])));
    assert!(t.notes.iter().any(|n| n.contains("two fuel columns")));
    let t = parse("dir\\f.csv", "time_s,speed_mps,battery_power_w\n5,0,1\n6,0,1\n").unwrap();
    assert_eq!(t.name, "f");
    assert_eq!(t.time_s, vec![0.0, 1.0]);
}

#[test]
fn empty_cells_in_slow_channels_take_the_previous_value() {
    let t = parse("g.csv", "time_s;speed_mps;soc_pct;ambient_c;battery_power_w\n0;0;;20;1\n1;1;80;;1\n2;1;;;1\n").unwrap();
    assert_eq!(t.soc_pct, Some(vec![80.0; 3]));
    assert_eq!(t.ambient_c, Some(vec![20.0; 3]));
    assert!(t.notes.iter().any(|n| n == "column `soc_pct`: 2 empty cells (the first on line 2) take the previous value"), "{:?}", t.notes);
    let t = parse("g.csv", "time_s,speed_mps,elevation_m,battery_power_w\n0,0,,1\n1,1,,1\n").unwrap();
    assert_eq!(t.elevation_m, None);
    assert_eq!(t.ignored, vec!["elevation_m".to_string()]);
    assert!(t.columns.iter().all(|c| c.quantity != "elevation"));
    assert!(t.notes.iter().any(|n| n.contains("empty on every row")));
    let e = err("g.csv", "time_s,speed_mps,battery_power_w\n0,0,1\n1,1,\n");
    assert_eq!(e, "g.csv: line 3: column `battery_power_w`: expected a number, got \"\"");
    let e = err("g.csv", "time_s,speed_mps,soc_pct,battery_power_w\n0,0,80,1\n1,1,x,1\n");
    assert!(e.starts_with("g.csv: line 3: column `soc_pct`: expected a number"), "{e}");
}

#[test]
fn battery_power_wins_over_voltage_and_current() {
    let t = parse("p.csv", "time_s,speed_mps,battery_voltage_v,battery_power_kw\n0,0,300,1\n1,1,300,2\n").unwrap();
    assert_eq!(t.battery_power_w, Some(vec![1000.0, 2000.0]));
    assert_eq!(t.ignored, vec!["battery_voltage_v".to_string()]);
}

#[test]
fn sign_detection_both_ways() {
    let pos = parse("s.csv", &synthetic(',', 1.0)).unwrap();
    let neg = parse("s.csv", &synthetic(',', -1.0)).unwrap();
    let (p, n) = (pos.battery_power_w.as_ref().unwrap(), neg.battery_power_w.as_ref().unwrap());
    for k in 0..p.len() {
        assert!(approx(p[k], n[k], 1e-9), "{k}: {} vs {}", p[k], n[k]);
    }
    assert!(p[5] > 0.0);
    assert!(pos.notes.iter().any(|n| n.contains("positive while accelerating")), "{:?}", pos.notes);
    assert!(neg.notes.iter().any(|n| n.contains("battery current is negative while accelerating: taken as negative = discharge")), "{:?}", neg.notes);
    // Standing still: nothing to tell by; the sign is kept, with a note.
    let t = parse("s.csv", "time_s,speed_mps,battery_voltage_v,battery_current_a\n0,0,300,-1\n1,0,300,-1\n2,0,300,-1\n").unwrap();
    assert_eq!(t.battery_power_w, Some(vec![-300.0; 3]));
    assert!(t.notes.iter().any(|n| n.contains("too few accelerating samples")), "{:?}", t.notes);
    // A logged battery power is never flipped, but a suspicious sign is noted.
    let text = synthetic(',', -1.0).replace("battery_voltage_v,battery_current_a", "x,battery_power_w");
    let t = parse("s.csv", &text).unwrap();
    assert!(t.battery_power_w.as_ref().unwrap()[5] < 0.0);
    assert!(t.notes.iter().any(|n| n.contains("check the logger's sign convention")), "{:?}", t.notes);
}

#[test]
fn small_negative_speed_is_clamped() {
    let t = parse("n.csv", "time_s,speed_mps,battery_power_w\n0,-0.3,1\n1,2,1\n").unwrap();
    assert_eq!(t.speed_mps, vec![0.0, 2.0]);
    assert!(t.notes.iter().any(|n| n.contains("slightly negative")));
    let e = err("n.csv", "time_s,speed_kmh,battery_power_w\n0,0,1\n1,-3,1\n");
    assert!(e.starts_with("n.csv: line 3: column `speed_kmh`:") && e.contains("negative"), "{e}");
}

#[test]
fn distance_is_trapezoidal() {
    let t = parse("d.csv", "time_s,speed_mps,battery_power_w\n0,0,1\n2,10,1\n3,10,1\n").unwrap();
    assert_eq!(t.distance_m(), vec![0.0, 10.0, 20.0]);
}

#[test]
fn grade_from_quantised_elevation() {
    // 10 m/s on a steady 5 % climb for 20 km, elevation logged in whole
    // metres, with a 60 s stop in the middle.
    let mut text = String::from("time_s,speed_mps,elevation_m,battery_power_w\n");
    let (mut x, mut v_prev) = (0.0f64, 10.0);
    for k in 0..2100 {
        let v = if (1000..1060).contains(&k) { 0.0 } else { 10.0 };
        if k > 0 {
            x += 0.5 * (v_prev + v);
        }
        text.push_str(&format!("{k},{v},{},1\n", (500.0 + 0.05 * x).floor()));
        v_prev = v;
    }
    let trip = parse("g.csv", &text).unwrap();
    let xs = trip.distance_m();
    let total = *xs.last().unwrap();
    for window in [100.0, 150.0, 200.0] {
        let g = trip.grade_series_pct(window);
        assert_eq!(g.len(), trip.len());
        for k in 0..g.len() {
            if xs[k] >= window && xs[k] <= total - window {
                assert!(approx(g[k], 5.0, 0.3), "window {window}: sample {k} at {} m: {} %", xs[k], g[k]);
            }
        }
    }
    // Standing still: the last moving value.
    let g = trip.grade_series_pct(150.0);
    assert_eq!(g[1030], g[999]);
    // A grade column is used as given, clamped; neither gives zeros.
    let t = parse("g.csv", "time_s,speed_mps,grade_pct,battery_power_w\n0,1,2,1\n1,1,45,1\n").unwrap();
    assert_eq!(t.grade_series_pct(150.0), vec![2.0, 30.0]);
    let t = parse("g.csv", "time_s,speed_mps,battery_power_w\n0,1,1\n1,1,1\n").unwrap();
    assert_eq!(t.grade_series_pct(150.0), vec![0.0, 0.0]);
    // A steep, short ramp is clamped; a bad window falls back to the default.
    let t = parse("g.csv", "time_s,speed_mps,elevation_m,battery_power_w\n0,1,0,1\n1,1,1,1\n2,1,2,1\n").unwrap();
    assert_eq!(t.grade_series_pct(f64::NAN), vec![30.0; 3]);
}

#[test]
fn errors_name_file_line_and_column() {
    let e = err("b.csv", "time_s,speed_mps,battery_power_w\n0,0,1\n1,abc,1\n");
    assert_eq!(e, "b.csv: line 3: column `speed_mps`: expected a number, got \"abc\"");
    let e = err("b.csv", "time_s,speed_mps,battery_power_w\n0,0,1\n1,1,NaN\n");
    assert_eq!(e, "b.csv: line 3: column `battery_power_w`: expected a number, got \"NaN\"");
    let e = err("b.csv", "time_s,speed_mps,battery_power_w\n0,0,1\n1,1,inf\n");
    assert!(e.contains("line 3") && e.contains("`battery_power_w`") && e.contains("\"inf\""), "{e}");
    let e = err("b.csv", "time_s,speed_mps,battery_power_w\n0,0,1\n1,,1\n");
    assert!(e.contains("line 3") && e.contains("got \"\""), "{e}");
    let e = err("b.csv", "time_s;speed_mps;battery_power_w\n0;0;1\n1;1\n");
    assert!(e.starts_with("b.csv: line 3:") && e.contains("expected 3 values"), "{e}");
    let e = err("b.csv", "time_s,speed_mps,battery_power_w\n0,0,1\n1,1,1\n1,1,1\n");
    assert!(e.starts_with("b.csv: line 4: column `time_s`:") && e.contains("increase"), "{e}");
    let e = err("b.csv", "time_s,speed_mps,battery_power_w\n0,0,1\n1,1,1\n0.5,1,1\n");
    assert!(e.starts_with("b.csv: line 4:") && e.contains("increase"), "{e}");
    let e = err("b.csv", "");
    assert!(e.contains("b.csv") && e.contains("empty"), "{e}");
    let e = err("b.csv", "time_s,speed_mps,battery_power_w\n");
    assert!(e.contains("line 1") && e.contains("no data rows"), "{e}");
    let e = err("b.csv", "time_s,speed_mps,battery_power_w\n0,0,1\n");
    assert!(e.contains("line 2") && e.contains("one data row"), "{e}");
    let e = err("b.csv", "time_s\n0\n");
    assert!(e.contains("line 1") && e.contains("single column"), "{e}");
    let e = err("b.csv", "a,b\0,c\n");
    assert!(e.contains("NUL"), "{e}");
}

#[test]
fn missing_channels_are_listed() {
    let e = err("m.csv", "time_s,speed_mps,Heater Power [kW],motor_speed_rpm\n0,0,1,0\n");
    assert!(e.starts_with("m.csv: line 1: missing an energy channel"), "{e}");
    assert!(e.contains("`time_s` as time") && e.contains("`speed_mps` as speed") && e.contains("`Heater Power [kW]`") && e.contains("fuel_rate_gps"), "{e}");
    let e = err("m.csv", "Zeit,speed_mps,battery_power_w\n0,0,1\n");
    assert!(e.contains("missing time") && e.contains("`Zeit`"), "{e}");
    let e = err("m.csv", "time_s,Speed [furlong/h],battery_power_w\n0,0,1\n");
    assert!(e.contains("missing speed") && e.contains("unit `furlong/h` is not understood"), "{e}");
    let e = err("m.csv", "time_s,speed_mps,battery_power\n0,0,1\n");
    assert!(e.contains("missing an energy channel") && e.contains("`battery_power` looks like battery_power but gives no unit"), "{e}");
    let e = err("m.csv", "time_s,speed_mps,Battery Voltage [V]\n0,0,1\n");
    assert!(e.starts_with("m.csv: line 1:") && e.contains("no battery current column"), "{e}");
    let e = err("m.csv", "time_s,speed_mps,battery_current_a\n0,0,1\n");
    assert!(e.contains("no battery voltage column") && e.contains("`battery_current_a`"), "{e}");
}

#[test]
fn limits() {
    let big = "x".repeat(MAX_FILE_BYTES + 1);
    assert!(err("l.csv", &big).contains("limit"));
    assert!(parse_bytes("l.csv", big.as_bytes()).unwrap_err().to_string().contains("limit"));
}

#[test]
fn motor_torque_is_read_by_name_and_unit_and_oriented() {
    // The TU Munich header, N·m written out, lbf·ft, a suffix unit.
    for (h, scale) in [("Motor Torque [Nm]", 1.0), ("motor torque (N·m)", 1.0), ("EM_Trq [lbf·ft]", NM_PER_LBF_FT), ("motor_torque_nm", 1.0), ("MotorTorque", 1.0)] {
        let t = parse("q.csv", &format!("time_s,speed_mps,battery_power_kw,{h}\n0,0,1,0\n1,2,5,100\n2,4,5,100\n3,4,1,10\n")).unwrap();
        let tq = t.motor_torque_nm.as_ref().unwrap_or_else(|| panic!("{h}: {:?}", t.ignored));
        assert!(approx(tq[1], 100.0 * scale, 1e-9), "{h}: {tq:?}");
        assert!(t.columns.iter().any(|c| c.quantity == "motor_torque"), "{h}");
    }
    // An engine's or a wheel's torque is not the motor's; nor is the motor's speed.
    for h in ["Engine Torque [Nm]", "Wheel Torque [Nm]", "torque_nm", "Motor Speed [rpm]"] {
        let t = parse("q.csv", &format!("time_s,speed_mps,battery_power_kw,{h}\n0,0,1,0\n1,2,5,100\n")).unwrap();
        assert!(t.motor_torque_nm.is_none() && t.ignored.iter().any(|i| i == h), "{h}");
    }
    // Logged negative while accelerating: turned round, with a note.
    let t = parse("q.csv", "time_s,speed_mps,battery_power_kw,motor_torque_nm\n0,0,1,0\n1,2,5,-100\n2,4,5,-100\n3,4,1,-10\n4,2,-3,50\n").unwrap();
    assert_eq!(t.motor_torque_nm.as_deref(), Some(&[0.0, 100.0, 100.0, 10.0, -50.0][..]));
    assert!(t.notes.iter().any(|n| n.contains("opposite sign")), "{:?}", t.notes);
    // A unit that is not a torque's is refused by name.
    let t = parse("q.csv", "time_s,speed_mps,battery_power_kw,Motor Torque [kW]\n0,0,1,0\n1,2,5,100\n").unwrap();
    assert!(t.motor_torque_nm.is_none() && t.notes.iter().any(|n| n.contains("N·m or lbf·ft")), "{:?}", t.notes);
    // Written and read back; kept by a join of trips that all have it.
    let back = parse("q.csv", &t2().to_csv(&[])).unwrap();
    assert_eq!(back.motor_torque_nm, t2().motor_torque_nm);
    let j = MeasuredTrip::join(&[t2(), t2()]).unwrap();
    assert_eq!(j.motor_torque_nm.map(|v| v.len()), Some(2 * t2().len()));
    let mut without = t2();
    without.motor_torque_nm = None;
    let j = MeasuredTrip::join(&[t2(), without]).unwrap();
    assert!(j.motor_torque_nm.is_none() && j.notes.iter().any(|n| n.contains("motor torque left out")), "{:?}", j.notes);
}

#[test]
fn engine_speed_is_read_by_name_and_unit() {
    let rad = crate::units::rad_per_s(1.0);
    // OBD and CAN spellings, rpm written several ways, rad/s, a bare `RPM`.
    for (h, scale) in [
        ("Engine Speed [rpm]", rad),
        ("engine_speed_rpm", rad),
        ("EngineRPM", rad),
        ("Eng_Spd [1/min]", rad),
        ("engine_rpm", rad),
        ("RPM", rad),
        ("OBD Engine RPM", rad),
        ("crankshaft speed [rad/s]", 1.0),
    ] {
        let t = parse("e.csv", &format!("time_s,speed_mps,fuel_rate_gps,{h}\n0,0,0.2,650\n1,2,1,1200\n2,4,1,1500\n")).unwrap();
        let w = t.engine_speed_rad_s.as_ref().unwrap_or_else(|| panic!("{h}: {:?} {:?}", t.ignored, t.notes));
        assert!(approx(w[1], 1200.0 * scale, 1e-9), "{h}: {w:?}");
        assert!(t.columns.iter().any(|c| c.quantity == "engine_speed"), "{h}");
    }
    // A motor's or a wheel's speed is not the engine's; the vehicle speed stays the speed.
    for h in ["Motor Speed [rpm]", "Wheel Speed [rpm]"] {
        let t = parse("e.csv", &format!("time_s,speed_mps,fuel_rate_gps,{h}\n0,0,0.2,650\n1,2,1,1200\n")).unwrap();
        assert!(t.engine_speed_rad_s.is_none() && t.ignored.iter().any(|i| i == h), "{h}");
    }
    // No unit: rpm, with a note; a unit that is not a speed's: refused by name.
    let t = parse("e.csv", "time_s,speed_mps,fuel_rate_gps,engine speed\n0,0,0.2,650\n1,2,1,1200\n").unwrap();
    assert!(approx(t.engine_speed_rad_s.as_ref().unwrap()[1], 1200.0 * rad, 1e-9));
    assert!(t.notes.iter().any(|n| n.contains("engine_speed taken as rpm")), "{:?}", t.notes);
    let t = parse("e.csv", "time_s,speed_mps,fuel_rate_gps,Engine Speed [km/h]\n0,0,0.2,650\n1,2,1,1200\n").unwrap();
    assert!(t.engine_speed_rad_s.is_none() && t.notes.iter().any(|n| n.contains("rpm (1/min) or rad/s")), "{:?}", t.notes);
    // Negative, or beyond any engine (a unit mistake): an error naming the line and the value.
    let e = err("e.csv", "time_s,speed_mps,fuel_rate_gps,engine_speed_rpm\n0,0,0.2,650\n1,2,1,-5\n");
    assert!(e.starts_with("e.csv: line 3:") && e.contains("engine speed -5 rpm") && e.contains("0…20000 rpm"), "{e}");
    let e = err("e.csv", "time_s,speed_mps,fuel_rate_gps,engine_speed_rpm\n0,0,0.2,650\n1,2,1,250000\n");
    assert!(e.starts_with("e.csv: line 3:"), "{e}");
    // Written and read back; kept by a join of trips that all have it.
    let e3 = || parse("e.csv", "time_s,speed_mps,fuel_rate_gps,engine_speed_rpm\n0,0,0.2,650\n1,2,1,1200\n2,4,1,1500\n3,4,0.8,1400\n").unwrap();
    let back = parse("e.csv", &e3().to_csv(&[])).unwrap();
    let (a, b) = (back.engine_speed_rad_s.unwrap(), e3().engine_speed_rad_s.unwrap());
    assert!(a.iter().zip(&b).all(|(x, y)| approx(*x, *y, 1e-9)), "{a:?} {b:?}");
    let j = MeasuredTrip::join(&[e3(), e3()]).unwrap();
    assert_eq!(j.engine_speed_rad_s.map(|v| v.len()), Some(2 * e3().len()));
    let mut without = e3();
    without.engine_speed_rad_s = None;
    let j = MeasuredTrip::join(&[e3(), without]).unwrap();
    assert!(j.engine_speed_rad_s.is_none() && j.notes.iter().any(|n| n.contains("engine speed left out")), "{:?}", j.notes);
}

fn t2() -> MeasuredTrip {
    parse("t2.csv", "time_s,speed_mps,battery_power_kw,motor_torque_nm\n0,0,1,0\n1,2,5,100\n2,4,5,100\n3,4,1,10\n4,2,-3,-50\n5,0,0.5,0\n").unwrap()
}

#[test]
fn empty_trip_methods_do_not_panic() {
    let t = MeasuredTrip {
        name: String::new(),
        file: String::new(),
        time_s: vec![],
        time_origin_s: None,
        speed_mps: vec![],
        grade_pct: None,
        elevation_m: Some(vec![]),
        ambient_c: None,
        battery_power_w: None,
        fuel: None,
        soc_pct: None,
        motor_torque_nm: None,
        engine_speed_rad_s: None,
        columns: vec![],
        ignored: vec![],
        notes: vec![],
        parts: vec![],
        facts: vec![],
    };
    assert!(t.is_empty() && t.distance_m().is_empty() && t.grade_series_pct(100.0).is_empty());
}

#[test]
fn joined_trips_follow_each_other_with_their_own_grades() {
    // Two climbs at 2 % on different hills: 100 m and 300 m up, 10 m/s.
    let climb = |name: &str, z0: f64, soc: bool| {
        let rows: Vec<String> = (0..=60).map(|k| format!("{k},10,{},{}{}", z0 + 0.2 * k as f64, 1000 + k, if soc { format!(",{}", 90 - k) } else { String::new() })).collect();
        let head = if soc { "time_s,speed_mps,elevation_m,battery_power_w,soc_pct" } else { "time_s,speed_mps,elevation_m,battery_power_w" };
        parse(&format!("{name}.csv"), &format!("{head}\n{}\n", rows.join("\n"))).unwrap()
    };
    let (a, b) = (climb("a", 100.0, true), climb("b", 300.0, false));
    let j = MeasuredTrip::join(&[a.clone(), b.clone()]).unwrap();
    assert_eq!(j.name, "a + b");
    assert_eq!(j.file, "a.csv + b.csv");
    assert_eq!(j.len(), 122);
    // b's first sample comes JOIN_GAP_S after a's last; times increase strictly.
    assert_eq!(j.time_s[61], 60.0 + JOIN_GAP_S);
    assert!(j.time_s.windows(2).all(|w| w[1] > w[0]));
    // The grade is each trip's own (2 %), not the 200 m jump between them.
    let g = j.grade_pct.as_ref().unwrap();
    assert!(g.iter().all(|g| (g - 2.0).abs() < 1e-6), "{g:?}");
    assert!(j.elevation_m.is_none());
    assert_eq!(&j.battery_power_w.as_ref().unwrap()[61..], &b.battery_power_w.as_ref().unwrap()[..]);
    // SoC only a has: dropped, and said.
    assert!(j.soc_pct.is_none());
    assert!(j.notes.iter().any(|n| n == "SoC left out: b.csv has none"), "{:?}", j.notes);
    assert!(j.notes[0].contains("2 trips joined"), "{:?}", j.notes);
    // The CSV text reads back to the same samples.
    let back = parse("j.csv", &j.to_csv(&j.notes)).unwrap();
    assert_eq!((back.time_s.clone(), back.speed_mps.clone(), back.grade_pct.clone(), back.battery_power_w.clone()), (j.time_s.clone(), j.speed_mps.clone(), j.grade_pct.clone(), j.battery_power_w.clone()));
    // Where each trip starts, kept through the CSV.
    assert_eq!(j.parts, vec![0, 61]);
    assert_eq!(back.parts, j.parts);
    // And split again into the trips, their samples as they were.
    let split = back.split_parts();
    assert_eq!(split.len(), 2);
    assert_eq!((split[1].time_s.clone(), split[1].battery_power_w.clone()), (b.time_s.clone(), b.battery_power_w.clone()));
    assert_eq!(split[0].speed_mps, a.speed_mps);
    // One trip is itself.
    assert_eq!(MeasuredTrip::join(&[a.clone()]).unwrap(), a);
    assert!(MeasuredTrip::join(&[]).is_err());
}

/// A `# parts:` comment that does not fit the rows is refused on its line.
#[test]
fn parts_must_be_increasing_sample_indices() {
    let rows = "time_s,speed_mps,battery_power_kw\n0,0,1\n1,1,2\n2,1,2\n";
    assert_eq!(parse("p.csv", &format!("# parts: 0 2\n{rows}")).unwrap().parts, vec![0, 2]);
    for bad in ["# parts: 0 3", "# parts: 1 2", "# parts: 0 2 2", "# parts: 0 x"] {
        let e = parse("p.csv", &format!("{bad}\n{rows}")).unwrap_err().to_string();
        assert!(e.contains("p.csv") && e.contains("line 1") && e.contains("# parts:"), "{bad}: {e}");
    }
}

#[test]
fn joined_trips_must_measure_the_same_channels() {
    let battery = parse("ev.csv", "time_s,speed_mps,battery_power_kw\n0,0,1\n1,1,2\n").unwrap();
    let grams = parse("car.csv", "time_s,speed_mps,fuel_rate_gps\n0,0,1\n1,1,2\n").unwrap();
    let ccs = parse("car2.csv", "time_s,speed_mps,fuel_rate_ccps\n0,0,1\n1,1,2\n").unwrap();
    let e = MeasuredTrip::join(&[battery.clone(), grams.clone()]).unwrap_err().to_string();
    assert!(e.contains("ev.csv: a battery channel; car.csv: no battery channel"), "{e}");
    let e = MeasuredTrip::join(&[grams.clone(), ccs]).unwrap_err().to_string();
    assert!(e.contains("car.csv: fuel in g/s; car2.csv: fuel in cm³/s"), "{e}");
    let j = MeasuredTrip::join(&[grams.clone(), grams]).unwrap();
    assert_eq!(j.fuel, Some(FuelChannel::MassGps(vec![1.0, 2.0, 1.0, 2.0])));
}
