//! One tree per entity kind per mesh over `obvhs`'s data structures, and the traversals picking
//! needs. The binary tree is our PLOC build (`ploc`), refined by obvhs's reinsertion pass and
//! collapsed by us (`collapse`) into obvhs's compressed 8-wide nodes; obvhs has no
//! distance-bounded traversal, so the walks are ours too.
//!
//! Trees are built in mesh-local `f32` coordinates. After the build, primitives are reordered
//! into leaf order ("direct layout"), so a leaf's `first_index .. first_index + prim_count`
//! indexes our primitive arrays without obvhs's `primitive_indices` indirection.

use glam::{BVec4A, DVec3, Vec3, Vec3A, Vec4};
use obvhs::{
    aabb::Aabb, bvh2::Bvh2, bvh2::reinsertion::ReinsertionOptimizer, cwbvh::node::CwBvhNode,
};

use crate::mesh::{Topology, TreeInputs};

mod collapse;
mod ploc;

/// An axis-aligned box in mesh-local `f32` coordinates (relative to the mesh centre).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LocalAabb {
    /// Minimum corner.
    pub min: Vec3,
    /// Maximum corner.
    pub max: Vec3,
}

impl LocalAabb {
    /// The empty box (min > max).
    pub const EMPTY: LocalAabb = LocalAabb {
        min: Vec3::splat(f32::INFINITY),
        max: Vec3::splat(f32::NEG_INFINITY),
    };

    /// Whether the box contains nothing.
    pub fn is_empty(&self) -> bool {
        self.min.x > self.max.x
    }

    fn union(&self, other: &LocalAabb) -> LocalAabb {
        LocalAabb {
            min: self.min.min(other.min),
            max: self.max.max(other.max),
        }
    }
}

/// Corner position indices of each face-tree leaf slot's triangle: 16-bit when the mesh has
/// at most 65 536 positions (most engine and CAD meshes, 6 of about 40 bytes per triangle
/// saved), else 32-bit. Read through [`FaceCorners::get`], whose branch on the width is the
/// same for every triangle of a mesh.
#[derive(Debug)]
pub(crate) enum FaceCorners {
    Narrow(Vec<[u16; 3]>),
    Wide(Vec<[u32; 3]>),
}

impl Default for FaceCorners {
    fn default() -> Self {
        FaceCorners::Narrow(Vec::new())
    }
}

impl FaceCorners {
    /// The corners of `triangles`' triangles in the order given, in the narrowest form that
    /// holds every index below `position_count`.
    fn new(triangles: impl Iterator<Item = [u32; 3]>, position_count: usize) -> Self {
        if position_count <= usize::from(u16::MAX) + 1 {
            // Every index is below the position count, so each fits.
            FaceCorners::Narrow(triangles.map(|c| c.map(|k| k as u16)).collect())
        } else {
            FaceCorners::Wide(triangles.collect())
        }
    }

    /// The corners of leaf slot `i`.
    #[inline(always)]
    pub(crate) fn get(&self, i: usize) -> [u32; 3] {
        match self {
            FaceCorners::Narrow(c) => c[i].map(u32::from),
            FaceCorners::Wide(c) => c[i],
        }
    }

    /// Number of leaf slots.
    pub(crate) fn len(&self) -> usize {
        match self {
            FaceCorners::Narrow(c) => c.len(),
            FaceCorners::Wide(c) => c.len(),
        }
    }

    /// The corners of every leaf slot, in slot order.
    pub(crate) fn iter(&self) -> impl Iterator<Item = [u32; 3]> + '_ {
        (0..self.len()).map(|i| self.get(i))
    }

    fn memory_bytes(&self) -> usize {
        match self {
            FaceCorners::Narrow(c) => c.capacity() * 6,
            FaceCorners::Wide(c) => c.capacity() * 12,
        }
    }
}

/// A tree over primitives of one kind.
#[derive(Debug, Default)]
pub(crate) struct Tree {
    pub nodes: Vec<obvhs::bvh2::node::Bvh2Node>,
}

/// An 8-wide tree (obvhs's compressed wide BVH): each 80-byte node holds the quantized boxes
/// of up to eight children, so a query descends about a third as many levels as in a binary
/// tree and touches far fewer cache lines, which is what cold queries on large meshes pay for.
/// Quantized child boxes are rounded outwards: they contain the exact boxes, so every bound
/// computed from them stays a lower bound.
#[derive(Debug, Default)]
pub(crate) struct WideTree {
    nodes: Vec<CwBvhNode>,
    /// Exact bounds of everything in the tree.
    bounds: Aabb,
}

/// The buffers of tree builds, reused across the trees of one mesh. The faces' tree is built
/// first and is the largest, so the edge and vertex trees reuse its memory instead of touching
/// fresh pages: every page a build touches for the first time costs a kernel page fault, and
/// those were about a sixth of a mesh build (see docs/PERFORMANCE.md).
#[derive(Default)]
pub(crate) struct TreeBuilder {
    /// The boxes of the tree to build next, filled by the caller; consumed by the build.
    pub boxes: Vec<Aabb>,
    ploc: ploc::PlocBuffers,
    binary: Bvh2,
    reinsertion: ReinsertionOptimizer,
    sizes: Vec<[u32; 2]>,
}

impl WideTree {
    /// Builds a tree over `boxes`; returns it and the leaf order (`order[slot] = primitive`).
    #[cfg(test)]
    fn build(boxes: Vec<Aabb>, params: BuildParams) -> (WideTree, Vec<u32>) {
        let mut builder = TreeBuilder {
            boxes,
            ..TreeBuilder::default()
        };
        WideTree::build_with(&mut builder, params)
    }

    /// Builds a tree over `builder.boxes` (left empty); returns it and the leaf order
    /// (`order[slot] = primitive`).
    fn build_with(builder: &mut TreeBuilder, params: BuildParams) -> (WideTree, Vec<u32>) {
        let boxes = &mut builder.boxes;
        if boxes.is_empty() {
            return (WideTree::default(), Vec::new());
        }
        // Boxes flat in some axis (axis-parallel segments, points, coplanar triangles) make the
        // builder's surface-area costs vanish and produce chains dozens of levels deep. A
        // padding of 1e-5 of the overall extent keeps the costs meaningful; larger boxes only
        // make culling slightly more conservative, never wrong.
        let mut total = Aabb::empty();
        for b in boxes.iter() {
            total = total.union(b);
        }
        let pad =
            Vec3A::splat((total.diagonal().max_element() * 1e-5).max(f32::MIN_POSITIVE * 1e6));
        // Each box's padding varies by up to 6 % with its index: evenly spaced equal boxes (points
        // on a line at integer coordinates) otherwise tie in every merge cost, and PLOC merges
        // so few pairs per pass that its build turns quadratic. In place: a copy of a million
        // boxes is 32 MB of fresh pages.
        for (i, b) in boxes.iter_mut().enumerate() {
            let jitter = ((i as u32).wrapping_mul(0x9E37_79B9) >> 24) as f32 / 4096.0;
            let pad = pad * (1.0 + jitter);
            *b = Aabb::new(b.min - pad, b.max + pad);
        }
        // A binary tree too small for this one is replaced by a zeroed one: the build's own
        // writes are then the first touch of its pages (growing it would write every node
        // twice).
        let n = boxes.len();
        if builder.binary.nodes.capacity() < 2 * n - 1 {
            builder.binary = Bvh2::zeroed(n);
        }
        // Our PLOC build (`ploc`) and obvhs's reinsertion, then our greedy collapse into wide
        // nodes (`collapse`): no ray-octant child ordering (our traversals order children by
        // distance) and no cost table.
        let binary = &mut builder.binary;
        ploc::build(&mut builder.ploc, binary, boxes);
        boxes.clear();
        builder
            .reinsertion
            .run(binary, params.reinsertion_batch_ratio, None);
        let bounds = *binary.nodes[0].aabb();
        // A wide node's leaf encodes 1 to 3 primitives.
        debug_assert!((1..=3).contains(&params.max_prims_per_leaf));
        let (mut nodes, order) =
            collapse::collapse(binary, params.max_prims_per_leaf, &mut builder.sizes);
        nodes.shrink_to_fit();
        (WideTree { nodes, bounds }, order)
    }

    fn bounds(&self) -> LocalAabb {
        if self.nodes.is_empty() {
            return LocalAabb::EMPTY;
        }
        LocalAabb {
            min: self.bounds.min.into(),
            max: self.bounds.max.into(),
        }
    }

    fn memory_bytes(&self) -> usize {
        self.nodes.capacity() * std::mem::size_of::<CwBvhNode>()
    }
}

/// The three per-mesh trees and their primitives in leaf order.
#[derive(Debug, Default)]
pub(crate) struct EntityTrees {
    pub faces: WideTree,
    /// Corner position indices of each triangle, in leaf order.
    pub face_corners: FaceCorners,
    /// Input triangle index of each leaf slot.
    pub face_triangles: Vec<u32>,
    /// Face id of each leaf slot's triangle: read with the triangle index from the same slot,
    /// not through it (two independent loads instead of two dependent cache misses per hit).
    pub face_elements: Vec<u32>,
    pub edges: WideTree,
    /// Each leaf slot's segment as the index of its first end in the topology's
    /// `edge_points` (the second end follows it): 4 bytes a segment instead of a 16-byte
    /// reference, for one more load per edge test. The polyline and the segment's index in
    /// it are found from this index (`Topology::polyline_of`, a binary search) only for
    /// segments that pass their exact test: results and snap candidates.
    pub edge_segments: Vec<u32>,
    pub vertices: WideTree,
    /// Position index of each vertex entity, in leaf order.
    pub vertex_points: Vec<u32>,
}

/// How a tree is built beyond the PLOC clustering (`ploc`).
#[derive(Clone, Copy, Debug)]
pub(crate) struct BuildParams {
    /// Share of the binary nodes obvhs's reinsertion pass tries to move (0: no pass).
    reinsertion_batch_ratio: f32,
    /// Most primitives in a wide tree's leaf, 1 to 3 (the wide node's leaf encoding).
    max_prims_per_leaf: u32,
}

/// Build preset for mesh trees: PLOC with a search over the 2 nearest neighbours in Morton
/// order (`ploc`), obvhs's light reinsertion pass of its `fast_build` preset (2 % of the
/// nodes), and up to 3 primitives per leaf. Mesh triangles in Morton order are already good
/// merge partners: against a search over 6 (obvhs's `fast_build`), a million-triangle torus
/// built in 4 % less time with queries within 1 % (nearest face −0.2 %, rays +0.9 %
/// instructions), and the CAD plate's queries took 5–6 % fewer instructions. A search over
/// 14 was worse on both.
fn mesh_build_params() -> BuildParams {
    BuildParams {
        reinsertion_batch_ratio: 0.02,
        max_prims_per_leaf: 3,
    }
}

