//! The page: eframe's web runner around the app, the browser's file picker, downloads, dropped
//! files, and the `softbody_state()` hook.

use std::cell::RefCell;

use softbody_app::app::{Phase, SoftbodyApp, WindowOptions};
use wasm_bindgen::JsCast;
use wasm_bindgen::prelude::*;

thread_local! {
    /// Files read by the browser (dropped or picked), waiting for the next frame: (name, bytes).
    static INBOX: RefCell<Vec<(String, Vec<u8>)>> = const { RefCell::new(Vec::new()) };
    /// What `softbody_state()` reports, updated every frame.
    static STATE: RefCell<String> = RefCell::new("{\"ready\": false}".into());
    /// The particle of body 0 whose place on the page the state reports (`softbody_watch`).
    static WATCH: RefCell<Option<usize>> = const { RefCell::new(None) };
}

/// Makes `softbody_state()` report where particle `index` of the first body is on the page
/// (`watched`, CSS pixels from the canvas's corner), from the next frame on.
#[wasm_bindgen]
pub fn softbody_watch(index: usize) {
    WATCH.with(|w| *w.borrow_mut() = Some(index));
}

fn performance_now() -> f64 {
    web_sys::window()
        .and_then(|w| w.performance())
        .map_or(0.0, |p| p.now())
}

/// The app's state as JSON, for tests and measurements: `ready`, `frames` (frames drawn so far),
/// `time` (ms, `performance.now()`), `phase`, `particles`, `three_d`, `physical` (`w`), `printed` (the at-rest
/// lines), `status`, `grab` (a particle of body 0 on the page, CSS pixels from the canvas's
/// corner: the top-right one of a 2D body, the front one of a 3D body), `grab_index` (its index),
/// `watched` (see [`softbody_watch`]).
#[wasm_bindgen]
pub fn softbody_state() -> String {
    STATE.with(|s| s.borrow().clone())
}

/// Runs a scene (its JSON text) headless in the page, as `softbody simulate` does, and returns the
/// result's JSON (or `{"error": …}`): the same core as the desktop, for comparing the two.
#[wasm_bindgen]
pub fn softbody_simulate(scene: &str, path: Option<String>) -> String {
    let options = softbody_scene::RunOptions::default();
    // Where the scene is, for the blueprint and image files it names (the embedded examples
    // are in memory under `scenes/`).
    let path = path.map(std::path::PathBuf::from);
    let path = path.as_deref();
    let files = crate::embedded::files();
    let result = softbody_scene::AnyScene::from_json(scene, path, &files).map(|s| match s {
        softbody_scene::AnyScene::Two(mut s) => s.run(&options),
        softbody_scene::AnyScene::Three(mut s) => s.run(&options),
    });
    match result {
        Ok(r) => r.to_json(),
        Err(e) => serde_json::json!({"error": e.to_string()}).to_string(),
    }
}

/// Starts the app on the page's `<canvas id="softbody">`.
#[wasm_bindgen(start)]
pub fn start() {
    softbody::stats::set_time_source(|| performance_now() / 1000.0);
    wasm_bindgen_futures::spawn_local(async {
        if let Err(e) = run().await {
            web_sys::console::error_1(&e);
            STATE.with(|s| {
                *s.borrow_mut() =
                    serde_json::json!({"ready": false, "error": format!("{e:?}")}).to_string();
            });
        }
    });
}

/// The options the URL asks for.
fn options() -> WindowOptions {
    let search = web_sys::window()
        .and_then(|w| w.location().search().ok())
        .unwrap_or_default();
    let params = web_sys::UrlSearchParams::new_with_str(&search).ok();
    let get = |k: &str| params.as_ref().and_then(|p| p.get(k));
    let particles = get("particles").and_then(|n| n.parse::<usize>().ok());
    WindowOptions {
        // With a particle count the body is deformed and released, and frames are counted.
        measure_frames: particles.map(|_| 3600.0),
        particles,
        three_d: get("3d").is_some(),
        scene: get("scene").map(|n| std::path::PathBuf::from(format!("scenes/{n}.json"))),
        ..WindowOptions::default()
    }
}

