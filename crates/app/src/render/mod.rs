//! Pictures of the pendulum in 3-D: a perspective camera, the scene, text, and the animation
//! writers (GIF with a fixed palette, MP4 through ffmpeg).

pub mod camera;
pub mod palette;
pub mod scene;
pub mod text;
pub mod video;