/// Build preset for the edge and vertex trees: [`mesh_build_params`] without the reinsertion
/// pass. Points and short segments in Morton order already make trees that reinsertion barely
/// improves: on the 100k torus (45 000 vertex entities, 69 000 feature segments) it cost 6 % of
/// the mesh build and changed the default request's picks by 0.1–0.4 % of their instructions
/// (fewer without it).
fn feature_build_params() -> BuildParams {
    BuildParams {
        reinsertion_batch_ratio: 0.0,
        ..mesh_build_params()
    }
}

fn aabb_of(points: &[Vec3]) -> Aabb {
    let mut min = Vec3A::splat(f32::INFINITY);
    let mut max = Vec3A::splat(f32::NEG_INFINITY);
    for &p in points {
        min = min.min(p.into());
        max = max.max(p.into());
    }
    Aabb::new(min, max)
}

impl EntityTrees {
    /// The tree of one entity kind (`None` for the interior, which has no tree of its own).
    pub(crate) fn tree(&self, kind: crate::query::EntityKind) -> Option<&WideTree> {
        match kind {
            crate::query::EntityKind::Vertex => Some(&self.vertices),
            crate::query::EntityKind::Edge => Some(&self.edges),
            crate::query::EntityKind::Face => Some(&self.faces),
            crate::query::EntityKind::Interior => None,
        }
    }

    pub(crate) fn build(
        positions: &[Vec3],
        triangles: &[[u32; 3]],
        topology: &Topology,
        inputs: &TreeInputs,
    ) -> Self {
        let p = |i: u32| positions[i as usize];
        let mut builder = TreeBuilder::default();

        let live: Vec<u32> = (0..triangles.len() as u32)
            .filter(|&t| !inputs.degenerate[t as usize])
            .collect();
        builder.boxes.extend(live.iter().map(|&t| {
            let c = triangles[t as usize];
            aabb_of(&[p(c[0]), p(c[1]), p(c[2])])
        }));
        let (faces, order) = WideTree::build_with(&mut builder, mesh_build_params());
        let face_triangles: Vec<u32> = order.iter().map(|&k| live[k as usize]).collect();
        let face_corners = FaceCorners::new(
            face_triangles.iter().map(|&t| triangles[t as usize]),
            positions.len(),
        );
        let face_elements: Vec<u32> = face_triangles
            .iter()
            .map(|&t| inputs.faces[t as usize])
            .collect();

        let segments: Vec<u32> = topology.segments().collect();
        builder.boxes.extend(segments.iter().map(|&k| {
            let (a, b) = topology.segment_ends(k);
            aabb_of(&[p(a), p(b)])
        }));
        let (edges, order) = WideTree::build_with(&mut builder, feature_build_params());
        let edge_segments: Vec<u32> = order.iter().map(|&k| segments[k as usize]).collect();

        builder
            .boxes
            .extend(inputs.vertices.iter().map(|&v| aabb_of(&[p(v)])));
        let (vertices, order) = WideTree::build_with(&mut builder, feature_build_params());
        let vertex_points: Vec<u32> = order.iter().map(|&k| inputs.vertices[k as usize]).collect();

        EntityTrees {
            faces,
            face_corners,
            face_triangles,
            face_elements,
            edges,
            edge_segments,
            vertices,
            vertex_points,
        }
    }

    pub(crate) fn bounds(&self) -> LocalAabb {
        self.faces
            .bounds()
            .union(&self.edges.bounds())
            .union(&self.vertices.bounds())
    }

    pub(crate) fn memory_bytes(&self) -> usize {
        self.faces.memory_bytes()
            + self.edges.memory_bytes()
            + self.vertices.memory_bytes()
            + self.face_corners.memory_bytes()
            + self.face_triangles.capacity() * 4
            + self.face_elements.capacity() * 4
            + self.edge_segments.capacity() * 4
            + self.vertex_points.capacity() * 4
    }
}

/// A depth-first stack that lives on the call stack for trees up to 64 levels deep and spills
/// to the heap only beyond that, so queries do not allocate.
///
/// Entries are stored as `(u64, f64)`: with no padding bytes the inline array is zeroed by
/// one `memset` (a `(u32, f64)` array was zeroed field by field and then copied, a few hundred
/// instructions per pick).
struct TraversalStack {
    inline: [(u64, f64); 64],
    len: usize,
    spill: Vec<(u32, f64)>,
}

impl TraversalStack {
    #[inline]
    fn new() -> Self {
        Self {
            inline: [(0, 0.0); 64],
            len: 0,
            spill: Vec::new(),
        }
    }

    #[inline]
    fn push(&mut self, item: (u32, f64)) {
        if self.len < self.inline.len() {
            self.inline[self.len] = (u64::from(item.0), item.1);
            self.len += 1;
        } else {
            self.spill.push(item);
        }
    }

    #[inline]
    fn pop(&mut self) -> Option<(u32, f64)> {
        if let Some(item) = self.spill.pop() {
            return Some(item);
        }
        if self.len == 0 {
            return None;
        }
        self.len -= 1;
        let (index, bound) = self.inline[self.len];
        Some((index as u32, bound))
    }
}

/// Counters of one traversal, added into the cursor statistics.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct TraversalCounters {
    /// Tree nodes whose box was tested.
    pub nodes_visited: u64,
    /// Exact primitive tests (closest point, overlap or ray-triangle).
    pub exact_tests: u64,
}

/// Best-first depth-first traversal with pruning.
///
/// `bound(min, max)` gives a lower bound of the key of anything inside the node box, or
/// `f64::INFINITY` to cull it. Children are visited nearest bound first; a node is skipped
/// when its bound exceeds `*best` (the key of the best primitive so far, which `leaf` may
/// lower). `leaf(first, count, best)` handles a leaf's primitive slots.
///
/// The bound must never exceed the true key: a wrong bound silently loses hits (unit-tested in
/// `tests::bounds_are_lower_bounds`).
#[inline]
pub(crate) fn traverse<T: Walk, B, L>(
    tree: &T,
    best: &mut f64,
    counters: &mut TraversalCounters,
    bound: B,
    leaf: L,
) where
    B: FnMut(DVec3, DVec3) -> f64,
    L: FnMut(usize, usize, &mut f64),
{
    tree.walk(best, counters, bound, leaf);
}

/// A tree [`traverse`] can walk.
pub(crate) trait Walk {
    /// See [`traverse`].
    fn walk<B, L>(&self, best: &mut f64, counters: &mut TraversalCounters, bound: B, leaf: L)
    where
        B: FnMut(DVec3, DVec3) -> f64,
        L: FnMut(usize, usize, &mut f64);
}

impl Walk for Tree {
    #[inline]
    fn walk<B, L>(&self, best: &mut f64, counters: &mut TraversalCounters, bound: B, leaf: L)
    where
        B: FnMut(DVec3, DVec3) -> f64,
        L: FnMut(usize, usize, &mut f64),
    {
        walk_binary(self, best, counters, bound, leaf);
    }
}

impl Walk for WideTree {
    #[inline]
    fn walk<B, L>(&self, best: &mut f64, counters: &mut TraversalCounters, mut bound: B, leaf: L)
    where
        B: FnMut(DVec3, DVec3) -> f64,
        L: FnMut(usize, usize, &mut f64),
    {
        self.walk_boxes(
            best,
            counters,
            |lo, hi| bound(lo.as_dvec3(), hi.as_dvec3()),
            leaf,
        );
    }
}

/// A pick region seen from a mesh's local frame, in `f32`, for [`WideTree::walk_region`]:
/// the cursor, the region's local box, the world-scale factor, and a rounding allowance.
#[derive(Clone, Copy, Debug)]
pub(crate) struct RegionQuery {
    /// The cursor in mesh storage coordinates, rounded to `f32`.
    pub p: Vec3A,
    /// The region's local box, rounded outwards.
    pub lo: Vec3A,
    pub hi: Vec3A,
    /// Added to every node box before the tests: covers the rounding of `p` and of the
    /// `f32` arithmetic, so the bound stays below the exact one.
    pub slack: f32,
    /// Square of the least world stretch of the object's transform, rounded down.
    pub scale_sq: f32,
}

/// The bound of [`WideTree::walk_region`] for one box: the squared world distance from the
/// cursor, scaled down by a rounding allowance, or infinity when the box misses the region.
#[inline]
fn region_bound(q: &RegionQuery, lo: Vec3A, hi: Vec3A) -> f64 {
    let slack = Vec3A::splat(q.slack);
    let lo = lo - slack;
    let hi = hi + slack;
    if !(lo.cmple(q.hi).all() && q.lo.cmple(hi).all()) {
        return f64::INFINITY;
    }
    let d = (lo - q.p).max(Vec3A::ZERO).max(q.p - hi);
    // f32 rounding of the three products and two sums is far below 1e-5.
    (d.length_squared() * q.scale_sq) as f64 * (1.0 - 1e-5)
}

/// `a` if it is the larger, else `b`; for finite values, without the NaN handling of
/// `f32::max`, so the lane loops below compile to plain SIMD max instructions.
#[inline(always)]
fn larger(a: f32, b: f32) -> f32 {
    if a > b { a } else { b }
}

/// The squared world distance bound (with its rounding allowance) from the cursor to each
/// of a node's eight child boxes, `f32::INFINITY` for children that miss the region (empty
/// children get arbitrary values: the walk masks them out).
///
/// The child boxes are decoded as obvhs's `child_aabb` does, `p + extent × q`, but relative to
/// the cursor: `(p − cursor ∓ slack) + extent × q`, once per node for the first term, so each
/// plane costs a multiply and an add and the distance and overlap tests need no further
/// subtraction (the region's box relative to the cursor is a per-query constant). `extent` is
/// a power of two and `q` a byte, so `extent × q` is exact; the two remaining roundings are of
/// terms within a few times the magnitudes the slack is proportioned to (`|p|` plus the mesh
/// extent, at a million times `f32`'s epsilon), so the boxes still contain the exact ones.
#[inline(always)]
fn region_bounds8(node: &CwBvhNode, q: &RegionQuery) -> [f32; 8] {
    let extent = node.compute_extent();
    let origin = Vec3A::from(node.p) - q.p;
    let (near, far) = (origin - q.slack, origin + q.slack);
    // The region's box is centred on the cursor (the bounding box of a cube, sphere or
    // rotated cube around it, rounded outwards), so a child meets it on an axis exactly when
    // its gap from the cursor on that axis is at most the box's half-width there: one compare
    // of the gap the distance needs anyway, instead of two of the planes. With the half-width
    // taken as the larger side, a box rounded unevenly passes at least what it did.
    let reach = (q.hi - q.p).max(q.p - q.lo);
    let planes = [
        lanes_f32(&node.child_min_x),
        lanes_f32(&node.child_max_x),
        lanes_f32(&node.child_min_y),
        lanes_f32(&node.child_max_y),
        lanes_f32(&node.child_min_z),
        lanes_f32(&node.child_max_z),
    ];
    let mut out = [f32::INFINITY; 8];
    // Lanes 0..4 and 4..8 as two SSE-width vectors (glam's `Vec4` is one register).
    for h in 0..2 {
        let lane = |k: usize| Vec4::from_slice(&planes[k][4 * h..]);
        // One axis: the child boxes' planes relative to the cursor, whether they meet the
        // region's, and the distance from the cursor to the slab (zero inside it).
        let axis = |a: usize| {
            let e = Vec4::splat(extent[a]);
            let low = e * lane(2 * a) + Vec4::splat(near[a]);
            let high = e * lane(2 * a + 1) + Vec4::splat(far[a]);
            let d = low.max(Vec4::ZERO).max(-high);
            (d.cmple(Vec4::splat(reach[a])), d * d)
        };
        lane_bounds([axis(0), axis(1), axis(2)], q.scale_sq).write_to_slice(&mut out[4 * h..]);
    }
    out
}

