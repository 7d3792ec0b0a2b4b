//! The physical world in the app: gravity, walls at the window's edges, collisions, plasticity and
//! regions, from the settings into the world.

use glam::Vec2;
use softbody::Mode;
use softbody::world::Bounds;

use super::space3d::physical_settings;
use super::state::{SoftbodyApp, on_world_ref};

impl SoftbodyApp {
    /// Puts the physical settings into the world and its bodies: gravity, walls (the scene's, or
    /// the window's edges), restitution, friction, particle collisions, substeps; plasticity and
    /// regions. Anything physical needs the live mode, which it switches on.
    pub fn apply_physics(&mut self) {
        let obstacles = on_world_ref!(self, |w| !w.obstacles().is_empty());
        if (self.settings.is_physical() || obstacles) && !self.settings.live {
            self.set_live(true);
            self.say("the physical world acts in the live mode: switched to live (l)");
        }
        let s = self.settings.clone();
        let mut error = None;
        match self.three.as_mut() {
            Some(space) => {
                let bounds = s.walls.then_some(space.room);
                let settings = physical_settings(&s, bounds, space.world.settings());
                error = space
                    .world
                    .set_settings(settings)
                    .err()
                    .map(|e| e.to_string());
                for body in space.world.bodies_mut() {
                    if let Err(e) = s.apply_body_physics(body) {
                        error = Some(e.to_string());
                    }
                }
            }
            None => {
                let bounds = if s.walls {
                    self.scene_bounds.or(self.window_bounds)
                } else {
                    None
                };
                let settings = physical_settings(&s, bounds, self.world.settings());
                if let Err(e) = self.world.set_settings(settings) {
                    error = Some(e.to_string());
                }
                for body in self.world.bodies_mut() {
                    if let Err(e) = s.apply_body_physics(body) {
                        error = Some(e.to_string());
                    }
                }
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
            if self.three.is_some() {
                "physical world (w): gravity and a room's walls; drag the body around, throw it"
            } else {
                "physical world (w): gravity and walls; drag bodies around, throw them"
            }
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
        on_world_ref!(self, |w| w.is_physical()
            && w.bodies().iter().any(|b| b.mode() == Mode::Continuous))
    }
}
