//! Viewpoints and the one exact question every ordering method asks: on which side of a face's
//! plane is the eye?
//!
//! A perspective eye is a point; the answer is `orient3d(a, b, c, eye)`. An orthographic view
//! looks along a direction `d`; its eye is the limit point `−t·d`, `t → ∞`, and the answer is
//! `−orient3d_direction(a, b, c, d)` ([`crate::exact`]). A face parallel to `d` is never crossed
//! by a ray at an angle, so it gets [`Orientation::Zero`], and imposes no order, exactly like a
//! face whose plane contains a perspective eye.

use tetcloud_geom::{orient3d, DVec3, Orientation};

use crate::OrderError;
use tetcloud_geom::orient3d_direction;

/// Where the viewer is.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum View {
    /// A finite eye point, inside or outside the mesh.
    Perspective {
        /// The eye position (world coordinates).
        eye: DVec3,
    },
    /// Parallel rays travelling along `direction` (need not be normalized).
    Orthographic {
        /// The direction rays travel, from the viewer into the scene.
        direction: DVec3,
    },
}

/// Compositing order of an ordering's output.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum SortDirection {
    /// Nearest cell first (for `color += T_acc ⊙ I`).
    #[default]
    FrontToBack,
    /// Farthest cell first (for `color = I + T ⊙ color`).
    BackToFront,
}

impl View {
    /// A perspective view from `eye`.
    ///
    /// ```
    /// use tetcloud_geom::DVec3;
    /// use tetcloud_order::View;
    /// let v = View::perspective(DVec3::new(3.0, 2.0, 2.5)).unwrap();
    /// assert!(View::perspective(DVec3::new(f64::NAN, 0.0, 0.0)).is_err());
    /// # let _ = v;
    /// ```
    pub fn perspective(eye: DVec3) -> Result<Self, OrderError> {
        let v = View::Perspective { eye };
        v.validate()?;
        Ok(v)
    }

    /// An orthographic view with rays along `direction`.
    ///
    /// ```
    /// use tetcloud_geom::DVec3;
    /// use tetcloud_order::View;
    /// assert!(View::orthographic(-DVec3::Z).is_ok());
    /// assert!(View::orthographic(DVec3::ZERO).is_err());
    /// ```
    pub fn orthographic(direction: DVec3) -> Result<Self, OrderError> {
        let v = View::Orthographic { direction };
        v.validate()?;
        Ok(v)
    }

    /// Checks that the eye is finite, or that the direction is finite and non-zero.
    pub fn validate(&self) -> Result<(), OrderError> {
        match *self {
            View::Perspective { eye } if !eye.is_finite() => Err(OrderError::NonFiniteEye { eye }),
            View::Orthographic { direction }
                if !direction.is_finite() || direction == DVec3::ZERO =>
            {
                Err(OrderError::BadDirection { direction })
            }
            _ => Ok(()),
        }
    }

    /// Exact side of the eye relative to the oriented plane `abc`, with the sign convention of
    /// `orient3d(a, b, c, eye)`.
    ///
    /// For a face oriented *outward* from cell `X` towards cell `Y`, [`Orientation::Negative`]
    /// means the eye is strictly on `X`'s side (so `X` comes first front to back),
    /// [`Orientation::Positive`] that it is on `Y`'s side, and [`Orientation::Zero`] that the
    /// face imposes no order.
    #[must_use]
    #[inline]
    pub fn side_of(&self, a: DVec3, b: DVec3, c: DVec3) -> Orientation {
        match *self {
            View::Perspective { eye } => orient3d(a, b, c, eye),
            View::Orthographic { direction } => match orient3d_direction(a, b, c, direction) {
                Orientation::Positive => Orientation::Negative,
                Orientation::Negative => Orientation::Positive,
                Orientation::Zero => Orientation::Zero,
            },
        }
    }
}
