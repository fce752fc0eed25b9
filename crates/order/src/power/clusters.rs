//! Cospherical clusters: tets that share one circumsphere exactly (the 5 or 6 tets of a
//! lattice cube), found once in [`PowerSort::new`] and ordered *directly* per view.
//!
//! All tets of a cluster have the same exact power key for every eye, so no key can order them:
//! sorted one by one they tie, the tie-break breaks their faces' constraints, and the repair
//! re-orders them interval by interval — on a lattice that is every cube, and the intervals merge
//! into most of the mesh. Instead the sort takes one item per cluster (its first member's key
//! and bound, which hold for every member: the exact keys are equal), and each cluster is then
//! expanded in place into a topological order of its own face constraints, decided by the exact
//! side test (Kahn's algorithm, member order as priority). A cluster is a subcomplex of a
//! regular (SoS-Delaunay) triangulation, so its constraints are acyclic; on other meshes a
//! cycle is reported.
//!
//! Why the result is still exact: faces inside a cluster hold by construction (the cluster is
//! contiguous and in its own topological order, and the repair's Kahn respects them too); faces
//! between clusters compare two *different* spheres, exactly as between single tets before, so
//! the check and repair of the module docs apply unchanged to them.
//!
//! Clusters are found by a union–find over the faces whose far vertex lies exactly on the tet's
//! circumsphere (`insphere` = `On`, the same exact call that certifies the face). Meshes without
//! such faces (points in general position) keep the per-tet path with no extra cost.

use tetcloud_geom::{DVec3, Orientation, TetMesh};

use super::PowerSort;
use crate::{Cycle, OrderError, View};

/// The clusters of a mesh, over slots (see [`PowerSort`]).
#[derive(Clone, Debug)]
pub(crate) struct Clusters {
    /// Member slots, cluster by cluster, in slot order; a cluster's first member is its
    /// representative.
    pub(crate) members: Vec<u32>,
    /// `members[start[c]..start[c + 1]]` is cluster `c`.
    pub(crate) start: Vec<u32>,
    /// The cluster of each slot.
    pub(crate) of_slot: Vec<u32>,
    /// Bit `i` of `internal[slot]`: face `i` leads to a tet of the same cluster.
    pub(crate) internal: Vec<u8>,
    /// The representative tet of each tet's cluster, by tet id.
    pub(crate) rep_of_tet: Vec<u32>,
    /// The internal faces of each cluster of at most [`SMALL`] members, cluster by cluster
    /// (`faces[face_start[c]..face_start[c + 1]]`), in the order the members and their faces
    /// come: what the per-view side tests read, in memory order (through the mesh they would
    /// load a far-away tet for every face).
    faces: Vec<ClusterFace>,
    face_start: Vec<u32>,
}

/// A face between two members of a small cluster: their local indices (the member in the
/// lower slot first) and the face's vertices as that member sees it.
#[derive(Clone, Copy, Debug)]
struct ClusterFace {
    near: u8,
    far: u8,
    vertices: [u32; 3],
}

fn find(parent: &mut [u32], mut x: u32) -> u32 {
    while parent[x as usize] != x {
        let p = parent[x as usize];
        parent[x as usize] = parent[p as usize];
        x = p;
    }
    x
}

