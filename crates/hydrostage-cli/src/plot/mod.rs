//! Plots: SVG or PNG, chosen by the file's extension, with the font built in.
//!
//! A plot is a [`Figure`]: something that can draw itself on any plotters backend. It is
//! rendered whole in memory (an SVG string, or an RGB buffer encoded to PNG bytes) and then
//! written with [`write_atomically`], so a failed plot never leaves half a file.
//!
//! - [`chart`]: one chart of lines (the paper's figures, each panel of a flight);
//! - [`flight`]: a flight's height, velocity and acceleration, every branch, its events;
//! - [`bars`]: the Table 1 bar chart;
//! - [`heatmap`]: a value over a grid of two parameters (two-parameter sweeps);
//! - [`montecarlo`]: the apogees' histogram and the landing points with their ellipses;
//! - [`style`]: colours, sizes and the small helpers they share; [`font`]: the font.

pub mod bars;
pub mod chart;
pub mod flight;
pub mod font;
pub mod heatmap;
pub mod montecarlo;
pub mod style;

use std::fmt::Display;
use std::path::Path;

use anyhow::{anyhow, bail, Context, Result};
use plotters::coord::Shift;
use plotters::prelude::*;

use crate::output::atomic::write_atomically;

/// The file formats a plot can be written in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    /// Scalable vector graphics (text stays text).
    Svg,
    /// A bitmap, 8-bit RGB.
    Png,
}

impl Format {
    /// Every format, for files written in all of them.
    pub const ALL: [Format; 2] = [Format::Svg, Format::Png];

    /// The file extension, without the dot.
    pub fn extension(self) -> &'static str {
        match self {
            Format::Svg => "svg",
            Format::Png => "png",
        }
    }

    /// The format named by `path`'s extension (`.svg` or `.png`, any case).
    ///
    /// # Errors
    /// Any other extension, or none: the message names it and what is accepted.
    pub fn from_path(path: &Path) -> Result<Self> {
        let Some(ext) = path.extension() else {
            bail!(
                "cannot plot to {}: the file has no extension; use .svg or .png",
                path.display()
            );
        };
        match ext.to_string_lossy().to_ascii_lowercase().as_str() {
            "svg" => Ok(Format::Svg),
            "png" => Ok(Format::Png),
            _ => bail!(
                "cannot plot to {}: unsupported extension \".{}\"; use .svg or .png",
                path.display(),
                ext.to_string_lossy()
            ),
        }
    }
}

/// Something that draws itself on any plotters backend.
pub trait Figure {
    /// Width and height, px.
    fn size(&self) -> (u32, u32);

    /// Draws the whole figure on `root`, which is `size()` large and blank.
    ///
    /// # Errors
    /// A drawing error from plotters.
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<()>;
}

/// Renders `figure` in `format` and returns the file's bytes.
///
/// # Errors
/// A drawing error, or the PNG encoder fails.
pub fn render(figure: &impl Figure, format: Format) -> Result<Vec<u8>> {
    font::ensure_registered()?;
    let (w, h) = figure.size();
    match format {
        Format::Svg => {
            let mut svg = String::new();
            {
                let root = SVGBackend::with_string(&mut svg, (w, h)).into_drawing_area();
                root.fill(&WHITE).drawn()?;
                figure.draw(&root)?;
                root.present().drawn()?;
            }
            Ok(svg.into_bytes())
        }
        Format::Png => {
            let mut rgb = vec![255u8; w as usize * h as usize * 3];
            {
                let root = BitMapBackend::with_buffer(&mut rgb, (w, h)).into_drawing_area();
                root.fill(&WHITE).drawn()?;
                figure.draw(&root)?;
                root.present().drawn()?;
            }
            encode_png(&rgb, w, h)
        }
    }
}

/// Renders `figure` in the format that `path`'s extension names and writes it atomically.
///
/// # Errors
/// An unsupported extension, a drawing error, or the file cannot be written.
pub fn save(figure: &impl Figure, path: &Path) -> Result<()> {
    let format = Format::from_path(path)?;
    let bytes = render(figure, format)?;
    write_atomically(path, |w| Ok(w.write_all(&bytes)?))
        .with_context(|| format!("writing {}", path.display()))
}

/// Encodes an 8-bit RGB buffer as PNG.
fn encode_png(rgb: &[u8], width: u32, height: u32) -> Result<Vec<u8>> {
    let mut bytes = Vec::new();
    {
        let mut encoder = png::Encoder::new(&mut bytes, width, height);
        encoder.set_color(png::ColorType::Rgb);
        encoder.set_depth(png::BitDepth::Eight);
        encoder.set_compression(png::Compression::Best);
        let mut writer = encoder.write_header().context("encoding the PNG")?;
        writer.write_image_data(rgb).context("encoding the PNG")?;
        writer.finish().context("encoding the PNG")?;
    }
    Ok(bytes)
}

/// Turns plotters' errors (generic over the backend) into anyhow errors.
pub(crate) trait Drawn<T> {
    /// The value, or the error as a message.
    fn drawn(self) -> Result<T>;
}

impl<T, E: Display> Drawn<T> for std::result::Result<T, E> {
    fn drawn(self) -> Result<T> {
        self.map_err(|e| anyhow!("drawing the plot failed: {e}"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_extension_picks_the_format() {
        assert_eq!(
            Format::from_path(Path::new("a/b.svg")).unwrap(),
            Format::Svg
        );
        assert_eq!(Format::from_path(Path::new("b.PNG")).unwrap(), Format::Png);
        let e = Format::from_path(Path::new("b.jpg"))
            .unwrap_err()
            .to_string();
        assert!(e.contains("\".jpg\"") && e.contains(".svg or .png"), "{e}");
        let e = Format::from_path(Path::new("plot"))
            .unwrap_err()
            .to_string();
        assert!(e.contains("no extension"), "{e}");
    }
}