/// Four lanes' bounds from their per-axis tests (whether the box meets the region on that
/// axis, and its squared gap from the cursor there): the squared distance times the world
/// scale, scaled down by 1e-5 (far above the `f32` rounding of the three products and two sums
/// and of the scale's own product, so the bound stays below the exact one), or infinity where
/// the box misses the region.
#[inline(always)]
fn lane_bounds(axes: [(BVec4A, Vec4); 3], scale_sq: f32) -> Vec4 {
    let [(mx, dx), (my, dy), (mz, dz)] = axes;
    let d2 = (dx + dy + dz) * Vec4::splat(scale_sq * (1.0 - 1e-5));
    Vec4::select(mx & my & mz, d2, Vec4::INFINITY)
}

/// `bound` rounded up to `f32` (so no lane whose bound is at most `bound` fails
/// [`lanes_within`]) and at most `f32::MAX` (so infinite lanes, which miss the query, never
/// pass, even while nothing is found yet and `bound` is infinite), in every lane.
#[inline(always)]
fn lane_limit(bound: f64) -> Vec4 {
    Vec4::splat(f32_at_least(bound).min(f32::MAX))
}

/// Bit `c` set for each of the eight lanes whose bound is at most `limit` (two four-lane
/// compares).
#[inline(always)]
fn lanes_within(bounds: &[f32; 8], limit: Vec4) -> u32 {
    let low = Vec4::from_slice(&bounds[..4]).cmple(limit).bitmask();
    let high = Vec4::from_slice(&bounds[4..]).cmple(limit).bitmask();
    low | high << 4
}

/// Bit `c` set for each non-empty child `c` of a wide node (empty ones have a zero meta
/// byte), and the number of non-empty children; with word arithmetic on the eight meta bytes.
#[inline(always)]
fn child_mask(node: &CwBvhNode) -> (u32, u32) {
    const LOW7: u64 = 0x7F7F_7F7F_7F7F_7F7F;
    let m = u64::from_le_bytes(node.child_meta);
    // Bit 7 of each byte: set when the byte is non-zero (no carry crosses a byte).
    let nonzero = (((m & LOW7) + LOW7) | m) & !LOW7;
    let ones = nonzero >> 7; // 0 or 1 per byte
    // Byte 7 of the product gathers bit c from byte c; the byte sum counts them.
    let mask = (ones.wrapping_mul(0x0102_0408_1020_4080) >> 56) as u32;
    let count = (ones.wrapping_mul(0x0101_0101_0101_0101) >> 56) as u32;
    (mask, count)
}

/// A ray in a mesh's local frame, in `f32`, for [`WideTree::walk_ray`].
#[derive(Clone, Copy, Debug)]
pub(crate) struct RayQuery {
    origin: Vec3A,
    inv_dir: Vec3A,
    /// Axes along which the direction is zero: the slab test there is "origin inside".
    parallel: [bool; 3],
    /// Whether the slab test may run in the folded form of [`ray_entries8_folded`]: every
    /// `1/dir` component is finite in `f32` and small enough that the folded terms (up to
    /// `|1/dir|·3·(extent + |origin|)`) stay far from `f32` overflow. Rays with zero or tiny
    /// direction components take [`ray_entries8`], whose differences come before the products.
    folded: bool,
    /// Per axis, whether the direction is negative there: the ray enters a slab through its
    /// upper plane. Chosen once per ray, so the folded test indexes each node's entry and exit
    /// rows instead of comparing per node.
    backwards: [bool; 3],
    /// Per axis, the slack as a ray parameter (`slack·|1/dir|`), for the folded test.
    widen: Vec3A,
    t_max: f32,
    /// Added to every node box: covers the rounding of the origin and of the box planes.
    slack: f32,
}

impl RayQuery {
    /// The ray `origin + t·dir`, `t ∈ [0, t_max]`, in a local frame whose coordinates are at
    /// most `extent` in magnitude.
    pub(crate) fn new(origin: DVec3, dir: DVec3, t_max: f64, extent: f64) -> Self {
        let o = origin.as_vec3a();
        let inv = dir.recip().as_vec3a();
        // The folded slab test rounds four times over terms up to about three times
        // `extent + |origin|` (see `ray_entries8_folded`): 4e-6 is over five times that.
        let slack = 4e-6 * (o.abs().max_element() + extent as f32) + f32::MIN_POSITIVE;
        Self {
            origin: o,
            inv_dir: inv,
            parallel: [dir.x == 0.0, dir.y == 0.0, dir.z == 0.0],
            folded: inv.is_finite()
                && inv.abs().max_element() * (o.abs().max_element() + extent as f32)
                    < f32::MAX / 1024.0,
            backwards: [inv.x < 0.0, inv.y < 0.0, inv.z < 0.0],
            widen: slack * inv.abs(),
            t_max: if t_max.is_finite() {
                (t_max as f32).max(0.0) * (1.0 + 4.0 * f32::EPSILON) + f32::MIN_POSITIVE
            } else {
                f32::INFINITY
            },
            slack,
        }
    }
}

/// Eight quantized plane offsets as `f32` lanes (a separate pass, so the conversion
/// vectorizes instead of running once per lane inside the arithmetic).
#[inline(always)]
fn lanes_f32(q: &[u8; 8]) -> [f32; 8] {
    let mut out = [0f32; 8];
    for (o, &v) in out.iter_mut().zip(q) {
        *o = f32::from(v);
    }
    out
}

/// [`ray_entries8`] with the dequantization folded into the slab parameters, for rays whose
/// `1/dir` is finite and not huge (`RayQuery::folded`): per axis and node,
/// `t = (scale·inv)·q + (p − o)·inv ∓ slack·|inv|`, one multiply-add per plane and child, with
/// the near and far planes chosen by the sign of `inv` (once per ray, in [`RayQuery`]) instead
/// of a compare and swap per child, and the per-node terms for the three axes in one vector.
///
/// Rounding: each parameter is within four roundings of terms bounded by
/// `|p − o| + |scale·q| ≤ 3·(extent + |origin|)` (times `|inv|`); with the roundings of the
/// origin, of `1/dir` and of the decoded planes that is under `8ε·(extent + |origin|)·|inv|`,
/// which the slack (`4e-6·(extent + |origin|)`, times `|inv|`, over four times as much) that
/// widens every plane covers, so no final widening is needed (unlike [`ray_entries8`], whose
/// products are not bounded that way). The two terms may be large and cancel: a nearly
/// axis-parallel ray would overflow them to infinities of opposite sign (a NaN that culls the
/// child), which is why such rays take [`ray_entries8`].
#[inline(always)]
fn ray_entries8_folded(node: &CwBvhNode, q: &RayQuery) -> [f32; 8] {
    // Per axis at once: the planes' step and the node origin as ray parameters, and the
    // latter widened by the slack towards entry and exit.
    let step = node.compute_extent() * q.inv_dir;
    let base = (Vec3A::from(node.p) - q.origin) * q.inv_dir;
    let (base_near, base_far) = (base - q.widen, base + q.widen);
    // Lanes 0..4 and 4..8 as two SSE-width vectors (glam's `Vec4` is one register).
    let mut near = [Vec4::ZERO; 2];
    let mut far = [Vec4::splat(q.t_max); 2];
    let axes = [
        [&node.child_min_x, &node.child_max_x],
        [&node.child_min_y, &node.child_max_y],
        [&node.child_min_z, &node.child_max_z],
    ];
    for (a, planes) in axes.into_iter().enumerate() {
        // A ray running backwards along the axis enters through the upper plane.
        let back = usize::from(q.backwards[a]);
        let (q_near, q_far) = (lanes_f32(planes[back]), lanes_f32(planes[1 - back]));
        let (step, base_near, base_far) = (
            Vec4::splat(step[a]),
            Vec4::splat(base_near[a]),
            Vec4::splat(base_far[a]),
        );
        for h in 0..2 {
            let t_in = step * Vec4::from_slice(&q_near[4 * h..]) + base_near;
            let t_out = step * Vec4::from_slice(&q_far[4 * h..]) + base_far;
            near[h] = near[h].max(t_in);
            far[h] = far[h].min(t_out);
        }
    }
    // No final widening of the parameters (as in `ray_entries8`): the slack already covers
    // every rounding above (see the doc comment), so `near` is at most the exact entry
    // parameter and `far` at least the exact exit of every box the ray meets.
    let mut out = [f32::INFINITY; 8];
    for h in 0..2 {
        let entry = Vec4::select(
            near[h].cmple(far[h]),
            near[h].max(Vec4::ZERO),
            Vec4::INFINITY,
        );
        entry.write_to_slice(&mut out[4 * h..]);
    }
    out
}

