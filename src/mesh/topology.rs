//! Topology derivation: welding, faces, feature edges chained into polylines, vertices.

use glam::{DVec3, Vec3};

use super::MeshDesc;
use crate::error::{Error, ErrorKind, Result};

/// A mesh's edge entities (polylines, in position indices) and face facts. The vertex
/// entities and the per-triangle face ids live in the trees' leaf arrays
/// (`EntityTrees::vertex_points`, `EntityTrees::face_elements`).
#[derive(Debug, Default)]
pub struct Topology {
    /// Polyline `e` is `edge_points[edge_offsets[e] .. edge_offsets[e + 1]]`.
    pub(crate) edge_offsets: Vec<u32>,
    /// Position indices along all polylines.
    pub(crate) edge_points: Vec<u32>,
    /// Entry `b`: the polyline holding point `b·2^BLOCK_SHIFT` of `edge_points` (or the last
    /// polyline, for the entry past the last block), so that [`Topology::polyline_of`]
    /// searches only the few offsets of one block (an eighth of a byte per point).
    pub(crate) polyline_blocks: Vec<u32>,
    /// Number of distinct faces.
    pub(crate) face_count: usize,
    /// Every edge shared by an even, non-zero number of triangles.
    pub(crate) auto_closed: bool,
    /// Every vertex and edge entity lies on a live (non-degenerate) triangle: the entities
    /// are derived (feature edges have a live triangle, vertices are their chain breaks) and
    /// no position is isolated. A point is then never nearer to a vertex or an edge than to
    /// the mesh's nearest face.
    pub(crate) features_on_faces: bool,
}

/// What the derivation finds that only the tree build needs: the trees' leaf arrays keep
/// what queries need of it (each live triangle's face id beside the triangle, each vertex
/// entity's position index), so the mesh does not hold these (5 bytes per triangle and 4 per
/// vertex entity).
pub(crate) struct TreeInputs {
    /// Face id of each triangle (input order).
    pub(crate) faces: Vec<u32>,
    /// Whether each triangle (input order) has zero area (never reported as a face hit, so in
    /// no tree).
    pub(crate) degenerate: Vec<bool>,
    /// Position indices of the vertex entities, sorted, no two at the same position.
    pub(crate) vertices: Vec<u32>,
}

/// `u32::MAX` marks "no neighbour" in adjacency arrays.
const NONE: u32 = u32::MAX;

impl Topology {
    /// Derives the entities from a validated description, with the per-triangle facts the
    /// tree build needs.
    pub(crate) fn derive(
        desc: &MeshDesc<'_>,
        positions: &[Vec3],
        triangles: &[[u32; 3]],
    ) -> Result<(Self, TreeInputs)> {
        let weld = weld_identical_positions(positions);
        let (degenerate, normals) = degeneracy_and_normals(positions, &weld, triangles);

        // Undirected welded edges of every triangle with three distinct welded corners, sorted
        // so that the triangles sharing an edge are adjacent in the list. A counting sort by
        // the smaller end followed by tiny per-vertex sorts is linear in practice.
        let half_edges = sorted_half_edges(triangles, &weld, positions.len())?;
        let cos_feature = desc.feature_angle_degrees.to_radians().cos();
        let scan = scan_edges(
            &half_edges,
            &degenerate,
            &normals,
            triangles.len(),
            desc.face_ids,
            desc.edges.is_none().then_some(cos_feature),
        );
        let auto_closed = scan.closed;

        let (triangle_faces, face_count) = match desc.face_ids {
            Some(ids) => {
                let mut distinct: Vec<u32> = ids.to_vec();
                distinct.sort_unstable();
                distinct.dedup();
                (ids.to_vec(), distinct.len())
            }
            None => derive_faces(
                &degenerate,
                &normals,
                &scan.neighbours,
                desc.coplanar_angle_degrees,
            ),
        };

        let (mut edge_offsets, mut edge_points, chain_breaks) = match desc.edges {
            Some(edges) => (edges.offsets.to_vec(), edges.indices.to_vec(), Vec::new()),
            None => chain_polylines(positions, &scan.feature_segments, cos_feature),
        };
        // The chains grow by pushes: up to half of their capacity would be held unused for the
        // mesh's life (100k torus: 7.7 of 78 bytes per triangle).
        edge_offsets.shrink_to_fit();
        edge_points.shrink_to_fit();

        let mut isolated = false;
        let vertices = match desc.vertices {
            Some(v) => sorted_unique(v.iter().map(|&i| weld[i as usize]), positions.len()),
            None => {
                let mut used = vec![false; positions.len()];
                for tri in triangles {
                    for &i in tri {
                        used[weld[i as usize] as usize] = true;
                    }
                }
                for &i in &edge_points {
                    used[weld[i as usize] as usize] = true;
                }
                let mut unused = weld
                    .iter()
                    .enumerate()
                    .filter(|&(i, &w)| w as usize == i && !used[i])
                    .map(|(i, _)| i as u32)
                    .peekable();
                isolated = unused.peek().is_some();
                let mut ends = Vec::new();
                if desc.edges.is_some() {
                    for e in 0..edge_offsets.len().saturating_sub(1) {
                        ends.push(weld[edge_points[edge_offsets[e] as usize] as usize]);
                        ends.push(weld[edge_points[edge_offsets[e + 1] as usize - 1] as usize]);
                    }
                }
                sorted_unique(
                    chain_breaks.into_iter().chain(ends).chain(unused),
                    positions.len(),
                )
            }
        };

        let topology = Topology {
            polyline_blocks: polyline_blocks(&edge_offsets),
            edge_offsets,
            edge_points,
            face_count,
            auto_closed,
            features_on_faces: desc.edges.is_none() && desc.vertices.is_none() && !isolated,
        };
        let inputs = TreeInputs {
            faces: triangle_faces,
            degenerate,
            vertices,
        };
        Ok((topology, inputs))
    }

