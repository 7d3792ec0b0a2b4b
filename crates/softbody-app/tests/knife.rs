//! The knife and fracture in the app, driven through its real UI with egui_kittest.
#![allow(clippy::unwrap_used)] // Test code: a failed unwrap is a failed test.

use egui_kittest::Harness;
use glam::{Vec2, Vec3};
use softbody_app::app::{BodyChoice, Settings, SoftbodyApp, Solid, Tool};

mod common;
use common::{default_app, drag, harness, temp_dir};

fn world_point(h: &Harness<'_, SoftbodyApp>, p: Vec2) -> egui::Pos2 {
    h.state().screen_of(p, h.ctx.pixels_per_point()).unwrap()
}

#[test]
fn the_knife_cuts_a_body_in_two_along_the_line_dragged_across_it() {
    let mut h = harness(default_app());
    h.key_press(egui::Key::K);
    h.step();
    assert_eq!(h.state().tool, Tool::Knife);
    let body = &h.state().world2().unwrap().bodies()[0];
    let rest: Vec<Vec2> = body.positions().to_vec();
    let n = rest.len();
    let (lo, hi) = rest.iter().fold((Vec2::MAX, Vec2::MIN), |(lo, hi), &p| {
        (lo.min(p), hi.max(p))
    });
    let mid = rest.iter().map(|p| p.x).sum::<f32>() / n as f32;
    // A little off any column of particles, from above the body to below it.
    let x = mid + 0.37;
    let (from, to) = (
        world_point(&h, Vec2::new(x, hi.y + 20.0)),
        world_point(&h, Vec2::new(x, lo.y - 20.0)),
    );
    drag(&mut h, from, to);
    h.run_steps(2);
    let world = h.state().world2().unwrap();
    assert_eq!(world.bodies().len(), 2, "two pieces");
    let mut seen = 0;
    for b in world.bodies() {
        let side = rest[b.original_index(0)].x > x;
        for i in 0..b.len() {
            assert_eq!(
                rest[b.original_index(i)].x > x,
                side,
                "a particle on the wrong side"
            );
        }
        seen += b.len();
    }
    assert_eq!(seen, n, "no particle lost");
    // Both pieces can still be grabbed and settle back: grab the other piece and release.
    h.key_press(egui::Key::K);
    h.step();
    assert_eq!(h.state().tool, Tool::Grab);
    let piece = &h.state().world2().unwrap().bodies()[1];
    let p = piece.positions()[0];
    let (a, b) = (
        world_point(&h, p),
        world_point(&h, p + Vec2::new(15.0, 10.0)),
    );
    drag(&mut h, a, b);
    let moved = h.state().world2().unwrap().bodies()[1].positions()[0];
    assert!(
        (moved - p).length() > 5.0,
        "the piece was dragged: {p} → {moved}"
    );
    h.key_press(egui::Key::S);
    for _ in 0..400 {
        h.step();
        if h.state().world2().unwrap().is_at_rest() {
            break;
        }
    }
    assert!(h.state().world2().unwrap().is_at_rest());
    // The textured and mesh looks draw the pieces (a mesh per piece, made afresh).
    for _ in 0..3 {
        h.key_press(egui::Key::V);
        h.run_steps(2);
    }
}

#[test]
fn a_body_torn_in_the_live_mode_keeps_the_particle_held_in_hand() {
    let settings = Settings {
        fracture: true,
        fracture_strain: 0.1,
        fracture_max_breaks: 1000,
        ..Settings::default()
    };
    let mut app = SoftbodyApp::new(BodyChoice::default(), settings).unwrap();
    app.set_live(true);
    let mut h = harness(app);
    assert!(
        h.state().world2().unwrap().bodies()[0].fracture().is_some(),
        "the panel's fracture reaches the body"
    );
    // Grab a corner and yank it far away: the body tears, the corner stays in hand.
    let body = &h.state().world2().unwrap().bodies()[0];
    let corner = (0..body.len())
        .max_by(|&a, &b| body.positions()[a].x.total_cmp(&body.positions()[b].x))
        .unwrap();
    let p = body.positions()[corner];
    let from = world_point(&h, p);
    let to = world_point(&h, p + Vec2::new(150.0, 0.0));
    h.hover_at(from);
    h.step();
    h.drag_at(from);
    h.step();
    for k in 1..=10 {
        h.hover_at(from + (to - from) * (k as f32 / 10.0));
        h.step();
    }
    let world = h.state().world2().unwrap();
    assert!(
        world.bodies().len() >= 2,
        "torn: {} bodies",
        world.bodies().len()
    );
    let (b, i) = h.state().space().held().expect("still holding");
    let held = &world.bodies()[b];
    assert!(
        held.positions()[i].distance(p + Vec2::new(150.0, 0.0)) < 30.0,
        "the held particle is at the pointer"
    );
    h.drop_at(to);
    h.run_steps(2);
}

