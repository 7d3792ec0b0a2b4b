//! The physical world in the app: gravity, walls at the window's edges, collisions, plasticity and
//! regions, from the settings into the world.

use glam::Vec2;
use softbody::Mode;
use softbody::world::{Bounds, WorldSettings};

use super::state::SoftbodyApp;

impl SoftbodyApp {
    /// Puts the physical settings into the world and its bodies: gravity, walls (the scene's, or
    /// the window's edges), restitution, friction, particle collisions, substeps; plasticity and
    /// regions. Anything physical needs the live mode, which it switches on.
    pub fn apply_physics(&mut self) {
        if (self.settings.is_physical() || !self.world.obstacles().is_empty())
            && !self.settings.live
        {
            self.set_live(true);
            self.say("the physical world acts in the live mode: switched to live (l)");
        }
        let s = &self.settings;
        let bounds = if s.walls {
            self.scene_bounds.or(self.window_bounds)
        } else {
            None
        };
        let settings = WorldSettings {
            gravity: Vec2::new(0.0, if s.gravity_on { -s.gravity } else { 0.0 }),
            bounds,
            restitution: s.restitution,
            friction: s.friction,
            particle_collisions: s.particle_collisions,
            substeps: s.substeps.round().clamp(1.0, 64.0) as u32,
            ..self.world.settings()
        };
        let mut error = self
            .world
            .set_settings(settings)
            .err()
            .map(|e| e.to_string());
        let settings = self.settings.clone();
        for body in self.world.bodies_mut() {
            if let Err(e) = settings.apply_body_physics(body) {
                error = Some(e.to_string());
            }
        }
        if let Some(e) = error {
            self.complain(e);
        }
    }

    /// The `w` key: the physical world on (gravity, walls, live mode, a step of 1/60 s) or off.
    pub fn toggle_physics(&mut self) {
        let on = !(self.settings.gravity_on && self.settings.walls);
        self.settings.set_physical(on);
        if on && !self.is_live() {
            self.set_live(true);
        }
        self.apply_settings();
        self.apply_physics();
        self.say(if on {
            "physical world (w): gravity and walls; drag bodies around, throw them"
        } else {
            "physical world off (w): no gravity, no walls"
        });
    }

    /// Keeps the walls at the window's edges (unless a scene brought its own): called every frame
    /// with the visible world rectangle.
    pub(super) fn follow_window(&mut self, min: Vec2, max: Vec2) {
        let Ok(window) = Bounds::new(min, max) else {
            return;
        };
        if self.window_bounds == Some(window) {
            return;
        }
        self.window_bounds = Some(window);
        if self.settings.walls && self.scene_bounds.is_none() {
            let mut s = self.world.settings();
            s.bounds = Some(window);
            let _ = self.world.set_settings(s);
        }
    }

    /// Whether the bodies step through the physical world (the live mode with something physical).
    pub fn is_physical(&self) -> bool {
        self.world.is_physical()
            && self
                .world
                .bodies()
                .iter()
                .any(|b| b.mode() == Mode::Continuous)
    }
}
