//! Collapsing a binary tree into 8-wide compressed nodes.
//!
//! Each wide node starts from the two children of a binary node and fills its eight slots
//! greedily (see [`open_children`]): a child small enough to fit the free slots as leaves is
//! replaced by them, else the widest child that needs a node of its own is opened, else leaves
//! are split while that pays. This is the greedy collapse of CPU ray tracers plus the packing
//! that keeps the bottom of the tree from filling with nodes of two or three children. The
//! cost-optimal collapse of the compressed-wide-BVH paper (obvhs's `bvh2_to_cwbvh`) keeps a
//! table of seven decisions per binary node (112 MB for a million triangles); a mesh build
//! with it took a fifth more instructions (4.2G against 3.5G for a million triangles). This
//! one needs two numbers per binary node.
//!
//! The nodes use obvhs's [`CwBvhNode`] layout and quantization: the node's box corner `p`, a
//! power-of-two step `e` per axis with `255 · e` at least the box extent, and child planes
//! rounded outwards (down for minima, up for maxima), so the decoded child boxes contain the
//! exact ones. Wide nodes are stored depth first, the internal children of a node next to each
//! other in slot order (what [`CwBvhNode::child_node_index`] expects), and the primitives of a
//! node's leaf children next to each other from its `primitive_base_idx`.

use glam::Vec3A;
use obvhs::{aabb::Aabb, bvh2::Bvh2, cwbvh::node::CwBvhNode};

/// Quantization steps per axis of a child plane (one byte).
const STEPS: f32 = 255.0;

/// The cost of visiting a leaf child relative to one exact primitive test.
const LEAF_VISIT: f32 = 1.5;

/// The wide nodes of `bvh2` (built with one primitive per leaf) and the primitive order of
/// their leaves. `max_leaf` (1 to 3) bounds the primitives of a leaf child. `sizes` is working
/// memory, kept by the caller for the next collapse.
pub(crate) fn collapse(
    bvh2: &Bvh2,
    max_leaf: u32,
    sizes: &mut Vec<[u32; 2]>,
) -> (Vec<CwBvhNode>, Vec<u32>) {
    let binary = &bvh2.nodes;
    if binary.is_empty() {
        return (Vec::new(), Vec::new());
    }
    let sizes = subtree_sizes(bvh2, max_leaf, sizes);
    let mut nodes = Vec::with_capacity(binary.len() / 8 + 1);
    nodes.push(CwBvhNode::default());
    let mut order = Vec::with_capacity(bvh2.primitive_indices.len());
    // (wide node to fill, binary node it stands for)
    let mut work = vec![(0u32, 0u32)];
    let mut leaf_stack = Vec::new();
    while let Some((wide, index)) = work.pop() {
        let (children, n) = open_children(bvh2, &sizes, max_leaf, index);
        let node_box = *binary[index as usize].aabb();
        let mut node = quantization(&node_box);
        let rcp_e = step_reciprocals(&node);
        node.primitive_base_idx = order.len() as u32;
        node.child_base_idx = nodes.len() as u32;
        let mut internal = [0u32; 8];
        let mut n_internal = 0;
        let mut primitives = 0u32;
        for (slot, &child) in children[..n].iter().enumerate() {
            let child_box = binary[child as usize].aabb();
            let lo = ((child_box.min - node_box.min) * rcp_e)
                .floor()
                .clamp(Vec3A::ZERO, Vec3A::splat(STEPS));
            let hi = ((child_box.max - node_box.min) * rcp_e)
                .ceil()
                .clamp(Vec3A::ZERO, Vec3A::splat(STEPS));
            node.child_min_x[slot] = lo.x as u8;
            node.child_min_y[slot] = lo.y as u8;
            node.child_min_z[slot] = lo.z as u8;
            node.child_max_x[slot] = hi.x as u8;
            node.child_max_y[slot] = hi.y as u8;
            node.child_max_z[slot] = hi.z as u8;
            let count = sizes.count(child);
            // The binary tree has one primitive per leaf, so a binary leaf is always within
            // `max_leaf` and every larger child can be opened.
            debug_assert!(count <= max_leaf || !binary[child as usize].is_leaf());
            if count <= max_leaf {
                // Offset in the low five bits, the count in unary in the high three.
                let unary = match count {
                    1 => 0b0010_0000,
                    2 => 0b0110_0000,
                    _ => 0b1110_0000,
                };
                node.child_meta[slot] = primitives as u8 | unary;
                primitives += count;
                leaf_primitives(bvh2, child, &mut leaf_stack, &mut order);
            } else {
                node.imask |= 1 << slot;
                node.child_meta[slot] = (24 + slot as u8) | 0b0010_0000;
                internal[n_internal] = child;
                n_internal += 1;
            }
        }
        let base = nodes.len() as u32;
        nodes.resize(nodes.len() + n_internal, CwBvhNode::default());
        nodes[wide as usize] = node;
        // Reversed, so the first internal child's subtree is laid out first.
        for k in (0..n_internal).rev() {
            work.push((base + k as u32, internal[k]));
        }
    }
    (nodes, order)
}

