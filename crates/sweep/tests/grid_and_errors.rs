//! Grid campaigns, and campaign files that are wrong: every error names file:line:column and
//! the field.

use std::path::Path;

use sweep::campaign::{self, Campaign, CampaignErrors};

fn parse(text: &str) -> Result<Campaign, CampaignErrors> {
    Campaign::parse(text, Path::new("camp.toml"))
}

/// The single error of `text`, which must start with `camp.toml:LINE:COL: FIELD: ` where
/// LINE:COL is the place of `needle`, and contain `words`.
#[track_caller]
fn one_error(text: &str, needle: &str, field: &str, words: &str) {
    let errs = parse(text).expect_err("expected an error");
    assert_eq!(errs.len(), 1, "{errs}");
    let pos = text.find(needle).unwrap_or_else(|| panic!("no {needle:?}"));
    let line = text[..pos].matches('\n').count() + 1;
    let col = pos - text[..pos].rfind('\n').map_or(0, |i| i + 1) + 1;
    let e = &errs.0[0];
    assert!(
        e.to_string()
            .starts_with(&format!("camp.toml:{line}:{col}: {field}: ")),
        "{e} (expected at {line}:{col}, field {field})"
    );
    assert!(e.message.contains(words), "{e}");
}

const GRID: &str = r#"name = "g"
kind = "grid"
seed = 4
base = "hils-crossing-patrol"
seeds_per_cell = 2

[axes]
"network.loss" = [0.0, 0.1, 0.3]
"plant.wind_mps" = [[0, 0, 0], [2, 0, 0]]
"params.margin_m" = [0, 3]
"#;

#[test]
fn grid_cells_times_seeds_are_the_runs_and_axes_land_in_the_scenario() {
    let c = parse(GRID).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(c.runs(), 3 * 2 * 2 * 2);
    assert_eq!(
        c.axes(),
        ["network.loss", "plant.wind_mps", "params.margin_m"]
    );
    let (s0, p0) = c.run(0).unwrap();
    let (s1, p1) = c.run(1).unwrap();
    // Runs 0 and 1 are the two seeds of cell 0.
    assert_eq!(p0, p1);
    assert_ne!(s0.seed, s1.seed);
    assert_eq!(s0.seed, campaign::run_seed(4, 0));
    assert_eq!(s1.name, "g-1");
    // The last axis varies fastest: run 2 is cell 1 (margin 3).
    let (s2, p2) = c.run(2).unwrap();
    assert_eq!(s2.params.margin_m, 3.0);
    assert_eq!(p2["params.margin_m"], 3);
    // Run 23 is the last cell: loss 0.3, wind [2, 0, 0], margin 3.
    let (s, p) = c.run(23).unwrap();
    assert_eq!(s.network.loss, 0.3);
    assert_eq!(s.plant.wind_mps, [2.0, 0.0, 0.0]);
    assert_eq!(s.params.margin_m, 3.0);
    assert_eq!(p["network.loss"], 0.3);
    assert_eq!(p["plant.wind_mps"], serde_json::json!([2, 0, 0]));
    // Everything else is the base.
    let base = scenario::builtin("hils-crossing-patrol").unwrap();
    assert_eq!(s.uavs, base.uavs);
    // What `hil check` does, and determinism.
    assert_eq!(scenario::parse("x.toml", &s.to_toml()).unwrap(), s);
    assert_eq!(c.run(23).unwrap(), (s, p));
    assert!(c.run(24).is_err());

    let b = campaign::builtin("crossing-grid").unwrap();
    assert_eq!(b.runs(), 3 * 3 * 5);
    for k in 0..b.runs() {
        b.run(k).unwrap();
    }
}

#[test]
fn nested_axis_tables_are_dotted_paths_too() {
    let t = GRID.replace("\"network.loss\" = ", "network.loss = ");
    let c = parse(&t).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(
        c.axes(),
        ["network.loss", "plant.wind_mps", "params.margin_m"]
    );
}