    /// Bytes held.
    pub(crate) fn memory_bytes(&self) -> usize {
        (self.edge_offsets.capacity()
            + self.edge_points.capacity()
            + self.polyline_blocks.capacity())
            * 4
    }

    /// Number of polylines.
    pub(crate) fn edge_count(&self) -> usize {
        self.edge_offsets.len().saturating_sub(1)
    }

    /// Points of polyline `e`.
    pub(crate) fn edge(&self, e: usize) -> &[u32] {
        &self.edge_points[self.edge_offsets[e] as usize..self.edge_offsets[e + 1] as usize]
    }

    /// Every segment of every polyline, as the index of its first end in `edge_points` (the
    /// form the edge tree stores), polyline by polyline.
    pub(crate) fn segments(&self) -> impl Iterator<Item = u32> + '_ {
        self.edge_offsets.windows(2).flat_map(|w| w[0]..w[1] - 1)
    }

    /// Position indices of the ends of the segment whose first end is `edge_points[k]`.
    #[inline(always)]
    pub(crate) fn segment_ends(&self, k: u32) -> (u32, u32) {
        let k = k as usize;
        (self.edge_points[k], self.edge_points[k + 1])
    }

    /// The polyline (edge id) of the segment whose first end is `edge_points[k]` (`k` not
    /// the last point of its polyline), and the segment's index in that polyline: a binary
    /// search over the offsets of the polylines from the one holding the first point of `k`'s
    /// block to the one holding the first point of the next.
    #[inline]
    pub(crate) fn polyline_of(&self, k: u32) -> (u32, u32) {
        let block = (k >> BLOCK_SHIFT) as usize;
        // The polylines of the block's first point and of the next block's: `k`'s lies
        // between them, the last of them whose first point is at most `k`.
        let (first, last) = (
            self.polyline_blocks[block] as usize,
            self.polyline_blocks[block + 1] as usize,
        );
        let edge = first + self.edge_offsets[first + 1..=last].partition_point(|&o| o <= k);
        (edge as u32, k - self.edge_offsets[edge])
    }
}

/// Points of `edge_points` per block of [`Topology::polyline_blocks`], as a power of two.
const BLOCK_SHIFT: u32 = 5;

