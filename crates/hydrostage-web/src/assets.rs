//! The page and its assets, embedded in the binary: the page works with no network at all.

use axum::http::{header, HeaderValue, StatusCode};
use axum::response::{IntoResponse, Response};

/// An embedded file: its URL path, content type and bytes.
pub struct Asset {
    /// URL path, from `/`.
    pub path: &'static str,
    /// `Content-Type`.
    pub content_type: &'static str,
    /// The file.
    pub body: &'static [u8],
}

/// One of the page's ES modules, `static/js/<name>.js`, served at `/js/<name>.js`. A browser
/// runs a module only when it comes with a JavaScript content type.
macro_rules! module {
    ($name:literal) => {
        Asset {
            path: concat!("/js/", $name, ".js"),
            content_type: "text/javascript; charset=utf-8",
            body: include_bytes!(concat!("../static/js/", $name, ".js")),
        }
    };
}

/// Every embedded file; the page first (it is also served at `/index.html`).
pub static ASSETS: [Asset; 16] = [
    Asset {
        path: "/",
        content_type: "text/html; charset=utf-8",
        body: include_bytes!("../static/index.html"),
    },
    Asset {
        path: "/style.css",
        content_type: "text/css; charset=utf-8",
        body: include_bytes!("../static/style.css"),
    },
    // The page's modules: main.js, the entry module, and every module it imports.
    module!("main"),
    module!("dom"),
    module!("units"),
    module!("api"),
    module!("fields"),
    module!("form"),
    module!("presets"),
    module!("flight"),
    module!("charts"),
    module!("downloads"),
    module!("sweep"),
    module!("compare"),
    Asset {
        path: "/vendor/uPlot.iife.min.js",
        content_type: "text/javascript; charset=utf-8",
        body: include_bytes!("../static/vendor/uPlot.iife.min.js"),
    },
    Asset {
        path: "/vendor/uPlot.min.css",
        content_type: "text/css; charset=utf-8",
        body: include_bytes!("../static/vendor/uPlot.min.css"),
    },
];

/// The response for an embedded file.
pub fn respond(asset: &'static Asset) -> Response {
    let mut r = (StatusCode::OK, asset.body).into_response();
    let h = r.headers_mut();
    h.insert(
        header::CONTENT_TYPE,
        HeaderValue::from_static(asset.content_type),
    );
    // The binary is the version: a new build may change the files, so revalidate.
    h.insert(header::CACHE_CONTROL, HeaderValue::from_static("no-cache"));
    r
}
