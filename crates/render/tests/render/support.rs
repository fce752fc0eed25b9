//! Test support: mesh builders, an exact topological visibility order, an independent
//! brute-force ray marcher and the DESIGN.md camera written out again (no renderer code).

use std::collections::HashMap;

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use tetcloud_geom::{
    mesh::FACE_VERTICES, orient3d, simplex::barycentric, DVec3, Orientation, TetMesh, NO_NEIGHBOR,
};
use tetcloud_render::TransferFunction;

/// Kuhn (Freudenthal) triangulation of an `n³` grid of cubes spanning `[lo, hi]³`: six
/// tetrahedra per cube around its main diagonal, conforming across cubes. `jitter` moves
/// interior vertices by up to that fraction of a cube (seeded).
pub fn kuhn_mesh(n: usize, lo: f64, hi: f64, jitter: f64, seed: u64) -> TetMesh {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let m = n + 1;
    let h = (hi - lo) / n as f64;
    let id = |i: usize, j: usize, k: usize| (i * m * m + j * m + k) as u32;
    let mut points = Vec::new();
    for i in 0..m {
        for j in 0..m {
            for k in 0..m {
                points.push(DVec3::new(
                    lo + h * i as f64,
                    lo + h * j as f64,
                    lo + h * k as f64,
                ));
            }
        }
    }
    let perms = [
        [0, 1, 2],
        [0, 2, 1],
        [1, 0, 2],
        [1, 2, 0],
        [2, 0, 1],
        [2, 1, 0],
    ];
    let mut tets = Vec::new();
    for i in 0..n {
        for j in 0..n {
            for k in 0..n {
                for p in perms {
                    let mut c = [i, j, k];
                    let mut t = [id(c[0], c[1], c[2]); 4];
                    for (s, &axis) in p.iter().enumerate() {
                        c[axis] += 1;
                        t[s + 1] = id(c[0], c[1], c[2]);
                    }
                    tets.push(t);
                }
            }
        }
    }
    let mut mesh = orient_and_link(points, tets);
    if jitter > 0.0 {
        for (v, p) in mesh.points.iter_mut().enumerate() {
            let (i, j, k) = (v / (m * m), (v / m) % m, v % m);
            if [i, j, k].iter().all(|&x| x > 0 && x < n) {
                *p += DVec3::new(
                    rng.gen_range(-1.0..1.0),
                    rng.gen_range(-1.0..1.0),
                    rng.gen_range(-1.0..1.0),
                ) * (jitter * h);
            }
        }
        for t in 0..mesh.tets.len() {
            assert!(mesh.tet_volume(t) > 0.0, "jitter flipped tet {t}");
        }
    }
    mesh
}

/// Makes every tet positive and fills the neighbour table.
pub fn orient_and_link(points: Vec<DVec3>, mut tets: Vec<[u32; 4]>) -> TetMesh {
    for t in &mut tets {
        let p = t.map(|v| points[v as usize]);
        if orient3d(p[0], p[1], p[2], p[3]) == Orientation::Negative {
            t.swap(2, 3);
        }
        let p = t.map(|v| points[v as usize]);
        assert!(tetcloud_geom::simplex::signed_volume(p) > 0.0, "flat tet");
    }
    let mut faces: HashMap<[u32; 3], (usize, usize)> = HashMap::new();
    let mut neighbors = vec![[NO_NEIGHBOR; 4]; tets.len()];
    for (ti, t) in tets.iter().enumerate() {
        for f in 0..4 {
            let mut key = FACE_VERTICES[f].map(|s| t[s]);
            key.sort_unstable();
            if let Some((o, of)) = faces.remove(&key) {
                neighbors[ti][f] = o as u32;
                neighbors[o][of] = ti as u32;
            } else {
                faces.insert(key, (ti, f));
            }
        }
    }
    TetMesh {
        points,
        tets,
        neighbors,
    }
}

/// How the visibility order is taken.
#[derive(Clone, Copy, Debug)]
pub enum Viewpoint {
    Eye(DVec3),
    Direction(DVec3),
}

