//! Contour surfaces, lights and clip planes (paper §5–§6; DESIGN.md "Contour surfaces" and
//! "Clip planes").
//!
//! A [`Contour`] is an isovalue of the field drawn as a shaded, possibly transparent surface.
//! Inside a tetrahedron the field is linear, so along a ray the surface is crossed at most
//! once, at one point found exactly from the ray's entry and exit values; there the surface
//! adds one *layer* (`Shader::layer`) between the cloud pieces in front of and behind it:
//!
//! `I = (1 − T)·(ka·C + Σ kd·max(N·L, 0)·C⊙light) + Σ ks·max(N·H, 0)^shininess·light`
//!
//! with `T` the layer's transmittance: `1 − opacity`, or for glass `exp(−κ/|V·N|)` computed at
//! the contour polygon's vertices and interpolated across it (paper §6: interpolating `T`
//! rather than the normal keeps the profile where it belongs). `N` is the normalized
//! interpolated vertex gradient turned towards the viewer, `V` the unit vector towards the eye
//! at the pixel, `L = −direction` for each [`Light`] (lights are at infinity) and
//! `H = normalize(L + V)`. With no light, a white head light shining along the view
//! direction (`L = −forward`) is used, so that contours still show their shape.
//!
//! A [`ClipPlane`] keeps the half-space `(x − point)·normal ≥ 0`. Cells are cut by it exactly:
//! the plane becomes one more face of every cell it crosses, so the cells stay convex and the
//! visibility order stays valid; cells wholly on the other side are dropped. With `cap` the
//! cut face is painted opaque with a colour map of `f` there, lit like a surface.

use tetcloud_geom::DVec3;
use thiserror::Error;

use crate::integrate::Segment;

/// The most clip planes a frame may have.
pub const MAX_CLIPS: usize = 8;

/// How much light a contour surface lets through.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Transparency {
    /// A constant opacity `α ∈ [0, 1]` (`T = 1 − α`); `1` hides everything behind.
    Opacity(f64),
    /// Glass with optical density `κ ≥ 0` per unit thickness: `T = exp(−κ/|V·N|)`, clear where
    /// the surface faces the viewer and dark at its profile.
    Glass(f64),
}

/// One contour surface.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Contour {
    /// The isovalue.
    pub value: f64,
    /// Linear-RGB surface colour `C`.
    pub color: [f64; 3],
    /// Opacity or glass.
    pub transparency: Transparency,
    /// Ambient coefficient.
    pub ka: f64,
    /// Diffuse coefficient.
    pub kd: f64,
    /// Specular coefficient.
    pub ks: f64,
    /// Blinn–Phong exponent.
    pub shininess: f64,
}

impl Contour {
    /// An opaque matte-ish contour of `color` at `value` (`ka` 0.15, `kd` 0.75, `ks` 0.3,
    /// shininess 40).
    #[must_use]
    pub fn new(value: f64, color: [f64; 3], transparency: Transparency) -> Self {
        Self {
            value,
            color,
            transparency,
            ka: 0.15,
            kd: 0.75,
            ks: 0.3,
            shininess: 40.0,
        }
    }
}

/// A light at infinity.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Light {
    /// The direction the light travels (towards the scene).
    pub direction: DVec3,
    /// Linear-RGB intensity.
    pub color: [f64; 3],
}

/// A clip plane: the half-space `(x − point)·normal ≥ 0` is kept.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ClipPlane {
    /// A point on the plane.
    pub point: DVec3,
    /// Points to the kept side (any length but zero).
    pub normal: DVec3,
    /// Paint the cut face opaque with a colour map of `f`.
    pub cap: bool,
}

impl ClipPlane {
    /// `(x − point)·normal`: positive on the kept side.
    #[must_use]
    #[inline]
    pub fn signed_distance(&self, x: DVec3) -> f64 {
        (x - self.point).dot(self.normal)
    }
}

