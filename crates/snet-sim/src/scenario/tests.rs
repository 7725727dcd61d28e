//! Scenario parsing and validation tests.

use super::*;

const MINIMAL: &str = r#"
version = 1
name = "t"
time_limit = 10.0
world = { min = [0.0, 0.0], max = [10.0, 10.0] }
sources = [{ position = [5.0, 5.0], intensity = 10.0 }]
selements = { count = 50, broadcast_range = 1.5 }
robots = [{ start = [1.0, 1.0], behaviour = "to-source-snet" }]
"#;

#[test]
fn minimal_scenario_gets_the_defaults() {
    let s = Scenario::from_toml("t.toml", MINIMAL).expect("valid");
    assert_eq!(s.time_step, 0.01);
    assert_eq!(s.robots[0].radius, 0.1);
    assert_eq!(s.robots[0].max_turn_rate, std::f64::consts::PI);
    assert_eq!(s.robots[0].count, 1);
    assert_eq!(s.radio.period, 0.01);
    assert_eq!(s.radio.loss, 0.0);
}

#[test]
fn toml_round_trip() {
    let s = Scenario::from_toml("t.toml", MINIMAL).expect("valid");
    let text = s.to_toml().expect("serialisable");
    assert_eq!(Scenario::from_toml("again.toml", &text).expect("valid"), s);
}

#[test]
fn unknown_keys_are_errors_that_name_the_file_and_key() {
    let text = MINIMAL.replace("time_limit = 10.0", "time_limit = 10.0\ntime_limt = 3.0");
    let e = Scenario::from_toml("typo.toml", &text).expect_err("unknown key");
    let msg = e.to_string();
    assert!(matches!(e, ScenarioError::Parse { .. }));
    assert!(
        msg.starts_with("typo.toml: ") && msg.contains("time_limt"),
        "{msg}"
    );
    let nested = MINIMAL.replace("broadcast_range = 1.5", "broadcast_range = 1.5, rang = 2.0");
    let msg = Scenario::from_toml("n.toml", &nested)
        .expect_err("unknown key")
        .to_string();
    assert!(msg.contains("rang"), "{msg}");
    let wrong_type = MINIMAL.replace("time_limit = 10.0", "time_limit = \"ten\"");
    assert!(matches!(
        Scenario::from_toml("w.toml", &wrong_type),
        Err(ScenarioError::Parse { .. })
    ));
}

#[test]
fn every_problem_is_reported_at_once() {
    let text = r#"
version = 2
name = "bad"
time_step = 0.0
time_limit = -1.0
world = { min = [0.0, 0.0], max = [10.0, 10.0], obstacles = [{ center = [2.0, 2.0], edge = 1.0 }] }
sources = [{ position = [20.0, 5.0], intensity = -1.0 }]
selements = { count = 0, broadcast_range = 0.0, noise_variance = -2.0, ranging_sigma = -0.1 }
robots = [
  { start = [2.2, 2.0], behaviour = "x" },
  { start = [1.0, 8.0], radius = -0.1, max_speed = 0.0, behaviour = "" },
]
radio = { range = -1.0, loss = 1.5, bit_error_rate = -0.1, period = 0.0 }
"#;
    let Err(ScenarioError::Invalid { file, issues }) = Scenario::from_toml("bad.toml", text) else {
        panic!("expected validation errors");
    };
    assert_eq!(file, "bad.toml");
    let fields: Vec<&str> = issues.iter().map(|i| i.field.as_str()).collect();
    for f in [
        "version",
        "time_step",
        "time_limit",
        "sources[0].position",
        "sources[0].intensity",
        "selements.count",
        "selements.broadcast_range",
        "selements.noise_variance",
        "selements.ranging_sigma",
        "robots[0].start",
        "robots[1].radius",
        "robots[1].max_speed",
        "robots[1].behaviour",
        "radio.range",
        "radio.loss",
        "radio.bit_error_rate",
        "radio.period",
    ] {
        assert!(fields.contains(&f), "{f} missing from {fields:?}");
    }
    let msg = ScenarioError::Invalid { file, issues }.to_string();
    assert!(msg.lines().count() >= 16, "{msg}");
    assert!(msg.lines().all(|l| l.starts_with("bad.toml: ")), "{msg}");
    assert!(
        msg.contains("robots[0].start: the robot overlaps world.obstacles[0]"),
        "{msg}"
    );
}

