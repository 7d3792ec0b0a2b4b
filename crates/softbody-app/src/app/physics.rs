//! The physical world in the app: gravity, walls, collisions, plasticity and regions, from the
//! settings into the space on screen.

use super::rigid_tool::RigidChange;
use super::state::SoftbodyApp;

impl SoftbodyApp {
    /// Puts the physical settings into the world and its bodies: gravity, walls (the scene's, the
    /// window's edges in 2D, a room in 3D), restitution, friction, particle collisions, substeps;
    /// plasticity and regions. Anything physical needs the live mode, which it switches on.
    pub fn apply_physics(&mut self) {
        let (obstacles, _) = self.space().obstacles();
        if (self.settings.is_physical() || obstacles) && !self.settings.live {
            self.set_live(true);
            self.say("the physical world acts in the live mode: switched to live (l)");
        }
        if let Err(e) = self.space.get_mut().apply_physics(&self.settings) {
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
            if self.space3().is_some() {
                "physical world (w): gravity and a room's walls; drag the body around, throw it"
            } else {
                "physical world (w): gravity and walls; drag bodies around, throw them"
            }
        } else {
            "physical world off (w): no gravity, no walls"
        });
    }
}

impl SoftbodyApp {
    /// The `b` key: drops a dynamic rigid body ([`SoftbodyApp::rigid_tool`]) at the pointer
    /// (above the bodies if the pointer is not over the world), turning the physical world on
    /// first if it is off, so that it falls.
    pub fn drop_rigid(&mut self) {
        if cfg!(target_arch = "wasm32") {
            self.complain("rigid bodies run in the desktop app, not yet in the web page");
            return;
        }
        if !self.settings.gravity_on {
            self.toggle_physics();
        }
        let tool = self.rigid_tool;
        self.with_space(|s, cx| s.drop_rigid(&tool, cx));
    }

    /// Puts the panel's density and friction into the rigid bodies, as `change` says.
    pub fn apply_rigid(&mut self, change: RigidChange) {
        let tool = self.rigid_tool;
        if change.clear {
            self.with_space(|s, cx| {
                let n = s.clear_rigid();
                cx.say(format!("removed {n} rigid bodies"));
            });
        }
        if change.density || change.friction {
            let result = self.with_space(|s, _| {
                s.set_rigid_material(
                    change.density.then_some(&tool),
                    change.friction.then_some(tool.friction),
                )
            });
            if let Err(e) = result {
                self.complain(e);
            }
        }
    }
}