/// Invalid surfaces, lights or clip planes.
#[derive(Clone, Debug, Error, PartialEq)]
pub enum SurfaceError {
    /// A number is NaN or infinite.
    #[error("{what} is not finite")]
    NotFinite {
        /// Which value.
        what: String,
    },
    /// A coefficient, colour or density is negative.
    #[error("{what} is negative ({value})")]
    Negative {
        /// Which value.
        what: String,
        /// The value.
        value: f64,
    },
    /// An opacity outside `[0, 1]`.
    #[error("contour {contour}: opacity {value} is outside [0, 1]")]
    Opacity {
        /// Contour index.
        contour: usize,
        /// The value.
        value: f64,
    },
    /// A non-positive shininess.
    #[error("contour {contour}: shininess {value} must be positive")]
    Shininess {
        /// Contour index.
        contour: usize,
        /// The value.
        value: f64,
    },
    /// A zero light direction or clip normal.
    #[error("{what} has zero length")]
    ZeroVector {
        /// Which vector.
        what: String,
    },
    /// Two contours at one value (their order along a ray would be undefined).
    #[error("contours {first} and {second} are both at value {value}")]
    DuplicateValue {
        /// First contour index.
        first: usize,
        /// Second contour index.
        second: usize,
        /// The value.
        value: f64,
    },
    /// More clip planes than [`MAX_CLIPS`].
    #[error("{count} clip planes given; at most {max} are supported")]
    TooManyClips {
        /// Planes given.
        count: usize,
        /// The limit.
        max: usize,
    },
    /// A colour-map range that is empty or not finite.
    #[error("cap colour range [{lo}, {hi}] is empty or not finite")]
    CapRange {
        /// Low end.
        lo: f64,
        /// High end.
        hi: f64,
    },
}

/// The surfaces of a frame: contours (sorted by value), lights and clip planes, validated.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Surfaces {
    contours: Vec<Contour>,
    levels: Vec<f64>,
    lights: Vec<Light>,
    clips: Vec<ClipPlane>,
    cap_range: [f64; 2],
}

