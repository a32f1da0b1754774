//! `models::topology`: each scenario topology becomes the air model's, every field kept.

use world::Topology as W;

#[test]
fn every_kind_keeps_its_fields() {
    let cases = [
        (scenario::Topology::Full, W::Full),
        (
            scenario::Topology::Range { range_m: 87.5 },
            W::Range { range_m: 87.5 },
        ),
        (scenario::Topology::Ring, W::Ring),
        (scenario::Topology::Line, W::Line),
        (
            scenario::Topology::Tree { fanout: 3 },
            W::Tree { fanout: 3 },
        ),
        (
            scenario::Topology::Explicit {
                edges: vec![[102, 113], [113, 25600], [7, 102]],
            },
            W::Explicit {
                edges: vec![(102, 113), (113, 25600), (7, 102)],
            },
        ),
    ];
    for (from, want) in cases {
        assert_eq!(models::topology(&from), want, "{from:?}");
    }
}

#[test]
fn the_air_config_uses_it() {
    let mut s = scenario::builtin(scenario::DEFAULT_SCENARIO).unwrap();
    s.network.topology = scenario::Topology::Tree { fanout: 2 };
    assert_eq!(models::air_config(&s, 1).topology, W::Tree { fanout: 2 });
}