#[test]
fn s_elements_need_exactly_one_layout() {
    let both = MINIMAL.replace("count = 50,", "count = 50, positions = [[1.0, 1.0]],");
    let Err(ScenarioError::Invalid { issues, .. }) = Scenario::from_toml("b.toml", &both) else {
        panic!("expected an error");
    };
    assert_eq!(issues[0].field, "selements");
    let outside = MINIMAL.replace("count = 50,", "positions = [[1.0, 1.0], [11.0, 1.0]],");
    let Err(ScenarioError::Invalid { issues, .. }) = Scenario::from_toml("o.toml", &outside) else {
        panic!("expected an error");
    };
    assert_eq!(issues[0].field, "selements.positions[1]");
}

#[test]
fn a_robot_touching_an_obstacle_is_rejected_and_one_clear_of_it_accepted() {
    let with = |x: f64| {
        MINIMAL
            .replace(
                "world = { min = [0.0, 0.0], max = [10.0, 10.0] }",
                "world = { min = [0.0, 0.0], max = [10.0, 10.0], obstacles = [{ center = [3.0, 1.0], edge = 1.0 }] }",
            )
            .replace("start = [1.0, 1.0]", &format!("start = [{x}, 1.0]"))
    };
    // The square spans x ∈ [2.5, 3.5]; the disc has radius 0.1.
    assert!(Scenario::from_toml("a.toml", &with(2.45)).is_err());
    assert!(Scenario::from_toml("b.toml", &with(2.35)).is_ok());
}

#[test]
fn behaviour_parameters_are_checked() {
    let ok = MINIMAL.replace(
        r#"robots = [{ start = [1.0, 1.0], behaviour = "to-source-snet" }]"#,
        r#"robots = [{ start = [1.0, 1.0], behaviour = "to-source-onboard", params = { stop_temperature = 90.0 } }]"#,
    );
    let s = Scenario::from_toml("p.toml", &ok).expect("valid");
    assert_eq!(s.robots[0].params["stop_temperature"], 90.0);
    let bad = ok.replace("stop_temperature = 90.0", "stop_temp = 90.0");
    let msg = Scenario::from_toml("p.toml", &bad)
        .expect_err("unknown parameter")
        .to_string();
    assert!(
        msg.contains("robots[0].params.stop_temp: unknown parameter")
            && msg.contains("allowed: stop_temperature"),
        "{msg}"
    );
    let negative = ok.replace("stop_temperature = 90.0", "stop_temperature = -1.0");
    assert!(Scenario::from_toml("p.toml", &negative).is_err());
    let none = MINIMAL.replace(
        r#"behaviour = "to-source-snet" }"#,
        r#"behaviour = "to-source-snet", params = { x = 1.0 } }"#,
    );
    let msg = Scenario::from_toml("p.toml", &none)
        .expect_err("no parameters")
        .to_string();
    assert!(msg.contains("allowed: none"), "{msg}");
}

#[test]
fn names_that_could_escape_the_output_folder_or_break_csv_are_refused() {
    let base = "version = 1\ntime_limit = 5.0\nworld = { min = [0.0, 0.0], max = [4.0, 4.0] }\n";
    for bad in [
        "../up",
        "/abs",
        "a,b",
        "q\\\"uote",
        "",
        ".hidden",
        "nul\\u0000",
    ] {
        let text = format!("name = \"{bad}\"\n{base}");
        let err = Scenario::from_toml("n.toml", &text)
            .err()
            .map(|e| e.to_string());
        assert!(
            err.as_deref().is_some_and(|e| e.contains("n.toml: name:")),
            "{bad:?}: {err:?}"
        );
    }
    let ok = format!("name = \"thesis-5.1_snet.v2\"\n{base}");
    assert!(Scenario::from_toml("n.toml", &ok).is_ok());
}

