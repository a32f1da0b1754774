//! Broken files: every error names file, line, column and field, and says what is wrong.

use scenario::{ErrorKind, ScenarioError, parse};

/// A small valid scenario; each test breaks one thing in it.
const BASE: &str = r#"name = "crossing"
duration_s = 100.0

[params]
safe_distance_m = 15.0

[[uav]]
id = 1
start = [0.0, 0.0]
route = [[100.0, 0.0], [200.0, 0.0]]
mode = "patrol"

[[uav]]
id = 2
start = [0.0, 40.0]
route = [[100.0, 40.0]]

[[obstacle]]
kind = "circle"
center = [50.0, 100.0]
radius_m = 10.0

[[fault]]
kind = "outage"
uav = 2
from_s = 10.0
to_s = 12.0
"#;

fn errors(text: &str) -> Vec<ScenarioError> {
    match parse("crossing.toml", text) {
        Ok(_) => panic!("expected errors for:\n{text}"),
        Err(e) => e.0,
    }
}

/// 1-based line and column of the `nth` occurrence of `needle`, for the expected position.
fn at(text: &str, needle: &str, nth: usize) -> (usize, usize) {
    let pos = text
        .match_indices(needle)
        .nth(nth)
        .unwrap_or_else(|| panic!("no {needle:?}"))
        .0;
    let line = text[..pos].matches('\n').count() + 1;
    let col = pos - text[..pos].rfind('\n').map_or(0, |i| i + 1) + 1;
    (line, col)
}

/// Line and column of the value in the `nth` occurrence of `assignment` ("key = value").
fn value_at(text: &str, assignment: &str, nth: usize) -> (usize, usize) {
    let (line, col) = at(text, assignment, nth);
    (line, col + assignment.find("= ").unwrap() + 2)
}

/// Exactly one error, at the given place and field, whose message contains `words`.
#[track_caller]
fn one(text: &str, (line, column): (usize, usize), field: &str, words: &str, kind: ErrorKind) {
    let errs = errors(text);
    assert_eq!(errs.len(), 1, "{errs:#?}");
    let e = &errs[0];
    assert_eq!(
        (e.file.as_str(), e.line, e.column, e.field.as_str()),
        ("crossing.toml", line, column, field),
        "{e}"
    );
    assert!(e.message.contains(words), "{e}");
    assert_eq!(e.kind, kind, "{e}");
    assert!(
        e.to_string()
            .starts_with(&format!("crossing.toml:{line}:{column}: {field}: ")),
        "{e}"
    );
}

#[test]
fn the_base_file_is_valid() {
    let s = parse("crossing.toml", BASE).unwrap();
    assert_eq!(s.uavs.len(), 2);
}

#[test]
fn unknown_key_at_top_level() {
    let t = BASE.replace("duration_s = 100.0\n", "duration_s = 100.0\nspeed = 3\n");
    one(
        &t,
        at(&t, "speed", 0),
        "speed",
        "unknown field `speed`",
        ErrorKind::Schema,
    );
}

#[test]
fn unknown_key_inside_a_uav() {
    let t = BASE.replace(
        "route = [[100.0, 40.0]]",
        "route = [[100.0, 40.0]]\nspeed_mps = 4.0",
    );
    one(
        &t,
        at(&t, "speed_mps", 0),
        "uav[1].speed_mps",
        "unknown field `speed_mps`",
        ErrorKind::Schema,
    );
}

#[test]
fn unknown_key_inside_params_and_an_obstacle() {
    let t = BASE.replace("safe_distance_m = 15.0", "safe_distance = 15.0");
    one(
        &t,
        at(&t, "safe_distance", 0),
        "params.safe_distance",
        "unknown field `safe_distance`",
        ErrorKind::Schema,
    );
    let t = BASE.replace("radius_m = 10.0", "radius = 10.0");
    one(
        &t,
        at(&t, "radius", 0),
        "obstacle[0].radius",
        "unknown field `radius`",
        ErrorKind::Schema,
    );
}

#[test]
fn wrong_type_of_a_route() {
    let t = BASE.replace("route = [[100.0, 40.0]]", "route = \"east\"");
    one(
        &t,
        at(&t, "\"east\"", 0),
        "uav[1].route",
        "expected an array of [x, y] points",
        ErrorKind::Schema,
    );
    let t = BASE.replace("start = [0.0, 40.0]", "start = [0.0, 40.0, 3.0]");
    one(
        &t,
        at(&t, "[0.0, 40.0, 3.0]", 0),
        "uav[1].start",
        "[x, y] point",
        ErrorKind::Schema,
    );
    let t = BASE.replace("id = 2", "id = \"two\"");
    one(
        &t,
        at(&t, "\"two\"", 0),
        "uav[1].id",
        "invalid type",
        ErrorKind::Schema,
    );
}

