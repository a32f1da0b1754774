//! The margin band pushes back, and a stale report widens it: a hovering UAV with a hovering
//! neighbour in the band must open the distance (faster the deeper it is), and the same
//! neighbour just outside the band counts as inside it once its report is old enough for it to
//! have manoeuvred that far.

use avoid::{Agent, DVec3, Neighbour, Obstacles, Params, decide};

/// Safe distance 15 m (7.5 m radii, the default), margin 3 m: the band is 15–18 m.
fn own() -> Agent {
    Agent {
        id: 1,
        position: DVec3::new(0.0, 0.0, 50.0),
        velocity: DVec3::ZERO,
        priority: 2,
        radius_m: 7.5,
    }
}

/// A hovering neighbour `x` m east whose report is `age_s` old.
fn hovering(x: f64, age_s: f64) -> Neighbour {
    Neighbour {
        id: 2,
        position: DVec3::new(x, 0.0, 50.0),
        velocity: DVec3::ZERO,
        priority: 2,
        age_s,
        radius_m: 7.5,
    }
}

/// Speed away from the neighbour (west) of the decision for a UAV that wants to hover.
fn opening_mps(nb: Neighbour) -> f64 {
    let d = decide(
        &Params::default(),
        &own(),
        DVec3::ZERO,
        &[nb],
        &Obstacles::empty(),
    );
    -d.chosen.x
}

#[test]
fn a_pair_in_the_band_opens_faster_the_deeper_it_is() {
    // Separation speed 1 m/s at 15 m, 0 at 18 m: 1/3 m/s at 17 m, 2/3 m/s at 16 m (the
    // acceleration limit allows 0.5 m/s in one period from a hover).
    let at_17 = opening_mps(hovering(17.0, 0.0));
    assert!((at_17 - 1.0 / 3.0).abs() < 1e-6, "{at_17}");
    let at_16 = opening_mps(hovering(16.0, 0.0));
    assert!(at_16 >= 0.5 - 1e-9, "{at_16}");
    // Outside the band a hover is free.
    assert!(opening_mps(hovering(18.5, 0.0)).abs() < 1e-12);
}

#[test]
fn a_stale_neighbour_just_outside_the_band_is_inside_it() {
    // At 2 m/s² a 2 s old report may be 4 m off: the band reaches 22 m, and 19.5 m is
    // (22 - 19.5) / 7 of the way in.
    assert!(opening_mps(hovering(19.5, 0.0)).abs() < 1e-12);
    let stale = opening_mps(hovering(19.5, 2.0));
    assert!((stale - 2.5 / 7.0).abs() < 1e-6, "{stale}");
}