/// Front-to-back order by Kahn's topological sort: across each interior face, the tet on the
/// viewer's side (exact `orient3d`; for a direction, the sign of `d·n`) comes first.
pub fn tet_order(mesh: &TetMesh, vp: Viewpoint) -> Vec<u32> {
    let n = mesh.tets.len();
    let mut indeg = vec![0usize; n];
    let mut out: Vec<Vec<u32>> = vec![Vec::new(); n];
    for a in 0..n {
        for f in 0..4 {
            let b = mesh.neighbors[a][f];
            if b == NO_NEIGHBOR || (b as usize) < a {
                continue;
            }
            let [p, q, r] = mesh.face_vertices(a, f).map(|v| mesh.points[v as usize]);
            // Outward face (p, q, r) of a: points on a's side are Negative for orient3d.
            let side = match vp {
                Viewpoint::Eye(e) => match orient3d(p, q, r, e) {
                    Orientation::Negative => -1,
                    Orientation::Positive => 1,
                    Orientation::Zero => 0,
                },
                Viewpoint::Direction(d) => {
                    // The ray travels from a into b iff d·n_out(a) > 0: a is in front.
                    let s = (q - p).cross(r - p).dot(d);
                    if s > 0.0 {
                        -1
                    } else if s < 0.0 {
                        1
                    } else {
                        0
                    }
                }
            };
            let (first, second) = match side {
                -1 => (a, b as usize),
                1 => (b as usize, a),
                _ => continue,
            };
            out[first].push(second as u32);
            indeg[second] += 1;
        }
    }
    kahn(indeg, &out)
}

/// Front-to-back order of a box lattice with `cells` boxes per axis on coordinates `xs`...
pub fn box_order(
    dims: [usize; 3],
    coords: [&[f64]; 3],
    vp: Viewpoint,
    cell_index: impl Fn(usize, usize, usize) -> usize,
) -> Vec<u32> {
    let nc = [dims[0] - 1, dims[1] - 1, dims[2] - 1];
    let n = nc[0] * nc[1] * nc[2];
    let mut indeg = vec![0usize; n];
    let mut out: Vec<Vec<u32>> = vec![Vec::new(); n];
    for i in 0..nc[0] {
        for j in 0..nc[1] {
            for k in 0..nc[2] {
                let c = [i, j, k];
                for axis in 0..3 {
                    if c[axis] + 1 >= nc[axis] {
                        continue;
                    }
                    let mut d = c;
                    d[axis] += 1;
                    let plane = coords[axis][c[axis] + 1];
                    // Lower cell in front iff the viewer is below the plane.
                    let s = match vp {
                        Viewpoint::Eye(e) => e[axis] - plane,
                        Viewpoint::Direction(dir) => -dir[axis],
                    };
                    let (a, b) = (cell_index(c[0], c[1], c[2]), cell_index(d[0], d[1], d[2]));
                    let (first, second) = if s < 0.0 {
                        (a, b)
                    } else if s > 0.0 {
                        (b, a)
                    } else {
                        continue;
                    };
                    out[first].push(second as u32);
                    indeg[second] += 1;
                }
            }
        }
    }
    kahn(indeg, &out)
}

fn kahn(mut indeg: Vec<usize>, out: &[Vec<u32>]) -> Vec<u32> {
    let mut queue: std::collections::VecDeque<u32> = (0..indeg.len() as u32)
        .filter(|&c| indeg[c as usize] == 0)
        .collect();
    let mut order = Vec::with_capacity(indeg.len());
    while let Some(c) = queue.pop_front() {
        order.push(c);
        for &d in &out[c as usize] {
            indeg[d as usize] -= 1;
            if indeg[d as usize] == 0 {
                queue.push_back(d);
            }
        }
    }
    assert_eq!(order.len(), indeg.len(), "visibility cycle in test mesh");
    order
}

/// The DESIGN.md camera, written out independently of the renderer.
#[derive(Clone, Copy, Debug)]
pub struct RefCamera {
    pub eye: DVec3,
    pub target: DVec3,
    pub up: DVec3,
    /// `Some(fov_y)` for perspective, else orthographic with `ortho_height`.
    pub fov_y: Option<f64>,
    pub ortho_height: f64,
    pub width: u32,
    pub height: u32,
}

impl RefCamera {
    pub fn ray(&self, i: u32, j: u32) -> (DVec3, DVec3) {
        let forward = (self.target - self.eye).normalize();
        let right = forward.cross(self.up).normalize();
        let true_up = right.cross(forward);
        let a = f64::from(self.width) / f64::from(self.height);
        let s = match self.fov_y {
            Some(f) => (f.to_radians() / 2.0).tan(),
            None => self.ortho_height / 2.0,
        };
        let u = (2.0 * (f64::from(i) + 0.5) / f64::from(self.width) - 1.0) * a * s;
        let v = (1.0 - 2.0 * (f64::from(j) + 0.5) / f64::from(self.height)) * s;
        match self.fov_y {
            Some(_) => (self.eye, (forward + u * right + v * true_up).normalize()),
            None => (self.eye + u * right + v * true_up, forward),
        }
    }

