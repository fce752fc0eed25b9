//! The camera of DESIGN.md, perspective and orthographic.
//!
//! A camera is an orthonormal frame (`forward`, `right`, `true_up`) at the eye plus a
//! [`Projection`]. Pixel `(i, j)` (`i` left→right, `j` top→bottom) has image-plane coordinates
//! `u = (2(i+0.5)/width − 1)·a·s`, `v = (1 − 2(j+0.5)/height)·s` with `a = width/height` and
//! `s = tan(fov_y/2)` (perspective) or `s = ortho_height/2` (orthographic). Perspective rays
//! leave the eye along `normalize(forward + u·right + v·true_up)`; orthographic rays leave
//! `eye + u·right + v·true_up` along `forward`. Rays count everything at `t ≥ 0`.
//!
//! For scan conversion (paper §4) the renderer works in *screen space*: a point with camera
//! coordinates `(x_c, y_c, z_c)` (along `right`, `true_up`, `forward`) lands at the continuous
//! pixel position `(px, py)` with pixel centres at `i + 0.5`. In perspective, the map
//! `(x_c, y_c, z_c) ↦ (x_c/z_c, y_c/z_c, 1/z_c)` sends planes to planes, which is what lets the
//! rasterizer treat depth as an affine function of the pixel (see [`crate::raster`]).

use tetcloud_geom::DVec3;
use thiserror::Error;

/// How rays leave the camera.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Projection {
    /// Rays from the eye; `fov_y_degrees` is the full vertical field of view.
    Perspective {
        /// Vertical field of view in degrees, in `(0, 180)`.
        fov_y_degrees: f64,
    },
    /// Parallel rays along `forward`; `height` is the world height the image spans.
    Orthographic {
        /// World-space height of the view, `> 0`.
        height: f64,
    },
}

/// A camera that cannot be built.
#[derive(Clone, Debug, Error, PartialEq)]
pub enum CameraError {
    /// Eye, target or up has a NaN or infinite coordinate.
    #[error("camera {what} is not finite")]
    NotFinite {
        /// Which input (`eye`, `target`, `up`, `fov_y`, `ortho_height`).
        what: &'static str,
    },
    /// Eye and target coincide, so there is no viewing direction.
    #[error("camera eye and target coincide")]
    EyeAtTarget,
    /// `up` is zero or parallel to the viewing direction.
    #[error("camera up vector is zero or parallel to the viewing direction")]
    UpParallel,
    /// The field of view is outside `(0, 180)` degrees.
    #[error("field of view {0} degrees is outside (0, 180)")]
    BadFov(f64),
    /// The orthographic height is not positive.
    #[error("orthographic height {0} is not positive")]
    BadOrthoHeight(f64),
    /// Width or height is zero, or the image is unreasonably large.
    #[error("image size {width}x{height} is empty or larger than 65536x65536")]
    BadSize {
        /// Requested width.
        width: u32,
        /// Requested height.
        height: u32,
    },
}

/// A ray: everything at `origin + t·direction` with `t ≥ 0` counts; `direction` is unit length.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ray {
    /// Start of the ray.
    pub origin: DVec3,
    /// Unit direction.
    pub direction: DVec3,
}

/// A validated camera with its orthonormal frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Camera {
    eye: DVec3,
    forward: DVec3,
    right: DVec3,
    true_up: DVec3,
    projection: Projection,
    width: u32,
    height: u32,
    /// `tan(fov_y/2)` or `ortho_height/2`.
    half_extent: f64,
}

