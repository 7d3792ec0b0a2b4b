//! The key bindings: one table that the help window, the HUD's hint and `softbody --help` are
//! written from.

/// One key (or gesture) and what it does.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub struct Binding {
    /// The keys, as shown (`"ctrl+z"`, `"g / o / c"`, `"3D: right-drag, alt+drag"`).
    pub keys: &'static str,
    /// What it does, in a sentence (the help window).
    pub does: &'static str,
    /// A word or two for the one-line summaries (`softbody --help`), if it is listed there.
    pub brief: Option<&'static str>,
    /// Whether the HUD's hint line names it.
    pub hud: bool,
}

impl Binding {
    /// Whether it is a gesture of the 3D view.
    pub fn is_3d(&self) -> bool {
        self.keys.starts_with("3D") || self.does.starts_with("3D")
    }

    /// The keys without a `3D: ` prefix.
    pub fn bare_keys(&self) -> &'static str {
        self.keys.strip_prefix("3D: ").unwrap_or(self.keys)
    }
}

/// Every key of the window, in the order the help window lists them.
pub const BINDINGS: &[Binding] = &[
    Binding {
        keys: "drag",
        does: "grab the particle nearest the pointer and move it; nearby particles follow",
        brief: Some("deform"),
        hud: false,
    },
    Binding {
        keys: "q",
        does: "single-particle mode on/off: only the grabbed particle moves (the thesis's q)",
        brief: Some("single particle"),
        hud: false,
    },
    Binding {
        keys: "s",
        does: "release: fit the pose, fix the goals, settle back (the thesis's s)",
        brief: Some("release"),
        hud: false,
    },
    Binding {
        keys: "l",
        does: "live mode on/off: simulate continuously, a grabbed particle pulls the body",
        brief: Some("live mode"),
        hud: false,
    },
    Binding {
        keys: "r",
        does: "reset the body to its rest shape",
        brief: Some("reset"),
        hud: false,
    },
    Binding {
        keys: "space",
        does: "pause / resume",
        brief: Some("pause"),
        hud: false,
    },
    Binding {
        keys: ".",
        does: "one step (while paused)",
        brief: Some("step"),
        hud: false,
    },
    Binding {
        keys: "ctrl+z",
        does: "undo the last drag",
        brief: Some("undo"),
        hud: false,
    },
    Binding {
        keys: "ctrl+o",
        does: "open a blueprint, scene or image (the desktop's file dialog, or a typed path; the file picker in the browser)",
        brief: None,
        hud: false,
    },
    Binding {
        keys: "ctrl+s",
        does: "save the scene (to the panel's file name; a download in the browser)",
        brief: None,
        hud: false,
    },
    Binding {
        keys: "p",
        does: "show / hide the parameter panel",
        brief: Some("parameters"),
        hud: true,
    },
    Binding {
        keys: "w",
        does: "physical world on/off: gravity and walls where the window's edges are (live mode)",
        brief: None,
        hud: false,
    },
    Binding {
        keys: "b",
        does: "drop a rigid box or ball at the pointer (the panel picks which; turns the physical world on); drag rigid bodies as particles",
        brief: None,
        hud: false,
    },
    Binding {
        keys: "t",
        does: "obstacle tool on/off: click to place, drag to move, right-click or Delete to remove",
        brief: None,
        hud: false,
    },
    Binding {
        keys: "g / o / c",
        does: "overlays: goal positions / rest shape at the fitted pose / centre of mass",
        brief: None,
        hud: false,
    },
    Binding {
        keys: "d",
        does: "drawing tool on/off: drag or click an outline, Enter makes the body, Escape cancels",
        brief: None,
        hud: false,
    },
    Binding {
        keys: "k",
        does: "knife on/off: drag a line across a body to cut it (3D: the line and the view direction make the blade)",
        brief: Some("knife"),
        hud: false,
    },
    Binding {
        keys: "v",
        does: "look: points / mesh / textured mesh",
        brief: None,
        hud: false,
    },
    Binding {
        keys: "3D: right-drag, alt+drag",
        does: "orbit the camera; middle-drag pans, the wheel zooms",
        brief: Some("orbit"),
        hud: false,
    },
    Binding {
        keys: "3D: shift+drag",
        does: "push the grabbed particle along the view axis",
        brief: Some("push along the view axis"),
        hud: false,
    },
    Binding {
        keys: "f, Home",
        does: "3D: reset the view",
        brief: Some("reset view"),
        hud: false,
    },
    Binding {
        keys: "h, F1",
        does: "this help",
        brief: Some("help"),
        hud: true,
    },
];

/// `keys = brief` for every listed binding of one view, joined by commas.
fn summary(three_d: bool) -> String {
    BINDINGS
        .iter()
        .filter(|b| b.is_3d() == three_d)
        .filter_map(|b| b.brief.map(|brief| format!("{} = {brief}", first_keys(b))))
        .collect::<Vec<_>>()
        .join(", ")
}

/// The first of a binding's alternative keys (`"h, F1"` → `"h"`), in full for gestures.
fn first_keys(b: &Binding) -> &'static str {
    let keys = b.bare_keys();
    if b.is_3d() {
        keys
    } else {
        keys.split(", ").next().unwrap_or(keys)
    }
}

/// The end of `softbody --help`: the keys of the window.
pub fn help_footer() -> String {
    format!(
        "In the window: {}.\nIn 3D (--3d, a 3D scene or voxel file): {}.\n\
         Scenes are JSON files (docs/scene-format.md); examples are in scenes/.\n\
         Every parameter, its unit, range and default: `softbody params`.",
        summary(false),
        summary(true)
    )
}

/// The HUD's hint line: `h: help · p: parameters`.
pub fn hud_hint() -> String {
    BINDINGS
        .iter()
        .filter(|b| b.hud)
        .map(|b| format!("{}: {}", first_keys(b), b.brief.unwrap_or(b.does)))
        .collect::<Vec<_>>()
        .join(" · ")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_summaries_are_written_from_the_table() {
        let footer = help_footer();
        for b in BINDINGS.iter().filter(|b| b.brief.is_some()) {
            assert!(
                footer.contains(first_keys(b)),
                "{} missing from {footer}",
                b.keys
            );
        }
        assert!(footer.contains("s = release"), "{footer}");
        assert!(footer.contains("right-drag, alt+drag = orbit"), "{footer}");
        assert_eq!(hud_hint(), "p: parameters · h: help");
        let mut keys: Vec<_> = BINDINGS.iter().map(|b| b.keys).collect();
        keys.sort_unstable();
        keys.dedup();
        assert_eq!(keys.len(), BINDINGS.len(), "each key once");
    }
}
