//! The files the pages load, embedded in the binary: the page script and style, and the
//! vendored three.js (`scripts/vendor-three` refreshes it from the npm registry).
//!
//! An asset is found by exact name in a fixed table, never through the file system, so
//! no URL (`..`, encoded or not, absolute paths) can reach a file outside this table.

use std::collections::HashMap;

use sha2::{Digest, Sha256};

/// One embedded file.
#[derive(Clone, Copy, Debug)]
pub struct Asset {
    /// Its name under `/assets/`.
    pub name: &'static str,
    /// Its `Content-Type`.
    pub content_type: &'static str,
    /// Its bytes.
    pub bytes: &'static [u8],
}

const JS: &str = "text/javascript; charset=utf-8";

/// The entry of [`ASSETS`] for the file `assets/NAME`, served as `/assets/NAME`.
macro_rules! asset {
    ($name:literal, $content_type:expr) => {
        Asset {
            name: $name,
            content_type: $content_type,
            bytes: include_bytes!(concat!("../assets/", $name)),
        }
    };
}

/// Every asset there is.
pub const ASSETS: &[Asset] = &[
    asset!("app.js", JS),
    asset!("viewer.js", JS),
    asset!("style.css", "text/css; charset=utf-8"),
    asset!("vendor/three/three.module.min.js", JS),
    asset!("vendor/three/three.core.min.js", JS),
    asset!("vendor/three/addons/controls/OrbitControls.js", JS),
    asset!("vendor/three/LICENSE", "text/plain; charset=utf-8"),
];

/// The version of the vendored three.js.
pub const THREE_VERSION: &str = include_str!("../assets/vendor/three/VERSION");

/// The asset of exactly this name, if there is one.
pub fn find(name: &str) -> Option<&'static Asset> {
    ASSETS.iter().find(|a| a.name == name)
}

/// The entity tag of each asset, by name: the first 8 bytes of its SHA-256, quoted.
pub fn etags() -> HashMap<&'static str, String> {
    ASSETS
        .iter()
        .map(|a| {
            let h = Sha256::digest(a.bytes);
            let hex: String = h[..8].iter().map(|b| format!("{b:02x}")).collect();
            (a.name, format!("\"{hex}\""))
        })
        .collect()
}

/// The import map that lets the page's modules import `three` and its add-ons by name.
pub const IMPORT_MAP: &str = r#"{"imports":{"three":"/assets/vendor/three/three.module.min.js","three/addons/":"/assets/vendor/three/addons/"}}"#;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_exact_names_are_found() {
        assert!(find("app.js").is_some());
        for name in [
            "",
            "/app.js",
            "./app.js",
            "../app.js",
            "vendor/../app.js",
            "vendor/three/../../app.js",
            "APP.JS",
            "app.js/",
            "vendor/three",
        ] {
            assert!(find(name).is_none(), "{name:?} must not be found");
        }
    }

    #[test]
    fn the_vendored_three_is_the_minified_module_build_with_its_license() {
        let module = find("vendor/three/three.module.min.js").unwrap();
        let text = std::str::from_utf8(module.bytes).unwrap();
        assert!(text.contains("from\"./three.core.min.js\""));
        let license = std::str::from_utf8(find("vendor/three/LICENSE").unwrap().bytes).unwrap();
        assert!(license.contains("MIT"), "{license}");
        assert!(THREE_VERSION.trim().starts_with("0."), "{THREE_VERSION}");
    }
}