#[test]
fn a_bad_axis_is_an_error_naming_it() {
    let t = GRID.replace("\"params.margin_m\"", "\"params.margn_m\"");
    one_error(&t, "0, 3]", "axes.\"params.margn_m\"[0]", "params.margn_m");
    let e = parse(&t).unwrap_err().to_string();
    assert!(e.contains("unknown field `margn_m`"), "{e}");

    let t = GRID.replace("\"params.margin_m\"", "\"weather.rain\"");
    one_error(
        &t,
        "0, 3]",
        "axes.\"weather.rain\"[0]",
        "`weather.rain` is not a field",
    );

    // A value the scenario rejects names the axis and the value's place.
    let t = GRID.replace("[0.0, 0.1, 0.3]", "[0.0, 1.5]");
    one_error(&t, "1.5]", "axes.\"network.loss\"[1]", "probability");

    let t = GRID.replace("\"params.margin_m\"", "\"fault\"");
    one_error(&t, "\"fault\"", "axes.fault", "a field of one");

    let t = GRID.replace("base = \"hils-crossing-patrol\"", "base = \"no-such.toml\"");
    one_error(&t, "\"no-such.toml\"", "base", "not a built-in scenario");
}

/// GRID with a `[[fault]]` crashing `uav`'s payload at 60 s, then `axes` more axes.
fn grid_with_crash(uav: u32, axes: &str) -> String {
    GRID.replace(
        "[axes]",
        &format!(
            "[[fault]]\nkind = \"payload_crash\"\nuav = {uav}\nfrom_s = 60.0\n\n[axes]\n{axes}"
        ),
    )
}

#[test]
fn a_grid_adds_its_faults_to_the_base_and_varies_their_fields() {
    let t = grid_with_crash(113, "\"fault[0].uav\" = [102, 107]");
    let c = parse(&t).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(c.runs(), 2 * 3 * 2 * 2 * 2);
    let (s, p) = c.run(c.runs() - 1).unwrap();
    assert_eq!(
        s.faults,
        [scenario::Fault::PayloadCrash {
            uav: 107,
            at_s: 60.0
        }]
    );
    assert_eq!(p["fault[0].uav"], 107);

    // The base must take the faults, and an axis cannot reach past them.
    let t = grid_with_crash(999, "");
    one_error(&t, "[[fault]]", "fault", "999");
    let t = GRID.replace("\"params.margin_m\"", "\"fault[0].uav\"");
    one_error(
        &t,
        "0, 3]",
        "axes.\"fault[0].uav\"[0]",
        "no `fault` in the base",
    );

    let b = campaign::builtin("payload-crashes").unwrap();
    assert_eq!(b.runs(), 8 * 25);
    for k in 0..b.runs() {
        b.run(k).unwrap();
    }
    // Two faults, each with its own crash time: every pair of times, both crashes in each run.
    let b = campaign::builtin("two-payload-crashes").unwrap();
    assert_eq!(b.runs(), 15 * 15);
    let mut pairs = std::collections::BTreeSet::new();
    for k in 0..b.runs() {
        let (s, _) = b.run(k).unwrap();
        let crash_of = |victim: u32| {
            s.faults
                .iter()
                .find_map(|f| match f {
                    scenario::Fault::PayloadCrash { uav, at_s } if *uav == victim => {
                        Some((at_s * 2.0) as i64)
                    }
                    _ => None,
                })
                .unwrap_or_else(|| panic!("run {k}: no crash of {victim}"))
        };
        pairs.insert((crash_of(103), crash_of(107)));
    }
    assert_eq!(pairs.len(), 15 * 15);
}