/// The children of the wide node standing for binary node `index`, in tree order, from its
/// two children up to eight:
///
/// 1. A child that would need a wide node of its own (more than `max_leaf` primitives) but
///    whose primitives fit in the free slots as leaves (`cover`: the fewest subtrees of at
///    most `max_leaf` primitives it splits into) is replaced by those leaves: otherwise the
///    bottom of the tree fills with nodes of two or three children.
/// 2. Else the widest child (surface area) that needs a node of its own is opened into its
///    two children.
/// 3. Else a leaf child is split when its two halves, each tested on its own, cost less than
///    the leaf (per visit, a primitive costs 1 and a leaf `LEAF_VISIT`), widest first.
///
/// A binary leaf as the root stands alone.
fn open_children(bvh2: &Bvh2, sizes: &Sizes, max_leaf: u32, index: u32) -> ([u32; 8], usize) {
    let binary = &bvh2.nodes;
    let node = &binary[index as usize];
    let mut children = [0u32; 8];
    if node.is_leaf() {
        children[0] = index;
        return (children, 1);
    }
    children[0] = node.first_index;
    children[1] = node.first_index + 1;
    let mut n = 2;
    let needs_node = |c: u32| sizes.count(c) > max_leaf;
    loop {
        let free = 8 - n;
        let absorbable = children[..n]
            .iter()
            .position(|&c| needs_node(c) && sizes.cover(c) as usize <= free + 1);
        if let Some(k) = absorbable {
            let mut leaves = [0u32; 8];
            let m = leaf_cover(bvh2, sizes, max_leaf, children[k], &mut leaves);
            children.copy_within(k + 1..n, k + m);
            children[k..k + m].copy_from_slice(&leaves[..m]);
            n += m - 1;
            continue;
        }
        if n == 8 {
            break;
        }
        let mut widest: Option<(usize, (bool, f32))> = None;
        for (k, &c) in children[..n].iter().enumerate() {
            let child = &binary[c as usize];
            if child.is_leaf() {
                continue;
            }
            let area = child.aabb().half_area();
            let big = needs_node(c);
            if !big {
                let (l, r) = (child.first_index as usize, child.first_index as usize + 1);
                let (al, ar) = (binary[l].aabb().half_area(), binary[r].aabb().half_area());
                let (cl, cr) = (sizes.count(l as u32) as f32, sizes.count(r as u32) as f32);
                let opened = al * (cl + LEAF_VISIT) + ar * (cr + LEAF_VISIT);
                if opened >= area * (sizes.count(c) as f32 + LEAF_VISIT) {
                    continue;
                }
            }
            let rank = (big, area);
            if widest.is_none_or(|(_, best)| rank > best) {
                widest = Some((k, rank));
            }
        }
        let Some((k, _)) = widest else { break };
        let first = binary[children[k] as usize].first_index;
        children.copy_within(k + 1..n, k + 2);
        children[k] = first;
        children[k + 1] = first + 1;
        n += 1;
    }
    (children, n)
}

/// The subtrees of at most `max_leaf` primitives that binary node `index` splits into (its
/// cover, at most eight), left to right, into `out`; returns how many.
fn leaf_cover(bvh2: &Bvh2, sizes: &Sizes, max_leaf: u32, index: u32, out: &mut [u32; 8]) -> usize {
    let mut stack = [0u32; 16];
    let (mut depth, mut m) = (1, 0);
    stack[0] = index;
    while depth > 0 {
        depth -= 1;
        let i = stack[depth];
        if sizes.count(i) <= max_leaf {
            out[m] = i;
            m += 1;
        } else {
            let first = bvh2.nodes[i as usize].first_index;
            stack[depth] = first + 1;
            stack[depth + 1] = first;
            depth += 2;
        }
    }
    m
}