/// [`Topology::polyline_blocks`] of the polylines with these offsets: per block of points, the
/// polyline holding its first point, and past the last block the last polyline (empty without
/// polylines).
fn polyline_blocks(edge_offsets: &[u32]) -> Vec<u32> {
    let points = edge_offsets.last().copied().unwrap_or(0);
    if points == 0 {
        return Vec::new();
    }
    let last = (edge_offsets.len() - 2) as u32;
    let blocks = points.div_ceil(1 << BLOCK_SHIFT);
    let mut out = Vec::with_capacity(blocks as usize + 1);
    let mut edge = 0usize;
    for b in 0..blocks {
        let point = b << BLOCK_SHIFT;
        while edge_offsets[edge + 1] <= point {
            edge += 1;
        }
        out.push(edge as u32);
    }
    out.push(last);
    out
}

/// The undirected welded edges of a mesh with the triangles on each, grouped by their smaller
/// end: edge `(lo, hi)` of triangle `t` is stored as `[hi, t]` among the entries of `lo`, so an
/// entry takes 8 bytes instead of 16 with the whole key (a million triangles have three
/// million entries).
struct HalfEdges {
    /// The entries of vertex `lo` are `entries[start[lo] .. start[lo + 1]]`, sorted.
    start: Vec<u32>,
    entries: Vec<[u32; 2]>,
}

impl HalfEdges {
    fn is_empty(&self) -> bool {
        self.entries.is_empty()
    }

    /// Calls `f(lo, hi, sharing)` for each edge once, ordered by its ends, with the entries
    /// `[hi, triangle]` of the triangles that have it (in triangle order). A plain loop: the
    /// same walk as a chain of iterator adapters took three times the instructions.
    fn for_each_edge(&self, mut f: impl FnMut(u32, u32, &[[u32; 2]])) {
        for (lo, range) in self.start.windows(2).enumerate() {
            let entries = &self.entries[range[0] as usize..range[1] as usize];
            let mut k = 0;
            while k < entries.len() {
                let hi = entries[k][0];
                let mut end = k + 1;
                while end < entries.len() && entries[end][0] == hi {
                    end += 1;
                }
                f(lo as u32, hi, &entries[k..end]);
                k = end;
            }
        }
    }
}

fn sorted_half_edges(
    triangles: &[[u32; 3]],
    weld: &[u32],
    vertex_count: usize,
) -> Result<HalfEdges> {
    let distinct = |w: &[u32; 3]| w[0] != w[1] && w[1] != w[2] && w[2] != w[0];
    let welded = |t: &[u32; 3]| {
        [
            weld[t[0] as usize],
            weld[t[1] as usize],
            weld[t[2] as usize],
        ]
    };
    let mut start = vec![0u32; vertex_count + 1];
    for t in triangles {
        let w = welded(t);
        if distinct(&w) {
            for k in 0..3 {
                start[w[k].min(w[(k + 1) % 3]) as usize + 1] += 1;
            }
        }
    }
    for v in 0..vertex_count {
        start[v + 1] += start[v];
    }
    let total = start[vertex_count] as usize;
    let mut entries: Vec<[u32; 2]> = Vec::new();
    entries
        .try_reserve_exact(total)
        .map_err(|_| Error::new(ErrorKind::OutOfMemory, "add_mesh: edge table"))?;
    entries.resize(total, [0, 0]);
    let mut cursor = start.clone();
    for (t, tri) in triangles.iter().enumerate() {
        let w = welded(tri);
        if !distinct(&w) {
            continue;
        }
        for k in 0..3 {
            let (a, b) = (w[k], w[(k + 1) % 3]);
            let lo = a.min(b);
            entries[cursor[lo as usize] as usize] = [a.max(b), t as u32];
            cursor[lo as usize] += 1;
        }
    }
    for v in 0..vertex_count {
        sort_by_far_end(&mut entries[start[v] as usize..start[v + 1] as usize]);
    }
    Ok(HalfEdges { start, entries })
}

/// Sorts one vertex's entries `[hi, triangle]`, which were filled in triangle order, by `hi`:
/// a stable insertion sort, so entries with the same `hi` stay in triangle order and the
/// result is the one of a full sort. A vertex has about six entries; the library sort's call
/// and dispatch cost several times the sorting at that size.
fn sort_by_far_end(entries: &mut [[u32; 2]]) {
    if entries.len() > 32 {
        entries.sort_unstable();
        return;
    }
    for i in 1..entries.len() {
        let entry = entries[i];
        let mut j = i;
        while j > 0 && entries[j - 1][0] > entry[0] {
            entries[j] = entries[j - 1];
            j -= 1;
        }
        entries[j] = entry;
    }
}

