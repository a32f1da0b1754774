//! `verdict::report::plot_obstacle`: a scenario obstacle as the plots draw it, every field kept.

use verdict::report::plot_obstacle;

#[test]
fn circle_keeps_centre_and_radius() {
    let got = plot_obstacle(&scenario::Obstacle::Circle {
        center: [12.5, -7.25],
        radius_m: 31.0,
    });
    assert_eq!(
        got,
        plots::Obstacle2d::Circle {
            center: [12.5, -7.25],
            radius_m: 31.0,
        }
    );
}

#[test]
fn polygon_keeps_its_vertices_in_order() {
    let vertices = vec![[1.0, 2.0], [30.0, 4.0], [5.0, 60.0], [-7.0, 8.5]];
    let got = plot_obstacle(&scenario::Obstacle::Polygon {
        vertices: vertices.clone(),
    });
    assert_eq!(got, plots::Obstacle2d::Polygon { vertices });
}
