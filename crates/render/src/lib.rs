//! # rotpend-render
//!
//! Pictures of the pendulum in 3-D. One scene, any painter:
//!
//! - [`camera`]: a perspective camera, world → screen through one transform;
//! - [`scene`]: the scene of a frame (floor, shadows, trail, pole, rods and joints far to near,
//!   the overlay) built once as a [`primitive::DisplayList`] of screen-space primitives;
//! - [`paint_skia`]: the painter of that list for the animation's frames, with tiny-skia for
//!   what the two below leave (the desktop viewer has an egui painter of the same list);
//! - [`stroke`], [`shade`]: polylines (trail, shadows, ghost) and the floor's grid, shaded convex
//!   polygons and discs (rods, pole, balls, sky), painted by distance, faster than a path filler;
//! - [`pixel_box`]: boxes of pixels, for what a frame changes;
//! - [`lzw`]: GIF's LZW compression, runs of the transparent index taken whole;
//! - [`text`], [`palette`], [`video`]: the bundled font, the GIF palette, and the animation
//!   writers (GIF with a fixed palette, MP4 through ffmpeg).
//!
//! It depends on the physics core and the scenario crate only; neither the command line nor
//! the viewer's GUI toolkit is needed to draw a frame.
//!
//! ```
//! use rotpend_core::model::{ModelParams, State};
//! use rotpend_render::paint_skia::SkiaPainter;
//! use rotpend_render::scene::{FrameContent, Overlay, Scene, ViewFrame, ViewSpec};
//!
//! let model = ModelParams::default().validate().unwrap();
//! let (azimuth, elevation) = ViewFrame::World.default_camera();
//! let view = ViewSpec { frame: ViewFrame::World, azimuth, elevation, width: 160, height: 120 };
//! let scene = Scene::new(model.clone(), view, "example");
//! let state = State { theta1: 0.5, ..State::default() };
//! let list = scene.build(&FrameContent::new(state, Overlay::constant_rate(&model, 0.0, &state), &[]));
//! let mut pixmap = tiny_skia::Pixmap::new(160, 120).unwrap();
//! SkiaPainter::new().paint(&mut pixmap, &list);
//! ```

pub mod camera;
pub mod lzw;
pub mod paint_skia;
pub mod palette;
pub mod pixel_box;
pub mod primitive;
mod raster;
pub mod scene;
pub mod shade;
pub mod stroke;
pub mod text;
pub mod video;
