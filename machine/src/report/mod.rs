//! The inspection report: one self-contained HTML page (`cas report`, `cas demo`) with the
//! model's faces tessellated from the exact surfaces and shaded, every measured point in the
//! model frame coloured by its signed deviation, a legend, the pose, the reliability bounds, a
//! table per face, convergence and deviation-histogram charts, and the options of the run.
//!
//! The page needs nothing at view time: the script, the styles and the data are inline (no
//! network access, opens from a `file://` URL). The 3-D view is drawn on a 2-D canvas (an
//! orthographic projection, faces painted far to near, then the points over them, nearest last,
//! so no measured point is hidden). The display keeps at most [`DISPLAY_POINTS`] points (every
//! k-th, and always the extremes); the table and the statistics use every point.
//!
//! **Colours.** With L = max(|d_min|, |d_max|) over all points, a deviation d maps to
//! t = clamp(d / L, −1, 1) and to the sRGB colour interpolated linearly from white
//! (247, 247, 247) at t = 0 to red (178, 24, 43) at t = 1 or blue (33, 102, 172) at t = −1,
//! each channel rounded. The legend spans [d_min, d_max] with round-number ticks and marks the
//! band ±t/2 of the tightest profile tolerance t of the measured faces.
//!
//! **Views.** With c the centre of the bounding box of the drawn vertices and points, R half its
//! diagonal, W × H the canvas in CSS pixels: a point p is drawn at
//! (W/2 + s (p − c)·r, H/2 − s (p − c)·u), s = 0.45 min(W, H)/R, for the preset's right and up
//! vectors (r, u): top r = x, u = y; front r = x, u = z; isometric r = (1, 1, 0)/√2,
//! u = (−1, 1, 2)/√6. `report.html#view=top` opens a preset.
//!
//! Every text from user files (face ids, model names, options) is escaped; the data island is
//! JSON with `<`, `>` and `&` written as `\u003c`, `\u003e`, `\u0026`.

mod content;
mod figures;
mod mesh;
mod page;

pub use content::{verdict, Report, ReportPoint, DISPLAY_POINTS};
pub use mesh::{tessellate, FaceMesh};