/// Entry parameters of a ray into a node's eight child boxes, rounded down (far parameters
/// rounded up) by four `f32` epsilons, so a child the exact ray meets is never missed;
/// infinity for children the ray misses (empty children get arbitrary values: the walk masks
/// them out).
#[inline(always)]
fn ray_entries8(node: &CwBvhNode, q: &RayQuery) -> [f32; 8] {
    let extent = node.compute_extent();
    let s = q.slack;
    let mut near = [0f32; 8];
    let mut far = [q.t_max; 8];
    let mut inside = [true; 8];
    let axes = [
        (&node.child_min_x, &node.child_max_x, node.p.x, extent.x),
        (&node.child_min_y, &node.child_max_y, node.p.y, extent.y),
        (&node.child_min_z, &node.child_max_z, node.p.z, extent.z),
    ];
    for (a, (q_lo, q_hi, origin, scale)) in axes.into_iter().enumerate() {
        let (o, inv) = (q.origin[a], q.inv_dir[a]);
        for c in 0..8 {
            let lo = origin + scale * q_lo[c] as f32 - s;
            let hi = origin + scale * q_hi[c] as f32 + s;
            if q.parallel[a] {
                inside[c] &= (lo <= o) & (o <= hi);
            } else {
                let (t0, t1) = ((lo - o) * inv, (hi - o) * inv);
                let (t_in, t_out) = if t0 < t1 { (t0, t1) } else { (t1, t0) };
                near[c] = larger(near[c], t_in);
                far[c] = if t_out < far[c] { t_out } else { far[c] };
            }
        }
    }
    let margin = 4.0 * f32::EPSILON;
    let mut out = [f32::INFINITY; 8];
    for c in 0..8 {
        let t_near = near[c] - near[c].abs() * margin;
        let t_far = far[c] + far[c].abs() * margin;
        // `&`, not `&&`: one select per lane instead of a branch per child.
        let live = inside[c] & (t_near <= t_far);
        out[c] = if live {
            larger(t_near, 0.0)
        } else {
            f32::INFINITY
        };
    }
    out
}

impl WideTree {
    /// The traversal of [`traverse`] for the common case of a pick region, with the node tests
    /// (region overlap and box distance) of all eight children of a node at once, in `f32`
    /// lanes that the compiler vectorizes, instead of one child at a time in `f64`.
    #[inline]
    pub(crate) fn walk_region<L>(
        &self,
        q: &RegionQuery,
        best: &mut f64,
        counters: &mut TraversalCounters,
        leaf: L,
    ) where
        L: FnMut(usize, usize, &mut f64),
    {
        self.walk_region_from(q, None, best, counters, leaf);
    }

    /// The traversal of [`traverse`] for a ray: children ordered and pruned by their entry
    /// parameter, all eight tested at once in `f32` lanes (conservatively rounded).
    #[inline]
    pub(crate) fn walk_ray<L>(
        &self,
        q: &RayQuery,
        best: &mut f64,
        counters: &mut TraversalCounters,
        leaf: L,
    ) where
        L: FnMut(usize, usize, &mut f64),
    {
        if self.nodes.is_empty() {
            return;
        }
        let origin: DVec3 = q.origin.as_dvec3();
        let root = ray_box_entry(
            origin,
            q.inv_dir.as_dvec3(),
            f64::INFINITY,
            (self.bounds.min - Vec3A::splat(q.slack)).as_dvec3(),
            (self.bounds.max + Vec3A::splat(q.slack)).as_dvec3(),
        );
        // The root box test in f64 from the f32 ray: widened like the children's.
        let root_bound = if root.is_finite() {
            (root * (1.0 - 4.0 * f32::EPSILON as f64)).max(0.0)
        } else {
            f64::INFINITY
        };
        if q.folded {
            self.walk_nodes(
                root_bound,
                best,
                counters,
                |node| ray_entries8_folded(node, q),
                leaf,
            );
        } else {
            self.walk_nodes(
                root_bound,
                best,
                counters,
                |node| ray_entries8(node, q),
                leaf,
            );
        }
    }

    /// The wide best-first walk with a bound per child box, the boxes in mesh-local `f32` as
    /// decoded from the quantized nodes (rounded outwards by obvhs, so they contain the exact
    /// boxes).
    #[inline]
    fn walk_boxes<B, L>(
        &self,
        best: &mut f64,
        counters: &mut TraversalCounters,
        mut bound: B,
        leaf: L,
    ) where
        B: FnMut(Vec3A, Vec3A) -> f64,
        L: FnMut(usize, usize, &mut f64),
    {
        if self.nodes.is_empty() {
            return;
        }
        let root_bound = bound(self.bounds.min, self.bounds.max);
        self.walk_nodes(
            root_bound,
            best,
            counters,
            |node| {
                let extent = node.compute_extent();
                let origin: Vec3A = node.p.into();
                let mut bounds = [f32::INFINITY; 8];
                for (c, b) in bounds.iter_mut().enumerate() {
                    if !node.is_child_empty(c) {
                        let local = node.local_child_aabb(c);
                        *b = f32_at_most(bound(
                            local.min * extent + origin,
                            local.max * extent + origin,
                        ));
                    }
                }
                bounds
            },
            leaf,
        );
    }

    /// The best-first walk shared by the walks above: `node_bounds` gives each child's bound
    /// in `f32` (a lower bound of the key of anything inside; infinity culls the child; the
    /// bounds of empty children are ignored); children are visited nearest first and skipped
    /// once their bound exceeds `*best`.
    #[inline(always)]
    fn walk_nodes<N, L>(
        &self,
        root_bound: f64,
        best: &mut f64,
        counters: &mut TraversalCounters,
        node_bounds: N,
        leaf: L,
    ) where
        N: FnMut(&CwBvhNode) -> [f32; 8],
        L: FnMut(usize, usize, &mut f64),
    {
        let Some(root) = root_entry(root_bound, *best, counters) else {
            return;
        };
        self.walk_stack(
            &mut WideStack::new(),
            Some(root),
            best,
            counters,
            node_bounds,
            leaf,
        );
    }

    /// [`Self::walk_region`] from the subtrees of a cut ([`Self::cut_near`]) when `cut` is
    /// given, instead of from the root: the subtrees' boxes are tested against the region
    /// eight at a time, as a node's children are, and those that pass are walked as the
    /// root's children would be. It finds what the walk from the root finds wherever the cut
    /// holds everything that can matter (the caller's condition: see [`Self::cut_near`]).
    #[inline]
    pub(crate) fn walk_region_from<L>(
        &self,
        q: &RegionQuery,
        cut: Option<&TreeCutBoxes>,
        best: &mut f64,
        counters: &mut TraversalCounters,
        leaf: L,
    ) where
        L: FnMut(usize, usize, &mut f64),
    {
        if self.nodes.is_empty() {
            return;
        }
        let mut stack = WideStack::new();
        let next = match cut {
            None => {
                let root_bound = region_bound(q, self.bounds.min, self.bounds.max);
                let Some(root) = root_entry(root_bound, *best, counters) else {
                    return;
                };
                Some(root)
            }
            Some(cut) => {
                counters.nodes_visited += cut.len as u64;
                let limit = lane_limit(*best);
                for group in &cut.groups {
                    let bounds = cut_bounds8(group, q);
                    let mut survivors = lanes_within(&bounds, limit) & group.present;
                    while survivors != 0 {
                        let c = survivors.trailing_zeros() as usize;
                        survivors &= survivors - 1;
                        stack.push((group.id[c], group.count[c], bounds[c]));
                    }
                }
                // Farthest first, so the nearest is popped first.
                stack.sort_farthest_first();
                None
            }
        };
        self.walk_stack(
            &mut stack,
            next,
            best,
            counters,
            |node| region_bounds8(node, q),
            leaf,
        );
    }

    /// The subtrees of a cut of the tree near `centre` (mesh-local): every child box whose
    /// key (squared local distance from `centre` times `scale_sq`, rounded down) is at most
    /// `reach_sq`, taken whole once it is a leaf or no wider than `max_extent` on any axis,
    /// else opened; into `out` (cleared first). Every primitive whose key from `centre` is at
    /// most `reach_sq` then lies in one of them, so a walk from them
    /// ([`Self::walk_region_from`]) at a cursor `δ` (in world units) from `centre` finds
    /// everything within world distance `√reach_sq − δ` of the cursor. Returns `false`, with
    /// `out` unusable, when the cut would hold more than [`CUT_MAX`] subtrees (or open more
    /// than 64 nodes at once on its way down).
    pub(crate) fn cut_near(
        &self,
        centre: DVec3,
        scale_sq: f64,
        reach_sq: f64,
        max_extent: f32,
        counters: &mut TraversalCounters,
        out: &mut TreeCutBoxes,
    ) -> bool {
        out.clear();
        if self.nodes.is_empty() {
            return true;
        }
        // The node test of the region walk with an unbounded region: each child's squared
        // world distance bound from `centre` (rounded down, the boxes widened by a slack that
        // covers the rounding of `centre` to `f32` and of the lane arithmetic).
        let p = centre.as_vec3a();
        let ball = RegionQuery {
            p,
            lo: Vec3A::NEG_INFINITY,
            hi: Vec3A::INFINITY,
            slack: 1e-6 * (p.abs().max_element() + self.bounds.diagonal().max_element())
                + f32::MIN_POSITIVE,
            scale_sq: (scale_sq as f32) * (1.0 - 1e-6),
        };
        let limit = lane_limit(reach_sq * (1.0 + 1e-9));
        counters.nodes_visited += 1;
        if region_bound(&ball, self.bounds.min, self.bounds.max) > reach_sq * (1.0 + 1e-9) {
            return true;
        }
        if (self.bounds.max - self.bounds.min).max_element() <= max_extent {
            out.push(0, 0, self.bounds.min, self.bounds.max);
            return true;
        }
        let mut open = [0u32; 64];
        let mut opened = 1;
        while opened > 0 {
            opened -= 1;
            let node = &self.nodes[open[opened] as usize];
            let (children_present, present) = child_mask(node);
            counters.nodes_visited += u64::from(present);
            let bounds = region_bounds8(node, &ball);
            let mut near = lanes_within(&bounds, limit) & children_present;
            if near == 0 {
                continue;
            }
            let extent = node.compute_extent();
            let origin: Vec3A = node.p.into();
            while near != 0 {
                let c = near.trailing_zeros() as usize;
                near &= near - 1;
                let local = node.local_child_aabb(c);
                let (lo, hi) = (local.min * extent + origin, local.max * extent + origin);
                let (id, count) = if node.is_leaf(c) {
                    let (start, count) = node.child_primitives(c);
                    (start | LEAF, count)
                } else if (hi - lo).max_element() <= max_extent {
                    (node.child_node_index(c), 0)
                } else {
                    if opened == open.len() {
                        return false;
                    }
                    open[opened] = node.child_node_index(c);
                    opened += 1;
                    continue;
                };
                if out.len == CUT_MAX {
                    return false;
                }
                out.push(id, count, lo, hi);
            }
        }
        true
    }

