//! A perspective camera orbiting a target: world → screen through one transform.

use rotpend_core::model::Point3;

/// Vertical field of view, degrees.
const FOV_DEG: f64 = 38.0;

/// A pinhole camera. Screen x grows right, y grows down, in pixels.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Camera {
    eye: Point3,
    right: Point3,
    up: Point3,
    forward: Point3,
    focal: f64,
    cx: f64,
    cy: f64,
}

/// A projected point: screen position (px) and depth along the view axis (m, > 0 in front).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Projected {
    /// px from the left.
    pub x: f64,
    /// px from the top.
    pub y: f64,
    /// m in front of the camera.
    pub depth: f64,
}

fn sub(a: Point3, b: Point3) -> Point3 {
    Point3 { x: a.x - b.x, y: a.y - b.y, z: a.z - b.z }
}
fn dot(a: Point3, b: Point3) -> f64 {
    a.x * b.x + a.y * b.y + a.z * b.z
}
fn cross(a: Point3, b: Point3) -> Point3 {
    Point3 { x: a.y * b.z - a.z * b.y, y: a.z * b.x - a.x * b.z, z: a.x * b.y - a.y * b.x }
}
fn normalized(a: Point3) -> Point3 {
    let n = dot(a, a).sqrt();
    Point3 { x: a.x / n, y: a.y / n, z: a.z / n }
}

impl Camera {
    /// A camera at `distance` (m) from `target`, at azimuth `azimuth` (rad, from +x towards +y)
    /// and elevation `elevation` (rad above the horizontal), for a `width × height` image.
    pub fn orbit(target: Point3, distance: f64, azimuth: f64, elevation: f64, width: u32, height: u32) -> Self {
        let (se, ce) = elevation.sin_cos();
        let (sa, ca) = azimuth.sin_cos();
        let eye =
            Point3 { x: target.x + distance * ce * ca, y: target.y + distance * ce * sa, z: target.z + distance * se };
        let forward = normalized(sub(target, eye));
        let right = normalized(cross(forward, Point3 { x: 0.0, y: 0.0, z: 1.0 }));
        let up = cross(right, forward);
        let focal = 0.5 * height as f64 / (0.5 * FOV_DEG.to_radians()).tan();
        Self { eye, right, up, forward, focal, cx: 0.5 * width as f64, cy: 0.5 * height as f64 }
    }

    /// Screen position and depth of a world point.
    pub fn project(&self, p: Point3) -> Projected {
        let d = sub(p, self.eye);
        let depth = dot(d, self.forward).max(1e-6);
        Projected {
            x: self.cx + self.focal * dot(d, self.right) / depth,
            y: self.cy - self.focal * dot(d, self.up) / depth,
            depth,
        }
    }

    /// Pixels covered by a length `size` (m) at `depth` (m).
    pub fn scale(&self, size: f64, depth: f64) -> f64 {
        self.focal * size / depth
    }

    /// Unit vector along the view axis.
    pub fn forward(&self) -> Point3 {
        self.forward
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn target_projects_to_the_centre() {
        let t = Point3 { x: 0.1, y: -0.2, z: -1.0 };
        let c = Camera::orbit(t, 5.0, 0.7, 0.3, 640, 480);
        let p = c.project(t);
        assert!((p.x - 320.0).abs() < 1e-9 && (p.y - 240.0).abs() < 1e-9 && (p.depth - 5.0).abs() < 1e-9);
        // Up in the world is up on the screen.
        let above = c.project(Point3 { z: t.z + 0.5, ..t });
        assert!(above.y < p.y);
    }
}