#[test]
fn a_saved_scene_of_a_cut_body_opens_cut_the_same_way() {
    let mut h = harness(default_app());
    let rest: Vec<Vec2> = h.state().world2().unwrap().bodies()[0].positions().to_vec();
    let (lo, hi) = rest.iter().fold((Vec2::MAX, Vec2::MIN), |(lo, hi), &p| {
        (lo.min(p), hi.max(p))
    });
    h.key_press(egui::Key::K);
    h.step();
    let y = 0.5 * (lo.y + hi.y) + 0.4;
    let (from, to) = (
        world_point(&h, Vec2::new(lo.x - 20.0, y)),
        world_point(&h, Vec2::new(hi.x + 20.0, y)),
    );
    drag(&mut h, from, to);
    h.run_steps(2);
    let cut = h.state().world2().unwrap();
    let pieces = cut.bodies().len();
    assert!(pieces >= 2);
    let broken: u64 = cut.bodies().iter().map(|b| b.broken_links()).sum();
    let dir = temp_dir("knife-save");
    let path = dir.join("cut.json");
    h.state_mut().save_scene(&path, false).unwrap();
    let mut again = SoftbodyApp::new(BodyChoice::Scene(path.clone()), Settings::default()).unwrap();
    let world = again.world2().unwrap();
    assert_eq!(world.bodies().len(), pieces, "the same pieces");
    assert_eq!(
        world.bodies().iter().map(|b| b.broken_links()).sum::<u64>(),
        broken,
        "the same broken links"
    );
    let sizes = |w: &softbody::World<softbody::Dim2>| {
        let mut s: Vec<usize> = w.bodies().iter().map(|b| b.len()).collect();
        s.sort_unstable();
        s
    };
    assert_eq!(sizes(world), sizes(h.state().world2().unwrap()));
    again.save_scene(&dir.join("again.json"), false).unwrap();
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn the_knife_in_3d_cuts_along_the_line_and_the_view() {
    let app = SoftbodyApp::new(BodyChoice::Solid(Solid::default()), Settings::default()).unwrap();
    let mut h = harness(app);
    h.key_press(egui::Key::K);
    h.step();
    let space = h.state().space3().unwrap();
    let body = &space.world.bodies()[0];
    let n = body.len();
    let c = body.positions().iter().copied().sum::<Vec3>() / n as f32;
    let (right, up) = space.view.camera.right_up();
    let r = body
        .positions()
        .iter()
        .map(|p| p.distance(c))
        .fold(0.0f32, f32::max);
    let ppp = h.ctx.pixels_per_point();
    // A vertical line on the screen through the middle of the body, a little to one side.
    let shift = right * 0.3;
    let from = h
        .state()
        .screen_of3(c + shift + up * (r + 20.0), ppp)
        .unwrap();
    let to = h
        .state()
        .screen_of3(c + shift - up * (r + 20.0), ppp)
        .unwrap();
    drag(&mut h, from, to);
    h.run_steps(2);
    let world = &h.state().space3().unwrap().world;
    assert_eq!(world.bodies().len(), 2, "cut in two");
    assert_eq!(world.bodies().iter().map(|b| b.len()).sum::<usize>(), n);
    // Each piece lies on one side of the plane of the line and the view.
    for b in world.bodies() {
        let side = (b.positions()[0] - c - shift).dot(right) > 0.0;
        assert!(
            b.positions()
                .iter()
                .all(|p| ((*p - c - shift).dot(right) > 0.0) == side)
        );
    }
}