#[test]
fn unknown_mode_and_missing_key() {
    let t = BASE.replace("mode = \"patrol\"", "mode = \"loiter\"");
    one(
        &t,
        at(&t, "\"loiter\"", 0),
        "uav[0].mode",
        "unknown variant `loiter`",
        ErrorKind::Schema,
    );
    let t = BASE.replace("id = 2\n", "");
    one(
        &t,
        at(&t, "[[uav]]", 1),
        "uav[1]",
        "missing field `id`",
        ErrorKind::Schema,
    );
}

#[test]
fn syntax_error() {
    let t = BASE.replace("mode = \"patrol\"", "mode = \"patrol");
    let errs = errors(&t);
    let e = &errs[0];
    assert_eq!(e.kind, ErrorKind::Syntax, "{e}");
    assert_eq!(
        (e.file.as_str(), e.line),
        ("crossing.toml", at(&t, "mode = ", 0).0),
        "{e}"
    );
    assert!(e.column >= 8, "{e}");
    assert!(
        e.to_string().starts_with(&format!(
            "crossing.toml:{}:{}: uav[0].mode: ",
            e.line, e.column
        )),
        "{e}"
    );
    let t = BASE.replace("duration_s = 100.0", "duration_s = = 100.0");
    let e = &errors(&t)[0];
    assert_eq!(
        (e.line, e.column, e.kind),
        (2, 14, ErrorKind::Syntax),
        "{e}"
    );
}

#[test]
fn duplicate_id() {
    let t = BASE
        .replace("id = 2", "id = 1")
        .replace("uav = 2", "uav = 1");
    one(
        &t,
        value_at(&t, "id = 1", 1),
        "uav[1].id",
        "duplicate id 1",
        ErrorKind::Semantic,
    );
}

#[test]
fn start_inside_an_obstacle() {
    let t = BASE.replace("start = [0.0, 40.0]", "start = [52.0, 98.0]");
    one(
        &t,
        at(&t, "[52.0, 98.0]", 0),
        "uav[1].start",
        "inside obstacle[0]",
        ErrorKind::Semantic,
    );
}

#[test]
fn route_point_inside_a_polygon() {
    let t = BASE.replace(
        "kind = \"circle\"\ncenter = [50.0, 100.0]\nradius_m = 10.0",
        "kind = \"polygon\"\nvertices = [[90.0, 30.0], [110.0, 30.0], [110.0, 50.0], [90.0, 50.0]]",
    );
    one(
        &t,
        at(&t, "[100.0, 40.0]", 0),
        "uav[1].route[0]",
        "inside obstacle[0]",
        ErrorKind::Semantic,
    );
}

#[test]
fn starts_too_close() {
    let t = BASE.replace("start = [0.0, 40.0]", "start = [0.0, 10.0]");
    one(
        &t,
        at(&t, "[0.0, 10.0]", 0),
        "uav[1].start",
        "starts 10.0 m from UAV 1",
        ErrorKind::Semantic,
    );
}

#[test]
fn bad_rates() {
    let t = BASE.replace(
        "safe_distance_m = 15.0",
        "safe_distance_m = 15.0\nsample_hz = 2.0",
    );
    let errs = errors(&t);
    assert_eq!(errs.len(), 1, "{errs:#?}");
    // command_hz is defaulted (4 Hz): the error points at the [params] table that lacks it.
    let e = &errs[0];
    assert_eq!(
        (e.line, e.column, e.field.as_str()),
        (at(&t, "[params]", 0).0, 1, "params.command_hz"),
        "{e}"
    );
    assert!(e.message.contains("exceeds the sample rate 2 Hz"), "{e}");

    let t = BASE.replace(
        "safe_distance_m = 15.0",
        "safe_distance_m = 15.0\nheartbeat_hz = 20.0",
    );
    let e = &errors(&t)[0];
    assert_eq!(
        (e.line, e.column, e.field.as_str()),
        (at(&t, "heartbeat_hz", 0).0, 16, "params.heartbeat_hz"),
        "{e}"
    );

    let t = BASE.replace("safe_distance_m = 15.0", "safe_distance_m = -15.0");
    one(
        &t,
        at(&t, "-15.0", 0),
        "params.safe_distance_m",
        "must be > 0",
        ErrorKind::Semantic,
    );
    let t = BASE.replace(
        "safe_distance_m = 15.0",
        "safe_distance_m = 15.0\nmax_range_m = 16.0",
    );
    one(
        &t,
        value_at(&t, "max_range_m = 16.0", 0),
        "params.max_range_m",
        "must exceed safe_distance_m + margin_m = 18 m",
        ErrorKind::Semantic,
    );
    let t = BASE.replace("safe_distance_m = 15.0", "safe_distance_m = nan");
    one(
        &t,
        at(&t, "nan", 0),
        "params.safe_distance_m",
        "finite",
        ErrorKind::Semantic,
    );
}

