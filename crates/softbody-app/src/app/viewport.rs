//! The drawing area: the space on screen draws itself with the pointer on it, the HUD goes on top.

use super::hud;
use super::state::{Parts, SoftbodyApp};

impl SoftbodyApp {
    /// Shows the space in the room left in `ui`: the pointer, the steps due by the frame's time,
    /// the picture, then the HUD.
    pub(super) fn viewport(&mut self, ui: &mut egui::Ui) {
        let Parts {
            space,
            screen,
            clock,
            paused,
            mut cx,
        } = self.parts();
        let rect = space.get_mut().ui(ui, screen, clock, paused, &mut cx);
        let events = cx.events;
        self.handle(events);
        self.check_rest();
        hud::show(self, ui, rect);
    }
}
