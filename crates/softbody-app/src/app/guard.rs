//! The last resort when a file is opened: a panic while loading is caught and reported, so the
//! user's body stays.
//!
//! Loading checks every size before it allocates and every value before it is used, so nothing a
//! file says should panic; this catches what those checks missed (a bug), on the desktop. On the
//! web page (wasm32) a panic cannot be caught: there the checks alone keep the page alive.

use std::panic::{AssertUnwindSafe, catch_unwind};

/// Runs `load`, turning a panic in it into an error that names `what` was being opened.
///
/// Nothing of the app's state is passed in: `load` builds something new from the file, and the
/// caller swaps it in only on success, so a caught panic leaves the app as it was.
pub(super) fn guarded<T>(
    what: &str,
    load: impl FnOnce() -> Result<T, String>,
) -> Result<T, String> {
    match catch_unwind(AssertUnwindSafe(load)) {
        Ok(result) => result,
        Err(panic) => {
            let reason = panic
                .downcast_ref::<&str>()
                .map(|s| (*s).to_string())
                .or_else(|| panic.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "unknown".into());
            Err(format!(
                "{what}: could not be opened (an internal error while loading: {reason}); your body is unchanged"
            ))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_panic_while_loading_becomes_an_error_naming_the_file() {
        let r: Result<(), String> = guarded("scenes/x.json", || panic!("boom"));
        let e = r.unwrap_err();
        assert!(e.contains("scenes/x.json") && e.contains("boom"), "{e}");
        assert_eq!(guarded("f", || Ok::<_, String>(3)), Ok(3));
        assert_eq!(
            guarded("f", || Err::<i32, _>("bad".into())),
            Err("bad".into())
        );
    }
}
