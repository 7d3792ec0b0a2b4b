//! The desktop app: the thesis's program, interactive, with every parameter in the UI.
//!
//! A window opens on a body. Press near a particle and drag: it follows the pointer, nearby
//! particles follow with the falloff; `q` moves one particle alone; `s` releases the body, which
//! settles back at the fixed step interval and says so when it is at rest. Beside that deform-then-
//! release mode is a live mode (`l`), simulated continuously, where a grabbed particle pulls the body
//! along. `w` turns on the physical world — gravity, walls at the window's edges — and `t` the
//! obstacle tool, which places, moves and deletes rigid obstacles; `b` drops a dynamic rigid
//! body (Rapier's) at the pointer, which the mouse drags as it drags particles. The side panel (`p`) holds every
//! parameter; `h` lists every key.
//!
//! A 3D body or scene opens in the 3D view: an orbit camera (right-drag or alt+drag, the wheel,
//! `f` to reset), particles picked by the pointer's ray and dragged in the plane facing the
//! camera (shift: along the view axis); `q`, `s` and the panel work as in 2D.
//!
//! [`SoftbodyApp`] is the whole state and [`SoftbodyApp::ui`] draws and handles one frame; it has
//! no window of its own, so the UI tests drive it through `egui_kittest` exactly as the window does.
//! [`run_window`] opens the window.

mod body_choice;
mod commands;
mod controls;
mod draw_tool;
mod file_dialog;
mod flat;
mod frame_stats;
mod guard;
mod hands;
mod hud;
mod look;
mod obstacle_tool;
mod open;
mod persist;
mod physics;
mod rigid_tool;
mod save;
mod screen;
mod settings;
mod shown;
mod space;
mod space3d;
mod state;
mod viewport;
mod window;

pub use body_choice::{BodyChoice, Built, Solid};
pub use commands::LARGE_BODY;
pub use draw_tool::Drawing;
pub use file_dialog::FileDialog;
pub use flat::Flat;
pub use frame_stats::FrameStats;
pub use look::Looks;
pub use obstacle_tool::ObstacleKind;
pub use persist::state_path;
pub use rigid_tool::{
    DropShape, DropSpec, RIGID_DENSITY, RIGID_FRICTION, RIGID_SIZE, RigidChange, RigidTool,
};
pub use screen::Screen;
pub use settings::TextureChoice;
pub use settings::{FalloffKind, Settings};
pub use shown::{Shown, Space2, Space3};
pub use space::{Area, Event, Frame, Pointer, Space, SpaceOf, SpaceView, Tool, Unrest};
pub use space3d::Orbit;
pub use state::{BACKGROUND_BUILD, Phase, SoftbodyApp};
pub use window::{WindowOptions, run_window};