    /// The loop of the best-first walks, from the entries on `stack` and `next` (visited
    /// first).
    ///
    /// The children that survive are found as a bit mask from two four-lane compares against
    /// `*best` rounded up to `f32` (so no child whose bound is at most `*best` is dropped) and
    /// the mask of non-empty children; only those are decoded and sorted.
    #[inline(always)]
    fn walk_stack<N, L>(
        &self,
        stack: &mut WideStack,
        mut next: Option<(u32, u32, f64)>,
        best: &mut f64,
        counters: &mut TraversalCounters,
        mut node_bounds: N,
        mut leaf: L,
    ) where
        N: FnMut(&CwBvhNode) -> [f32; 8],
        L: FnMut(usize, usize, &mut f64),
    {
        let mut children: [(f32, u32, u32); 8] = [(0.0, 0, 0); 8];
        // Only a leaf changes `*best`, so the limit is rounded again after each.
        let mut limit = lane_limit(*best);
        while let Some((id, count, entry_bound)) = next
            .take()
            .or_else(|| stack.pop().map(|(id, count, b)| (id, count, f64::from(b))))
        {
            if entry_bound > *best {
                continue;
            }
            if id & LEAF != 0 {
                counters.exact_tests += count as u64;
                leaf((id & !LEAF) as usize, count as usize, best);
                limit = lane_limit(*best);
                continue;
            }
            let node = &self.nodes[id as usize];
            let (children_present, present) = child_mask(node);
            counters.nodes_visited += u64::from(present);
            let bounds = node_bounds(node);
            let mut survivors = lanes_within(&bounds, limit) & children_present;
            let mut n = 0;
            while survivors != 0 {
                let c = survivors.trailing_zeros() as usize;
                survivors &= survivors - 1;
                let b = bounds[c];
                let (id, count) = if node.is_leaf(c) {
                    let (start, count) = node.child_primitives(c);
                    (start | LEAF, count)
                } else {
                    (node.child_node_index(c), 0)
                };
                // Insertion sort, farthest first, so the nearest child is pushed last.
                let mut k = n;
                while k > 0 && children[k - 1].0 < b {
                    children[k] = children[k - 1];
                    k -= 1;
                }
                children[k] = (b, id, count);
                n += 1;
            }
            if let Some((&(b, id, count), farther)) = children[..n].split_last() {
                for &(b, id, count) in farther {
                    stack.push((id, count, b));
                }
                next = Some((id, count, f64::from(b)));
            }
        }
    }
}

/// The root as the first entry of a walk, counted as a visit; `None` when its bound culls it
/// (infinity: it misses the query) or exceeds `best`.
#[inline(always)]
fn root_entry(
    root_bound: f64,
    best: f64,
    counters: &mut TraversalCounters,
) -> Option<(u32, u32, f64)> {
    counters.nodes_visited += 1;
    let culled = root_bound == f64::INFINITY || root_bound > best;
    (!culled).then_some((0, 0, root_bound))
}

/// Walk entries name a node by its index, or a leaf's first primitive slot with this bit set.
const LEAF: u32 = 1 << 31;

/// Most subtrees of a cut ([`WideTree::cut_near`]): a cut that would hold more is not kept.
pub(crate) const CUT_MAX: usize = 48;
// A walk from a cut pushes its subtrees on the stack's inline part and sorts them there.
const _: () = assert!(CUT_MAX <= WIDE_STACK_INLINE);

/// The subtrees of a cut ([`WideTree::cut_near`]), eight to a group in the layout of a wide
/// node's children, so the region test runs on eight at once ([`cut_bounds8`]): each a node
/// (by index) or a leaf (its first primitive slot with [`LEAF`] set, and its count), with its
/// box in mesh-local `f32` as decoded from its parent.
#[derive(Clone, Debug, Default)]
pub(crate) struct TreeCutBoxes {
    groups: Vec<CutGroup>,
    len: usize,
}

#[derive(Clone, Copy, Debug, Default)]
struct CutGroup {
    /// Per axis, the eight boxes' lower and upper planes.
    lo: [[f32; 8]; 3],
    hi: [[f32; 8]; 3],
    id: [u32; 8],
    count: [u32; 8],
    /// Bit `c` set for each lane in use.
    present: u32,
}

impl TreeCutBoxes {
    fn clear(&mut self) {
        self.groups.clear();
        self.len = 0;
    }

    fn push(&mut self, id: u32, count: u32, lo: Vec3A, hi: Vec3A) {
        let lane = self.len % 8;
        if lane == 0 {
            self.groups.push(CutGroup::default());
        }
        let g = self.groups.last_mut().expect("pushed above");
        for a in 0..3 {
            g.lo[a][lane] = lo[a];
            g.hi[a][lane] = hi[a];
        }
        g.id[lane] = id;
        g.count[lane] = count;
        g.present |= 1 << lane;
        self.len += 1;
    }
}

/// [`region_bounds8`] for eight boxes of a cut: the squared world distance bound from the
/// cursor to each box, `f32::INFINITY` for boxes that miss the region (unused lanes get
/// arbitrary values: the walk masks them out). The same tests as [`region_bounds8`]'s, on
/// boxes stored whole: each box widened by the slack, its gap from the cursor per axis against
/// the region box's half-width there, the distance scaled down by the same allowance.
#[inline(always)]
fn cut_bounds8(g: &CutGroup, q: &RegionQuery) -> [f32; 8] {
    let reach = (q.hi - q.p).max(q.p - q.lo);
    let mut out = [f32::INFINITY; 8];
    for h in 0..2 {
        let axis = |a: usize| {
            let lo = Vec4::from_slice(&g.lo[a][4 * h..]) - Vec4::splat(q.slack);
            let hi = Vec4::from_slice(&g.hi[a][4 * h..]) + Vec4::splat(q.slack);
            let p = Vec4::splat(q.p[a]);
            let d = (lo - p).max(Vec4::ZERO).max(p - hi);
            (d.cmple(Vec4::splat(reach[a])), d * d)
        };
        lane_bounds([axis(0), axis(1), axis(2)], q.scale_sq).write_to_slice(&mut out[4 * h..]);
    }
    out
}

/// The least `f32` at least `x` (`x` itself when it is one).
#[inline(always)]
fn f32_at_least(x: f64) -> f32 {
    let f = x as f32;
    if f64::from(f) < x { f.next_up() } else { f }
}

/// The greatest `f32` at most `x`, so a lower bound stays one in `f32`.
#[inline(always)]
fn f32_at_most(x: f64) -> f32 {
    let f = x as f32;
    if f64::from(f) > x { f.next_down() } else { f }
}

/// Entries of [`WideStack`] held inline.
const WIDE_STACK_INLINE: usize = 64;

/// The wide traversal's stack: inline for the usual depth, spilling to the heap beyond it.
/// Bounds are the children's `f32` bounds as computed: 12-byte entries, so the inline array
/// that every walk zeroes is three quarters of what `f64` bounds would make it.
struct WideStack {
    inline: [(u32, u32, f32); WIDE_STACK_INLINE],
    len: usize,
    spill: Vec<(u32, u32, f32)>,
}

impl WideStack {
    #[inline]
    fn new() -> Self {
        Self {
            inline: [(0, 0, 0.0); WIDE_STACK_INLINE],
            len: 0,
            spill: Vec::new(),
        }
    }

    #[inline]
    fn push(&mut self, item: (u32, u32, f32)) {
        if self.len < self.inline.len() {
            self.inline[self.len] = item;
            self.len += 1;
        } else {
            self.spill.push(item);
        }
    }

    /// Sorts the inline entries by bound, farthest first (an insertion sort: they are few).
    fn sort_farthest_first(&mut self) {
        let entries = &mut self.inline[..self.len];
        for i in 1..entries.len() {
            let e = entries[i];
            let mut k = i;
            while k > 0 && entries[k - 1].2 < e.2 {
                entries[k] = entries[k - 1];
                k -= 1;
            }
            entries[k] = e;
        }
    }

    #[inline]
    fn pop(&mut self) -> Option<(u32, u32, f32)> {
        if let Some(item) = self.spill.pop() {
            return Some(item);
        }
        if self.len == 0 {
            return None;
        }
        self.len -= 1;
        Some(self.inline[self.len])
    }
}

/// The binary-tree walk behind [`traverse`] for [`Tree`].
#[inline]
fn walk_binary<B, L>(
    tree: &Tree,
    best: &mut f64,
    counters: &mut TraversalCounters,
    mut bound: B,
    mut leaf: L,
) where
    B: FnMut(DVec3, DVec3) -> f64,
    L: FnMut(usize, usize, &mut f64),
{
    let nodes = &tree.nodes;
    let Some(root) = nodes.first() else {
        return;
    };
    let node_box =
        |n: &obvhs::bvh2::node::Bvh2Node| (n.aabb().min.as_dvec3(), n.aabb().max.as_dvec3());
    counters.nodes_visited += 1;
    let (lo, hi) = node_box(root);
    let root_bound = bound(lo, hi);
    if root_bound == f64::INFINITY || root_bound > *best {
        return;
    }
    // A tree of one leaf (a scene of one object) needs no stack, and zeroing one costs more
    // than the rest of the walk.
    if root.is_leaf() {
        counters.exact_tests += root.prim_count as u64;
        leaf(root.first_index as usize, root.prim_count as usize, best);
        return;
    }
    let mut stack = TraversalStack::new();
    stack.push((0, root_bound));
    while let Some((index, node_bound)) = stack.pop() {
        if node_bound > *best {
            continue;
        }
        let node = &nodes[index as usize];
        if node.is_leaf() {
            counters.exact_tests += node.prim_count as u64;
            leaf(node.first_index as usize, node.prim_count as usize, best);
            continue;
        }
        let left = node.first_index;
        let right = left + 1;
        counters.nodes_visited += 2;
        let (l_lo, l_hi) = node_box(&nodes[left as usize]);
        let (r_lo, r_hi) = node_box(&nodes[right as usize]);
        let bl = bound(l_lo, l_hi);
        let br = bound(r_lo, r_hi);
        let keep_l = bl != f64::INFINITY && bl <= *best;
        let keep_r = br != f64::INFINITY && br <= *best;
        match (keep_l, keep_r) {
            (true, true) => {
                if bl <= br {
                    stack.push((right, br));
                    stack.push((left, bl));
                } else {
                    stack.push((left, bl));
                    stack.push((right, br));
                }
            }
            (true, false) => stack.push((left, bl)),
            (false, true) => stack.push((right, br)),
            (false, false) => {}
        }
    }
}

/// Whether two boxes overlap (touching counts).
#[inline]
pub(crate) fn boxes_overlap(a_min: DVec3, a_max: DVec3, b_min: DVec3, b_max: DVec3) -> bool {
    // One mask of all six comparisons and one branch on it: `all() && all()` branches per
    // axis, and in the zone scans and object culls, where the outcome has no pattern, those
    // branches mispredicted about as often as they went either way.
    (a_min.cmple(b_max) & b_min.cmple(a_max)).bitmask() == 0b111
}