/// Maps every position index to the smallest index with bit-identical coordinates, so that
/// meshes with split vertices (STL, per-face normals) still have connected topology.
///
/// An open-addressing table of first occurrences, filled in index order: a position's
/// canonical index is the one already in the table with the same coordinates, if any. One
/// probe sequence per position instead of a sort of all of them. The table's hash is drawn at
/// random for each mesh (multiply-add-shift over the three coordinate words), so no file can
/// be made to collide on purpose; the result does not depend on it.
fn weld_identical_positions(positions: &[Vec3]) -> Vec<u32> {
    // +0.0 and -0.0 weld together.
    let canon = |x: f32| if x == 0.0 { 0u32 } else { x.to_bits() };
    let key = |p: &Vec3| [canon(p.x), canon(p.y), canon(p.z)];
    const EMPTY: u32 = u32::MAX;
    // At most half full, so probe sequences stay short.
    let capacity = (positions.len() * 2).next_power_of_two().max(16);
    let mask = capacity - 1;
    let shift = 64 - capacity.trailing_zeros();
    let mut table = vec![EMPTY; capacity];
    let mut weld = Vec::with_capacity(positions.len());
    let random = std::collections::hash_map::RandomState::new();
    let draw = |n: u64| std::hash::BuildHasher::hash_one(&random, n);
    let (a0, a1, a2, b) = (draw(0), draw(1), draw(2), draw(3));
    for (i, p) in positions.iter().enumerate() {
        let k = key(p);
        // The high bits of a random affine combination of the words index the table.
        let mixed = a0
            .wrapping_mul(u64::from(k[0]))
            .wrapping_add(a1.wrapping_mul(u64::from(k[1])))
            .wrapping_add(a2.wrapping_mul(u64::from(k[2])))
            .wrapping_add(b);
        let mut slot = (mixed >> shift) as usize;
        loop {
            let held = table[slot];
            if held == EMPTY {
                table[slot] = i as u32;
                weld.push(i as u32);
                break;
            }
            if key(&positions[held as usize]) == k {
                weld.push(held);
                break;
            }
            slot = (slot + 1) & mask;
        }
    }
    weld
}

/// Per triangle: whether it has zero area (two corners welded together, or a cross product of
/// its edges at most 1e-10 of its longest edge squared), and its unit normal (zero when it has
/// none), from one cross product.
fn degeneracy_and_normals(
    positions: &[Vec3],
    weld: &[u32],
    triangles: &[[u32; 3]],
) -> (Vec<bool>, Vec<DVec3>) {
    let mut degenerate = Vec::with_capacity(triangles.len());
    let mut normals = Vec::with_capacity(triangles.len());
    for t in triangles {
        let a = positions[t[0] as usize].as_dvec3();
        let b = positions[t[1] as usize].as_dvec3();
        let c = positions[t[2] as usize].as_dvec3();
        let cross = (b - a).cross(c - a);
        let length = cross.length();
        let w = [
            weld[t[0] as usize],
            weld[t[1] as usize],
            weld[t[2] as usize],
        ];
        let welded_corners = w[0] == w[1] || w[1] == w[2] || w[2] == w[0];
        let longest = (b - a)
            .length_squared()
            .max((c - b).length_squared())
            .max((a - c).length_squared());
        degenerate.push(welded_corners || !(length > longest * 1e-10));
        // What `normalize_or_zero` computes, with the length already at hand.
        let recip = 1.0 / length;
        normals.push(if recip.is_finite() && recip > 0.0 {
            cross * recip
        } else {
            DVec3::ZERO
        });
    }
    (degenerate, normals)
}

/// What one pass over the welded edges finds.
struct EdgeScan {
    /// Every edge shared by an even, non-zero number of triangles (and there is an edge).
    closed: bool,
    /// Per triangle, up to three non-degenerate triangles sharing a two-triangle edge with it
    /// ([`NONE`] where there are fewer); empty when faces are given.
    neighbours: Vec<[u32; 3]>,
    /// Welded segments that are feature edges; empty when edges are given.
    feature_segments: Vec<(u32, u32)>,
}