impl Surfaces {
    /// Validates and builds the surfaces; contours are sorted by value. `cap_range` is the
    /// value range the caps' colour map spans (usually the data's range; `[0, 1]` when no
    /// plane has a cap).
    ///
    /// ```
    /// use tetcloud_geom::DVec3;
    /// use tetcloud_render::{Contour, Light, Surfaces, Transparency};
    /// let s = Surfaces::new(
    ///     vec![Contour::new(0.5, [0.9, 0.9, 1.0], Transparency::Glass(0.3))],
    ///     vec![Light { direction: DVec3::new(-1.0, -1.0, -2.0), color: [1.0; 3] }],
    ///     vec![],
    ///     [0.0, 1.0],
    /// ).unwrap();
    /// assert_eq!(s.levels(), &[0.5]);
    /// ```
    ///
    /// # Errors
    /// A [`SurfaceError`] naming the first invalid value.
    pub fn new(
        mut contours: Vec<Contour>,
        lights: Vec<Light>,
        clips: Vec<ClipPlane>,
        cap_range: [f64; 2],
    ) -> Result<Self, SurfaceError> {
        let finite = |what: String, xs: &[f64]| {
            if xs.iter().all(|x| x.is_finite()) {
                Ok(())
            } else {
                Err(SurfaceError::NotFinite { what })
            }
        };
        let non_negative = |what: String, xs: &[f64]| match xs.iter().find(|&&x| x < 0.0) {
            Some(&value) => Err(SurfaceError::Negative { what, value }),
            None => Ok(()),
        };
        for (k, c) in contours.iter().enumerate() {
            let coeffs = [c.ka, c.kd, c.ks, c.shininess];
            finite(format!("contour {k}: value"), &[c.value])?;
            finite(format!("contour {k}: color"), &c.color)?;
            finite(format!("contour {k}: ka, kd, ks or shininess"), &coeffs)?;
            non_negative(format!("contour {k}: color"), &c.color)?;
            non_negative(format!("contour {k}: ka, kd or ks"), &coeffs[..3])?;
            if c.shininess <= 0.0 {
                return Err(SurfaceError::Shininess {
                    contour: k,
                    value: c.shininess,
                });
            }
            match c.transparency {
                Transparency::Opacity(a) => {
                    if !(0.0..=1.0).contains(&a) {
                        return Err(SurfaceError::Opacity {
                            contour: k,
                            value: a,
                        });
                    }
                }
                Transparency::Glass(kappa) => {
                    finite(format!("contour {k}: glass"), &[kappa])?;
                    non_negative(format!("contour {k}: glass"), &[kappa])?;
                }
            }
        }
        for (k, l) in lights.iter().enumerate() {
            finite(format!("light {k}: direction"), &l.direction.to_array())?;
            finite(format!("light {k}: color"), &l.color)?;
            non_negative(format!("light {k}: color"), &l.color)?;
            if l.direction.length_squared() == 0.0 || !l.direction.length().is_finite() {
                return Err(SurfaceError::ZeroVector {
                    what: format!("light {k}: direction"),
                });
            }
        }
        if clips.len() > MAX_CLIPS {
            return Err(SurfaceError::TooManyClips {
                count: clips.len(),
                max: MAX_CLIPS,
            });
        }
        for (k, c) in clips.iter().enumerate() {
            finite(format!("clip {k}: point"), &c.point.to_array())?;
            finite(format!("clip {k}: normal"), &c.normal.to_array())?;
            if c.normal.length_squared() == 0.0 || !c.normal.length().is_finite() {
                return Err(SurfaceError::ZeroVector {
                    what: format!("clip {k}: normal"),
                });
            }
        }
        let [lo, hi] = cap_range;
        if !(lo.is_finite() && hi.is_finite() && lo <= hi) {
            return Err(SurfaceError::CapRange { lo, hi });
        }
        // Stable: contours given in one order keep it among equal keys (refused below).
        let mut idx: Vec<usize> = (0..contours.len()).collect();
        idx.sort_by(|&a, &b| contours[a].value.total_cmp(&contours[b].value));
        for w in idx.windows(2) {
            if contours[w[0]].value == contours[w[1]].value {
                return Err(SurfaceError::DuplicateValue {
                    first: w[0].min(w[1]),
                    second: w[0].max(w[1]),
                    value: contours[w[0]].value,
                });
            }
        }
        contours = idx.iter().map(|&k| contours[k]).collect();
        let levels = contours.iter().map(|c| c.value).collect();
        Ok(Self {
            contours,
            levels,
            lights,
            clips,
            cap_range,
        })
    }

    /// No contours, lights or clip planes: the cloud alone.
    #[must_use]
    pub fn none() -> Self {
        Self {
            cap_range: [0.0, 1.0],
            ..Self::default()
        }
    }

    /// The contours, sorted by value.
    #[must_use]
    pub fn contours(&self) -> &[Contour] {
        &self.contours
    }

    /// The contour values, sorted.
    #[must_use]
    pub fn levels(&self) -> &[f64] {
        &self.levels
    }

    /// The lights.
    #[must_use]
    pub fn lights(&self) -> &[Light] {
        &self.lights
    }

    /// The clip planes.
    #[must_use]
    pub fn clips(&self) -> &[ClipPlane] {
        &self.clips
    }

    /// The value range of the caps' colour map.
    #[must_use]
    pub fn cap_range(&self) -> [f64; 2] {
        self.cap_range
    }

    /// Whether some contour lies in `[lo, hi]` in the sense of the crossing rule: a cell with
    /// vertex values in `[lo, hi]` holds the surface `f = c` iff `lo < c ≤ hi` (a value equal
    /// to `c` counts as above it, so a surface through a vertex is drawn once).
    #[must_use]
    #[inline]
    pub fn has_level_in(&self, lo: f64, hi: f64) -> bool {
        !self.levels_in(lo, hi).is_empty()
    }

    /// The indices of the levels (and contours) a cell with vertex values in `[lo, hi]` can
    /// cross: those with `lo < c ≤ hi` (see [`Surfaces::has_level_in`]). A cell whose values
    /// are all at or above a level lies above it everywhere, whatever `f` rounds to inside.
    #[must_use]
    #[inline]
    pub fn levels_in(&self, lo: f64, hi: f64) -> std::ops::Range<usize> {
        self.levels.partition_point(|&c| c <= lo)..self.levels.partition_point(|&c| c <= hi)
    }