    pub fn camera(&self) -> tetcloud_render::Camera {
        let p = match self.fov_y {
            Some(f) => tetcloud_render::Projection::Perspective { fov_y_degrees: f },
            None => tetcloud_render::Projection::Orthographic {
                height: self.ortho_height,
            },
        };
        tetcloud_render::Camera::new(self.eye, self.target, self.up, p, self.width, self.height)
            .unwrap()
    }
}

/// Ray / axis-aligned box intersection `[t0, t1]` with `t ≥ 0`.
pub fn ray_box(o: DVec3, d: DVec3, lo: DVec3, hi: DVec3) -> Option<(f64, f64)> {
    let (mut t0, mut t1) = (0.0f64, f64::INFINITY);
    for a in 0..3 {
        if d[a] == 0.0 {
            if o[a] < lo[a] || o[a] > hi[a] {
                return None;
            }
            continue;
        }
        let (x, y) = ((lo[a] - o[a]) / d[a], (hi[a] - o[a]) / d[a]);
        t0 = t0.max(x.min(y));
        t1 = t1.min(x.max(y));
    }
    (t0 < t1).then_some((t0, t1))
}

/// Something the marcher can sample: `f` at a point, or `None` outside the mesh.
pub trait Field {
    fn sample(&mut self, x: DVec3) -> Option<f64>;
    fn bounds(&self) -> (DVec3, DVec3);
}

/// Point location in a tet mesh by barycentric coordinates, with a uniform grid of candidate
/// lists and a last-hit cache.
pub struct TetLocator<'a> {
    mesh: &'a TetMesh,
    values: &'a [f64],
    lo: DVec3,
    hi: DVec3,
    n: usize,
    grid: Vec<Vec<u32>>,
    last: usize,
}

impl<'a> TetLocator<'a> {
    pub fn new(mesh: &'a TetMesh, values: &'a [f64]) -> Self {
        let (mut lo, mut hi) = (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY));
        for &p in &mesh.points {
            lo = lo.min(p);
            hi = hi.max(p);
        }
        let n = 12;
        let mut grid = vec![Vec::new(); n * n * n];
        let cell = |p: DVec3| {
            let c = (p - lo) / (hi - lo) * n as f64;
            [c.x, c.y, c.z].map(|v| (v.max(0.0) as usize).min(n - 1))
        };
        for (t, tet) in mesh.tets.iter().enumerate() {
            let (mut a, mut b) = (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY));
            for &v in tet {
                a = a.min(mesh.points[v as usize]);
                b = b.max(mesh.points[v as usize]);
            }
            let (ca, cb) = (cell(a), cell(b));
            for x in ca[0]..=cb[0] {
                for y in ca[1]..=cb[1] {
                    for z in ca[2]..=cb[2] {
                        grid[(x * n + y) * n + z].push(t as u32);
                    }
                }
            }
        }
        Self {
            mesh,
            values,
            lo,
            hi,
            n,
            grid,
            last: 0,
        }
    }

    fn try_tet(&self, t: usize, x: DVec3) -> Option<f64> {
        let l = barycentric(self.mesh.tet_points(t), x)?;
        if l.iter().all(|&c| c >= -1e-12) {
            let ids = self.mesh.tets[t];
            Some((0..4).map(|k| l[k] * self.values[ids[k] as usize]).sum())
        } else {
            None
        }
    }
}

impl Field for TetLocator<'_> {
    fn sample(&mut self, x: DVec3) -> Option<f64> {
        if let Some(f) = self.try_tet(self.last, x) {
            return Some(f);
        }
        if !(x.cmpge(self.lo).all() && x.cmple(self.hi).all()) {
            return None;
        }
        let c = ((x - self.lo) / (self.hi - self.lo) * self.n as f64).floor();
        let idx = |v: f64| (v.max(0.0) as usize).min(self.n - 1);
        let g = (idx(c.x) * self.n + idx(c.y)) * self.n + idx(c.z);
        for k in 0..self.grid[g].len() {
            let t = self.grid[g][k] as usize;
            if let Some(f) = self.try_tet(t, x) {
                self.last = t;
                return Some(f);
            }
        }
        None
    }
    fn bounds(&self) -> (DVec3, DVec3) {
        (self.lo, self.hi)
    }
}