#[test]
fn outage_of_an_unknown_uav() {
    let t = BASE.replace("uav = 2", "uav = 7");
    one(
        &t,
        at(&t, "7", 0),
        "fault[0].uav",
        "no [[uav]] has id 7",
        ErrorKind::Semantic,
    );
}

#[test]
fn window_that_ends_before_it_starts() {
    let t = BASE.replace("to_s = 12.0", "to_s = 10.0");
    one(
        &t,
        value_at(&t, "to_s = 10.0", 0),
        "fault[0].to_s",
        "ends (10 s) before it starts (10 s)",
        ErrorKind::Semantic,
    );
}

#[test]
fn loss_above_one() {
    let t = BASE.replace("[[obstacle]]", "[network]\nloss = 1.5\n\n[[obstacle]]");
    one(
        &t,
        at(&t, "1.5", 0),
        "network.loss",
        "probability in [0, 1]",
        ErrorKind::Semantic,
    );
    let t = BASE.replace("kind = \"outage\"\nuav = 2", "kind = \"loss\"\nloss = -0.1");
    one(
        &t,
        at(&t, "-0.1", 0),
        "fault[0].loss",
        "probability in [0, 1]",
        ErrorKind::Semantic,
    );
}

#[test]
fn self_intersecting_polygon() {
    let t = BASE.replace(
        "kind = \"circle\"\ncenter = [50.0, 100.0]\nradius_m = 10.0",
        "kind = \"polygon\"\nvertices = [[0.0, 100.0], [20.0, 120.0], [20.0, 100.0], [0.0, 120.0]]",
    );
    one(
        &t,
        at(&t, "[[0.0, 100.0]", 0),
        "obstacle[0].vertices",
        "self-intersecting",
        ErrorKind::Semantic,
    );
    let t = BASE.replace(
        "radius_m = 10.0",
        "radius_m = 10.0\nvertices = [[0.0, 0.0], [1.0, 0.0]]",
    );
    one(
        &t,
        value_at(&t, "vertices = [[0.0, 0.0]", 0),
        "obstacle[0].vertices",
        "not used by a circle",
        ErrorKind::Semantic,
    );
}

#[test]
fn every_semantic_error_is_reported_in_file_order() {
    let t = BASE
        .replace(
            "safe_distance_m = 15.0",
            "safe_distance_m = 15.0\ncommand_hz = 40.0",
        )
        .replace("id = 2", "id = 1")
        .replace("radius_m = 10.0", "radius_m = -1.0")
        .replace("from_s = 10.0", "from_s = 20.0");
    let errs = errors(&t);
    let fields: Vec<&str> = errs.iter().map(|e| e.field.as_str()).collect();
    // UAV 2 is gone (renamed 1), so the outage of UAV 2 is an error too.
    assert_eq!(
        fields,
        [
            "params.command_hz",
            "uav[1].id",
            "obstacle[0].radius_m",
            "fault[0].uav",
            "fault[0].to_s"
        ],
        "{errs:#?}"
    );
    let text = scenario::ScenarioErrors(errs.clone()).to_string();
    assert_eq!(text.lines().count(), 5);
    assert!(
        text.lines().all(|l| l.starts_with("crossing.toml:")),
        "{text}"
    );
}