/// Whether the whole line `origin + t·dir` (`t` of any sign; `inv_dir` = `1 / dir`) meets a
/// box: one slab test instead of two opposite rays. NaN (0 · ∞ when the origin lies on a slab
/// plane of a flat box) counts as inside the slab, which keeps the test conservative.
#[inline]
pub(crate) fn line_meets_box(origin: DVec3, inv_dir: DVec3, min: DVec3, max: DVec3) -> bool {
    let t0 = (min - origin) * inv_dir;
    let t1 = (max - origin) * inv_dir;
    t0.min(t1).max_element() <= t0.max(t1).min_element()
}

/// Entry parameter of a ray into a box, or infinity when it misses within `[0, t_max]`.
#[inline]
pub(crate) fn ray_box_entry(
    origin: DVec3,
    inv_dir: DVec3,
    t_max: f64,
    min: DVec3,
    max: DVec3,
) -> f64 {
    let t0 = (min - origin) * inv_dir;
    let t1 = (max - origin) * inv_dir;
    // NaN (0 · ∞ when the origin lies on a slab plane of a flat box) is treated as "inside the
    // slab" by min/max, which keeps the test conservative.
    let t_near = t0.min(t1).max_element().max(0.0);
    let t_far = t0.max(t1).min_element().min(t_max);
    if t_near <= t_far {
        t_near
    } else {
        f64::INFINITY
    }
}

/// The dynamic top-level tree over objects' world boxes (`f32`, rounded outwards).
#[derive(Clone, Default)]
pub(crate) struct ObjectTree {
    bvh: Bvh2,
}

impl std::fmt::Debug for ObjectTree {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ObjectTree")
            .field("nodes", &self.bvh.nodes.len())
            .finish()
    }
}

/// Rounds an `f64` box outwards to `f32`, so the `f32` box always contains the `f64` one.
pub(crate) fn outward_f32_box(min: DVec3, max: DVec3) -> Aabb {
    Aabb::new(f32_down(min), f32_up(max))
}

/// `v` rounded down to `f32` componentwise (every component at most the `f64` one).
/// An `f32` box containing the `f64` box `[min, max]`, without branches: rounding to nearest
/// is off by at most half an ulp, and `|v|·2⁻²²` is at least two ulps of `v` (one of the next
/// binade up), so each bound moves past the exact value; `f32::MIN_POSITIVE` covers zero and
/// values too small for the relative step. At most about four ulps looser than
/// [`outward_f32_box`], whose per-coordinate branches mispredict on query positions.
#[inline]
pub(crate) fn outward_f32_box_fast(min: DVec3, max: DVec3) -> (Vec3A, Vec3A) {
    const STEP: f32 = 1.0 / (1u32 << 22) as f32;
    let tiny = Vec3A::splat(f32::MIN_POSITIVE);
    let (lo, hi) = (min.as_vec3a(), max.as_vec3a());
    (lo - lo.abs() * STEP - tiny, hi + hi.abs() * STEP + tiny)
}

pub(crate) fn f32_down(v: DVec3) -> Vec3A {
    Vec3A::new(f32_at_most(v.x), f32_at_most(v.y), f32_at_most(v.z))
}

/// `v` rounded up to `f32` componentwise (every component at least the `f64` one).
pub(crate) fn f32_up(v: DVec3) -> Vec3A {
    Vec3A::new(f32_at_least(v.x), f32_at_least(v.y), f32_at_least(v.z))
}

impl ObjectTree {
    /// Inserts object `slot` with the given world box.
    pub(crate) fn insert(&mut self, slot: u32, aabb: Aabb) {
        self.bvh.insert_primitive(aabb, slot);
    }

    /// Moves object `slot` to a new world box: the leaf is resized and reinserted where it fits
    /// best, which keeps the tree quality without a rebuild.
    pub(crate) fn update(&mut self, slot: u32, aabb: Aabb) {
        self.bvh.move_primitive(aabb, slot);
    }

    /// Removes object `slot`.
    pub(crate) fn remove(&mut self, slot: u32) {
        if self.bvh.nodes.len() <= 1 {
            self.bvh = Bvh2::default();
        } else {
            self.bvh.remove_primitive(slot);
        }
    }

    /// A read-only copy for a snapshot: only the nodes and the slot mapping.
    pub(crate) fn freeze(&self) -> FrozenObjectTree {
        FrozenObjectTree {
            tree: Tree {
                nodes: self.bvh.nodes.clone(),
            },
            slots: self.bvh.primitive_indices.clone(),
        }
    }
}

/// The object tree as published in a snapshot.
#[derive(Debug, Default)]
pub(crate) struct FrozenObjectTree {
    pub tree: Tree,
    /// Object slot of each leaf primitive index.
    pub slots: Vec<u32>,
}

impl FrozenObjectTree {
    /// Whether the box `[min, max]` meets the box around all objects (false for an empty
    /// scene): when it does not, no object's box meets it either.
    pub(crate) fn root_meets(&self, min: DVec3, max: DVec3) -> bool {
        self.tree.nodes.first().is_some_and(|root| {
            boxes_overlap(
                root.aabb().min.as_dvec3(),
                root.aabb().max.as_dvec3(),
                min,
                max,
            )
        })
    }