/// Brute-force emission–absorption along one ray: midpoint steps of at most `h`, each with
/// the exact exponential for its constant density. Returns (premultiplied colour, T).
pub fn march(
    field: &mut dyn Field,
    tf: &TransferFunction,
    o: DVec3,
    d: DVec3,
    h: f64,
) -> ([f64; 3], [f64; 3]) {
    let (lo, hi) = field.bounds();
    let Some((t0, t1)) = ray_box(o, d, lo - 1e-9, hi + 1e-9) else {
        return ([0.0; 3], [1.0; 3]);
    };
    let steps = ((t1 - t0) / h).ceil().max(1.0) as usize;
    let dt = (t1 - t0) / steps as f64;
    let (mut color, mut trans) = ([0.0f64; 3], [1.0f64; 3]);
    for s in 0..steps {
        let t = t0 + (s as f64 + 0.5) * dt;
        let Some(f) = field.sample(o + t * d) else {
            continue;
        };
        let Some(b) = tf.band_index(f) else { continue };
        let band = &tf.bands()[b];
        let rho = band.density_at(f) * tf.density_scale();
        let c = match tf.mode() {
            tetcloud_render::ColorMode::Constant => band.color,
            tetcloud_render::ColorMode::Mixture => band.color_at(f),
        };
        for k in 0..3 {
            let sg = band.sigma.map_or(1.0, |x| x[k]);
            let tk = (-sg * rho * dt).exp();
            let ik = if sg == 0.0 {
                c[k] * rho * dt
            } else {
                c[k] / sg * (1.0 - tk)
            };
            color[k] += trans[k] * ik;
            trans[k] *= tk;
        }
    }
    (color, trans)
}

/// Seeded random values.
pub fn rng(seed: u64) -> ChaCha8Rng {
    ChaCha8Rng::seed_from_u64(seed)
}

/// What [`march_surfaces`] needs to know about the surfaces: the renderer's plain data types
/// (contours, lights, clip planes), read here by code of its own.
pub struct RefSurfaces<'a> {
    pub contours: &'a [tetcloud_render::Contour],
    pub lights: &'a [tetcloud_render::Light],
    pub clips: &'a [tetcloud_render::ClipPlane],
    /// The field's gradient at a point (the test's analytic one).
    pub gradient: &'a dyn Fn(DVec3) -> DVec3,
    /// The camera's forward vector (for the default head light).
    pub forward: DVec3,
}

/// The DESIGN.md surface layer at a point with gradient `g`, towards-eye unit vector `v` and
/// transmittance `t`, written out independently of the renderer.
fn ref_layer(
    s: &RefSurfaces<'_>,
    c: &tetcloud_render::Contour,
    g: DVec3,
    v: DVec3,
    t: f64,
) -> [f64; 3] {
    let mut n = g.normalize();
    if n.dot(v) < 0.0 {
        n = -n;
    }
    let lights: Vec<(DVec3, [f64; 3])> = if s.lights.is_empty() {
        vec![(-s.forward, [1.0; 3])]
    } else {
        s.lights
            .iter()
            .map(|l| (-l.direction.normalize(), l.color))
            .collect()
    };
    let mut out = [0.0; 3];
    for k in 0..3 {
        let mut diffuse = 0.0;
        let mut spec = 0.0;
        for (l, col) in &lights {
            let h = (*l + v).normalize();
            diffuse += c.kd * n.dot(*l).max(0.0) * c.color[k] * col[k];
            spec += c.ks * n.dot(h).max(0.0).powf(c.shininess) * col[k];
        }
        out[k] = (1.0 - t) * (c.ka * c.color[k] + diffuse) + spec;
    }
    out
}

