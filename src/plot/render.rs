//! Rendering a picture to a file: the embedded font, the [`Picture`]
//! trait every picture implements, and the SVG and PNG encoders behind
//! [`write_picture`], which picks the format from the extension and writes
//! the file atomically. A PNG is the SVG rasterised ([`super::raster`]).

use crate::error::{Error, Result};
use crate::plot::PictureSize;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::FontStyle;
use std::cell::RefCell;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

/// Font family used for all text; registered from the embedded font.
pub(super) const FONT: &str = "sans-serif";
/// DejaVu Sans, embedded so that no system font is needed.
pub(super) const FONT_BYTES: &[u8] = include_bytes!("../../data/fonts/DejaVuSans.ttf");
/// A rendering failure inside plotters, as a message.
pub(super) type DrawResult = std::result::Result<(), String>;

/// A picture that can be drawn on any plotters backend.
pub(super) trait Picture {
    /// The picture's own size in pixels (width, height).
    fn size(&self) -> (u32, u32);
    /// Draws the whole picture on `root` (which starts at pixel (0, 0)),
    /// laid out for the size of `root`.
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult;
}

/// Where a picture goes and how big it is: a path (SVG, or PNG if it ends
/// in `.png`, any case) and a [`PictureSize`].
///
/// Every picture function takes `impl Into<PictureFile>`: a `&Path` or
/// `&PathBuf` alone gives the picture's own size, and
/// `PictureFile::new(path, size)` (or `(path, size)`) the size asked.
///
/// [`render`] draws a picture into memory instead: the path then only
/// chooses the format and names errors.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct PictureFile<'a> {
    /// The file.
    pub path: &'a Path,
    /// Its size in pixels.
    pub size: PictureSize,
    /// Where the bytes go instead of the file, if anywhere.
    memory: Option<&'a RefCell<Vec<u8>>>,
}

impl<'a> PictureFile<'a> {
    /// The picture `path` of `size`.
    pub fn new(path: &'a Path, size: PictureSize) -> PictureFile<'a> {
        PictureFile {
            path,
            size,
            memory: None,
        }
    }
}

/// The bytes of the picture that `draw` draws to the file it is given,
/// rendered in memory with nothing written: `path` chooses the format (PNG
/// for `.png`, any case, SVG otherwise) and names errors, `size` as
/// [`PictureFile::new`]. For a picture that is one member of a study's
/// outputs ([`crate::fs::Outputs`]).
///
/// # Errors
/// Whatever `draw` returns, as the picture function would.
pub fn render(
    path: &Path,
    size: PictureSize,
    draw: impl FnOnce(PictureFile<'_>) -> Result<()>,
) -> Result<Vec<u8>> {
    let memory = RefCell::new(Vec::new());
    draw(PictureFile {
        path,
        size,
        memory: Some(&memory),
    })?;
    Ok(memory.into_inner())
}

impl<'a> From<&'a Path> for PictureFile<'a> {
    fn from(path: &'a Path) -> Self {
        PictureFile::new(path, PictureSize::default())
    }
}

impl<'a> From<&'a PathBuf> for PictureFile<'a> {
    fn from(path: &'a PathBuf) -> Self {
        PictureFile::new(path, PictureSize::default())
    }
}

impl<'a> From<(&'a Path, PictureSize)> for PictureFile<'a> {
    fn from((path, size): (&'a Path, PictureSize)) -> Self {
        PictureFile::new(path, size)
    }
}

impl<'a> From<(&'a PathBuf, PictureSize)> for PictureFile<'a> {
    fn from((path, size): (&'a PathBuf, PictureSize)) -> Self {
        PictureFile::new(path, size)
    }
}

/// Renders `picture` to `file`, at the size asked (its own size for the
/// sides not given), as PNG if the extension is `png` (any case) and as
/// SVG otherwise, and writes the file atomically.
///
/// # Errors
/// [`Error::InvalidParameter`] if a side of the size is outside
/// [`crate::plot::PICTURE_PX`] (nothing is written); [`Error::Io`] if
/// rendering or writing fails.
pub(super) fn write_picture(file: PictureFile<'_>, picture: &impl Picture) -> Result<()> {
    file.size.validate()?;
    let path = file.path;
    let size = file.size.resolve(picture.size());
    register_font().map_err(|m| plot_error(path, m))?;
    let png = path
        .extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case("png"));
    let svg = render_svg(path, size, picture)?;
    let bytes = if png {
        super::raster::png(&svg, file.size.png_scale()).map_err(|m| plot_error(path, m))?
    } else {
        svg.into_bytes()
    };
    if let Some(memory) = file.memory {
        *memory.borrow_mut() = bytes;
        return Ok(());
    }
    crate::fs::atomic_write(path, |out| {
        out.write_all(&bytes).map_err(|source| Error::Io {
            path: path.to_owned(),
            source,
        })
    })
}

/// Registers the embedded font with plotters, once per process.
fn register_font() -> std::result::Result<(), String> {
    static REGISTERED: OnceLock<bool> = OnceLock::new();
    let ok = *REGISTERED.get_or_init(|| {
        plotters::style::register_font(FONT, FontStyle::Normal, FONT_BYTES).is_ok()
    });
    if ok {
        Ok(())
    } else {
        Err("the embedded font DejaVuSans.ttf could not be loaded".to_string())
    }
}

/// A rendering failure, reported against the output file.
fn plot_error(path: &Path, message: String) -> Error {
    Error::Io {
        path: path.to_owned(),
        source: std::io::Error::other(message),
    }
}

/// Smallest font size (px) a title is shrunk to.
const MIN_TITLE_FONT: u32 = 11;

/// The part of `area` under `title`, set in `size` px, or smaller (down
/// to 11 px) where that is needed to fit the title in the width of a
/// narrow picture.
pub(super) fn titled<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    title: &str,
    size: u32,
) -> std::result::Result<DrawingArea<DB, Shift>, String> {
    let room = area.dim_in_pixel().0.saturating_sub(10);
    let mut fitted = size;
    while fitted > MIN_TITLE_FONT {
        let font: TextStyle = (FONT, fitted).into_font().into();
        let (w, _) = area.estimate_text_size(title, &font).map_err(msg)?;
        if w <= room {
            break;
        }
        fitted -= 1;
    }
    area.titled(title, (FONT, fitted)).map_err(msg)
}

/// Turns any displayable error (plotters' errors) into a message.
pub(super) fn msg<E: std::fmt::Display>(e: E) -> String {
    e.to_string()
}

/// Renders an SVG document in memory.
fn render_svg(path: &Path, size: (u32, u32), picture: &impl Picture) -> Result<String> {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
        picture.draw(&root).map_err(|m| plot_error(path, m))?;
        root.present().map_err(|e| plot_error(path, msg(e)))?;
    }
    Ok(svg)
}