    /// The largest absolute coordinate of any object's box (0 without objects): the scale of
    /// the rounding in distances computed in world space.
    pub(crate) fn magnitude(&self) -> f64 {
        self.tree.nodes.first().map_or(0.0, |root| {
            f64::from(
                root.aabb()
                    .min
                    .abs()
                    .max(root.aabb().max.abs())
                    .max_element(),
            )
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn face_corners_are_16_bit_up_to_65_536_positions_and_read_back_exactly() {
        let corners = [[0u32, 1, 65_535], [65_535, 7, 0], [3, 65_534, 65_535]];
        let narrow = FaceCorners::new(corners.into_iter(), 65_536);
        assert!(matches!(narrow, FaceCorners::Narrow(_)));
        let mut wide_corners = corners.to_vec();
        wide_corners.push([65_536, 0, 65_535]);
        let wide = FaceCorners::new(wide_corners.iter().copied(), 65_537);
        assert!(matches!(wide, FaceCorners::Wide(_)));
        assert_eq!(narrow.iter().collect::<Vec<_>>(), corners);
        assert_eq!(wide.iter().collect::<Vec<_>>(), wide_corners);
        assert_eq!((narrow.len(), wide.len()), (3, 4));
        assert_eq!((narrow.memory_bytes(), wide.memory_bytes()), (18, 48));
    }

    /// The leaf arrays the queries read (and the oracle too) against the derivation's own
    /// per-triangle and per-vertex lists: each live triangle's face beside it, every vertex
    /// entity once.
    #[test]
    fn leaf_arrays_carry_the_derived_faces_and_vertex_entities() {
        use crate::mesh::{MeshDesc, Positions};
        // A grid of 5×5 quads with a ridge (feature edges and vertices), one degenerate
        // triangle and face ids of its own.
        let n = 6u32;
        let mut positions = Vec::new();
        for j in 0..n {
            for i in 0..n {
                let z = if i == 3 { 0.5 } else { 0.0 };
                positions.extend([i as f32, j as f32, z]);
            }
        }
        let mut triangles = Vec::new();
        for j in 0..n - 1 {
            for i in 0..n - 1 {
                let (a, b, c, d) = (
                    j * n + i,
                    j * n + i + 1,
                    (j + 1) * n + i,
                    (j + 1) * n + i + 1,
                );
                triangles.extend([a, b, d, a, d, c]);
            }
        }
        triangles.extend([0, 1, 1]);
        let face_ids: Vec<u32> = (0..triangles.len() as u32 / 3)
            .map(|t| (t * 7) % 11)
            .collect();
        for ids in [None, Some(face_ids.as_slice())] {
            let mut desc = MeshDesc::new(Positions::packed_f32(&positions), &triangles);
            if let Some(ids) = ids {
                desc = desc.with_face_ids(ids);
            }
            let points: Vec<Vec3> = positions
                .chunks_exact(3)
                .map(|p| Vec3::new(p[0], p[1], p[2]))
                .collect();
            let tris: Vec<[u32; 3]> = triangles
                .chunks_exact(3)
                .map(|t| [t[0], t[1], t[2]])
                .collect();
            let (topology, inputs) = Topology::derive(&desc, &points, &tris).expect("valid");
            let trees = EntityTrees::build(&points, &tris, &topology, &inputs);
            let live = inputs.degenerate.iter().filter(|&&d| !d).count();
            assert_eq!(trees.face_triangles.len(), live);
            assert_eq!(
                live,
                tris.len() - 1,
                "the one degenerate triangle is in no slot"
            );
            for (slot, &t) in trees.face_triangles.iter().enumerate() {
                assert!(!inputs.degenerate[t as usize]);
                assert_eq!(trees.face_elements[slot], inputs.faces[t as usize]);
                assert_eq!(trees.face_corners.get(slot), tris[t as usize]);
            }
            let mut vertices = trees.vertex_points.clone();
            vertices.sort_unstable();
            assert_eq!(vertices, inputs.vertices);
            assert!(!vertices.is_empty(), "the ridge has vertex entities");
        }
    }

    #[test]
    fn bounds_are_lower_bounds() {
        // The point-box bound used by nearest queries never exceeds the distance to any point
        // inside the box; the ray bound never exceeds the parameter of any point of the box hit.
        let min = DVec3::new(-1.0, 0.5, 2.0);
        let max = DVec3::new(1.0, 1.5, 3.0);
        let mut state = 7u64;
        let mut next = || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        for _ in 0..2000 {
            let p = DVec3::new(next() * 8.0 - 4.0, next() * 8.0 - 4.0, next() * 8.0 - 4.0);
            let inside = min + (max - min) * DVec3::new(next(), next(), next());
            let bound = crate::geom::distance_squared_point_aabb(p, min, max);
            assert!(bound <= p.distance_squared(inside) + 1e-12);
            let dir = (inside - p).normalize();
            let t = ray_box_entry(p, dir.recip(), f64::INFINITY, min, max);
            assert!(
                t <= p.distance(inside) + 1e-9,
                "ray bound {t} beyond the point"
            );
        }
    }

    #[test]
    fn outward_rounding_contains_the_f64_box() {
        let min = DVec3::new(1.0e7 + 0.1, -3.3333333333, 0.1);
        let max = DVec3::new(1.0e7 + 0.2, -1.1111111111, 0.2);
        let b = outward_f32_box(min, max);
        assert!((b.min.x as f64) <= min.x && (b.max.x as f64) >= max.x);
        assert!((b.min.y as f64) <= min.y && (b.max.y as f64) >= max.y);
        assert!((b.min.z as f64) <= min.z && (b.max.z as f64) >= max.z);
    }

    #[test]
    fn branch_free_outward_rounding_contains_the_f64_box_and_stays_tight() {
        let mut state = 0x2545_F491_4F6C_DD1Du64;
        let mut next = move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            state
        };
        // Powers of two and their neighbours (binade edges), zeros, subnormals, the f32
        // limits, and random values over many magnitudes, of both signs.
        let mut values = vec![0.0, -0.0, 1e-45, -1e-45, 1e-39, -1e-39, 3.4e38, -3.4e38];
        for k in -130..128 {
            let p = 2f64.powi(k);
            for v in [
                p,
                p * (1.0 + 1e-9),
                p * (1.0 - 1e-9),
                p * (1.0 + 2f64.powi(-24)),
            ] {
                values.extend([v, -v]);
            }
        }
        for _ in 0..20_000 {
            let mantissa = (next() >> 11) as f64 / (1u64 << 53) as f64;
            let exponent = (next() % 80) as i32 - 40;
            let sign = if next() & 1 == 0 { 1.0 } else { -1.0 };
            values.push(sign * mantissa * 2f64.powi(exponent));
        }
        for &v in &values {
            let point = DVec3::splat(v);
            let (lo, hi) = outward_f32_box_fast(point, point);
            assert!(
                (lo.x as f64) <= v && v <= hi.x as f64,
                "{v:e}: [{}, {}]",
                lo.x,
                hi.x
            );
            // Within a few ulps (relative) or of the smallest normal (absolute).
            let loose = 8.0 * f32::EPSILON as f64 * v.abs() + 4.0 * f32::MIN_POSITIVE as f64;
            if v.abs() < 3e38 {
                assert!(
                    v - lo.x as f64 <= loose && hi.x as f64 - v <= loose,
                    "{v:e}"
                );
            }
        }
    }

    #[test]
    fn wide_stack_is_last_in_first_out_across_its_spill() {
        let mut stack = WideStack::new();
        let mut expected = Vec::new();
        // Past the inline capacity, back below it, and past it again.
        for round in 0..3u32 {
            for k in 0..(50 + 40 * round) {
                let item = (round * 1000 + k, k % 4, k as f32 * 0.5);
                stack.push(item);
                expected.push(item);
            }
            for _ in 0..(20 + 10 * round) {
                assert_eq!(stack.pop(), expected.pop());
            }
        }
        while let Some(item) = expected.pop() {
            assert_eq!(stack.pop(), Some(item));
        }
        assert_eq!(stack.pop(), None);
    }

    #[test]
    fn object_tree_insert_move_remove() {
        let mut tree = ObjectTree::default();
        for slot in 0..10u32 {
            let lo = DVec3::splat(slot as f64 * 3.0);
            tree.insert(slot, outward_f32_box(lo, lo + 1.0));
        }
        tree.update(3, outward_f32_box(DVec3::splat(-50.0), DVec3::splat(-49.0)));
        tree.remove(5);
        let frozen = tree.freeze();
        let mut found = Vec::new();
        let mut counters = TraversalCounters::default();
        let mut best = f64::INFINITY;
        traverse(
            &frozen.tree,
            &mut best,
            &mut counters,
            |lo, hi| {
                if boxes_overlap(lo, hi, DVec3::splat(-60.0), DVec3::splat(100.0)) {
                    0.0
                } else {
                    f64::INFINITY
                }
            },
            |first, count, _| found.extend((first..first + count).map(|i| frozen.slots[i])),
        );
        found.sort_unstable();
        assert_eq!(found, vec![0, 1, 2, 3, 4, 6, 7, 8, 9]);
    }
}
#[cfg(test)]
mod wide_tree_tests {
    use super::*;

    #[test]
    fn child_mask_marks_exactly_the_non_empty_children() {
        // Every byte value in every position, and mixed nodes, against the per-byte rule.
        let check = |meta: [u8; 8]| {
            let node = CwBvhNode {
                child_meta: meta,
                ..CwBvhNode::default()
            };
            let want: u32 = (0..8).filter(|&c| meta[c] != 0).map(|c| 1 << c).sum();
            assert_eq!(child_mask(&node), (want, want.count_ones()), "{meta:?}");
        };
        for c in 0..8 {
            for v in 0..=255u8 {
                let mut meta = [0u8; 8];
                meta[c] = v;
                check(meta);
                check(meta.map(|m| if m == 0 { 0x80 } else { m }));
                check(meta.map(|m| if m == 0 { 0xFF } else { m }));
            }
        }
        let mut x = 0x9E37_79B9_7F4A_7C15u64;
        for _ in 0..10_000 {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            // Zero out some bytes so empty and non-empty children mix.
            let holes = (x >> 3) & 0x0101_0101_0101_0101;
            check((x & !(holes * 0xFF)).to_le_bytes());
        }
    }

    fn depth(tree: &WideTree, node: usize) -> usize {
        let n = &tree.nodes[node];
        (0..8)
            .filter(|&c| !n.is_child_empty(c) && !n.is_leaf(c))
            .map(|c| 1 + depth(tree, n.child_node_index(c) as usize))
            .max()
            .unwrap_or(1)
    }

    /// Uniform numbers in [0, 1) from a xorshift sequence seeded with `seed` (not zero).
    fn unit_random(mut state: u64) -> impl FnMut() -> f64 {
        move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64
        }
    }

    /// The region query of a cube of half-size `h` around `p` in a mesh `extent` wide, with
    /// the slack `ObjectFrame::region_query` gives it (unit scale).
    fn cube_query(p: DVec3, h: f64, extent: f32) -> RegionQuery {
        let (lo, hi) = outward_f32_box_fast(p - h, p + h);
        RegionQuery {
            p: p.as_vec3a(),
            lo,
            hi,
            slack: 1e-6 * (p.abs().max_element() as f32 + extent) + f32::MIN_POSITIVE,
            scale_sq: 1.0,
        }
    }

    /// 3 000 boxes up to 0.05 wide with corners uniform in the 10-wide cube at `offset`, in
    /// `f64`; the tree over them (rounded outwards to `f32`) and its leaf order.
    fn scattered_box_tree(
        next: &mut impl FnMut() -> f64,
        offset: DVec3,
    ) -> (Vec<(DVec3, DVec3)>, WideTree, Vec<u32>) {
        let boxes: Vec<(DVec3, DVec3)> = (0..3000)
            .map(|_| {
                let lo = offset + DVec3::new(next(), next(), next()) * 10.0;
                (lo, lo + DVec3::new(next(), next(), next()) * 0.05)
            })
            .collect();
        let f32_boxes = boxes
            .iter()
            .map(|&(lo, hi)| outward_f32_box(lo, hi))
            .collect();
        let (tree, order) = WideTree::build(f32_boxes, mesh_build_params());
        (boxes, tree, order)
    }

    /// A tree over 2 000 random boxes: corners uniform in the cube `spread` wide at `offset`,
    /// sizes uniform up to `size` per axis.
    fn random_box_tree(
        next: &mut impl FnMut() -> f64,
        offset: DVec3,
        spread: f64,
        size: f64,
    ) -> WideTree {
        let boxes = (0..2000)
            .map(|_| {
                let lo = offset + DVec3::new(next(), next(), next()) * spread;
                outward_f32_box(lo, lo + DVec3::new(next(), next(), next()) * size)
            })
            .collect();
        WideTree::build(boxes, mesh_build_params()).0
    }

    /// Child `c`'s box as obvhs decodes it (origin + extent × byte), exact in `f64`.
    fn decoded_child_box(node: &CwBvhNode, c: usize) -> (DVec3, DVec3) {
        let local = node.local_child_aabb(c);
        let extent = node.compute_extent().as_dvec3();
        let origin = Vec3A::from(node.p).as_dvec3();
        (
            origin + local.min.as_dvec3() * extent,
            origin + local.max.as_dvec3() * extent,
        )
    }

    /// A random node of `tree` and one of its child slots, when that slot is not empty.
    fn random_child<'t>(
        tree: &'t WideTree,
        next: &mut impl FnMut() -> f64,
    ) -> Option<(&'t CwBvhNode, usize)> {
        let node = &tree.nodes[(next() * tree.nodes.len() as f64) as usize];
        let c = (next() * 8.0) as usize;
        (!node.is_child_empty(c)).then_some((node, c))
    }

    #[test]
    fn region_walk_bounds_are_lower_bounds_and_culling_keeps_every_box_meeting_the_region() {
        // Boxes scattered far from the origin (so the f32 roundings of the node origins and of
        // the cursor matter); cursors and regions around them. For a box that meets a region,
        // a walk pruned at the exact squared distance from the cursor to that box must still
        // reach it: every node bound on its way is at most that distance, and no node on its
        // way is culled as missing the region.
        let mut next = unit_random(0x9E37_79B9_7F4A_7C15);
        let offset = DVec3::new(1000.0, -500.0, 3.0);
        let (boxes, tree, order) = scattered_box_tree(&mut next, offset);
        let mut slot_of = vec![0usize; boxes.len()];
        for (slot, &primitive) in order.iter().enumerate() {
            slot_of[primitive as usize] = slot;
        }
        let mut checked = 0;
        for _ in 0..300 {
            let p = offset + DVec3::new(next(), next(), next()) * 10.0;
            let h = 0.05 + next() * 0.8;
            let q = cube_query(p, h, 10.0);
            for (j, &(b_lo, b_hi)) in boxes.iter().enumerate() {
                if !boxes_overlap(b_lo, b_hi, p - h, p + h) {
                    continue;
                }
                let mut best = crate::geom::distance_squared_point_aabb(p, b_lo, b_hi);
                let mut reached = false;
                let mut counters = TraversalCounters::default();
                tree.walk_region(&q, &mut best, &mut counters, |first, count, _| {
                    reached |= (first..first + count).contains(&slot_of[j]);
                });
                assert!(
                    reached,
                    "box {j} meets the region around {p} but was not reached"
                );
                checked += 1;
            }
        }
        assert!(checked > 300, "only {checked} boxes met a region");
    }