/// Brute force with surfaces: the ray is sampled at steps of at most `h`; where `f` changes
/// side of a contour value between two samples (a value equal to it counting as above) the
/// crossing is located by bisection and the DESIGN.md layer composited there (glass:
/// `T = exp(−κ/|V·N|)` with this pixel's `V`); the cloud between events is integrated by the
/// midpoint rule; samples on the discarded side of a clip plane count as empty. Returns
/// (premultiplied colour, T).
pub fn march_surfaces(
    field: &mut dyn Field,
    tf: &TransferFunction,
    s: &RefSurfaces<'_>,
    o: DVec3,
    d: DVec3,
    h: f64,
) -> ([f64; 3], [f64; 3]) {
    let (lo, hi) = field.bounds();
    let Some((t0, t1)) = ray_box(o, d, lo - 1e-9, hi + 1e-9) else {
        return ([0.0; 3], [1.0; 3]);
    };
    let kept = |x: DVec3| s.clips.iter().all(|c| (x - c.point).dot(c.normal) >= 0.0);
    let steps = ((t1 - t0) / h).ceil().max(1.0) as usize;
    let dt = (t1 - t0) / steps as f64;
    let (mut color, mut trans) = ([0.0f64; 3], [1.0f64; 3]);
    let cloud =
        |field: &mut dyn Field, a: f64, b: f64, color: &mut [f64; 3], trans: &mut [f64; 3]| {
            let x = o + 0.5 * (a + b) * d;
            if !kept(x) {
                return;
            }
            let Some(f) = field.sample(x) else { return };
            let Some(bi) = tf.band_index(f) else { return };
            let band = &tf.bands()[bi];
            let rho = band.density_at(f) * tf.density_scale();
            let c = match tf.mode() {
                tetcloud_render::ColorMode::Constant => band.color,
                tetcloud_render::ColorMode::Mixture => band.color_at(f),
            };
            let len = b - a;
            for k in 0..3 {
                let sg = band.sigma.map_or(1.0, |x| x[k]);
                let tk = (-sg * rho * len).exp();
                let ik = if sg == 0.0 {
                    c[k] * rho * len
                } else {
                    c[k] / sg * (1.0 - tk)
                };
                color[k] += trans[k] * ik;
                trans[k] *= tk;
            }
        };
    let mut f_prev = field.sample(o + t0 * d);
    for k in 0..steps {
        let (a, b) = (t0 + k as f64 * dt, t0 + (k + 1) as f64 * dt);
        let f_next = field.sample(o + b * d);
        let (mut f_end, mut t_end) = (f_next, b);
        if f_next.is_none() && f_prev.is_some() {
            // Leaving the mesh inside this step: take the value just inside its boundary,
            // so that a crossing next to the hull is not lost.
            let (mut x0, mut x1) = (a, b);
            for _ in 0..60 {
                let m = 0.5 * (x0 + x1);
                if field.sample(o + m * d).is_some() {
                    x0 = m;
                } else {
                    x1 = m;
                }
            }
            (f_end, t_end) = (field.sample(o + x0 * d), x0);
        }
        // Crossings strictly between the two samples, in ray order.
        let mut events: Vec<(f64, usize)> = Vec::new();
        if let (Some(fa), Some(fb)) = (f_prev, f_end) {
            for (ci, c) in s.contours.iter().enumerate() {
                if (fa < c.value) != (fb < c.value) {
                    let (mut x0, mut x1) = (a, t_end);
                    for _ in 0..60 {
                        let m = 0.5 * (x0 + x1);
                        let fm = field.sample(o + m * d).unwrap_or(fa);
                        if (fm < c.value) == (fa < c.value) {
                            x0 = m;
                        } else {
                            x1 = m;
                        }
                    }
                    events.push((0.5 * (x0 + x1), ci));
                }
            }
        }
        events.sort_by(|x, y| x.0.total_cmp(&y.0));
        let mut start = a;
        for (tc, ci) in events {
            cloud(field, start, tc, &mut color, &mut trans);
            let x = o + tc * d;
            if kept(x) {
                let c = &s.contours[ci];
                let v = -d;
                let g = (s.gradient)(x);
                let t = match c.transparency {
                    tetcloud_render::Transparency::Opacity(al) => 1.0 - al,
                    tetcloud_render::Transparency::Glass(kappa) => {
                        let vn = v.dot(g.normalize()).abs();
                        if vn > 0.0 {
                            (-kappa / vn).exp()
                        } else {
                            0.0
                        }
                    }
                };
                let e = ref_layer(s, c, g, v, t);
                for ch in 0..3 {
                    color[ch] += trans[ch] * e[ch];
                    trans[ch] *= t;
                }
            }
            start = tc;
        }
        cloud(field, start, b, &mut color, &mut trans);
        f_prev = f_next;
    }
    (color, trans)
}