/// The node's corner and per-axis steps: the least power of two `e` with `255 · e` at least
/// the extent (computed as obvhs computes it).
fn quantization(node_box: &Aabb) -> CwBvhNode {
    let e = ((node_box.max - node_box.min).max(Vec3A::splat(1e-20)) * (1.0 / STEPS))
        .log2()
        .ceil()
        .exp2();
    // A power of two has only exponent bits.
    let exponent = |c: f32| (c.to_bits() >> 23) as u8;
    CwBvhNode {
        p: node_box.min.into(),
        e: [exponent(e.x), exponent(e.y), exponent(e.z)],
        ..CwBvhNode::default()
    }
}

fn step_reciprocals(node: &CwBvhNode) -> Vec3A {
    1.0 / node.compute_extent()
}

/// Appends the primitives under binary node `index` to `order`, left to right.
fn leaf_primitives(bvh2: &Bvh2, index: u32, stack: &mut Vec<u32>, order: &mut Vec<u32>) {
    stack.clear();
    stack.push(index);
    while let Some(i) = stack.pop() {
        let node = &bvh2.nodes[i as usize];
        if node.is_leaf() {
            let first = node.first_index as usize;
            order.extend_from_slice(
                &bvh2.primitive_indices[first..first + node.prim_count as usize],
            );
        } else {
            stack.push(node.first_index + 1);
            stack.push(node.first_index);
        }
    }
}

/// Per binary node: the primitives under it, and its cover (see [`open_children`]). The two
/// numbers of a node sit together, and those of two siblings in one 16-byte block, so the
/// collapse reads both children's with one cache line.
struct Sizes<'a> {
    per_node: &'a [[u32; 2]],
}

impl Sizes<'_> {
    #[inline]
    fn count(&self, node: u32) -> u32 {
        self.per_node[node as usize][0]
    }

    #[inline]
    fn cover(&self, node: u32) -> u32 {
        self.per_node[node as usize][1]
    }
}

/// The [`Sizes`] of every binary node.
///
/// PLOC stores children after their parents, and the reinsertion pass moves only a few nodes,
/// so one pass from the last node to the first finds almost every node's children done:
/// sequential reads, where a depth-first walk chases one child pointer after another through
/// the whole node array (twice as slow at a million triangles). A node is done once its count
/// is set (every subtree holds a primitive). The few nodes above a child stored before its
/// parent are finished by a depth-first walk from the root that enters only unfinished nodes.
/// `per_node` is the memory for them (any previous contents are discarded).
fn subtree_sizes<'a>(bvh2: &Bvh2, max_leaf: u32, per_node: &'a mut Vec<[u32; 2]>) -> Sizes<'a> {
    let binary = &bvh2.nodes;
    let combine = |l: [u32; 2], r: [u32; 2]| {
        let count = l[0] + r[0];
        let cover = if count <= max_leaf {
            1
        } else {
            l[1].saturating_add(r[1])
        };
        [count, cover]
    };
    per_node.clear();
    per_node.resize(binary.len(), [0, 0]);
    for (i, node) in binary.iter().enumerate().rev() {
        if node.is_leaf() {
            per_node[i] = [node.prim_count, 1];
        } else {
            let first = node.first_index as usize;
            let (l, r) = (per_node[first], per_node[first + 1]);
            if l[0] != 0 && r[0] != 0 {
                per_node[i] = combine(l, r);
            }
        }
    }
    // (unfinished node, whether its children are finished)
    let mut stack = Vec::new();
    if per_node.first().is_some_and(|root| root[0] == 0) {
        stack.push((0u32, false));
    }
    while let Some((i, children_done)) = stack.pop() {
        let first = binary[i as usize].first_index as usize;
        if children_done {
            per_node[i as usize] = combine(per_node[first], per_node[first + 1]);
            continue;
        }
        stack.push((i, true));
        for child in [first, first + 1] {
            if per_node[child][0] == 0 {
                stack.push((child as u32, false));
            }
        }
    }
    Sizes { per_node }
}

#[cfg(test)]
mod tests {
    use glam::Vec3A;
    use obvhs::aabb::Aabb;

    use crate::bvh::{WideTree, mesh_build_params};