    /// Whether there is anything besides the cloud.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.contours.is_empty() && self.clips.is_empty()
    }
}

/// Shades contour layers for one frame.
#[derive(Clone, Debug)]
pub(crate) struct Shader {
    /// `L` (unit, towards the light) and the colour of each light.
    lights: Vec<(DVec3, [f64; 3])>,
}

impl Shader {
    /// The frame's lights, or the head light (along `forward`) when there are none.
    pub fn new(surfaces: &Surfaces, forward: DVec3) -> Self {
        let lights = if surfaces.lights.is_empty() {
            vec![(-forward, [1.0; 3])]
        } else {
            surfaces
                .lights
                .iter()
                .map(|l| (-l.direction.normalize(), l.color))
                .collect()
        };
        Self { lights }
    }

    /// The lights as (unit vector towards the light, colour).
    pub fn lights(&self) -> &[(DVec3, [f64; 3])] {
        &self.lights
    }

    /// The layer of a surface of colour `color` with the given coefficients at a point whose
    /// unit normal `n` faces the viewer, `v` the unit vector towards the eye, `t` the layer's
    /// transmittance.
    #[inline]
    pub fn layer(&self, s: &Contour, n: DVec3, v: DVec3, t: f64) -> Segment {
        let a = 1.0 - t;
        let mut diffuse = [0.0f64; 3];
        let mut specular = [0.0f64; 3];
        for &(to_light, color) in &self.lights {
            let nl = n.dot(to_light).max(0.0);
            let h = (to_light + v).normalize_or_zero();
            let nh = n.dot(h).max(0.0);
            let spec = if s.ks > 0.0 && nh > 0.0 {
                // Integer exponents (the usual ones) by repeated squaring: a few multiplies
                // instead of a libm pow.
                let whole = s.shininess.fract() == 0.0 && s.shininess <= 1024.0;
                s.ks * if whole {
                    nh.powi(s.shininess as i32)
                } else {
                    nh.powf(s.shininess)
                }
            } else {
                0.0
            };
            for c in 0..3 {
                diffuse[c] += s.kd * nl * color[c];
                specular[c] += spec * color[c];
            }
        }
        Segment {
            emitted: std::array::from_fn(|c| {
                a * (s.ka * s.color[c] + diffuse[c] * s.color[c]) + specular[c]
            }),
            transmittance: [t; 3],
        }
    }
}

/// The caps' colour map: a blue–white–red diverging map (Moreland's "cool to warm", the
/// ParaView default) from `range[0]` to `range[1]`, in linear RGB.
#[must_use]
pub fn cap_color(f: f64, range: [f64; 2]) -> [f64; 3] {
    // Moreland (2009) control points, converted from sRGB to linear.
    const COOL: [f64; 3] = [0.0529, 0.0975, 0.6920];
    const MID: [f64; 3] = [0.7835, 0.7835, 0.7835];
    const WARM: [f64; 3] = [0.6308, 0.0030, 0.0289];
    let span = range[1] - range[0];
    let x = if span > 0.0 {
        ((f - range[0]) / span).clamp(0.0, 1.0)
    } else {
        0.5
    };
    let x = if x.is_nan() { 0.5 } else { x };
    let (a, b, t) = if x < 0.5 {
        (COOL, MID, 2.0 * x)
    } else {
        (MID, WARM, 2.0 * x - 1.0)
    };
    std::array::from_fn(|c| a[c] + (b[c] - a[c]) * t)
}

