use super::*;
use crate::route::Node;

#[test]
fn format_time_is_the_inverse_of_parse_time() {
    for s in ["1970-01-01T00:00:00Z", "2000-02-29T23:59:59Z", "2026-12-15T05:40:01Z", "1969-07-20T20:17:40Z", "2100-03-01T00:00:00Z"] {
        assert_eq!(format_time(parse_time(s).unwrap()), s);
    }
    assert_eq!(format_time(parse_time("2026-06-01T12:00:00+02:00").unwrap()), "2026-06-01T10:00:00Z");
}

#[test]
fn a_timed_track_drops_untimed_and_backward_points_and_ignores_standing_drift() {
    let g = r#"<gpx><trk><trkseg>
<trkpt lat="0" lon="0"><time>2026-06-01T10:00:00Z</time></trkpt>
<trkpt lat="0" lon="0.000001"><time>2026-06-01T10:00:01Z</time></trkpt>
<trkpt lat="0" lon="0.001"></trkpt>
<trkpt lat="0" lon="0.001"><time>2026-06-01T10:00:00Z</time></trkpt>
<trkpt lat="0" lon="0.001"><ele>12</ele><time>2026-06-01T10:00:11Z</time></trkpt>
</trkseg></trk></gpx>"#;
    let t = timed_track("d.gpx", g).unwrap();
    assert_eq!(t.time_s.len(), 3);
    // 0.11 m of drift adds nothing; then 111 m.
    assert_eq!(t.distance_m[1], 0.0);
    assert!((t.distance_m[2] - 111.19).abs() < 0.1, "{}", t.distance_m[2]);
    assert_eq!(t.elevation_m, Some(vec![12.0, 12.0, 12.0]));
    assert!(t.notes.iter().any(|n| n.contains("1 points without <time>")) && t.notes.iter().any(|n| n.contains("1 points dropped")), "{:?}", t.notes);
    assert!(timed_track("one.gpx", r#"<gpx><trk><trkseg><trkpt lat="0" lon="0"><time>2026-06-01T10:00:00Z</time></trkpt></trkseg></trk></gpx>"#).unwrap_err().to_string().contains("1 timed points"));
}

/// A GPX 1.1 document around `body` (the inside of <trkseg>).
fn gpx(body: &str) -> String {
    format!(
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<gpx version=\"1.1\" creator=\"test\" xmlns=\"http://www.topografix.com/GPX/1/1\">\n<trk><name>Test track</name><trkseg>\n{body}</trkseg></trk>\n</gpx>\n"
    )
}

/// Points going north along a meridian, `step` m apart, one per second,
/// with an optional elevation function of the index.
fn straight(n: usize, step_m: f64, ele: Option<&dyn Fn(usize) -> f64>, t0: &str) -> String {
    let base = parse_time(t0).unwrap();
    let dlat = step_m / (EARTH_RADIUS_M * std::f64::consts::PI / 180.0);
    let mut s = String::new();
    for i in 0..n {
        let t = base + i as f64;
        s.push_str(&format!("<trkpt lat=\"{:.8}\" lon=\"8.5\">", 47.0 + dlat * i as f64));
        if let Some(e) = ele {
            s.push_str(&format!("<ele>{:.2}</ele>", e(i)));
        }
        s.push_str(&format!("<time>{}</time></trkpt>\n", iso(t)));
    }
    s
}

fn iso(t: f64) -> String {
    format_time(t.round())
}

#[test]
fn times_parse_with_zones_and_fractions() {
    assert_eq!(parse_time("1970-01-01T00:00:00Z"), Some(0.0));
    assert_eq!(parse_time("2000-03-01T00:00:00Z"), Some(951_868_800.0));
    assert_eq!(parse_time("2024-02-29T12:34:56Z"), Some(1_709_210_096.0));
    assert_eq!(parse_time("2024-02-29T14:34:56+02:00"), Some(1_709_210_096.0));
    assert_eq!(parse_time("2024-02-29T07:04:56-0530"), Some(1_709_210_096.0));
    assert_eq!(parse_time("2024-02-29T12:34:56"), Some(1_709_210_096.0));
    assert!((parse_time("2024-02-29T12:34:56.250Z").unwrap() - 1_709_210_096.25).abs() < 1e-6);
    for bad in ["2023-02-29T00:00:00Z", "2024-13-01T00:00:00Z", "2024-01-01 00:00Z", "2024-01-01T24:00:00Z", "2024-01-01T00:00:00.Z", "2024-01-01T00:00:00Q", "yesterday", ""] {
        assert_eq!(parse_time(bad), None, "{bad}");
    }
    assert_eq!(iso(1_709_210_096.0), "2024-02-29T12:34:56Z");
}

#[test]
fn haversine_matches_a_known_distance() {
    // One degree of latitude on the mean sphere.
    let d = haversine_m(0.0, 0.0, 1.0, 0.0);
    assert!((d - EARTH_RADIUS_M * std::f64::consts::PI / 180.0).abs() < 1e-6, "{d}");
    assert!(haversine_m(10.0, 179.9999, 10.0, -179.9999) < 25.0);
}

#[test]
fn track_with_elevation_has_grade_and_exact_time() {
    // 121 points, 10 m apart at 1 Hz: a 10 m/s drive over 1200 m up a 5 % ramp.
    let ele = |i: usize| 100.0 + 0.5 * i as f64;
    let text = gpx(&straight(121, 10.0, Some(&ele), "2024-05-01T10:00:00Z"));
    let g = parse("ramp.gpx", &text).unwrap();
    let r = &g.route;
    assert_eq!(r.name, "Test track");
    assert_eq!(g.outline.len(), r.nodes.len());
    assert!((r.total_distance_m() - 1200.0).abs() < 0.5, "{}", r.total_distance_m());
    assert!((r.total_time_s() - 120.0).abs() < 1e-6, "{}", r.total_time_s());
    // Starts and ends moving at 10 m/s (faster than START_STOP_MPS).
    assert!((r.nodes[0].speed_mps - 10.0).abs() < 0.05);
    // A uniform ramp keeps its grade through the smoothing, ends included.
    for n in &r.nodes[..r.nodes.len() - 1] {
        assert!((n.grade_pct - 5.0).abs() < 0.05, "{n:?}");
    }
    assert!(g.notes.iter().any(|n| n.contains("read 121 points")), "{:?}", g.notes);
}

#[test]
fn track_without_elevation_is_flat_with_a_note() {
    let g = parse("flat.gpx", &gpx(&straight(20, 8.0, None, "2024-05-01T10:00:00Z"))).unwrap();
    assert!(g.route.nodes.iter().all(|n| n.grade_pct == 0.0));
    assert!(g.notes.iter().any(|n| n.contains("no <ele>")), "{:?}", g.notes);
}

#[test]
fn a_stop_becomes_idle_time_at_a_node_of_speed_zero() {
    // Drive 30 points north, stand 20 s (with sub-metre jitter), drive on.
    let t0 = parse_time("2024-05-01T10:00:00Z").unwrap();
    let dlat = 10.0 / (EARTH_RADIUS_M * std::f64::consts::PI / 180.0);
    let mut body = String::new();
    let mut t = t0;
    let mut lat = 47.0;
    let mut push = |lat: f64, t: f64| body.push_str(&format!("<trkpt lat=\"{lat:.8}\" lon=\"8.5\"><ele>400</ele><time>{}</time></trkpt>\n", iso(t)));
    for _ in 0..30 {
        push(lat, t);
        lat += dlat;
        t += 1.0;
    }
    let stop_lat = lat;
    for k in 0..21 {
        push(stop_lat + (k % 3) as f64 * 2e-6, t); // ±0.2 m
        t += 1.0;
    }
    lat = stop_lat;
    for _ in 0..30 {
        lat += dlat;
        push(lat, t);
        t += 1.0;
    }
    let g = parse("stop.gpx", &gpx(&body)).unwrap();
    let r = &g.route;
    let stops: Vec<&Node> = r.nodes.iter().filter(|n| n.idle_s > 0.0).collect();
    assert_eq!(stops.len(), 1, "{:?}", r.nodes);
    assert_eq!(stops[0].speed_mps, 0.0);
    assert!((stops[0].idle_s - 20.0).abs() < 1e-9, "{}", stops[0].idle_s);
    let track_s = t - 1.0 - t0;
    assert!((r.total_time_s() - track_s).abs() < 1e-6, "{} vs {track_s}", r.total_time_s());
    assert!(g.notes.iter().any(|n| n.contains("into 1 stop")), "{:?}", g.notes);
}

#[test]
fn timezone_offsets_are_honoured() {
    // The same instants, half in +02:00 and half in Z: no time jump.
    let mut body = straight(10, 10.0, None, "2024-05-01T10:00:00Z");
    body = body.replacen("2024-05-01T10:00:00Z", "2024-05-01T12:00:00+02:00", 1);
    body = body.replacen("2024-05-01T10:00:01Z", "2024-05-01T05:00:01-05:00", 1);
    let g = parse("tz.gpx", &gpx(&body)).unwrap();
    assert!((g.route.total_time_s() - 9.0).abs() < 1e-9, "{}", g.route.total_time_s());
}

#[test]
fn glitches_and_duplicates_are_dropped_and_noted() {
    let mut body = straight(30, 10.0, None, "2024-05-01T10:00:00Z");
    // A point 5 km off at line 11 (the 10th point) and a duplicate of the 20th.
    let lines: Vec<String> = body.lines().map(String::from).collect();
    let mut out = Vec::new();
    for (i, l) in lines.iter().enumerate() {
        if i == 9 {
            out.push(l.replace("lat=\"47.", "lat=\"48."));
        } else {
            out.push(l.clone());
        }
        if i == 19 {
            out.push(l.clone());
        }
    }
    body = out.join("\n") + "\n";
    let g = parse("glitch.gpx", &gpx(&body)).unwrap();
    assert!(g.notes.iter().any(|n| n.contains("1 point as GPS glitches") && n.contains("line 13")), "{:?}", g.notes);
    assert!(g.notes.iter().any(|n| n.contains("1 duplicate point")), "{:?}", g.notes);
    assert!((g.route.total_distance_m() - 290.0).abs() < 0.5, "{}", g.route.total_distance_m());
    assert!((g.route.total_time_s() - 29.0).abs() < 1e-6);
}

#[test]
fn a_bad_first_point_is_dropped() {
    let body = straight(10, 10.0, None, "2024-05-01T10:00:00Z").replacen("lat=\"47.", "lat=\"12.", 1);
    let g = parse("first.gpx", &gpx(&body)).unwrap();
    assert!((g.route.total_distance_m() - 80.0).abs() < 0.5, "{}", g.route.total_distance_m());
}

#[test]
fn a_jumping_track_is_an_error() {
    let mut body = straight(15, 10.0, None, "2024-05-01T10:00:00Z");
    body.push_str(&straight(15, 10.0, None, "2024-05-01T10:00:20Z").replace("lon=\"8.5\"", "lon=\"9.5\""));
    let e = parse("jump.gpx", &gpx(&body)).unwrap_err().to_string();
    assert!(e.starts_with("jump.gpx: line ") && e.contains("jumps"), "{e}");
}

#[test]
fn bad_values_name_the_line() {
    let body = "<trkpt lat=\"47.0\" lon=\"8.5\"><time>2024-05-01T10:00:00Z</time></trkpt>\n<trkpt\n lat=\"abc\" lon=\"8.5\"><time>2024-05-01T10:00:01Z</time></trkpt>\n";
    let e = parse("track.gpx", &gpx(body)).unwrap_err().to_string();
    assert_eq!(e, "track.gpx: line 6: trkpt lat `abc` is not a number");
    let e = parse("t.gpx", &gpx("<trkpt lat=\"47\" lon=\"8\"><time>noon</time></trkpt>")).unwrap_err().to_string();
    assert!(e.starts_with("t.gpx: line 4: trkpt <time> `noon` is not an ISO 8601 time"), "{e}");
    let e = parse("t.gpx", &gpx("<trkpt lat=\"47\" lon=\"8\"><ele>high</ele></trkpt>")).unwrap_err().to_string();
    assert!(e.contains("line 4") && e.contains("<ele> `high`"), "{e}");
    let e = parse("t.gpx", &gpx("<trkpt lat=\"91\" lon=\"8\"/>")).unwrap_err().to_string();
    assert!(e.contains("out of range"), "{e}");
    let e = parse("t.gpx", &gpx("<trkpt lon=\"8\"/>")).unwrap_err().to_string();
    assert!(e.contains("no `lat` attribute"), "{e}");
}

#[test]
fn empty_and_non_gpx_inputs_are_clear_errors() {
    let e = parse("e.gpx", &gpx("")).unwrap_err().to_string();
    assert!(e.starts_with("e.gpx: GPX has no track points"), "{e}");
    let e = parse("w.gpx", "<gpx><wpt lat=\"1\" lon=\"2\"/></gpx>").unwrap_err().to_string();
    assert!(e.contains("1 waypoints"), "{e}");
    for text in ["", "hello, world", "distance_m,speed_mps\n0,0\n", "<gpx><trk>", "\0\0\0"] {
        let e = parse("x.gpx", text).unwrap_err().to_string();
        assert!(e.contains("not a GPX file"), "{text:?}: {e}");
    }
    let e = parse("k.kml", "<kml><Document/></kml>").unwrap_err().to_string();
    assert!(e.contains("root element is <kml>"), "{e}");
    let bomb = "<?xml version=\"1.0\"?><!DOCTYPE gpx [<!ENTITY a \"aaaaaaaaaa\"><!ENTITY b \"&a;&a;&a;&a;&a;&a;&a;&a;\">]><gpx><trk><name>&b;</name></trk></gpx>";
    let e = parse("bomb.gpx", bomb).unwrap_err().to_string();
    assert!(e.contains("DTD"), "{e}");
}

#[test]
fn missing_time_is_an_error_unless_a_speed_is_given() {
    let body = "<trkpt lat=\"47.0\" lon=\"8.5\"><ele>400</ele></trkpt><trkpt lat=\"47.001\" lon=\"8.5\"><ele>410</ele></trkpt><trkpt lat=\"47.002\" lon=\"8.5\"><ele>410</ele></trkpt>";
    let e = parse("nt.gpx", &gpx(body)).unwrap_err().to_string();
    assert!(e.starts_with("nt.gpx: GPX has no <time> on its points: speed cannot be derived"), "{e}");
    let g = parse_with_speed("nt.gpx", &gpx(body), 10.0).unwrap();
    let r = &g.route;
    assert_eq!(r.nodes.first().unwrap().speed_mps, 0.0);
    assert_eq!(r.nodes.last().unwrap().speed_mps, 0.0);
    assert!(r.nodes[1..r.nodes.len() - 1].iter().all(|n| n.speed_mps == 10.0));
    assert!((r.total_distance_m() - 222.4).abs() < 0.5, "{}", r.total_distance_m());
    // Two points only: a halfway node at the cruising speed.
    let two = "<trkpt lat=\"47.0\" lon=\"8.5\"/><trkpt lat=\"47.01\" lon=\"8.5\"/>";
    let g = parse_with_speed("two.gpx", &gpx(two), 15.0).unwrap();
    assert_eq!(g.route.nodes.len(), 3);
    assert_eq!(g.route.nodes[1].speed_mps, 15.0);
    assert_eq!(g.outline.len(), 3);
    assert!(parse_with_speed("two.gpx", &gpx(two), 0.0).is_err());
}

/// A 296-point track with 5 timed points was a 53 m route, ranked first.
#[test]
fn a_track_mostly_without_times_is_refused_not_shortened() {
    let mut body = String::new();
    for i in 0..40 {
        let time = if i < 3 { format!("<time>2026-06-01T10:00:0{i}Z</time>") } else { String::new() };
        body.push_str(&format!("<trkpt lat=\"{}\" lon=\"8.5\">{time}</trkpt>\n", 47.0 + 0.0001 * i as f64));
    }
    let e = parse("few.gpx", &gpx(&body)).unwrap_err().to_string();
    assert!(e.starts_with("few.gpx: line 7: ") && e.contains("37 of the 40 points have no <time>"), "{e}");
    let g = parse_with_speed("few.gpx", &gpx(&body), 10.0).unwrap();
    assert!((g.route.total_distance_m() - 433.7).abs() < 1.0, "{}", g.route.total_distance_m());
    assert!(g.notes.iter().any(|n| n.contains("37 of the 40 points have no <time>")), "{:?}", g.notes);
    // One untimed point in 40 is a glitch: dropped with a note.
    let body: String = (0..40).map(|i| {
        let time = if i == 5 { String::new() } else { format!("<time>2026-06-01T10:{:02}:{:02}Z</time>", i / 60, i % 60) };
        format!("<trkpt lat=\"{}\" lon=\"8.5\">{time}</trkpt>\n", 47.0 + 0.0001 * i as f64)
    }).collect();
    let g = parse("glitch.gpx", &gpx(&body)).unwrap();
    assert!(g.notes.iter().any(|n| n.contains("dropped 1 point without <time>")), "{:?}", g.notes);
}

#[test]
fn a_track_named_by_its_start_time_is_named_after_its_file() {
    for (name, want) in [("2026-06-01 10:00", "morning ride"), ("2026-06-01T10:00:00Z", "morning ride"), ("Commute 3", "Commute 3")] {
        let body = straight(20, 10.0, None, "2026-06-01T10:00:00Z");
        let text = gpx(&body).replace("<name>Test track</name>", &format!("<name>{name}</name>"));
        assert_eq!(parse("rides/morning ride.gpx", &text).unwrap().route.name, want, "{name}");
    }
}

#[test]
fn gpx_1_0_route_points_and_file_stem_name() {
    let text = "<?xml version=\"1.0\"?>\n<gpx version=\"1.0\" xmlns=\"http://www.topografix.com/GPX/1/0\"><rte>\
        <rtept lat=\"47.0\" lon=\"8.5\"><time>2024-05-01T10:00:00Z</time></rtept>\
        <rtept lat=\"47.001\" lon=\"8.5\"><time>2024-05-01T10:00:10Z</time></rtept>\
        <rtept lat=\"47.002\" lon=\"8.5\"><time>2024-05-01T10:00:20Z</time></rtept></rte></gpx>";
    let g = parse("dir/My Ride.GPX", text).unwrap();
    assert_eq!(g.route.name, "My Ride");
    assert!((g.route.total_time_s() - 20.0).abs() < 1e-9);
    assert!(g.notes[0].contains("1 route"), "{:?}", g.notes);
}

#[test]
fn prefixed_namespace_bom_segments_and_a_stop_at_the_start() {
    // Two segments with a 60 s pause in between at the same place, the
    // first starting with 5 s standing; a BOM and a namespace prefix.
    let seg = |t0: &str, lat0: f64| {
        let base = parse_time(t0).unwrap();
        let mut s = String::from("<g:trkseg>\n");
        for i in 0..20 {
            let moved = (i as f64 - 5.0).max(0.0) * 9e-5; // 10 m per second after 5 s
            s.push_str(&format!("<g:trkpt lat=\"{:.7}\" lon=\"8.5\"><g:time>{}</g:time></g:trkpt>\n", lat0 + moved, iso(base + i as f64)));
        }
        s + "</g:trkseg>\n"
    };
    let text = format!(
        "\u{feff}<?xml version=\"1.0\"?>\n<g:gpx xmlns:g=\"http://www.topografix.com/GPX/1/1\"><g:trk>\n{}{}</g:trk></g:gpx>",
        seg("2024-05-01T10:00:00Z", 47.0),
        seg("2024-05-01T10:01:19Z", 47.0 + 14.0 * 9e-5)
    );
    let g = parse("ns.gpx", &text).unwrap();
    let r = &g.route;
    assert_eq!(r.name, "ns");
    assert_eq!(r.nodes[0].speed_mps, 0.0);
    assert!((r.nodes[0].idle_s - 5.0).abs() < 1e-9, "{:?}", &r.nodes[..3]);
    let pause: Vec<&Node> = r.nodes.iter().filter(|n| n.idle_s > 50.0).collect();
    assert_eq!(pause.len(), 1, "{:?}", r.nodes);
    assert!((pause[0].idle_s - 65.0).abs() < 1e-9, "{}", pause[0].idle_s);
    assert!((r.total_time_s() - 98.0).abs() < 1e-6, "{}", r.total_time_s());
    assert!(g.notes[0].contains("2 segments"), "{:?}", g.notes);
}

#[test]
fn long_tracks_are_simplified_and_keep_length_and_time() {
    // 30 000 points at 1 Hz, 15 m apart, gentle hills.
    let ele = |i: usize| 300.0 + 30.0 * (i as f64 / 400.0).sin();
    let text = gpx(&straight(30_000, 15.0, Some(&ele), "2024-05-01T10:00:00Z"));
    let g = parse("long.gpx", &text).unwrap();
    let r = &g.route;
    assert!(r.nodes.len() < 10_000, "{}", r.nodes.len());
    assert!((r.total_distance_m() - 15.0 * 29_999.0).abs() < 5.0, "{}", r.total_distance_m());
    assert!((r.total_time_s() - 29_999.0).abs() < 1e-3, "{}", r.total_time_s());
    assert!(g.notes.iter().any(|n| n.starts_with("simplified 30000 points to ")), "{:?}", g.notes);
    // The climb survives: Σ grade·dx within the tolerance of the smoothed profile.
    let climb: f64 = r.nodes.windows(2).map(|w| w[0].grade_pct / 100.0 * (w[1].distance_m - w[0].distance_m)).filter(|c| *c > 0.0).sum();
    assert!(climb > 30.0 * 2.0 * 8.0, "{climb}");
}

#[test]
fn too_many_points_is_an_error() {
    let mut body = String::with_capacity(26 * (MAX_POINTS + 1));
    for _ in 0..=MAX_POINTS {
        body.push_str("<trkpt lat=\"1\" lon=\"2\"/>\n");
    }
    let e = parse("big.gpx", &gpx(&body)).unwrap_err().to_string();
    assert!(e.contains("more than 200000 points"), "{e}");
}

#[test]
fn hill_loop_fixture() {
    let text = include_str!("../../../../tests/fixtures/hill_loop.gpx");
    let g = parse("tests/fixtures/hill_loop.gpx", text).unwrap();
    let r = &g.route;
    assert_eq!(r.name, "Hill loop");
    assert_eq!(g.outline.len(), r.nodes.len());
    // ~3 km loop, back where it started.
    assert!((r.total_distance_m() - 3000.0).abs() < 100.0, "{}", r.total_distance_m());
    let (a, b) = (g.outline[0], g.outline[g.outline.len() - 1]);
    assert!(haversine_m(a[0], a[1], b[0], b[1]) < 20.0);
    // The time of the track, and one stop of about 20 s.
    let first = parse_time("2024-05-01T09:00:00Z").unwrap();
    let times: Vec<f64> = text.match_indices("<time>").map(|(i, _)| parse_time(&text[i + 6..i + 26]).unwrap()).collect();
    let track_s = times.last().unwrap() - first;
    assert!((r.total_time_s() - track_s).abs() < 1e-6, "{} vs {track_s}", r.total_time_s());
    let stops: Vec<&Node> = r.nodes.iter().filter(|n| n.idle_s > 0.0).collect();
    let idle: f64 = stops.iter().map(|n| n.idle_s).sum();
    assert!((idle - 20.0).abs() <= 3.0, "{idle} s idle at {stops:?}");
    assert_eq!(r.nodes[0].speed_mps, 0.0);
    assert_eq!(r.nodes.last().unwrap().speed_mps, 0.0);
    // The elevation profile the fixture was made from (plus correlated
    // noise of 1.5 m): 420 m, a 2 m undulation once round the loop, and
    // a 40 m hill between 500 m and 1700 m.
    let truth = |s: f64| {
        let hill = if (500.0..=1700.0).contains(&s) { 40.0 * (std::f64::consts::PI * (s - 500.0) / 1200.0).sin().powi(2) } else { 0.0 };
        420.0 + 2.0 * (2.0 * std::f64::consts::PI * s / 3000.0).sin() + hill
    };
    let mut z = vec![0.0];
    for w in r.nodes.windows(2) {
        z.push(z[z.len() - 1] + w[0].grade_pct / 100.0 * (w[1].distance_m - w[0].distance_m));
    }
    let offset = r.nodes.iter().zip(&z).map(|(n, z)| truth(n.distance_m) - z).sum::<f64>() / z.len() as f64;
    let rms = (r.nodes.iter().zip(&z).map(|(n, z)| (truth(n.distance_m) - z - offset).powi(2)).sum::<f64>() / z.len() as f64).sqrt();
    assert!(rms < 2.0, "elevation rms error {rms} m");
    let at = |x: f64| z[r.nodes.iter().position(|n| n.distance_m >= x).unwrap()];
    let hill = at(1100.0) - at(500.0);
    assert!((hill - (truth(1100.0) - truth(500.0))).abs() < 4.0, "hill {hill} m");
    assert!(z[z.len() - 1].abs() < 3.0, "net climb {} m on a loop", z[z.len() - 1]);
    assert!(r.nodes.iter().all(|n| n.grade_pct.abs() < 15.0));
    assert!(r.nodes.iter().all(|n| n.speed_mps < 20.0));
}
