//! An external stage's surfaces meet the world's contact response: a wall of the stage bounces a
//! body as the world's own wall does, and a party of the stage takes the response's impulses with
//! momentum kept.
#![allow(clippy::unwrap_used)] // Test code: a failed unwrap is a failed test.

use glam::Vec2;
use softbody::world::{Bounds, ExternalContacts, ExternalStage, Substep, Surface, WorldSettings};
use softbody::{Body, BodyBuilder, Builtin, Dim, Dim2, Mode, RigidMotion, World};

/// A wall at x = 0 that the core knows nothing about: particles left of their radius are pushed
/// out, and every push is recorded for the response (as a fixed surface, or as party 0).
struct Wall {
    contacts: ExternalContacts<Dim2>,
    /// The party's mass, if the wall is one; what the response and the pushes gave it.
    party: Option<f64>,
    momentum: f64,
}

impl Wall {
    fn push_out(&mut self, step: &Substep<Dim2>, bodies: &mut [Body<Dim2>], first: bool) {
        let surface = if self.party.is_some() {
            Surface::Party(0)
        } else {
            Surface::Fixed(7)
        };
        for (k, body) in bodies.iter_mut().enumerate() {
            let r = body.collision_radius();
            let centre = <Dim2 as Dim>::narrow(body.pose().centre);
            let masses: Vec<f32> = (0..body.len()).map(|i| body.rest().mass(i)).collect();
            let (x, x0) = body.predicted_mut();
            for i in 0..x.len() {
                if x[i].x >= r {
                    continue;
                }
                let speed = (x0[i].x - x[i].x) / step.h;
                if first && speed > 1.0 {
                    let m = f64::from(masses[i]);
                    self.contacts
                        .fast(k, surface, centre, m, x[i], Vec2::X, f64::from(speed));
                }
                let depth = r - x[i].x;
                x[i].x = r;
                let w = f64::from(masses[i] * depth);
                self.contacts
                    .push(k, surface, centre, w, x[i], Vec2::X, Vec2::ZERO);
                // The push's reaction on the wall.
                self.momentum -= w / f64::from(step.h);
            }
        }
    }
}

impl ExternalStage<Dim2> for Wall {
    fn collide(&mut self, step: &Substep<Dim2>, bodies: &mut [Body<Dim2>]) {
        self.contacts.clear();
        self.push_out(step, bodies, true);
    }

    fn settle(&mut self, step: &Substep<Dim2>, bodies: &mut [Body<Dim2>]) {
        self.push_out(step, bodies, false);
    }

    fn contacts(&mut self) -> Option<&mut ExternalContacts<Dim2>> {
        if let Some(mass) = self.party {
            let mut motion = RigidMotion::<Dim2>::still([-50.0, 0.0].into());
            motion.mass = mass;
            motion.inverse_inertia = glam::DMat2::from_diagonal([1.0 / (mass * 1e4); 2].into());
            self.contacts.add_party(motion);
        }
        (!self.contacts.is_empty()).then_some(&mut self.contacts)
    }

    fn end_substep(&mut self, _: &Substep<Dim2>, _: &[Body<Dim2>]) {
        if let (Some(mass), Some((dv, _))) = (self.party, self.contacts.party_change(0)) {
            self.momentum += dv.x * mass;
        }
    }
}

fn block() -> Body<Dim2> {
    let mut b = BodyBuilder::builtin(Builtin::Rectangle {
        width: 6,
        height: 6,
    })
    .unwrap()
    .spacing(4.0)
    .origin([40.0, 50.0])
    .stiffness(1.0)
    .damping(0.0)
    .mode(Mode::Continuous)
    .build()
    .unwrap();
    let n = b.len();
    b.set_velocities(&vec![Vec2::new(-200.0, 0.0); n]).unwrap();
    b
}

fn world(bounds: bool) -> World<Dim2> {
    let mut w = World::<Dim2>::new(1.0 / 60.0).unwrap();
    w.set_settings(WorldSettings {
        restitution: 0.5,
        bounds: bounds.then(|| Bounds::new(Vec2::new(0.0, -1e4), Vec2::new(1e4, 1e4)).unwrap()),
        ..WorldSettings::default()
    })
    .unwrap();
    w.add(block());
    w
}

#[test]
fn a_body_bounces_off_an_external_wall_as_off_the_worlds_own() {
    let mut own = world(true);
    for _ in 0..60 {
        own.step().unwrap();
    }
    let mut outside = world(false);
    let mut wall = Wall {
        contacts: ExternalContacts::default(),
        party: None,
        momentum: 0.0,
    };
    for _ in 0..60 {
        outside.step_with(&mut wall).unwrap();
    }
    let v = |w: &World<Dim2>| w.bodies()[0].rigid_motion().velocity.x;
    let (a, b) = (v(&own), v(&outside));
    // Restitution 0.5 of the body as a whole: it leaves at about half its speed.
    assert!((a - 100.0).abs() < 10.0, "off the world's wall: {a}");
    assert!(
        (a - b).abs() < 0.01 * a.abs(),
        "world's wall {a}, external wall {b}"
    );
}