async fn run() -> Result<(), JsValue> {
    let document = web_sys::window()
        .and_then(|w| w.document())
        .ok_or("no document")?;
    let canvas = document
        .get_element_by_id("softbody")
        .ok_or("the page has no <canvas id=\"softbody\">")?
        .dyn_into::<web_sys::HtmlCanvasElement>()?;
    let options = options();
    let fresh = options.particles.is_none() && options.scene.is_none() && !options.three_d;
    let kept = storage().and_then(|s| s.get_item(STATE_KEY).ok().flatten());
    let mut app = match kept.filter(|_| fresh) {
        // No URL parameters: the last session in this browser, as the desktop app restores its own.
        Some(text) => {
            let path = std::path::Path::new("browser/state.json");
            let mut files = crate::embedded::files();
            files.add(path, text.into_bytes());
            SoftbodyApp::restore_in(path, files).or_else(|e| {
                let mut app = SoftbodyApp::from_options_in(&options, crate::embedded::files())?;
                app.say(format!("could not restore the last session: {e}"));
                Ok::<_, String>(app)
            })
        }
        None => SoftbodyApp::from_options_in(&options, crate::embedded::files()),
    }
    .map_err(|e| JsValue::from_str(&e))?;
    app.use_file_picker();
    app.save_as_downloads();
    file_input(&canvas)?;
    open_on_ctrl_o();
    let runner = eframe::WebRunner::new();
    let page = Page {
        app,
        frames: 0,
        logged: 0,
        kept_at: 0.0,
        kept: String::new(),
    };
    runner
        .start(
            canvas,
            eframe::WebOptions::default(),
            Box::new(move |_cc| Ok(Box::new(page))),
        )
        .await
}

/// Where the page keeps the session (the body and the settings) in the browser's local storage.
const STATE_KEY: &str = "softbody-state";

fn storage() -> Option<web_sys::Storage> {
    web_sys::window()?.local_storage().ok().flatten()
}

struct Page {
    app: SoftbodyApp,
    frames: u64,
    logged: usize,
    /// When the session was last written to local storage (ms), and what was written.
    kept_at: f64,
    kept: String,
}

impl eframe::App for Page {
    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        let ctx = ui.ctx().clone();
        // Dropped files are read asynchronously and opened on a later frame.
        for file in ctx.input(|i| i.raw.dropped_files.clone()) {
            let ctx = ctx.clone();
            wasm_bindgen_futures::spawn_local(async move {
                let name = file.path().to_string_lossy().into_owned();
                match file.bytes_async().await {
                    Ok(bytes) => INBOX.with(|q| q.borrow_mut().push((name, bytes))),
                    Err(e) => web_sys::console::error_1(&format!("{name}: {e}").into()),
                }
                ctx.request_repaint();
            });
        }
        for (name, bytes) in INBOX.with(|q| std::mem::take(&mut *q.borrow_mut())) {
            self.app.open_bytes(&name, &bytes);
        }
        self.app.ui(ui);
        if self.app.take_file_request() {
            pick_file();
        }
        for (name, bytes) in self.app.take_downloads() {
            if let Err(e) = download(&name, &bytes) {
                web_sys::console::error_1(&e);
            }
        }
        for line in &self.app.printed[self.logged..] {
            web_sys::console::log_1(&line.into());
        }
        self.logged = self.app.printed.len();
        self.frames += 1;
        // The session, kept in local storage about once a second when it changed.
        let now = performance_now();
        if now - self.kept_at > 1000.0 {
            self.kept_at = now;
            let json = self.app.state_json();
            if json != self.kept
                && let Some(s) = storage()
                && s.set_item(STATE_KEY, &json).is_ok()
            {
                self.kept = json;
            }
        }
        let state = self.state(ctx.pixels_per_point());
        STATE.with(|s| *s.borrow_mut() = state);
    }
}

impl Page {
    fn state(&self, ppp: f32) -> String {
        let app = &self.app;
        let phase = match app.phase() {
            Phase::Deforming => "deforming",
            Phase::Settling => "settling",
            Phase::AtRest => "at rest",
            Phase::Paused => "paused",
        };
        let grab = match app.space3() {
            Some(space) => space.world.bodies().first().and_then(|b| {
                let eye = space.view.camera.eye();
                let (i, front) = b
                    .positions()
                    .iter()
                    .enumerate()
                    .min_by(|(_, p), (_, q)| p.distance(eye).total_cmp(&q.distance(eye)))?;
                Some((i, app.screen_of3(*front, ppp)?))
            }),
            None => app.world2().and_then(|w| w.bodies().first()).and_then(|b| {
                // The top-right particle: the rightmost of the top row.
                let top = b.positions().iter().map(|p| p.y).fold(f32::MIN, f32::max);
                let (i, p) = b
                    .positions()
                    .iter()
                    .enumerate()
                    .filter(|(_, p)| p.y > top - 1e-3)
                    .max_by(|(_, p), (_, q)| p.x.total_cmp(&q.x))?;
                Some((i, app.screen_of(*p, ppp)?))
            }),
        };
        let watched = WATCH
            .with(|w| *w.borrow())
            .and_then(|i| match app.space3() {
                Some(space) => {
                    let p = *space.world.bodies().first()?.positions().get(i)?;
                    app.screen_of3(p, ppp)
                }
                None => app.screen_of(*app.world2()?.bodies().first()?.positions().get(i)?, ppp),
            });
        serde_json::json!({
            "ready": true,
            "frames": self.frames,
            "time": performance_now(),
            "phase": phase,
            "particles": app.particle_count(),
            "three_d": app.space3().is_some(),
            "physical": app.is_physical(),
            "printed": app.printed,
            "status": app.status(),
            "grab": grab.map(|(_, p)| [p.x, p.y]),
            "grab_index": grab.map(|(i, _)| i),
            "watched": watched.map(|p| [p.x, p.y]),
        })
        .to_string()
    }
}