#[test]
fn a_grid_base_file_is_relative_to_the_campaign() {
    let dir = std::env::temp_dir().join(format!("sweep-grid-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let base = scenario::builtin("paper-case4").unwrap();
    std::fs::write(dir.join("base.toml"), base.to_toml()).unwrap();
    let text = GRID.replace("\"hils-crossing-patrol\"", "\"base.toml\"");
    std::fs::write(dir.join("camp.toml"), &text).unwrap();
    let c = Campaign::load(&dir.join("camp.toml")).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(c.run(0).unwrap().0.uavs, base.uavs);
    std::fs::remove_dir_all(&dir).unwrap();
}

const RANDOM: &str = r#"name = "r"
kind = "random"
runs = 10

[uavs]
count = [8, 12]
area_m = [400, 600]

[network]
loss = [0.0, 0.2]
outages = { count = [0, 2], length_s = 2.0 }
"#;

#[test]
fn a_small_random_campaign_parses() {
    let c = parse(RANDOM).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(c.runs(), 10);
    for k in 0..10 {
        let (s, _) = c.run(k).unwrap();
        assert!((8..=12).contains(&s.uavs.len()));
    }
}

#[test]
fn unknown_keys_are_errors() {
    let t = RANDOM.replace("area_m = [400, 600]", "area_m = [400, 600]\nspeed = 3");
    one_error(&t, "speed", "uavs.speed", "unknown field `speed`");
    let t = RANDOM.replace("runs = 10", "runs = 10\nrun = 3");
    one_error(&t, "run = 3", "run", "unknown field `run`");
    let t = RANDOM.replace("[network]", "[params]\nsafe_dist = 3\n\n[network]");
    one_error(
        &t,
        "safe_dist",
        "params.safe_dist",
        "unknown field `safe_dist`",
    );
    let t = RANDOM.replace("length_s = 2.0", "length = 2.0");
    one_error(
        &t,
        "length = ",
        "network.outages.length",
        "unknown field `length`",
    );
}

#[test]
fn bad_ranges_are_errors() {
    let t = RANDOM.replace("count = [8, 12]", "count = [12, 8]");
    one_error(
        &t,
        "[12, 8]",
        "uavs.count",
        "lo = 12 is greater than hi = 8",
    );
    let t = RANDOM.replace("count = [0, 2]", "count = [-1, 2]");
    one_error(&t, "-1", "network.outages.count[0]", "must be >= 0");
    let t = RANDOM.replace("loss = [0.0, 0.2]", "loss = [0.0, 1.2]");
    one_error(&t, "1.2", "network.loss[1]", "must be in [0, 1]");
    let t = RANDOM.replace("area_m = [400, 600]", "area_m = [400, 600, 800]");
    one_error(&t, "[400, 600, 800]", "uavs.area_m", "a range is [lo, hi]");
    let t = RANDOM.replace("runs = 10", "runs = -5");
    one_error(&t, "-5", "runs", "must be >= 0");
    // 12 UAVs on patrol lanes 18 m apart do not fit in 100 m.
    let t = RANDOM.replace("area_m = [400, 600]", "area_m = 100\nmin_spacing_m = 18");
    let errs = parse(&t).unwrap_err();
    assert!(errs.iter().all(|e| e.field == "uavs.area_m"), "{errs}");
    assert!(
        errs.to_string().contains("patrol_lanes layout needs"),
        "{errs}"
    );
}

#[test]
fn wrong_types_are_errors() {
    let t = RANDOM.replace("count = [8, 12]", "count = \"many\"");
    one_error(
        &t,
        "\"many\"",
        "uavs.count",
        "invalid type: a string, expected an integer or a [lo, hi] range",
    );
    let t = RANDOM.replace("count = [8, 12]", "count = [8.5, 12]");
    one_error(
        &t,
        "8.5",
        "uavs.count[0]",
        "invalid type: a float, expected an integer",
    );
    let t = RANDOM.replace("runs = 10", "runs = 10\n[[uavs]]");
    assert!(parse(&t).is_err());
    let t = RANDOM.replace("[uavs]", "[uavs]\nlayout = [\"antipodal\", \"spiral\"]");
    one_error(
        &t,
        "\"spiral\"",
        "uavs.layout[1]",
        "unknown value \"spiral\"",
    );
    let t = RANDOM.replace("kind = \"random\"", "kind = \"sweep\"");
    one_error(&t, "\"sweep\"", "kind", "expected \"random\" or \"grid\"");
}

#[test]
fn several_errors_are_all_reported_in_file_order() {
    let t = RANDOM
        .replace("count = [8, 12]", "count = [12, 8]")
        .replace("loss = [0.0, 0.2]", "loss = \"high\"");
    let errs = parse(&t).unwrap_err();
    assert_eq!(errs.len(), 2, "{errs}");
    assert_eq!(errs.0[0].field, "uavs.count");
    assert_eq!(errs.0[1].field, "network.loss");
    assert!(errs.0[0].line < errs.0[1].line);
}

#[test]
fn syntax_errors_and_missing_files_are_located() {
    let errs = parse("name = \"x\"\nkind = = 3\n").unwrap_err();
    assert!(errs.to_string().starts_with("camp.toml:2:"), "{errs}");
    let e = Campaign::load(Path::new("/no/such/campaign.toml")).unwrap_err();
    assert!(e.to_string().contains("/no/such/campaign.toml"), "{e}");
}
