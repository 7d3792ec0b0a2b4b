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
        // The loop passes through the cell of every particle: at most half a diagonal away.
        let d = outline.distance_to_edge(*q);
        assert!(
            d <= std::f32::consts::FRAC_1_SQRT_2 * S + 1e-3,
            "{q:?} is {d} from the outline"
        );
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

/// Whether any 2 × 2 block of cells is all set: a wall two particles thick somewhere.
fn has_thick_spot(bp: &softbody::Blueprint) -> Option<(usize, usize)> {
    for r in 0..bp.height().saturating_sub(1) {
        for c in 0..bp.width().saturating_sub(1) {
            if bp.get(r, c) && bp.get(r + 1, c) && bp.get(r, c + 1) && bp.get(r + 1, c + 1) {
                return Some((r, c));
            }
        }
    }
    None
}

/// Set cells with no set cell among their four side neighbours: gaps in a wall.
fn loose_cells(bp: &softbody::Blueprint) -> usize {
    let mut loose = 0;
    for r in 0..bp.height() {
        for c in 0..bp.width() {
            let near = (r > 0 && bp.get(r - 1, c))
                || bp.get(r + 1, c)
                || (c > 0 && bp.get(r, c - 1))
                || bp.get(r, c + 1);
            if bp.get(r, c) && !near {
                loose += 1;
            }
        }
    }
    loose
}

#[test]
fn a_hollow_outline_is_one_particle_thick_at_any_position_and_spacing() {
    // The L of the issue: 40 × 30, perimeter 140, at spacing 1, and moved and scaled around.
    let l_shape = |x: f32, y: f32, k: f32| {
        Outline::new(vec![
            [
                [0.0, 0.0],
                [40.0, 0.0],
                [40.0, 10.0],
                [15.0, 10.0],
                [15.0, 30.0],
                [0.0, 30.0],
            ]
            .iter()
            .map(|p| [x + k * p[0], y + k * p[1]])
            .collect(),
        ])
        .unwrap()
    };
    for (x, y) in [
        (0.0, 0.0),
        (0.5, 0.5),
        (0.25, 0.75),
        (100.3, -7.9),
        (-3.5, 2.0),
    ] {
        for (k, spacing) in [(1.0, 1.0), (6.0, 6.0), (5.0, 3.0), (2.0, 0.7)] {
            let outline = l_shape(x, y, k);
            let bp = outline.to_blueprint(spacing, false).unwrap().blueprint;
            assert_eq!(
                has_thick_spot(&bp),
                None,
                "the wall is two thick at offset ({x}, {y}), scale {k}, spacing {spacing}:\n{}",
                bp.to_text()
            );
            assert_eq!(loose_cells(&bp), 0, "a gap in the wall:\n{}", bp.to_text());
            // Along lattice lines the wall has a particle per spacing of outline: its perimeter
            // (140 × k) in spacings, give or take the corners and the staircase of a line that
            // does not lie on the lattice (never twice as many).
            let perimeter = 140.0 * k / spacing;
            let n = bp.particle_count() as f32;
            assert!(
                n >= perimeter - 6.0 && n <= perimeter + 8.0,
                "{n} particles for a perimeter of {perimeter} spacings (offset ({x}, {y}), scale {k}, spacing {spacing})"
            );
        }
    }
    // The case exactly: the wall had 274 particles (two thick along lattice lines).
    let bp = l_shape(0.0, 0.0, 1.0)
        .to_blueprint(1.0, false)
        .unwrap()
        .blueprint;
    assert!(
        (139..=141).contains(&bp.particle_count()),
        "{}",
        bp.particle_count()
    );
}

#[test]
fn a_hollow_circle_and_a_drawn_stroke_are_one_thick_and_closed() {
    for (r, spacing) in [(60.0, 5.0), (10.0, 1.0), (33.3, 2.7)] {
        let outline = Outline::new(vec![circle([13.7, -4.2], r, 97)]).unwrap();
        let bp = outline.to_blueprint(spacing, false).unwrap().blueprint;
        assert_eq!(has_thick_spot(&bp), None, "{}", bp.to_text());
        assert_eq!(loose_cells(&bp), 0, "{}", bp.to_text());
    }
}

#[test]
fn sharp_corners_and_jittery_strokes_stay_one_thick() {
    let shapes: Vec<Vec<[f32; 2]>> = vec![
        vec![[0.0, 0.0], [40.0, 0.0], [20.0, 30.0]],
        vec![[20.0, 0.0], [40.0, 15.0], [20.0, 30.0], [0.0, 15.0]],
        vec![[0.0, 0.0], [50.0, 3.0], [0.0, 6.0]],
        // A freehand circle: corners 3 units apart with a jitter of a unit.
        (0..120)
            .map(|i| {
                let a = i as f32 / 120.0 * std::f32::consts::TAU;
                let j = if i % 2 == 0 { 1.0 } else { -1.0 };
                [(60.0 + j) * a.cos(), (60.0 + j) * a.sin()]
            })
            .collect(),
    ];
    for shape in shapes {
        for spacing in [1.0, 2.5, 6.0] {
            let outline = Outline::new(vec![shape.clone()]).unwrap();
            let bp = outline.to_blueprint(spacing, false).unwrap().blueprint;
            assert_eq!(
                has_thick_spot(&bp),
                None,
                "spacing {spacing}:\n{}",
                bp.to_text()
            );
            assert_eq!(loose_cells(&bp), 0, "a gap in the wall:\n{}", bp.to_text());
        }
    }
}

#[test]
fn outlines_of_many_points_or_great_length_are_refused_before_the_work() {
    // A zigzag of 10^6 corners across a 5000 × 1000 lattice: 10^6 edges of 5000 spacings each.
    let zig: Vec<[f32; 2]> = (0..1_000_000)
        .map(|i| [if i % 2 == 0 { 0.0 } else { 5_000.0 }, i as f32 * 1e-3])
        .collect();
    let outline = Outline::new(vec![zig]).unwrap();
    let e = outline.to_blueprint(1.0, false).unwrap_err().to_string();
    assert!(
        e.contains("outline length") && e.contains("over the limit"),
        "{e}"
    );
}