#[test]
fn a_party_takes_the_responses_impulses_and_momentum_is_kept() {
    let mut w = world(false);
    let mut wall = Wall {
        contacts: ExternalContacts::default(),
        party: Some(1e6),
        momentum: 0.0,
    };
    let before = w.bodies()[0].rigid_motion().velocity.x * w.bodies()[0].rest().total_mass();
    for _ in 0..60 {
        w.step_with(&mut wall).unwrap();
    }
    let b = &w.bodies()[0];
    let after = b.rigid_motion().velocity.x * b.rest().total_mass();
    assert!(after > 0.3 * before.abs(), "it bounced: {before} → {after}");
    let total = after + wall.momentum;
    assert!(
        (total - before).abs() < 1e-3 * before.abs(),
        "momentum {before} → {after} + the wall's {}",
        wall.momentum
    );
}

/// A block stretched to the right and let go in a physical world with nothing near it: its
/// right edge after 0.5 s, stepped at `dt` with `substeps`.
fn wobble(dt: f64, substeps: u32) -> f64 {
    let mut w = World::<Dim2>::new(dt).unwrap();
    w.set_settings(WorldSettings {
        bounds: Some(Bounds::new(Vec2::splat(-1e4), Vec2::splat(1e4)).unwrap()),
        substeps,
        ..WorldSettings::default()
    })
    .unwrap();
    let mut b = BodyBuilder::builtin(Builtin::Rectangle {
        width: 8,
        height: 4,
    })
    .unwrap()
    .spacing(4.0)
    .stiffness(0.05)
    .damping(0.05)
    .deformation(softbody::Deformation::Linear { beta: 1.0 })
    .mode(Mode::Continuous)
    .build()
    .unwrap();
    let stretched: Vec<Vec2> = b
        .positions()
        .iter()
        .map(|p| Vec2::new(p.x * 1.3, p.y))
        .collect();
    b.set_positions(&stretched).unwrap();
    w.add(b);
    let steps = (0.5 / dt).round() as usize;
    for _ in 0..steps {
        w.step().unwrap();
    }
    let right = w.bodies()[0]
        .positions()
        .iter()
        .map(|p| p.x)
        .fold(f32::MIN, f32::max);
    f64::from(right)
}

#[test]
fn stiffness_and_damping_mean_the_same_at_any_step_and_substep_count() {
    // Stiffness and damping are per 1/60 s: the wobble converges as the step shrinks, at first
    // order (the implicit pull's error is O(h): each halving takes about 0.7 of the difference
    // here; the stability issue's target is 0.6)…
    let h = 1.0 / 60.0;
    let e: Vec<f64> = [1.0, 2.0, 4.0].iter().map(|k| wobble(h / k, 1)).collect();
    let (d1, d2) = ((e[0] - e[1]).abs(), (e[1] - e[2]).abs());
    assert!(d2 <= 0.75 * d1 && d2 < 4.0, "h, h/2, h/4: {e:?}");
    // …and as the substeps grow, automatic ones the same way.
    let s: Vec<f64> = [1, 2, 4, 8].iter().map(|&n| wobble(h, n)).collect();
    let d: Vec<f64> = s.windows(2).map(|w| (w[0] - w[1]).abs()).collect();
    assert!(
        d[1] <= 0.75 * d[0] && d[2] <= 0.75 * d[1],
        "1, 2, 4, 8 substeps: {s:?}"
    );
    // The same spring: after 0.5 s the edge is where the finest run has it, to a tenth of the
    // stretch, at every step tried (per substep, 8 substeps were 8 times as stiff).
    for x in e.iter().chain(&s) {
        assert!((x - s[3]).abs() < 0.1 * 0.3 * 14.0, "{e:?} {s:?}");
    }
}

#[test]
fn elastic_energy_is_zero_at_rest_and_grows_with_the_square_of_the_stretch() {
    let body = || {
        BodyBuilder::builtin(Builtin::Rectangle {
            width: 6,
            height: 6,
        })
        .unwrap()
        .spacing(2.0)
        .stiffness(0.3)
        .mode(Mode::Continuous)
        .build()
        .unwrap()
    };
    let rest = body();
    assert!(rest.elastic_energy() < 1e-9, "{}", rest.elastic_energy());
    // One corner pulled out by d: the rigid fit takes part of it up, the rest is the stretch.
    let pulled = |d: f32| {
        let mut b = body();
        let mut x = b.positions().to_vec();
        x[0] += Vec2::new(d, 0.0);
        b.set_positions(&x).unwrap();
        b.elastic_energy()
    };
    let (e1, e2) = (pulled(0.1), pulled(0.2));
    assert!(e1 > 0.0);
    assert!((e2 / e1 - 4.0).abs() < 0.05, "{e1} {e2}");
}