impl Clusters {
    /// Clusters from the cospherical face masks (`cospherical[slot]` bit `i`: face `i` leads to
    /// a higher slot with the same sphere); `None` when no two tets share a sphere.
    pub(crate) fn find(
        mesh: &TetMesh,
        neighbors: &[[u32; 4]],
        cospherical: &[u8],
        order: &[u32],
    ) -> Option<Self> {
        if cospherical.iter().all(|&m| m == 0) {
            return None;
        }
        let n = neighbors.len();
        let mut parent: Vec<u32> = (0..n as u32).collect();
        for (slot, (&mask, row)) in cospherical.iter().zip(neighbors).enumerate() {
            for (i, &ns) in row.iter().enumerate() {
                if mask & (1 << i) != 0 {
                    let (a, b) = (find(&mut parent, slot as u32), find(&mut parent, ns));
                    // The lower slot becomes the root: roots are the first members.
                    if a != b {
                        parent[a.max(b) as usize] = a.min(b);
                    }
                }
            }
        }
        let mut of_slot = vec![u32::MAX; n];
        let mut sizes: Vec<u32> = Vec::new();
        for slot in 0..n {
            let root = find(&mut parent, slot as u32) as usize;
            if of_slot[root] == u32::MAX {
                of_slot[root] = sizes.len() as u32;
                sizes.push(0);
            }
            of_slot[slot] = of_slot[root];
            sizes[of_slot[slot] as usize] += 1;
        }
        let mut start = Vec::with_capacity(sizes.len() + 1);
        let mut acc = 0u32;
        for &s in &sizes {
            start.push(acc);
            acc += s;
        }
        start.push(acc);
        let mut fill = start.clone();
        let mut members = vec![0u32; n];
        for (slot, &c) in of_slot.iter().enumerate() {
            let c = c as usize;
            members[fill[c] as usize] = slot as u32;
            fill[c] += 1;
        }
        let internal: Vec<u8> = neighbors
            .iter()
            .enumerate()
            .map(|(slot, row)| {
                let mut m = 0u8;
                for (i, &ns) in row.iter().enumerate() {
                    if (ns as usize) < n && of_slot[ns as usize] == of_slot[slot] {
                        m |= 1 << i;
                    }
                }
                m
            })
            .collect();
        let mut rep_of_tet = vec![0u32; n];
        for slot in 0..n {
            let rep = members[start[of_slot[slot] as usize] as usize];
            rep_of_tet[order[slot] as usize] = order[rep as usize];
        }
        let (mut faces, mut face_start) = (Vec::new(), Vec::with_capacity(sizes.len() + 1));
        for c in 0..sizes.len() {
            face_start.push(faces.len() as u32);
            let own = &members[start[c] as usize..start[c + 1] as usize];
            if own.len() > SMALL {
                continue;
            }
            for (k, &slot) in own.iter().enumerate() {
                let mask = internal[slot as usize];
                for (i, &ns) in neighbors[slot as usize].iter().enumerate() {
                    if mask & (1 << i) == 0 || ns < slot {
                        continue;
                    }
                    let Some(kn) = own.iter().position(|&s| s == ns) else {
                        continue;
                    };
                    faces.push(ClusterFace {
                        near: k as u8,
                        far: kn as u8,
                        vertices: mesh.face_vertices(order[slot as usize] as usize, i),
                    });
                }
            }
        }
        face_start.push(faces.len() as u32);
        Some(Self {
            members,
            start,
            of_slot,
            internal,
            rep_of_tet,
            faces,
            face_start,
        })
    }

    /// Number of clusters.
    pub(crate) fn len(&self) -> usize {
        self.start.len() - 1
    }

    /// The member slots of cluster `c`.
    pub(crate) fn members(&self, c: usize) -> &[u32] {
        &self.members[self.start[c] as usize..self.start[c + 1] as usize]
    }
}

/// Clusters up to this size (a lattice cube has 5 or 6 tets) are ordered on the stack.
const SMALL: usize = 8;

