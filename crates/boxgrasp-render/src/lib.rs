//! Figures (PNG, SVG) and 3D scenes (glTF binary) of boxgrasp objects, their boxes and hand
//! poses (issue 6), drawn from plain scene data with no viewer, GPU or system font needed.
//!
//! - [`Scene`]: points, ordered boxes, the hand's boxes and the poses, in the object frame.
//! - [`write_figure`]: orthographic views (front, side, top, iso) with axes in millimetres, a
//!   scale bar and a legend; poses green/red by [`PoseOutcomes`].
//! - [`write_success_map`]: the paper's Fig. 8, x_t against alpha_t per box.
//! - [`write_scene_glb`]: a `.glb` scene with named nodes for points, boxes and poses.
//!
//! Every writer renders into memory first and writes the file whole
//! ([`boxgrasp::output::write_atomic`]).
//!
//! ```
//! use boxgrasp::math::Vec3;
//! use boxgrasp_render::{ImageFormat, Scene, View, render_figure};
//! let points: Vec<Vec3> = (0..1000).map(|i| {
//!     let a = i as f64 * 0.1;
//!     Vec3::new(0.04 * a.cos(), 0.04 * a.sin(), 0.0001 * i as f64)
//! }).collect();
//! let scene = Scene { points, ..Scene::empty("spiral") };
//! let png = render_figure(&scene, &View::STANDARD, ImageFormat::Png).unwrap();
//! assert_eq!(&png[1..4], b"PNG");
//! ```

#![warn(missing_docs)]

mod bitmap_text;
mod canvas;
mod error;
mod figure;
mod figure_options;
mod font;
mod format;
mod glb;
mod legend;
mod outcomes;
mod panel;
pub mod plot_math;
mod scene;
mod style;
mod success_map;
mod view;
pub mod wireframe;

pub use error::{Error, Result};
pub use figure::{render_figure, render_figure_with, write_figure};
pub use figure_options::{DESIGN_DPI, DPI_RANGE, FONT_SCALE_RANGE, FigureOptions, MAX_WIDTH_PX};
pub use format::{ImageFormat, OutputFormat};
pub use glb::{check_scene_path, scene_glb_bytes, write_scene_glb};
pub use outcomes::{Outcome, PoseOutcomes};
pub use scene::{Scene, SceneBox, ScenePose};
pub use success_map::{
    SuccessSample, render_success_map, render_success_map_with, write_success_map,
};
pub use view::{Projection, View};