/// One pass over the welded edges for everything derived from them: whether the mesh is
/// closed, the triangle adjacency that face derivation grows regions over (unless `face_ids`
/// are given) and the feature segments (when `cos_feature` is given): a million and a half
/// edges at a million triangles, walked once instead of once per purpose.
///
/// Feature edges are boundaries, non-manifold edges, edges between different explicit faces,
/// and edges with a dihedral angle above the feature angle.
fn scan_edges(
    half_edges: &HalfEdges,
    degenerate: &[bool],
    normals: &[DVec3],
    triangle_count: usize,
    face_ids: Option<&[u32]>,
    cos_feature: Option<f64>,
) -> EdgeScan {
    let want_neighbours = face_ids.is_none();
    let mut neighbours = if want_neighbours {
        vec![[NONE; 3]; triangle_count]
    } else {
        Vec::new()
    };
    let mut fill = if want_neighbours {
        vec![0u8; triangle_count]
    } else {
        Vec::new()
    };
    let mut closed = !half_edges.is_empty();
    let mut feature_segments = Vec::new();
    let live = |t: u32| !degenerate[t as usize];
    half_edges.for_each_edge(|lo, hi, sharing| {
        closed &= sharing.len() % 2 == 0;
        // The two live triangles of a manifold edge, if that is what it has.
        let pair = match *sharing {
            [[_, t0], [_, t1]] if live(t0) && live(t1) => Some((t0, t1)),
            _ => None,
        };
        if want_neighbours {
            if let Some((t0, t1)) = pair {
                for (a, b) in [(t0, t1), (t1, t0)] {
                    let slot = &mut fill[a as usize];
                    if *slot < 3 {
                        neighbours[a as usize][*slot as usize] = b;
                        *slot += 1;
                    }
                }
            }
        }
        let Some(cos_feature) = cos_feature else {
            return;
        };
        let dihedral_feature = |t0: u32, t1: u32| {
            let (t0, t1) = (t0 as usize, t1 as usize);
            face_ids.is_some_and(|f| f[t0] != f[t1]) || normals[t0].dot(normals[t1]) < cos_feature
        };
        let feature = match pair {
            Some((t0, t1)) => dihedral_feature(t0, t1),
            None => {
                let mut alive = sharing.iter().map(|e| e[1]).filter(|&t| live(t));
                match (alive.next(), alive.next(), alive.next().is_some()) {
                    (None, _, _) => false,
                    (Some(t0), Some(t1), false) => dihedral_feature(t0, t1),
                    _ => true,
                }
            }
        };
        if feature {
            feature_segments.push((lo, hi));
        }
    });
    EdgeScan {
        closed,
        neighbours,
        feature_segments,
    }
}

/// Groups coplanar neighbours into faces by region growing from a seed triangle; every member
/// is compared with the seed's normal, so slowly curving surfaces do not merge by drift.
fn derive_faces(
    degenerate: &[bool],
    normals: &[DVec3],
    neighbours: &[[u32; 3]],
    coplanar_angle_degrees: f64,
) -> (Vec<u32>, usize) {
    let n = degenerate.len();
    let cos_tol = coplanar_angle_degrees.to_radians().cos();
    let mut faces = vec![NONE; n];
    let mut next_face = 0u32;
    let mut queue = Vec::new();
    for seed in 0..n {
        if faces[seed] != NONE {
            continue;
        }
        faces[seed] = next_face;
        if !degenerate[seed] {
            let seed_normal = normals[seed];
            queue.clear();
            queue.push(seed as u32);
            while let Some(t) = queue.pop() {
                for &nb in &neighbours[t as usize] {
                    if nb != NONE
                        && faces[nb as usize] == NONE
                        && normals[nb as usize].dot(seed_normal) >= cos_tol
                    {
                        faces[nb as usize] = next_face;
                        queue.push(nb);
                    }
                }
            }
        }
        next_face += 1;
    }
    (faces, next_face as usize)
}

/// The distinct values of `ids` (each below `bound`), ascending: by marking, which is linear
/// where a sort of all of them is not (a position index per feature-segment end, twice the
/// segment count, on meshes with many feature edges).
fn sorted_unique(ids: impl Iterator<Item = u32>, bound: usize) -> Vec<u32> {
    let mut marked = vec![false; bound];
    let mut count = 0;
    for id in ids {
        let seen = std::mem::replace(&mut marked[id as usize], true);
        count += usize::from(!seen);
    }
    let mut out = Vec::with_capacity(count);
    out.extend(
        marked
            .iter()
            .enumerate()
            .filter(|&(_, &m)| m)
            .map(|(i, _)| i as u32),
    );
    out
}