    /// Boxes of a deterministic pseudo-random scatter (small boxes, some flat or degenerate).
    fn scatter(n: usize) -> Vec<Aabb> {
        let mut state = 0x9E37_79B9_7F4A_7C15u64;
        let mut next = move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 40) as f32 / (1u64 << 24) as f32
        };
        (0..n)
            .map(|k| {
                let c = Vec3A::new(next(), next(), next()) * 10.0;
                let size = if k % 7 == 0 {
                    Vec3A::ZERO
                } else {
                    Vec3A::new(next(), next(), 0.0) * 0.2
                };
                Aabb::new(c, c + size)
            })
            .collect()
    }

    /// Every primitive is in exactly one leaf, leaves hold one to three, internal children are
    /// in range, and every decoded child box contains the boxes of everything under it.
    #[test]
    fn collapsed_trees_cover_every_primitive_once_inside_their_child_boxes() {
        for n in [1, 2, 3, 4, 5, 9, 24, 100, 2000] {
            let boxes = scatter(n);
            let (tree, order) = WideTree::build(boxes.clone(), mesh_build_params());
            assert_eq!(order.len(), n);
            let mut seen = vec![0u32; n];
            // (node, box its parent decoded for it)
            let mut stack = vec![(0usize, None::<Aabb>)];
            while let Some((index, parent_box)) = stack.pop() {
                let node = &tree.nodes[index];
                let extent = node.compute_extent();
                let origin: Vec3A = node.p.into();
                let mut under = Aabb::empty();
                for c in 0..8 {
                    if node.is_child_empty(c) {
                        continue;
                    }
                    let local = node.local_child_aabb(c);
                    let decoded =
                        Aabb::new(local.min * extent + origin, local.max * extent + origin);
                    let tolerance = Vec3A::splat(1e-5 * 10.0);
                    if node.is_leaf(c) {
                        let (start, count) = node.child_primitives(c);
                        assert!((1..=3).contains(&count), "n {n}: leaf of {count}");
                        for &prim in &order[start as usize..(start + count) as usize] {
                            seen[prim as usize] += 1;
                            let b = boxes[prim as usize];
                            // The build pads boxes by 1e-5 of the extent; decoding rounds.
                            assert!(
                                (decoded.min - tolerance).cmple(b.min).all()
                                    && b.max.cmple(decoded.max + tolerance).all(),
                                "n {n}: primitive {prim} {b:?} outside its leaf box {decoded:?}"
                            );
                            under = under.union(&b);
                        }
                    } else {
                        let child = node.child_node_index(c) as usize;
                        assert!(child > index && child < tree.nodes.len(), "n {n}");
                        stack.push((child, Some(decoded)));
                    }
                }
                // A wide child's own box lies in the box its parent decoded for it.
                if let Some(parent) = parent_box {
                    let tolerance = Vec3A::splat(1e-4);
                    assert!((parent.min - tolerance).cmple(origin).all(), "n {n}");
                    if under.min.cmple(under.max).all() {
                        assert!(under.max.cmple(parent.max + tolerance).all(), "n {n}");
                    }
                }
            }
            assert!(seen.iter().all(|&k| k == 1), "n {n}: {seen:?}");
        }
    }
}

#[cfg(test)]
mod shape_tests {
    use glam::Vec3A;
    use obvhs::{
        aabb::Aabb,
        bvh2::{Bvh2, node::Bvh2Node},
        cwbvh::node::CwBvhNode,
    };

    struct Rng(u64);
    impl Rng {
        fn next(&mut self) -> u64 {
            self.0 ^= self.0 << 13;
            self.0 ^= self.0 >> 7;
            self.0 ^= self.0 << 17;
            self.0
        }
        fn f(&mut self) -> f32 {
            (self.next() >> 40) as f32 / (1u64 << 24) as f32
        }
    }

    /// A binary tree with one primitive per leaf of any shape (left or right chains, balanced,
    /// random): `split(n)` picks the left size.
    fn tree(n: u32, boxes: &[Aabb], split: &mut dyn FnMut(u32) -> u32) -> Bvh2 {
        let mut nodes = vec![Bvh2Node::new(Aabb::empty(), 0, 0)];
        // (node, first primitive, count)
        let mut work = vec![(0usize, 0u32, n)];
        let mut order = Vec::new();
        while let Some((i, first, count)) = work.pop() {
            if count == 1 {
                nodes[i] = Bvh2Node::new(boxes[first as usize], 1, first);
                order.push(i);
                continue;
            }
            let l = split(count).clamp(1, count - 1);
            let c = nodes.len();
            nodes.push(Bvh2Node::new(Aabb::empty(), 0, 0));
            nodes.push(Bvh2Node::new(Aabb::empty(), 0, 0));
            nodes[i] = Bvh2Node::new(Aabb::empty(), 0, c as u32);
            work.push((c, first, l));
            work.push((c + 1, first + l, count - l));
        }
        // Refit, children before parents (children have larger indices).
        for i in (0..nodes.len()).rev() {
            if !nodes[i].is_leaf() {
                let f = nodes[i].first_index as usize;
                let b = nodes[f].aabb().union(nodes[f + 1].aabb());
                nodes[i] = Bvh2Node::new(b, 0, f as u32);
            }
        }
        Bvh2 {
            nodes,
            primitive_indices: (0..n).collect(),
            ..Default::default()
        }
    }

