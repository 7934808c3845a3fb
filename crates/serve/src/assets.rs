//! The files the pages load, embedded in the binary: the page script and style, and the
//! vendored three.js (`scripts/vendor-three` refreshes it from the npm registry).
//!
//! An asset is found by exact name in a fixed table, never through the file system, so
//! no URL (`..`, encoded or not, absolute paths) can reach a file outside this table.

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

/// Every asset there is.
pub const ASSETS: &[Asset] = &[
    Asset {
        name: "app.js",
        content_type: JS,
        bytes: include_bytes!("../assets/app.js"),
    },
    Asset {
        name: "viewer.js",
        content_type: JS,
        bytes: include_bytes!("../assets/viewer.js"),
    },
    Asset {
        name: "style.css",
        content_type: "text/css; charset=utf-8",
        bytes: include_bytes!("../assets/style.css"),
    },
    Asset {
        name: "vendor/three/three.module.min.js",
        content_type: JS,
        bytes: include_bytes!("../assets/vendor/three/three.module.min.js"),
    },
    Asset {
        name: "vendor/three/three.core.min.js",
        content_type: JS,
        bytes: include_bytes!("../assets/vendor/three/three.core.min.js"),
    },
    Asset {
        name: "vendor/three/addons/controls/OrbitControls.js",
        content_type: JS,
        bytes: include_bytes!("../assets/vendor/three/addons/controls/OrbitControls.js"),
    },
    Asset {
        name: "vendor/three/LICENSE",
        content_type: "text/plain; charset=utf-8",
        bytes: include_bytes!("../assets/vendor/three/LICENSE"),
    },
];

/// The version of the vendored three.js.
pub const THREE_VERSION: &str = include_str!("../assets/vendor/three/VERSION");

/// The asset of exactly this name, if there is one.
pub fn find(name: &str) -> Option<&'static Asset> {
    ASSETS.iter().find(|a| a.name == name)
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