/// The cap's surface parameters: opaque, mostly diffuse.
pub(crate) fn cap_surface(color: [f64; 3]) -> Contour {
    Contour {
        value: 0.0,
        color,
        transparency: Transparency::Opacity(1.0),
        ka: 0.35,
        kd: 0.65,
        ks: 0.0,
        shininess: 1.0,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn glass(v: f64) -> Contour {
        Contour::new(v, [1.0; 3], Transparency::Glass(0.2))
    }

    #[test]
    fn validation_and_sorting() {
        let s = Surfaces::new(vec![glass(0.7), glass(0.2)], vec![], vec![], [0.0, 1.0]).unwrap();
        assert_eq!(s.levels(), &[0.2, 0.7]);
        assert!(s.has_level_in(0.1, 0.2)); // 0.1 < 0.2 <= 0.2
        assert!(!s.has_level_in(0.2, 0.5)); // a vertex at the value counts as above it
        assert!(s.has_level_in(0.5, 0.9));
        assert!(!s.has_level_in(0.8, 0.9));
        let dup = Surfaces::new(vec![glass(0.5), glass(0.5)], vec![], vec![], [0.0, 1.0]);
        assert!(matches!(dup, Err(SurfaceError::DuplicateValue { .. })));
        let mut c = glass(0.5);
        c.transparency = Transparency::Opacity(1.5);
        assert!(matches!(
            Surfaces::new(vec![c], vec![], vec![], [0.0, 1.0]),
            Err(SurfaceError::Opacity { .. })
        ));
        c.transparency = Transparency::Glass(-1.0);
        assert!(Surfaces::new(vec![c], vec![], vec![], [0.0, 1.0]).is_err());
        let light = Light {
            direction: DVec3::ZERO,
            color: [1.0; 3],
        };
        assert!(matches!(
            Surfaces::new(vec![], vec![light], vec![], [0.0, 1.0]),
            Err(SurfaceError::ZeroVector { .. })
        ));
        let clip = ClipPlane {
            point: DVec3::ZERO,
            normal: DVec3::new(0.0, f64::NAN, 0.0),
            cap: false,
        };
        assert!(Surfaces::new(vec![], vec![], vec![clip], [0.0, 1.0]).is_err());
    }

    #[test]
    fn layer_follows_the_design_formula() {
        let s = Surfaces::new(
            vec![],
            vec![
                Light {
                    direction: DVec3::new(0.0, 0.0, -1.0),
                    color: [1.0, 0.5, 0.25],
                },
                Light {
                    direction: DVec3::new(-1.0, 0.0, 0.0),
                    color: [0.2; 3],
                },
            ],
            vec![],
            [0.0, 1.0],
        )
        .unwrap();
        let shader = Shader::new(&s, DVec3::X);
        let c = Contour {
            value: 0.0,
            color: [0.8, 0.4, 0.2],
            transparency: Transparency::Opacity(0.6),
            ka: 0.1,
            kd: 0.7,
            ks: 0.4,
            shininess: 8.0,
        };
        let n = DVec3::new(0.0, 0.6, 0.8);
        let v = DVec3::new(0.0, 0.0, 1.0);
        let seg = shader.layer(&c, n, v, 0.4);
        for ch in 0..3 {
            // Light 0: L = +z; light 1: L = +x.
            let (l0, l1) = (DVec3::Z, DVec3::X);
            let h0 = (l0 + v).normalize();
            let h1 = (l1 + v).normalize();
            let lc = [[1.0, 0.5, 0.25], [0.2, 0.2, 0.2]];
            let diffuse =
                0.7 * n.dot(l0).max(0.0) * lc[0][ch] + 0.7 * n.dot(l1).max(0.0) * lc[1][ch];
            let spec = 0.4 * n.dot(h0).max(0.0).powf(8.0) * lc[0][ch]
                + 0.4 * n.dot(h1).max(0.0).powf(8.0) * lc[1][ch];
            let want = 0.6 * (0.1 * c.color[ch] + diffuse * c.color[ch]) + spec;
            assert!((seg.emitted[ch] - want).abs() < 1e-15, "{ch}");
            assert_eq!(seg.transmittance[ch], 0.4);
        }
    }

    #[test]
    fn cap_colors_span_the_map() {
        let lo = cap_color(-5.0, [0.0, 1.0]);
        let hi = cap_color(1.0, [0.0, 1.0]);
        assert!(lo[2] > lo[0] && hi[0] > hi[2]);
        assert_eq!(cap_color(f64::NAN, [0.0, 1.0]), cap_color(0.5, [0.0, 1.0]));
        assert_eq!(cap_color(3.0, [2.0, 2.0]), cap_color(0.5, [0.0, 1.0]));
    }
}
