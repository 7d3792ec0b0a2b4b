//! Drawn outlines become bodies: hollow ones along the outline, filled ones with the outline's
//! area, holes empty, bad outlines a clear error.
#![allow(clippy::unwrap_used)] // Test code: a failed unwrap is a failed test.

use softbody::body::Outline;
use softbody::{BodyBuilder, Dim2};

const S: f32 = 5.0;

fn circle(c: [f32; 2], r: f32, n: usize) -> Vec<[f32; 2]> {
    (0..n)
        .map(|i| {
            let a = i as f32 / n as f32 * std::f32::consts::TAU;
            [c[0] + r * a.cos(), c[1] + r * a.sin()]
        })
        .collect()
}

fn particles(outline: &Outline, filled: bool) -> Vec<[f32; 2]> {
    let drawn = outline.to_blueprint(S, filled).unwrap();
    let body = BodyBuilder::blueprint(&drawn.blueprint)
        .spacing(S)
        .origin(drawn.centre)
        .build()
        .unwrap();
    body.positions().iter().map(|p| [p.x, p.y]).collect()
}

#[test]
fn a_hollow_body_has_particles_only_along_the_outline_at_the_spacing() {
    let outline = Outline::new(vec![circle([100.0, 50.0], 60.0, 90)]).unwrap();
    let p = particles(&outline, false);
    for q in &p {
        let d = outline.distance_to_edge(*q);
        assert!(d <= 0.5 * S + 1e-3, "{q:?} is {d} from the outline");
    }
    // Every stretch of the outline has a particle near it, and neighbours are a spacing apart.
    for t in circle([100.0, 50.0], 60.0, 200) {
        let near = p
            .iter()
            .map(|q| ((q[0] - t[0]).powi(2) + (q[1] - t[1]).powi(2)).sqrt())
            .fold(f32::MAX, f32::min);
        assert!(near <= S, "a gap in the outline at {t:?}: {near}");
    }
    let perimeter = std::f32::consts::TAU * 60.0;
    let n = p.len() as f32;
    assert!(
        n > perimeter / S && n < 2.0 * perimeter / S,
        "{n} particles for {perimeter}"
    );
    // Nothing in the middle.
    assert!(
        p.iter()
            .all(|q| ((q[0] - 100.0).powi(2) + (q[1] - 50.0).powi(2)).sqrt() > 50.0)
    );
}

#[test]
fn a_filled_body_has_as_many_particles_as_its_area_holds() {
    let shapes = [
        circle([0.0, 0.0], 80.0, 120),
        vec![[0.0, 0.0], [200.0, 0.0], [200.0, 90.0], [0.0, 90.0]],
        vec![[0.0, 0.0], [150.0, 20.0], [60.0, 140.0]],
    ];
    for shape in shapes {
        let outline = Outline::new(vec![shape]).unwrap();
        let n = particles(&outline, true).len() as f32;
        let expected = outline.area() / (S * S);
        assert!(
            (n - expected).abs() < 0.12 * expected,
            "{n} particles, area holds {expected}"
        );
    }
}

#[test]
fn an_inner_loop_cuts_a_hole_with_no_particles() {
    let outline = Outline::new(vec![
        vec![[0.0, 0.0], [200.0, 0.0], [200.0, 120.0], [0.0, 120.0]],
        circle([100.0, 60.0], 35.0, 80),
    ])
    .unwrap();
    let p = particles(&outline, true);
    for q in &p {
        let r = ((q[0] - 100.0).powi(2) + (q[1] - 60.0).powi(2)).sqrt();
        assert!(r > 35.0 - 0.5 * S - 1e-3, "{q:?} is in the hole");
    }
    let expected = outline.area() / (S * S);
    assert!((p.len() as f32 - expected).abs() < 0.15 * expected);
    // The hole's own outline row is there: particles ring the hole.
    assert!(p.iter().any(|q| {
        let r = ((q[0] - 100.0).powi(2) + (q[1] - 60.0).powi(2)).sqrt();
        r < 35.0 + 0.5 * S
    }));
}

#[test]
fn a_body_is_built_where_it_was_drawn() {
    let outline = Outline::new(vec![vec![
        [300.0, 200.0],
        [400.0, 200.0],
        [400.0, 260.0],
        [300.0, 260.0],
    ]])
    .unwrap();
    let drawn = outline.to_blueprint(S, true).unwrap();
    let body = BodyBuilder::<Dim2>::blueprint(&drawn.blueprint)
        .spacing(S)
        .origin(drawn.centre)
        .build()
        .unwrap();
    let c = body.centre_of_mass();
    assert!(
        (c.x - 350.0).abs() < 1.0 && (c.y - 230.0).abs() < 1.0,
        "{c}"
    );
}

#[test]
fn self_intersecting_and_tiny_outlines_give_a_body_or_a_clear_reason() {
    // A bow tie crosses itself: its two lobes are filled.
    let bow = Outline::new(vec![vec![
        [0.0, 0.0],
        [100.0, 60.0],
        [100.0, 0.0],
        [0.0, 60.0],
    ]])
    .unwrap();
    let n = particles(&bow, true).len();
    assert!(n > 50, "{n}");
    // A shape far below the spacing has no lattice point near it.
    let tiny = Outline::new(vec![vec![[0.1, 0.1], [0.2, 0.1], [0.15, 0.2]]]).unwrap();
    let err = tiny.to_blueprint(1000.0, true).unwrap_err().to_string();
    assert!(err.contains("smaller than one particle"), "{err}");
    // Bad input.
    let e = Outline::new(vec![vec![[0.0, 0.0], [1.0, 1.0]]])
        .unwrap_err()
        .to_string();
    assert!(e.contains("outline[0]") && e.contains("at least 3"), "{e}");
    let e = Outline::new(vec![vec![[0.0, 0.0], [f32::NAN, 1.0], [2.0, 0.0]]])
        .unwrap_err()
        .to_string();
    assert!(e.contains("outline[0][1]") && e.contains("finite"), "{e}");
    assert!(Outline::new(Vec::new()).is_err());
    let huge = Outline::new(vec![vec![[0.0, 0.0], [1e9, 0.0], [0.0, 1e9]]]).unwrap();
    assert!(
        huge.to_blueprint(1.0, true)
            .unwrap_err()
            .to_string()
            .contains("over the limit")
    );
    assert!(bow.to_blueprint(0.0, true).is_err());
}