/// Sizes, geometry and precision limits are named errors before anything is allocated.
#[test]
fn limits_and_impossible_geometry_are_named() {
    let with = |extra: &str, world: &str, robot: &str| {
        let text = format!(
            "version = 1\nname = \"l\"\ntime_limit = 5.0\nworld = {{ {world} }}\n{extra}\nrobots = [{{ {robot}, behaviour = \"to-source-onboard\" }}]\n"
        );
        match Scenario::from_toml("l.toml", &text) {
            Ok(_) => String::new(),
            Err(e) => e.to_string(),
        }
    };
    let w = "min = [0.0, 0.0], max = [10.0, 10.0]";
    let r = "start = [5.0, 5.0]";
    for (extra, world, robot, needle) in [
        (
            "selements = { count = 4000000000, broadcast_range = 1.0 }",
            w,
            r,
            "selements.count: 4000000000 is more than the limit 10000000",
        ),
        (
            "selements = { count = 800, broadcast_range = 1e300 }",
            w,
            r,
            "selements.broadcast_range: 1e300 m gives each of the 800 s-elements about 799 radio neighbours, more than the limit 250",
        ),
        (
            "",
            "min = [0.0, 0.0], max = [10.0, 10.0], random_obstacles = { count = 4000000000, edge = 1.0 }",
            r,
            "world.random_obstacles.count: 4000000000 is more than the limit 100000",
        ),
        (
            "",
            "min = [0.0, 0.0], max = [10.0, 10.0], random_obstacles = { count = 50, edge = 20.0 }",
            r,
            "world.random_obstacles.edge: 20 m is as large as the world",
        ),
        (
            "",
            w,
            "start = [5.0, 5.0], count = 20000000",
            "robots: 20000000 robots is more than the limit 10000000",
        ),
        (
            "",
            "min = [0.0, 0.0], max = [10.0, 10.0], obstacles = [{ center = [5.0, 7.5], edge = 1.0 }]",
            "start = [5.0, 5.0], count = 3, spacing = 1.0",
            "robots[0].start: its copy 2 overlaps world.obstacles[0]",
        ),
        (
            "",
            w,
            "start = [1.0, 1.0], count = 4, columns = 0",
            "robots[0].columns: 0 columns: at least one",
        ),
        (
            "",
            w,
            "start = [5.0, 5.0], radius = 6.0",
            "robots[0].start: the robot (radius 6 m, 1 copy) does not fit",
        ),
        (
            "",
            w,
            "start = [0.05, 5.0]",
            "robots[0].start: the robot (radius 0.1 m, 1 copy) does not fit",
        ),
        (
            "",
            w,
            "start = [5.0, 9.0], count = 8",
            "does not fit inside the world's walls",
        ),
        (
            "",
            "min = [0.0, 0.0], max = [20000.0, 10.0]",
            r,
            "world.max[0]: 20000 m is beyond ±8192 m",
        ),
        (
            "time_step = 1e-9",
            w,
            r,
            "time_limit: 5 s is more than 1e9 steps",
        ),
        (
            "sources = [{ position = [2.0, 2.0], intensity = 1.0 }]",
            "min = [0.0, 0.0], max = [10.0, 10.0], obstacles = [{ center = [2.0, 2.0], edge = 1.0 }]",
            r,
            "sources[0].position: lies inside world.obstacles[0]",
        ),
    ] {
        let err = with(extra, world, robot);
        assert!(err.contains(needle), "{needle}: {err:?}");
    }
    // Random obstacles that cannot all be placed clear of the robots: a named shortfall.
    let crowded = with(
        "",
        "min = [0.0, 0.0], max = [2.0, 2.0], random_obstacles = { count = 3, edge = 1.9 }",
        "start = [1.0, 1.0]",
    );
    assert!(
        crowded.contains("can be placed clear of the robots"),
        "{crowded}"
    );
    assert_eq!(with("", w, r), "");
}

/// A point or rectangle of another length is a named parse error, never cut to size (serde's
/// `[f64; 2]` alone would take `[1, 2, 3]` as `[1, 2]`).
#[test]
fn points_of_the_wrong_length_are_named_errors() {
    for (from, to, key) in [
        ("start = [1.0, 1.0]", "start = [1.0, 1.0, 7.0]", "start"),
        ("start = [1.0, 1.0]", "start = [1.0]", "start"),
        ("max = [10.0, 10.0]", "max = [10.0, 10.0, 10.0]", "max"),
        (
            "position = [5.0, 5.0]",
            "position = [5.0, 5.0, 0.0, 0.0]",
            "position",
        ),
        (
            "count = 50,",
            "count = 50, area = [[0.0, 0.0], [5.0, 5.0, 1.0]],",
            "area",
        ),
        (
            "count = 50,",
            "count = 50, area = [[0.0, 0.0], [5.0, 5.0], [1.0, 1.0]],",
            "area",
        ),
        (
            "count = 50,",
            "positions = [[1.0, 1.0], [2.0, 2.0, 2.0]],",
            "positions",
        ),
    ] {
        let text = MINIMAL.replace(from, to);
        assert_ne!(text, MINIMAL, "{from}");
        let e = Scenario::from_toml("len.toml", &text).expect_err(to);
        let msg = e.to_string();
        assert!(
            msg.starts_with("len.toml: ") && msg.contains("invalid length") && msg.contains(key),
            "{to}: {msg}"
        );
    }
    let area = MINIMAL.replace(
        "count = 50,",
        "count = 50, area = [[0.0, 0.0], [5.0, 5.0]],",
    );
    let s = Scenario::from_toml("area.toml", &area).expect("a 2-corner area is valid");
    assert_eq!(
        s.selements.and_then(|e| e.area),
        Some([[0.0, 0.0], [5.0, 5.0]])
    );
}