/// Chains feature segments into polylines. Chains break at junctions (degree ≠ 2) and at turns
/// sharper than the feature angle; the break points are returned as derived vertices.
fn chain_polylines(
    positions: &[Vec3],
    segments: &[(u32, u32)],
    cos_feature: f64,
) -> (Vec<u32>, Vec<u32>, Vec<u32>) {
    let mut offsets = vec![0u32];
    let mut points = Vec::new();
    let mut breaks = Vec::new();
    if segments.is_empty() {
        return (offsets, points, breaks);
    }
    // Compressed adjacency: for each welded vertex, the segments touching it.
    let verts = sorted_unique(segments.iter().flat_map(|&(a, b)| [a, b]), positions.len());
    // Slot of each endpoint by direct lookup: a binary search over the endpoints per step cost
    // more than the rest of the chaining on meshes with many feature edges.
    let mut slots = vec![u32::MAX; positions.len()];
    for (k, &v) in verts.iter().enumerate() {
        slots[v as usize] = k as u32;
    }
    let slot = |v: u32| slots[v as usize] as usize;
    let mut start = vec![0u32; verts.len() + 1];
    for &(a, b) in segments {
        start[slot(a) + 1] += 1;
        start[slot(b) + 1] += 1;
    }
    for k in 0..verts.len() {
        start[k + 1] += start[k];
    }
    let mut cursor = start.clone();
    let mut incident = vec![0u32; segments.len() * 2];
    for (s, &(a, b)) in segments.iter().enumerate() {
        for v in [a, b] {
            let k = slot(v);
            incident[cursor[k] as usize] = s as u32;
            cursor[k] += 1;
        }
    }
    let other = |s: usize, v: u32| {
        if segments[s].0 == v {
            segments[s].1
        } else {
            segments[s].0
        }
    };
    let pos = |v: u32| positions[v as usize].as_dvec3();
    let is_break: Vec<bool> = (0..verts.len())
        .map(|k| {
            let deg = start[k + 1] - start[k];
            if deg != 2 {
                return true;
            }
            let v = verts[k];
            let s0 = incident[start[k] as usize] as usize;
            let s1 = incident[start[k] as usize + 1] as usize;
            let d0 = (pos(v) - pos(other(s0, v))).normalize_or_zero();
            let d1 = (pos(other(s1, v)) - pos(v)).normalize_or_zero();
            d0.dot(d1) < cos_feature
        })
        .collect();
    let mut used = vec![false; segments.len()];
    let walk =
        |first_vertex: u32, first_segment: usize, used: &mut Vec<bool>, points: &mut Vec<u32>| {
            points.push(first_vertex);
            let mut v = first_vertex;
            let mut s = first_segment;
            loop {
                used[s] = true;
                let w = other(s, v);
                points.push(w);
                let k = slot(w);
                if is_break[k] || w == first_vertex {
                    break;
                }
                let range = start[k] as usize..start[k + 1] as usize;
                match incident[range]
                    .iter()
                    .map(|&x| x as usize)
                    .find(|&x| !used[x])
                {
                    Some(next) => {
                        v = w;
                        s = next;
                    }
                    None => break,
                }
            }
        };
    for k in 0..verts.len() {
        if !is_break[k] {
            continue;
        }
        breaks.push(verts[k]);
        for idx in start[k]..start[k + 1] {
            let s = incident[idx as usize] as usize;
            if !used[s] {
                walk(verts[k], s, &mut used, &mut points);
                offsets.push(points.len() as u32);
            }
        }
    }
    // What is left are closed loops without break points (circles, smooth outlines).
    for s in 0..segments.len() {
        if !used[s] {
            walk(segments[s].0, s, &mut used, &mut points);
            offsets.push(points.len() as u32);
        }
    }
    (offsets, points, breaks)
}

#[cfg(test)]
mod tests {
    use glam::Vec3;

    use super::{Topology, sort_by_far_end, weld_identical_positions};