/// ctrl+O (⌘O) opens the file picker at once, inside the key's own event: a browser opens a
/// picker only in answer to the user. The key is kept from the app and from the browser (whose own
/// shortcut it is).
fn open_on_ctrl_o() {
    let Some(window) = web_sys::window() else {
        return;
    };
    let on_key = Closure::<dyn FnMut(web_sys::KeyboardEvent)>::new(|e: web_sys::KeyboardEvent| {
        if (e.ctrl_key() || e.meta_key()) && e.key().eq_ignore_ascii_case("o") {
            e.prevent_default();
            e.stop_propagation();
            pick_file();
        }
    });
    // The capture phase at the window: before eframe's own listeners.
    let _ = window.add_event_listener_with_callback_and_bool(
        "keydown",
        on_key.as_ref().unchecked_ref(),
        true,
    );
    on_key.forget();
}

/// The page's file input (`<input type="file" id="softbody-file">`, made when the page has none):
/// a chosen file is read and opened on a later frame, and the canvas gets the keys back.
fn file_input(canvas: &web_sys::HtmlCanvasElement) -> Result<web_sys::HtmlInputElement, JsValue> {
    let document = web_sys::window()
        .and_then(|w| w.document())
        .ok_or("no document")?;
    let input = match document.get_element_by_id(FILE_INPUT) {
        Some(e) => e.dyn_into::<web_sys::HtmlInputElement>()?,
        None => {
            let e = document
                .create_element("input")?
                .dyn_into::<web_sys::HtmlInputElement>()?;
            e.set_id(FILE_INPUT);
            e.set_type("file");
            e.set_accept(".txt,.json,.png,.jpg,.jpeg");
            e.set_hidden(true);
            document.body().ok_or("no body")?.append_child(&e)?;
            e
        }
    };
    let chosen = input.clone();
    let canvas = canvas.clone();
    let on_change = Closure::<dyn FnMut()>::new(move || {
        let _ = canvas.focus();
        let Some(file) = chosen.files().and_then(|f| f.get(0)) else {
            return;
        };
        // Choosing the same file again is a change too.
        chosen.set_value("");
        wasm_bindgen_futures::spawn_local(async move {
            let name = file.name();
            match wasm_bindgen_futures::JsFuture::from(file.array_buffer()).await {
                Ok(buffer) => {
                    let bytes = js_sys::Uint8Array::new(&buffer).to_vec();
                    INBOX.with(|q| q.borrow_mut().push((name, bytes)));
                }
                Err(e) => web_sys::console::error_1(&e),
            }
        });
    });
    input.set_onchange(Some(on_change.as_ref().unchecked_ref()));
    on_change.forget();
    Ok(input)
}

/// The id of the page's file input.
const FILE_INPUT: &str = "softbody-file";

/// Opens the browser's file picker on the page's file input (see [`file_input`]).
fn pick_file() {
    if let Some(input) = web_sys::window()
        .and_then(|w| w.document())
        .and_then(|d| d.get_element_by_id(FILE_INPUT))
        .and_then(|e| e.dyn_into::<web_sys::HtmlInputElement>().ok())
    {
        input.click();
    }
}

/// Offers `bytes` as a download named `name`.
fn download(name: &str, bytes: &[u8]) -> Result<(), JsValue> {
    let document = web_sys::window()
        .and_then(|w| w.document())
        .ok_or("no document")?;
    let parts = js_sys::Array::of1(&js_sys::Uint8Array::from(bytes));
    let blob = web_sys::Blob::new_with_u8_array_sequence(&parts)?;
    let url = web_sys::Url::create_object_url_with_blob(&blob)?;
    let a = document
        .create_element("a")?
        .dyn_into::<web_sys::HtmlAnchorElement>()?;
    a.set_href(&url);
    a.set_download(name);
    a.click();
    // The URL lives on a while: revoking it at once can cancel the download.
    let revoke = Closure::once_into_js(move || {
        let _ = web_sys::Url::revoke_object_url(&url);
    });
    web_sys::window()
        .ok_or("no window")?
        .set_timeout_with_callback_and_timeout_and_arguments_0(revoke.unchecked_ref(), 30_000)?;
    Ok(())
}
