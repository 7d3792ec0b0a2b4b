//! # softbody-web
//!
//! The softbody app as a web page: the same [`softbody_app::app::SoftbodyApp`] — the same bodies,
//! keys, panel and simulation core — compiled to `wasm32-unknown-unknown` and run by eframe's web
//! runner on a `<canvas>`. Only the platform glue is here:
//!
//! - the example scenes (and the blueprint files they name) are embedded in the module and laid in
//!   memory under `scenes/` ([`softbody_scene::files`]), so the panel's scene picker works;
//! - the panel's Open button opens the browser's file picker, and a file dropped on the page is read
//!   and opened ([`SoftbodyApp::open_bytes`](softbody_app::app::SoftbodyApp::open_bytes));
//! - saves become downloads, and the session (body and settings) is kept in the browser's local
//!   storage and restored when the page opens without URL parameters;
//! - the stage timers read `performance.now()` ([`softbody::stats::set_time_source`]);
//! - `softbody_state()` (exported to JavaScript) reports what the app is doing, for tests and for
//!   measuring frames per second; the at-rest lines go to the browser console.
//!
//! The page takes URL parameters: `?particles=N` (a rectangle of about N particles, deformed and
//! settling, as `softbody --measure-frames … --particles N`), `&3d` (a 3D body), `?scene=NAME` (an
//! example scene).
//!
//! `scripts/web.sh build` builds the site into `dist/`, `scripts/web.sh serve` serves it on
//! localhost. On a native target this crate is only [`embedded`], so the workspace builds and tests
//! it like any other crate.

pub mod embedded;
#[cfg(target_arch = "wasm32")]
mod page;
