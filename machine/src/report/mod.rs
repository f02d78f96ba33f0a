//! The inspection report: one self-contained HTML page (`cas report`, `cas demo`) with the
//! model's faces tessellated from the exact surfaces and shaded, every measured point in the
//! model frame coloured by its signed deviation, a legend, the pose, the reliability bounds, a
//! table per face, convergence and deviation-histogram charts, and the options of the run.
//!
//! The page needs nothing at view time: the script, the styles and the data are inline (no
//! network access, opens from a `file://` URL). The 3-D view is an orthographic projection,
//! drawn with WebGL where the browser has it and on a 2-D canvas otherwise (faces and edges
//! painted far to near, then the points). The faces' B-rep edges are drawn (the edge loops of
//! STEP faces, but seams; the trim box of catalog faces). A point behind the part (a face covers
//! it on screen more than R/100 nearer the viewer) is hidden, unless the page's checkbox is
//! cleared or the URL asks `#hidden=show`. The display keeps at most [`DISPLAY_POINTS`] points
//! (every k-th, and always the extremes); the table and the statistics use every point.
//!
//! **Shading.** A light fixed to the camera, l = (−0.35 r + 0.5 u + 0.8 o)/‖·‖ for the view's
//! right r, up u and out-of-screen o = r × u: a face of unit normal n is grey
//! g = round(205 (0.3 + 0.7 |n·l|)), blue g + 8 (faces of different orientation differ in
//! every preset view; a light along o would grey the isometric view's top, walls and floor
//! alike).
//!
//! **Colours.** With L = max(|d_min|, |d_max|) over all points, a deviation d maps to
//! t = clamp(d / L, −1, 1) and to the sRGB colour interpolated linearly from white
//! (247, 247, 247) at t = 0 to red (178, 24, 43) at t = 1 or blue (33, 102, 172) at t = −1,
//! each channel rounded. The legend spans [d_min, d_max] with round-number ticks and marks the
//! band ±t/2 of the tightest profile tolerance t of the measured faces.
//!
//! **Views.** With c the centre of the bounding box of the drawn vertices and points, R half its
//! diagonal, W × H the canvas in CSS pixels: a point p is drawn at
//! (W/2 + s (p − c)·r, H/2 − s (p − c)·u) for the preset's right and up vectors (r, u): top
//! r = x, u = y; front r = x, u = z; isometric r = (1, 1, 0)/√2, u = (−1, 1, 2)/√6. The scale
//! fits the part to the canvas: s = 0.9 min(W / 2a_r, H / 2a_u), a_r and a_u the largest
//! |(p − c)·r| and |(p − c)·u| over the drawn vertices and points (set when a preset is chosen;
//! the wheel zooms from it). `report.html#view=top` opens a preset.
//!
//! Every text from user files (face ids, model names, options) is escaped; the data island is
//! JSON with `<`, `>` and `&` written as `\u003c`, `\u003e`, `\u0026`.

mod content;
mod figures;
mod mesh;
mod page;

pub use content::{verdict, Report, ReportPoint, DISPLAY_POINTS};
pub use mesh::{tessellate, FaceMesh};