    #[test]
    fn cuts_hold_every_box_within_their_reach_and_walks_from_them_find_what_root_walks_find() {
        // Boxes far from the origin (f32 roundings matter), cuts of random reach and width
        // around random centres, at world scales below, at and above the mesh's; then regions
        // that the cut covers (circumradius plus the cursor's distance from the centre within
        // the reach): the boxes nearest the cursor among those meeting the region (every one
        // tied at the least distance) are the same from the cut as from the root.
        let mut next = unit_random(0xD1B5_4A32_D192_ED03);
        let offset = DVec3::new(-2000.0, 700.0, 5.0);
        let (boxes, tree, order) = scattered_box_tree(&mut next, offset);
        let mut cut = TreeCutBoxes::default();
        let (mut cuts, mut compared) = (0, 0);
        for round in 0..300 {
            let scale = [1.0, 0.5, 3.0][round % 3];
            let scale_sq = scale * scale;
            let centre = offset + DVec3::new(next(), next(), next()) * 10.0;
            // In local units; the world reach is `scale` times it. Every fourth cut reaches
            // exactly to some box, which must then be in it whatever the roundings.
            let mut reach = 0.05 + next() * 1.5;
            if round % 4 == 3 {
                let (lo, hi) = boxes[(next() * boxes.len() as f64) as usize % boxes.len()];
                let d = crate::geom::distance_squared_point_aabb(centre, lo, hi).sqrt();
                if d > 0.05 && d < 2.0 {
                    reach = d;
                }
            }
            let width = [0.5, 1.0, 2.0, 4.0][(next() * 4.0) as usize % 4];
            let mut counters = TraversalCounters::default();
            if !tree.cut_near(
                centre,
                scale_sq,
                scale_sq * reach * reach,
                (width * reach) as f32,
                &mut counters,
                &mut cut,
            ) {
                continue;
            }
            cuts += 1;
            // Everything under the cut: an unbounded region, every bound zero.
            let all = RegionQuery {
                lo: Vec3A::NEG_INFINITY,
                hi: Vec3A::INFINITY,
                scale_sq: 0.0,
                ..cube_query(centre, 1.0, 10.0)
            };
            let mut under = vec![false; boxes.len()];
            let mut unbounded = f64::INFINITY;
            tree.walk_region_from(
                &all,
                Some(&cut),
                &mut unbounded,
                &mut counters,
                |f, n, _| {
                    for slot in f..f + n {
                        under[order[slot] as usize] = true;
                    }
                },
            );
            for (j, &(lo, hi)) in boxes.iter().enumerate() {
                let d = crate::geom::distance_squared_point_aabb(centre, lo, hi).sqrt();
                assert!(
                    d > reach || under[j],
                    "box {j} lies {d} from the centre, within the reach {reach}, but not in the cut"
                );
            }
            for _ in 0..5 {
                let h = next() * reach / 3f64.sqrt();
                let room = reach - h * 3f64.sqrt();
                let dir = DVec3::new(next() - 0.5, next() - 0.5, next() - 0.5).normalize_or_zero();
                // Now and then a cursor inside a box, whose distance ties at zero.
                let p = if next() < 0.2 {
                    let (lo, hi) = boxes[(next() * boxes.len() as f64) as usize % boxes.len()];
                    (lo + hi) * 0.5
                } else {
                    centre + dir * room * next() * 0.999
                };
                if (p - centre).length() + h * 3f64.sqrt() > reach * 0.999 {
                    continue;
                }
                let q = RegionQuery {
                    scale_sq: (scale_sq as f32) * (1.0 - 1e-6),
                    ..cube_query(p, h, 10.0)
                };
                let nearest = |cut: Option<&TreeCutBoxes>| {
                    let mut best = f64::INFINITY;
                    let mut tied = Vec::new();
                    let mut counters = TraversalCounters::default();
                    tree.walk_region_from(&q, cut, &mut best, &mut counters, |f, n, key| {
                        for slot in f..f + n {
                            let (lo, hi) = boxes[order[slot] as usize];
                            if !boxes_overlap(lo, hi, p - h, p + h) {
                                continue;
                            }
                            let d = crate::geom::distance_squared_point_aabb(p, lo, hi) * scale_sq;
                            if d < *key {
                                *key = d;
                                tied.clear();
                            }
                            if d == *key {
                                tied.push(order[slot]);
                            }
                        }
                    });
                    tied.sort_unstable();
                    (tied, best)
                };
                let from_root = nearest(None);
                let from_cut = nearest(Some(&cut));
                assert_eq!(from_cut, from_root, "cursor {p}, h {h}, cut at {centre}");
                compared += usize::from(!from_root.0.is_empty());
            }
        }
        assert!(
            cuts > 100 && compared > 100,
            "{cuts} cuts, {compared} regions with a box"
        );
    }

    #[test]
    fn region_bounds_of_wide_nodes_are_tight_lower_bounds() {
        // Each lane of `region_bounds8` against the f64 squared distance from the cursor to the
        // child box as obvhs decodes it (origin + extent × byte, exact in f64): never above it,
        // within the slack's widening below it, and infinite exactly when the child box misses
        // the region (up to the slack).
        let mut next = unit_random(0x2545_F491_4F6C_DD1D);
        let offset = DVec3::new(-2000.0, 700.0, 0.5);
        let tree = random_box_tree(&mut next, offset, 4.0, 0.1);
        let mut tested = 0;
        for _ in 0..200 {
            let p = offset + DVec3::new(next(), next(), next()) * 5.0 - 0.5;
            let h = 0.02 + next();
            let q = cube_query(p, h, 4.0);
            let widen = 4.0 * f64::from(q.slack);
            for node in &tree.nodes {
                let bounds = region_bounds8(node, &q);
                for (c, &bound) in bounds.iter().enumerate() {
                    if node.is_child_empty(c) {
                        continue;
                    }
                    let (b_lo, b_hi) = decoded_child_box(node, c);
                    let exact = crate::geom::distance_squared_point_aabb(p, b_lo, b_hi);
                    if boxes_overlap(b_lo, b_hi, p - h, p + h) {
                        assert!(f64::from(bound) <= exact, "{bound} above {exact}");
                        let gap = (exact.sqrt() - widen).max(0.0);
                        assert!(
                            f64::from(bound) >= gap * gap * (1.0 - 1e-4),
                            "{bound} far below {exact}"
                        );
                        tested += 1;
                    } else if !boxes_overlap(b_lo - widen, b_hi + widen, p - h, p + h) {
                        assert!(
                            bound.is_infinite(),
                            "a child box missing the region got {bound}"
                        );
                    }
                }
            }
        }
        assert!(tested > 1000, "only {tested} child boxes met a region");
        // Regions that only touch a child box (the region's face on the box's): never culled.
        for _ in 0..2000 {
            let Some((node, c)) = random_child(&tree, &mut next) else {
                continue;
            };
            let (b_lo, b_hi) = decoded_child_box(node, c);
            let h = 0.05 + next();
            let axis = (next() * 3.0) as usize;
            let mut p = (b_lo + b_hi) * 0.5;
            p[axis] = if next() < 0.5 {
                b_lo[axis] - h
            } else {
                b_hi[axis] + h
            };
            let q = cube_query(p, h, 4.0);
            let bound = f64::from(region_bounds8(node, &q)[c]);
            let exact = crate::geom::distance_squared_point_aabb(p, b_lo, b_hi);
            assert!(bound <= exact, "touching child box: {bound} above {exact}");
        }
    }

    /// The exact entry parameter of the ray `o + t·d`, `t ∈ [0, t_max]`, into the box, in `f64`
    /// (`None` when it misses); the slab test with the direction itself, not its inverse.
    fn exact_ray_entry(o: DVec3, d: DVec3, t_max: f64, lo: DVec3, hi: DVec3) -> Option<f64> {
        let (mut near, mut far) = (0.0f64, t_max);
        for a in 0..3 {
            if d[a] == 0.0 {
                if o[a] < lo[a] || o[a] > hi[a] {
                    return None;
                }
                continue;
            }
            let (t0, t1) = ((lo[a] - o[a]) / d[a], (hi[a] - o[a]) / d[a]);
            near = near.max(t0.min(t1));
            far = far.min(t0.max(t1));
        }
        (near <= far).then_some(near)
    }

    #[test]
    fn folded_ray_entries_of_wide_nodes_are_lower_bounds_of_the_exact_ones() {
        // Each lane of `ray_entries8_folded` against the f64 entry parameter of the ray into the
        // child box as obvhs decodes it: a child the exact ray meets is never culled and its
        // entry is never above the exact one. The rays aim at points on the child boxes'
        // boundaries (grazing faces, edges and corners), from origins near and far, in a mesh
        // far from its frame's origin, so every rounding the slack must cover is exercised.
        let mut next = unit_random(0x51_7CC1_B727_220A);
        let offset = DVec3::new(300.0, -1200.0, 40.0);
        let tree = random_box_tree(&mut next, offset, 6.0, 0.2);
        let extent = 1300.0;
        let mut tested = 0;
        for _ in 0..20_000 {
            let Some((node, c)) = random_child(&tree, &mut next) else {
                continue;
            };
            let (b_lo, b_hi) = decoded_child_box(node, c);
            // A point on the box's boundary: random inside, then up to three coordinates
            // pushed onto a face.
            let mut target = b_lo + (b_hi - b_lo) * DVec3::new(next(), next(), next());
            for a in 0..3 {
                if next() < 0.6 {
                    target[a] = if next() < 0.5 { b_lo[a] } else { b_hi[a] };
                }
            }
            let reach = [0.01, 1.0, 100.0][(next() * 3.0) as usize];
            let o = target
                + DVec3::new(next() - 0.5, next() - 0.5, next() - 0.5).normalize_or(DVec3::X)
                    * reach
                    * (0.1 + next());
            let d = (target - o).normalize();
            let t_max = if next() < 0.5 {
                f64::INFINITY
            } else {
                (target - o).length() * 1.5
            };
            let Some(exact) = exact_ray_entry(o, d, t_max, b_lo, b_hi) else {
                continue;
            };
            let q = RayQuery::new(o, d, t_max, extent);
            if !q.folded {
                continue;
            }
            let entry = ray_entries8_folded(node, &q)[c];
            assert!(
                f64::from(entry) <= exact,
                "ray from {o} along {d}: entry {entry} above the exact {exact} (box {b_lo}..{b_hi})"
            );
            tested += 1;
        }
        assert!(tested > 5000, "only {tested} rays tested");
    }

    #[test]
    fn flat_boxes_still_build_shallow_trees() {
        // Axis-parallel segments along two sides of a square: boxes flat in two axes.
        let mut segments = Vec::new();
        for k in 0..600 {
            let (a, b) = (k as f32 / 600.0, (k + 1) as f32 / 600.0);
            segments.push(Aabb::new(Vec3A::new(a, 0.0, 0.0), Vec3A::new(b, 0.0, 0.0)));
            segments.push(Aabb::new(Vec3A::new(1.0, a, 0.0), Vec3A::new(1.0, b, 0.0)));
        }
        let (tree, order) = WideTree::build(segments.clone(), mesh_build_params());
        assert_eq!(order.len(), segments.len());
        assert!(depth(&tree, 0) <= 8, "depth {}", depth(&tree, 0));
        // Every primitive is reachable through the traversal, exactly once.
        let mut seen = vec![0u32; segments.len()];
        let mut best = f64::INFINITY;
        let mut counters = TraversalCounters::default();
        traverse(
            &tree,
            &mut best,
            &mut counters,
            |_, _| 0.0,
            |first, count, _| {
                for slot in first..first + count {
                    seen[order[slot] as usize] += 1;
                }
            },
        );
        assert!(seen.iter().all(|&n| n == 1));
    }
}