    /// A topology of polylines alone, with its block table.
    fn polylines(edge_offsets: Vec<u32>, edge_points: Vec<u32>) -> Topology {
        Topology {
            polyline_blocks: super::polyline_blocks(&edge_offsets),
            edge_offsets,
            edge_points,
            face_count: 0,
            auto_closed: false,
            features_on_faces: false,
        }
    }

    /// Each segment index resolves to the ends, polyline and index in it that walking the
    /// polylines gives, for polylines of 2 to 40 points, first, middle and last among them;
    /// and for single polylines whose lengths end on, before and after a block boundary.
    #[test]
    fn segment_indices_resolve_to_their_polyline_and_place_in_it() {
        // Short and long polylines, so blocks of 32 points hold many or part of one; the
        // polyline of 40 points ends exactly at a block boundary (point 64).
        let lengths = [
            2u32, 5, 2, 3, 4, 6, 2, 40, 2, 2, 2, 2, 2, 2, 2, 2, 2, 2, 2, 17, 16, 15, 3,
        ];
        let mut edge_offsets = vec![0u32];
        for &n in &lengths {
            edge_offsets.push(edge_offsets.last().unwrap() + n);
        }
        let points = *edge_offsets.last().unwrap();
        // Distinct position indices, so a wrong end shows.
        let topology = polylines(edge_offsets, (0..points).map(|i| 1000 + 7 * i).collect());
        let mut want = Vec::new();
        for e in 0..topology.edge_count() {
            for (k, w) in topology.edge(e).windows(2).enumerate() {
                want.push((w[0], w[1], e as u32, k as u32));
            }
        }
        let got: Vec<_> = topology
            .segments()
            .map(|k| {
                let ((a, b), (edge, segment)) = (topology.segment_ends(k), topology.polyline_of(k));
                (a, b, edge, segment)
            })
            .collect();
        assert_eq!(got, want);
        assert_eq!(
            got.len(),
            lengths.iter().map(|&n| n as usize - 1).sum::<usize>()
        );
        for n in [2u32, 31, 32, 33, 64, 65] {
            let topology = polylines(vec![0, n], (0..n).collect());
            let got: Vec<_> = topology
                .segments()
                .map(|k| topology.polyline_of(k))
                .collect();
            let want: Vec<_> = (0..n - 1).map(|k| (0, k)).collect();
            assert_eq!(got, want, "one polyline of {n} points");
        }
    }

    /// Against the definition: the smallest index with bit-identical coordinates, +0.0 and
    /// -0.0 alike, over positions drawn from a handful of values so that most repeat.
    #[test]
    fn welding_maps_each_position_to_its_first_identical_one() {
        let values = [0.0f32, -0.0, 1.0, -1.0, 0.5, 1e-30, f32::MIN_POSITIVE, 3.25];
        let mut x = 0x2545_F491_4F6C_DD1Du64;
        let mut pick = || {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            values[(x % values.len() as u64) as usize]
        };
        for n in [0usize, 1, 2, 7, 100, 3000] {
            let positions: Vec<Vec3> = (0..n).map(|_| Vec3::new(pick(), pick(), pick())).collect();
            let same = |a: Vec3, b: Vec3| a.x == b.x && a.y == b.y && a.z == b.z;
            let want: Vec<u32> = (0..n)
                .map(|i| (0..=i).find(|&j| same(positions[j], positions[i])).unwrap() as u32)
                .collect();
            assert_eq!(weld_identical_positions(&positions), want, "{n} positions");
        }
    }

    /// A vertex's entries come in triangle order; sorting them by the far end alone must give
    /// the full sort, below and above the insertion-sort limit, with many repeated far ends.
    #[test]
    fn far_end_sort_equals_the_full_sort_of_entries_in_triangle_order() {
        let mut x = 0x9E37_79B9_7F4A_7C15u64;
        let mut next = |m: u64| {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            (x % m) as u32
        };
        for len in 0..70 {
            for _ in 0..20 {
                let mut triangle = 0;
                let mut entries: Vec<[u32; 2]> = (0..len)
                    .map(|_| {
                        triangle += 1 + next(3);
                        [next(8), triangle]
                    })
                    .collect();
                let mut want = entries.clone();
                want.sort_unstable();
                sort_by_far_end(&mut entries);
                assert_eq!(entries, want, "{len} entries");
            }
        }
    }
}