    /// The same tree with its sibling pairs stored in a random order (the root stays first), so
    /// that many children sit before their parents, as after obvhs's reinsertion pass.
    fn shuffled(bvh2: &Bvh2, rng: &mut Rng) -> Bvh2 {
        let pairs = (bvh2.nodes.len() - 1) / 2;
        let mut place: Vec<usize> = (0..pairs).collect();
        for k in (1..pairs).rev() {
            place.swap(k, (rng.next() % (k as u64 + 1)) as usize);
        }
        // Pair p (nodes 2p+1, 2p+2) moves to slot place[p].
        let moved = |i: usize| {
            if i == 0 {
                0
            } else {
                2 * place[(i - 1) / 2] + 1 + (i - 1) % 2
            }
        };
        let mut nodes = bvh2.nodes.clone();
        for (i, node) in bvh2.nodes.iter().enumerate() {
            let mut node = *node;
            if !node.is_leaf() {
                node.first_index = moved(node.first_index as usize) as u32;
            }
            nodes[moved(i)] = node;
        }
        Bvh2 {
            nodes,
            primitive_indices: bvh2.primitive_indices.clone(),
            ..Default::default()
        }
    }

    /// Subtree primitive count and cover by plain recursion.
    fn reference_sizes(bvh2: &Bvh2, max_leaf: u32, i: usize) -> [u32; 2] {
        let node = &bvh2.nodes[i];
        if node.is_leaf() {
            return [node.prim_count, 1];
        }
        let f = node.first_index as usize;
        let (l, r) = (
            reference_sizes(bvh2, max_leaf, f),
            reference_sizes(bvh2, max_leaf, f + 1),
        );
        let count = l[0] + r[0];
        [count, if count <= max_leaf { 1 } else { l[1] + r[1] }]
    }

    #[test]
    fn subtree_sizes_do_not_depend_on_the_node_order() {
        let mut rng = Rng(0x0bad_cafe_f00d_1234);
        // One buffer for every round: what a previous tree left in it must not matter.
        let mut buffer = Vec::new();
        for round in 0..200 {
            let n = 1 + (rng.next() % 400) as u32;
            let boxes = random_boxes(n as usize, &mut rng, 10.0, 0.0);
            let mut r2 = Rng(rng.next() | 1);
            let mut split = |c: u32| 1 + (r2.next() % c as u64) as u32;
            let ordered = tree(n, &boxes, &mut split);
            let shuffled = shuffled(&ordered, &mut rng);
            for bvh2 in [&ordered, &shuffled] {
                for max_leaf in 1..=3 {
                    let sizes = super::subtree_sizes(bvh2, max_leaf, &mut buffer);
                    for i in 0..bvh2.nodes.len() {
                        assert_eq!(
                            sizes.per_node[i],
                            reference_sizes(bvh2, max_leaf, i),
                            "round {round} n {n} node {i} max_leaf {max_leaf}"
                        );
                    }
                }
            }
            check(
                &shuffled,
                &boxes,
                3,
                &format!("round {round} n {n} shuffled"),
            );
        }
    }

    fn decoded(node: &CwBvhNode, c: usize) -> Aabb {
        let extent = node.compute_extent();
        let origin: Vec3A = node.p.into();
        let local = node.local_child_aabb(c);
        Aabb::new(local.min * extent + origin, local.max * extent + origin)
    }

