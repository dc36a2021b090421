//! The page's files, compiled into the binary (no build step, works offline): `index.html`,
//! `app.js`, `style.css`, and uPlot 1.6.32 (MIT, vendored from the npm package `uplot`:
//! `uPlot.iife.min.js`, `uPlot.min.css`, its licence `uPlot-LICENSE.txt`).

use axum::extract::Path;
use axum::http::header;
use axum::response::{IntoResponse, Response};

use crate::error::ApiError;

/// The files under `/assets/`: (name, content type, bytes).
pub const FILES: &[(&str, &str, &str)] = &[
    (
        "app.js",
        "text/javascript; charset=utf-8",
        include_str!("../assets/app.js"),
    ),
    (
        "style.css",
        "text/css; charset=utf-8",
        include_str!("../assets/style.css"),
    ),
    (
        "uPlot.iife.min.js",
        "text/javascript; charset=utf-8",
        include_str!("../assets/uPlot.iife.min.js"),
    ),
    (
        "uPlot.min.css",
        "text/css; charset=utf-8",
        include_str!("../assets/uPlot.min.css"),
    ),
    (
        "uPlot-LICENSE.txt",
        "text/plain; charset=utf-8",
        include_str!("../assets/uPlot-LICENSE.txt"),
    ),
];

/// The page.
pub const INDEX: &str = include_str!("../assets/index.html");

/// `GET /`: the page.
pub async fn index() -> Response {
    ([(header::CONTENT_TYPE, "text/html; charset=utf-8")], INDEX).into_response()
}

/// `GET /assets/{file}`.
pub async fn file(Path(name): Path<String>) -> Response {
    match FILES.iter().find(|(n, _, _)| *n == name) {
        Some((_, kind, body)) => ([(header::CONTENT_TYPE, *kind)], *body).into_response(),
        None => ApiError::not_found(format!("no asset {}", moving_mass::error::quote(&name)))
            .into_response(),
    }
}