impl Camera {
    /// Builds the camera of DESIGN.md.
    ///
    /// ```
    /// use tetcloud_geom::DVec3;
    /// use tetcloud_render::{Camera, Projection};
    /// let cam = Camera::new(
    ///     DVec3::new(0.0, -5.0, 0.0), DVec3::ZERO, DVec3::Z,
    ///     Projection::Perspective { fov_y_degrees: 30.0 }, 64, 48,
    /// ).unwrap();
    /// // The ray through the image centre looks at the target.
    /// let r = cam.ray(32, 24);
    /// assert!(r.direction.y > 0.999);
    /// ```
    pub fn new(
        eye: DVec3,
        target: DVec3,
        up: DVec3,
        projection: Projection,
        width: u32,
        height: u32,
    ) -> Result<Self, CameraError> {
        for (what, v) in [("eye", eye), ("target", target), ("up", up)] {
            if !v.is_finite() {
                return Err(CameraError::NotFinite { what });
            }
        }
        if width == 0 || height == 0 || width > 65536 || height > 65536 {
            return Err(CameraError::BadSize { width, height });
        }
        let forward = (target - eye)
            .try_normalize()
            .ok_or(CameraError::EyeAtTarget)?;
        let right = forward
            .cross(up)
            .try_normalize()
            .ok_or(CameraError::UpParallel)?;
        let true_up = right.cross(forward);
        let half_extent = match projection {
            Projection::Perspective { fov_y_degrees } => {
                if !fov_y_degrees.is_finite() {
                    return Err(CameraError::NotFinite { what: "fov_y" });
                }
                if !(fov_y_degrees > 0.0 && fov_y_degrees < 180.0) {
                    return Err(CameraError::BadFov(fov_y_degrees));
                }
                (fov_y_degrees.to_radians() / 2.0).tan()
            }
            Projection::Orthographic { height: h } => {
                if !h.is_finite() {
                    return Err(CameraError::NotFinite {
                        what: "ortho_height",
                    });
                }
                if h <= 0.0 {
                    return Err(CameraError::BadOrthoHeight(h));
                }
                h / 2.0
            }
        };
        Ok(Self {
            eye,
            forward,
            right,
            true_up,
            projection,
            width,
            height,
            half_extent,
        })
    }

    /// The same camera (frame and projection kept bit for bit) with another image size, e.g.
    /// `N` times larger for `N×N` samples per pixel.
    ///
    /// # Errors
    /// [`CameraError::BadSize`] for a zero or too large size.
    pub fn with_size(&self, width: u32, height: u32) -> Result<Self, CameraError> {
        if width == 0 || height == 0 || width > 65536 || height > 65536 {
            return Err(CameraError::BadSize { width, height });
        }
        Ok(Self {
            width,
            height,
            ..*self
        })
    }

    /// The eye position.
    #[must_use]
    pub fn eye(&self) -> DVec3 {
        self.eye
    }
    /// `normalize(target − eye)`.
    #[must_use]
    pub fn forward(&self) -> DVec3 {
        self.forward
    }
    /// `normalize(forward × up)`.
    #[must_use]
    pub fn right(&self) -> DVec3 {
        self.right
    }
    /// `right × forward`.
    #[must_use]
    pub fn true_up(&self) -> DVec3 {
        self.true_up
    }
    /// The projection.
    #[must_use]
    pub fn projection(&self) -> Projection {
        self.projection
    }
    /// Image width in pixels.
    #[must_use]
    pub fn width(&self) -> u32 {
        self.width
    }
    /// Image height in pixels.
    #[must_use]
    pub fn height(&self) -> u32 {
        self.height
    }
    /// Whether rays share the eye as origin.
    #[must_use]
    pub fn is_perspective(&self) -> bool {
        matches!(self.projection, Projection::Perspective { .. })
    }

    /// Image-plane coordinate `u` of pixel column `i` (DESIGN.md formula).
    #[must_use]
    pub fn pixel_u(&self, i: f64) -> f64 {
        let a = f64::from(self.width) / f64::from(self.height);
        (2.0 * (i + 0.5) / f64::from(self.width) - 1.0) * a * self.half_extent
    }

    /// Image-plane coordinate `v` of pixel row `j` (DESIGN.md formula).
    #[must_use]
    pub fn pixel_v(&self, j: f64) -> f64 {
        (1.0 - 2.0 * (j + 0.5) / f64::from(self.height)) * self.half_extent
    }

    /// `u` as an affine function of the column: `u = du_di·i + u0`.
    #[must_use]
    pub(crate) fn u_affine(&self) -> (f64, f64) {
        let a = f64::from(self.width) / f64::from(self.height);
        let w = f64::from(self.width);
        (
            2.0 * a * self.half_extent / w,
            (1.0 / w - 1.0) * a * self.half_extent,
        )
    }

    /// `v` as an affine function of the row: `v = dv_dj·j + v0`.
    #[must_use]
    pub(crate) fn v_affine(&self) -> (f64, f64) {
        let h = f64::from(self.height);
        (
            -2.0 * self.half_extent / h,
            (1.0 - 1.0 / h) * self.half_extent,
        )
    }