    /// Every primitive and node once, leaves of one to `max_leaf` primitives at offsets below
    /// 24, internal children contiguous in slot order, decoded boxes containing exactly what
    /// lies under them (and under their parent's decoded box).
    fn check(bvh2: &Bvh2, boxes: &[Aabb], max_leaf: u32, what: &str) {
        let n = boxes.len();
        let (nodes, order) = super::collapse(bvh2, max_leaf, &mut Vec::new());
        assert_eq!(order.len(), n, "{what}");
        let mut seen = vec![0u32; n];
        let mut node_seen = vec![0u32; nodes.len()];
        let mut stack = vec![(0usize, None::<Aabb>)];
        while let Some((index, parent)) = stack.pop() {
            node_seen[index] += 1;
            let node = &nodes[index];
            let mut prim_end = 0;
            let mut internal = 0;
            for c in 0..8 {
                if node.is_child_empty(c) {
                    continue;
                }
                let d = decoded(node, c);
                if node.is_leaf(c) {
                    let meta = node.child_meta[c];
                    assert!((meta & 31) < 24, "{what}: offset {meta:#b}");
                    let (start, count) = node.child_primitives(c);
                    assert!((1..=max_leaf).contains(&count), "{what}: count {count}");
                    assert!(start >= node.primitive_base_idx);
                    prim_end = prim_end.max(start + count - node.primitive_base_idx);
                    for &p in &order[start as usize..(start + count) as usize] {
                        seen[p as usize] += 1;
                        let b = boxes[p as usize];
                        assert!(
                            d.min.cmple(b.min).all() && b.max.cmple(d.max).all(),
                            "{what}: prim {p} {b:?} outside decoded {d:?}"
                        );
                        if let Some(a) = parent {
                            assert!(
                                a.min.cmple(b.min).all() && b.max.cmple(a.max).all(),
                                "{what}: prim {p} {b:?} outside parent-decoded {a:?}"
                            );
                        }
                    }
                } else {
                    let ci = node.child_node_index(c) as usize;
                    assert_eq!(ci, node.child_base_idx as usize + internal, "{what}");
                    internal += 1;
                    assert!(ci > index && ci < nodes.len(), "{what}");
                    // Every primitive under the child must lie in `d`, checked at its level.
                    stack.push((ci, Some(d)));
                }
            }
            assert!(prim_end <= 24, "{what}");
        }
        assert!(seen.iter().all(|&k| k == 1), "{what}: {seen:?}");
        assert!(
            node_seen.iter().all(|&k| k == 1),
            "{what}: unreachable or shared nodes"
        );
    }

    fn random_boxes(n: usize, rng: &mut Rng, scale: f32, offset: f32) -> Vec<Aabb> {
        (0..n)
            .map(|_| {
                let c = Vec3A::new(rng.f(), rng.f(), rng.f()) * scale + Vec3A::splat(offset);
                let s = Vec3A::new(rng.f(), rng.f(), rng.f()) * scale * 0.01;
                Aabb::new(c, c + s)
            })
            .collect()
    }

    #[test]
    fn every_tree_shape_collapses_into_valid_nodes() {
        let mut rng = Rng(0x1234_5678_9abc_def1);
        for round in 0..400 {
            let n = 1 + (rng.next() % 300) as usize;
            let kind = round % 5;
            let boxes = match kind {
                0 => vec![Aabb::new(Vec3A::ONE, Vec3A::ONE); n],
                1 => random_boxes(n, &mut rng, 1e6, 1e14),
                2 => random_boxes(n, &mut rng, 1e-3, -7.0),
                _ => random_boxes(n, &mut rng, 10.0, 0.0),
            };
            let mut r2 = Rng(rng.next() | 1);
            let shape = round % 4;
            let mut split = |c: u32| match shape {
                0 => 1,     // left chain
                1 => c - 1, // right chain
                2 => c / 2, // balanced
                _ => 1 + (r2.next() % c as u64) as u32,
            };
            let bvh2 = tree(n as u32, &boxes, &mut split);
            for max_leaf in 1..=3 {
                check(
                    &bvh2,
                    &boxes,
                    max_leaf,
                    &format!("round {round} n {n} kind {kind} shape {shape} max_leaf {max_leaf}"),
                );
            }
        }
    }

    #[test]
    fn identical_boxes_build_trees_with_every_primitive_once() {
        use crate::bvh::{WideTree, mesh_build_params};
        for n in [1usize, 2, 7, 8, 9, 25, 1000, 5000] {
            let boxes = vec![Aabb::new(Vec3A::splat(3.0), Vec3A::splat(3.0)); n];
            let (tree, order) = WideTree::build(boxes.clone(), mesh_build_params());
            let mut sorted = order.clone();
            sorted.sort();
            assert_eq!(sorted, (0..n as u32).collect::<Vec<_>>());
            let _ = tree;
        }
    }
}
