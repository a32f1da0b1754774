//! `obstacle_from_wire`: a wire obstacle becomes the avoidance's, every field kept.

use glam::DVec2;
use payload_core::obstacle_from_wire;
use proto::gcs_to_uav::Obstacle;

#[test]
fn circle_keeps_centre_and_radius() {
    let got = obstacle_from_wire(&Obstacle::Circle {
        center: [12.5, -7.25],
        radius_m: 31.0,
    });
    assert_eq!(
        got,
        avoid::ObstacleShape::Circle {
            center: DVec2::new(12.5, -7.25),
            radius_m: 31.0,
        }
    );
}

#[test]
fn polygon_keeps_its_vertices_in_order() {
    let got = obstacle_from_wire(&Obstacle::Polygon {
        vertices: vec![[1.0, 2.0], [30.0, 4.0], [5.0, 60.0], [-7.0, 8.5]],
    });
    assert_eq!(
        got,
        avoid::ObstacleShape::Polygon {
            vertices: vec![
                DVec2::new(1.0, 2.0),
                DVec2::new(30.0, 4.0),
                DVec2::new(5.0, 60.0),
                DVec2::new(-7.0, 8.5),
            ],
        }
    );
}