#[test]
fn load_names_the_file() {
    let dir = std::env::temp_dir().join(format!("scenario-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("broken.toml");
    std::fs::write(&path, BASE.replace("id = 2", "id = 1")).unwrap();
    let err = scenario::load(&path).unwrap_err();
    assert!(
        err.to_string()
            .starts_with(&format!("{}:14:6: uav[1].id:", path.display())),
        "{err}"
    );
    let missing = dir.join("missing.toml");
    let err = scenario::load(&missing).unwrap_err();
    assert!(
        matches!(err, scenario::LoadError::Io { .. }) && err.to_string().contains("missing.toml"),
        "{err}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn topology_keys_must_match_the_topology() {
    let t = BASE.replace(
        "[[obstacle]]",
        "[network]\ntopology = \"tree\"\nrange_m = 50.0\n\n[[obstacle]]",
    );
    let errs = errors(&t);
    let got: Vec<(usize, &str, &str)> = errs
        .iter()
        .map(|e| (e.line, e.field.as_str(), e.message.as_str()))
        .collect();
    let net = at(&t, "[network]", 0).0;
    assert_eq!(
        got,
        [
            (
                net,
                "network",
                "missing `fanout`, required for topology = \"tree\""
            ),
            (
                net + 2,
                "network.range_m",
                "`range_m` is not used by topology = \"tree\""
            ),
        ],
        "{errs:#?}"
    );
    let t = BASE.replace(
        "[[obstacle]]",
        "[network]\ntopology = \"explicit\"\nedges = [[1, 2], [2, 9]]\n\n[[obstacle]]",
    );
    one(
        &t,
        at(&t, "[2, 9]", 0),
        "network.edges[1]",
        "no [[uav]] has id 9",
        ErrorKind::Semantic,
    );
}

#[test]
fn gcs_timeline_must_be_in_order() {
    let t = BASE.replace(
        "[[obstacle]]",
        "[gcs]\nlaunch_at_s = 5.0\nstart_mission = 3.0\n\n[[obstacle]]",
    );
    one(
        &t,
        value_at(&t, "start_mission = 3.0", 0),
        "gcs.start_mission",
        "not after launch_at_s = 5",
        ErrorKind::Semantic,
    );
    let t = BASE.replace(
        "[[obstacle]]",
        "[gcs]\nrecover_at_s = 50.0\nland = 40.0\n\n[[obstacle]]",
    );
    one(
        &t,
        value_at(&t, "land = 40.0", 0),
        "gcs.land",
        "not after recover_at_s = 50",
        ErrorKind::Semantic,
    );
    let t = BASE.replace(
        "[[obstacle]]",
        "[gcs]\nstart_mission = \"soon\"\n\n[[obstacle]]",
    );
    one(
        &t,
        value_at(&t, "start_mission = \"soon\"", 0),
        "gcs.start_mission",
        "expected \"at_altitude\" or a time",
        ErrorKind::Schema,
    );
}

#[test]
fn uav_fields_are_checked() {
    let t = BASE.replace("mode = \"patrol\"", "mode = \"patrol\"\npriority = 4");
    one(
        &t,
        value_at(&t, "priority = 4", 0),
        "uav[0].priority",
        "must be 1 (low), 2 or 3 (high)",
        ErrorKind::Semantic,
    );
    let t = BASE.replace("route = [[100.0, 40.0]]", "route = []");
    one(
        &t,
        value_at(&t, "route = []", 0),
        "uav[1].route",
        "at least one",
        ErrorKind::Semantic,
    );
    let t = BASE.replace(
        "route = [[100.0, 0.0], [200.0, 0.0]]",
        "route = [[100.0, 0.0]]",
    );
    one(
        &t,
        value_at(&t, "route = [[100.0, 0.0]]", 0),
        "uav[0].route",
        "a patrol needs at least 2 points",
        ErrorKind::Semantic,
    );
    let t = BASE.replace("kind = \"outage\"", "kind = \"latency\"\nextra_ms = 5.0");
    one(
        &t,
        value_at(&t, "uav = 2", 0),
        "fault[0].uav",
        "not used by a latency window",
        ErrorKind::Semantic,
    );
    let t = BASE.replace("duration_s = 100.0", "duration_s = 0");
    let errs = errors(&t);
    assert_eq!(
        (errs[0].line, errs[0].column, errs[0].field.as_str()),
        (2, 14, "duration_s"),
        "{errs:#?}"
    );
}

#[test]
fn gusts_are_read_checked_and_written_back() {
    let t = BASE.replace(
        "safe_distance_m = 15.0",
        "safe_distance_m = 15.0\n\n[plant]\ngust_mps = 1.5",
    );
    let s = parse("crossing.toml", &t).unwrap();
    assert_eq!(s.plant.gust_mps, 1.5);
    assert!(s.to_toml().contains("gust_mps = 1.5"));
    assert_eq!(parse("copy.toml", &s.to_toml()).unwrap(), s);
    // Absent: steady wind.
    assert_eq!(parse("crossing.toml", BASE).unwrap().plant.gust_mps, 0.0);

    let t = BASE.replace(
        "safe_distance_m = 15.0",
        "safe_distance_m = 15.0\n\n[plant]\ngust_mps = -1.0",
    );
    one(
        &t,
        value_at(&t, "gust_mps = -1.0", 0),
        "plant.gust_mps",
        "must be >= 0",
        ErrorKind::Semantic,
    );
}

#[test]
fn a_payload_crash_has_a_time_and_no_end_and_a_window_needs_its_end() {
    let crash = BASE.replace("kind = \"outage\"", "kind = \"payload_crash\"");
    one(
        &crash,
        value_at(&crash, "to_s = 12.0", 0),
        "fault[0].to_s",
        "`to_s` is not used by a payload crash (it does not end)",
        ErrorKind::Semantic,
    );
    let crash = crash.replace("to_s = 12.0\n", "");
    let s = parse("crossing.toml", &crash).expect("a crash without to_s is valid");
    assert_eq!(
        s.faults,
        [scenario::Fault::PayloadCrash { uav: 2, at_s: 10.0 }]
    );
    let open = BASE.replace("to_s = 12.0\n", "");
    one(
        &open,
        at(&open, "[[fault]]", 0),
        "fault[0]",
        "missing `to_s`, required for a fault window",
        ErrorKind::Semantic,
    );
}