impl PowerSort<'_> {
    /// [`PowerSort::order_cluster`] for cluster `c` of at most [`SMALL`] members: its faces'
    /// side tests from the cluster's own list, successor bit sets and in-degrees on the stack,
    /// the lowest ready member first.
    fn order_small_cluster(
        &self,
        clusters: &Clusters,
        c: usize,
        view: &View,
        out: &mut [u32],
    ) -> Result<usize, OrderError> {
        let members = clusters.members(c);
        let m = members.len();
        let mut successors = [0u8; SMALL];
        let mut indegree = [0u8; SMALL];
        let faces =
            &clusters.faces[clusters.face_start[c] as usize..clusters.face_start[c + 1] as usize];
        let p = &self.mesh.points;
        for face in faces {
            let [a, b, cc] = face.vertices;
            let (from, to) = match view.side_of(p[a as usize], p[b as usize], p[cc as usize]) {
                Orientation::Negative => (face.near, face.far),
                Orientation::Positive => (face.far, face.near),
                Orientation::Zero => continue,
            };
            successors[usize::from(from)] |= 1 << to;
            indegree[usize::from(to)] += 1;
        }
        let tested = faces.len();
        let mut done = 0u8;
        for slot_out in out.iter_mut().take(m) {
            let Some(k) = (0..m).find(|&k| done & (1 << k) == 0 && indegree[k] == 0) else {
                let left: Vec<u32> = (0..m)
                    .filter(|&k| done & (1 << k) == 0)
                    .map(|k| self.order[members[k] as usize])
                    .collect();
                let count = left.len();
                return Err(OrderError::Cycle(Cycle::new(
                    left,
                    |t| {
                        self.mesh
                            .tet_points(t as usize)
                            .iter()
                            .copied()
                            .sum::<DVec3>()
                            * 0.25
                    },
                    count,
                )));
            };
            done |= 1 << k;
            *slot_out = self.order[members[k] as usize];
            for (to, d) in indegree.iter_mut().enumerate().take(m) {
                if successors[k] & (1 << to) != 0 {
                    *d -= 1;
                }
            }
        }
        Ok(tested)
    }

    /// Writes the tets of cluster `c` into `out` in a topological order of the exact face
    /// constraints among them for `view` (member order as priority); returns the number of
    /// faces it tested exactly.
    pub(super) fn order_cluster(
        &self,
        clusters: &Clusters,
        c: usize,
        view: &View,
        out: &mut [u32],
    ) -> Result<usize, OrderError> {
        let members = clusters.members(c);
        if let [only] = members {
            out[0] = self.order[*only as usize];
            return Ok(0);
        }
        if members.len() <= SMALL {
            return self.order_small_cluster(clusters, c, view, out);
        }
        let mut tested = 0;
        let m = members.len();
        let local = |slot: u32| members.binary_search(&slot).ok();
        // successors as (from, to) pairs in local ids; indegrees.
        let mut edges: Vec<(u16, u16)> = Vec::with_capacity(2 * m);
        let mut indegree = vec![0u32; m];
        let mut wide_edges: Vec<(u32, u32)> = Vec::new();
        let mesh = self.mesh;
        for (k, &slot) in members.iter().enumerate() {
            let mask = clusters.internal[slot as usize];
            for i in 0..4 {
                let ns = self.neighbors[slot as usize][i];
                if mask & (1 << i) == 0 || ns < slot {
                    continue;
                }
                let Some(kn) = local(ns) else { continue };
                tested += 1;
                let t = self.order[slot as usize] as usize;
                let [a, b, cc] = mesh.face_vertices(t, i);
                let p = &mesh.points;
                let (from, to) = match view.side_of(p[a as usize], p[b as usize], p[cc as usize]) {
                    Orientation::Negative => (k, kn),
                    Orientation::Positive => (kn, k),
                    Orientation::Zero => continue,
                };
                indegree[to] += 1;
                if m <= usize::from(u16::MAX) {
                    edges.push((from as u16, to as u16));
                } else {
                    wide_edges.push((from as u32, to as u32));
                }
            }
        }
        let mut succ: Vec<(u32, u32)> = edges
            .iter()
            .map(|&(a, b)| (u32::from(a), u32::from(b)))
            .chain(wide_edges)
            .collect();
        succ.sort_unstable();
        let mut heap: std::collections::BinaryHeap<std::cmp::Reverse<u32>> = (0..m as u32)
            .filter(|&k| indegree[k as usize] == 0)
            .map(std::cmp::Reverse)
            .collect();
        let mut written = 0;
        while let Some(std::cmp::Reverse(k)) = heap.pop() {
            out[written] = self.order[members[k as usize] as usize];
            written += 1;
            let from = succ.partition_point(|e| e.0 < k);
            for &(_, to) in succ[from..].iter().take_while(|e| e.0 == k) {
                indegree[to as usize] -= 1;
                if indegree[to as usize] == 0 {
                    heap.push(std::cmp::Reverse(to));
                }
            }
        }
        if written < m {
            let left: Vec<u32> = (0..m)
                .filter(|&k| indegree[k] > 0)
                .map(|k| self.order[members[k] as usize])
                .collect();
            let count = left.len();
            return Err(OrderError::Cycle(Cycle::new(
                left,
                |t| mesh.tet_points(t as usize).iter().copied().sum::<DVec3>() * 0.25,
                count,
            )));
        }
        Ok(tested)
    }
}
