//! The font every plot is drawn with, embedded in the binary.
//!
//! plotters' own text rendering asks the system for fonts (fontconfig and freetype), which
//! a fresh machine may not have. Instead the `ab_glyph` renderer draws DejaVu Sans, whose
//! TrueType files the `dejavu` crate carries as bytes (Bitstream Vera licence: free to
//! use and redistribute). SVG files name the family `sans-serif`, so a viewer shows them in
//! its own sans-serif font; the embedded font is used to lay the text out and, in PNGs, to
//! draw it.

use std::sync::OnceLock;

use anyhow::{anyhow, Result};
use plotters::style::{register_font, FontStyle};

/// The family every text style of the plots uses.
pub const FAMILY: &str = "sans-serif";

/// Registers the embedded fonts under [`FAMILY`], once per process.
///
/// # Errors
/// The embedded font does not parse (a broken build, never the user's input).
pub fn ensure_registered() -> Result<()> {
    static REGISTERED: OnceLock<Result<(), String>> = OnceLock::new();
    REGISTERED
        .get_or_init(|| {
            let faces: [(FontStyle, &'static [u8]); 2] = [
                (FontStyle::Normal, dejavu::sans::regular()),
                (FontStyle::Bold, dejavu::sans::bold()),
            ];
            for (style, bytes) in faces {
                register_font(FAMILY, style, bytes).map_err(|_| {
                    format!(
                        "the embedded DejaVu Sans ({}) is not a valid font",
                        style.as_str()
                    )
                })?;
            }
            Ok(())
        })
        .clone()
        .map_err(|e| anyhow!(e))
}