/// Placing random obstacles is bounded work (`PLACEMENT_BUDGET`): a crowd that cannot be
/// placed clear of 1 000 robot specs is refused within a second (issue 21's bound; without
/// the budget it is 10⁵ squares × 1000 draws × 1000 specs, 10¹¹ checks).
#[test]
fn an_unplaceable_crowd_of_obstacles_is_refused_within_a_second() {
    let robots: Vec<String> = (0..1000)
        .map(|k| {
            format!(
                "{{ start = [{}, {}], behaviour = \"to-source-onboard\" }}",
                0.5 + f64::from(k % 40) * 0.22,
                0.5 + f64::from(k / 40) * 0.22
            )
        })
        .collect();
    let text = format!(
        "version = 1\nname = \"crowd\"\ntime_limit = 10.0\nworld = {{ min = [0.0, 0.0], max = [10.0, 10.0], random_obstacles = {{ count = 100000, edge = 9.0 }} }}\nsources = [{{ position = [5.0, 5.0], intensity = 10.0 }}]\nrobots = [{}]\n",
        robots.join(", ")
    );
    let started = std::time::Instant::now();
    let e = Scenario::from_toml("crowd.toml", &text).expect_err("unplaceable");
    let took = started.elapsed().as_secs_f64();
    assert!(
        e.to_string().contains("can be placed clear of the robots"),
        "{e}"
    );
    assert!(took < 1.0, "validation took {took:.2} s");
}

#[test]
fn the_shared_medium_options_are_checked_and_named() {
    // The default medium is ideal, and nothing of the shared medium is written out then.
    let s = Scenario::from_toml("t.toml", MINIMAL).expect("valid");
    assert_eq!(s.radio.medium, MediumKind::Ideal);
    let text = toml::to_string(&s).expect("serialises");
    for key in ["medium", "interference_range", "acks", "mac"] {
        assert!(
            !text.contains(key),
            "{key} written for the ideal medium:\n{text}"
        );
    }
    // Shared with its defaults: 2 × range, acknowledgements on, IEEE 802.15.4's PIB.
    let shared = format!("{MINIMAL}radio = {{ medium = \"shared\" }}\n");
    let s = Scenario::from_toml("s.toml", &shared).expect("valid");
    assert_eq!(s.radio.medium, MediumKind::Shared);
    assert!(s.radio.acks && s.radio.interference_range.is_none());
    assert_eq!((s.radio.mac.min_be, s.radio.mac.max_be), (3, 5));
    assert_eq!(
        (s.radio.mac.max_csma_backoffs, s.radio.mac.max_frame_retries),
        (4, 3)
    );
    let back = Scenario::from_toml("s.toml", &toml::to_string(&s).expect("serialises"));
    assert_eq!(back.expect("round trip").radio, s.radio);
    // Options of the shared medium on the ideal one, and values outside the standard.
    for (radio, field, reason) in [
        ("{ acks = false }", "radio.acks", "only with radio.medium"),
        (
            "{ interference_range = 4.0 }",
            "radio.interference_range",
            "only with",
        ),
        ("{ mac = { min_be = 2 } }", "radio.mac", "only with"),
        (
            "{ medium = \"shared\", range = 2.0, interference_range = 1.0 }",
            "radio.interference_range",
            "at least radio.range",
        ),
        (
            "{ medium = \"shared\", mac = { max_be = 9 } }",
            "radio.mac.max_be",
            "3 … 8",
        ),
        (
            "{ medium = \"shared\", mac = { min_be = 6 } }",
            "radio.mac.min_be",
            "0 … max_be",
        ),
        (
            "{ medium = \"shared\", mac = { max_csma_backoffs = 6 } }",
            "radio.mac.max_csma_backoffs",
            "0 … 5",
        ),
        (
            "{ medium = \"shared\", mac = { max_frame_retries = 8 } }",
            "radio.mac.max_frame_retries",
            "0 … 7",
        ),
    ] {
        let text = format!("{MINIMAL}radio = {radio}\n");
        let Err(ScenarioError::Invalid { issues, .. }) = Scenario::from_toml("m.toml", &text)
        else {
            panic!("{radio}: expected an error");
        };
        assert!(
            issues
                .iter()
                .any(|i| i.field == field && i.reason.contains(reason)),
            "{radio}: {issues:?}"
        );
    }
    // An unknown medium is named by serde.
    let text = format!("{MINIMAL}radio = {{ medium = \"ether\" }}\n");
    let err = Scenario::from_toml("e.toml", &text).expect_err("unknown medium");
    assert!(err.to_string().contains("ether"), "{err}");
}