    /// The ray through the centre of pixel `(i, j)`.
    #[must_use]
    pub fn ray(&self, i: u32, j: u32) -> Ray {
        let u = self.pixel_u(f64::from(i));
        let v = self.pixel_v(f64::from(j));
        match self.projection {
            Projection::Perspective { .. } => Ray {
                origin: self.eye,
                direction: (self.forward + u * self.right + v * self.true_up).normalize(),
            },
            Projection::Orthographic { .. } => Ray {
                origin: self.eye + u * self.right + v * self.true_up,
                direction: self.forward,
            },
        }
    }

    /// World point → camera coordinates `(x_c, y_c, z_c)` along (`right`, `true_up`, `forward`).
    #[must_use]
    #[inline]
    pub fn world_to_camera(&self, p: DVec3) -> DVec3 {
        let d = p - self.eye;
        DVec3::new(d.dot(self.right), d.dot(self.true_up), d.dot(self.forward))
    }

    /// Camera coordinates → continuous pixel position `(px, py)`; pixel centres sit at
    /// `i + 0.5`. In perspective the point must have `z_c > 0`.
    #[must_use]
    #[inline]
    pub fn camera_to_screen(&self, c: DVec3) -> [f64; 2] {
        let (u, v) = match self.projection {
            Projection::Perspective { .. } => (c.x / c.z, c.y / c.z),
            Projection::Orthographic { .. } => (c.x, c.y),
        };
        let a = f64::from(self.width) / f64::from(self.height);
        [
            (u / (a * self.half_extent) + 1.0) * 0.5 * f64::from(self.width),
            (1.0 - v / self.half_extent) * 0.5 * f64::from(self.height),
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cam(p: Projection) -> Camera {
        Camera::new(DVec3::new(3.0, 2.0, 2.5), DVec3::ZERO, DVec3::Z, p, 40, 30).unwrap()
    }

    #[test]
    fn frame_is_orthonormal() {
        let c = cam(Projection::Perspective {
            fov_y_degrees: 30.0,
        });
        assert!((c.forward().length() - 1.0).abs() < 1e-15);
        assert!(c.forward().dot(c.right()).abs() < 1e-15);
        assert!((c.true_up().length() - 1.0).abs() < 1e-15);
        assert!(c.true_up().z > 0.0);
    }

    #[test]
    fn screen_projection_inverts_rays() {
        for p in [
            Projection::Perspective {
                fov_y_degrees: 50.0,
            },
            Projection::Orthographic { height: 2.0 },
        ] {
            let c = cam(p);
            for (i, j) in [(0, 0), (39, 29), (17, 3)] {
                let r = c.ray(i, j);
                let q = c.world_to_camera(r.origin + 2.7 * r.direction);
                let s = c.camera_to_screen(q);
                assert!((s[0] - (f64::from(i) + 0.5)).abs() < 1e-9, "{s:?}");
                assert!((s[1] - (f64::from(j) + 0.5)).abs() < 1e-9, "{s:?}");
                let (du, u0) = c.u_affine();
                let (dv, v0) = c.v_affine();
                assert!((du * f64::from(i) + u0 - c.pixel_u(f64::from(i))).abs() < 1e-14);
                assert!((dv * f64::from(j) + v0 - c.pixel_v(f64::from(j))).abs() < 1e-14);
            }
        }
    }

    #[test]
    fn bad_cameras_are_errors() {
        let p = Projection::Perspective {
            fov_y_degrees: 30.0,
        };
        assert_eq!(
            Camera::new(DVec3::ONE, DVec3::ONE, DVec3::Z, p, 4, 4),
            Err(CameraError::EyeAtTarget)
        );
        assert_eq!(
            Camera::new(DVec3::Z, DVec3::ZERO, DVec3::Z, p, 4, 4),
            Err(CameraError::UpParallel)
        );
        assert!(Camera::new(DVec3::X, DVec3::ZERO, DVec3::Z, p, 0, 4).is_err());
        let bad = Projection::Perspective {
            fov_y_degrees: 180.0,
        };
        assert!(Camera::new(DVec3::X, DVec3::ZERO, DVec3::Z, bad, 4, 4).is_err());
        let bad = Projection::Orthographic { height: -1.0 };
        assert!(Camera::new(DVec3::X, DVec3::ZERO, DVec3::Z, bad, 4, 4).is_err());
    }
}
