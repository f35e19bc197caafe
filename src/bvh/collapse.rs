//! Collapsing a binary tree into 8-wide compressed nodes.
//!
//! Each wide node starts from the two children of a binary node and fills its eight slots
//! greedily (see [`open_children`]): a child small enough to fit the free slots as leaves is
//! replaced by them, else the widest child that needs a node of its own is opened, else leaves
//! are split while that pays. This is the greedy collapse of CPU ray tracers plus the packing
//! that keeps the bottom of the tree from filling with nodes of two or three children. The
//! cost-optimal collapse of the compressed-wide-BVH paper (obvhs's `bvh2_to_cwbvh`) keeps a
//! table of seven decisions per binary node (112 MB for a million triangles) and took a
//! sixth of a mesh build's instructions; this one needs two numbers per binary node.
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
/// their leaves. `max_leaf` (1 to 3) bounds the primitives of a leaf child.
pub(crate) fn collapse(bvh2: &Bvh2, max_leaf: u32) -> (Vec<CwBvhNode>, Vec<u32>) {
    let binary = &bvh2.nodes;
    if binary.is_empty() {
        return (Vec::new(), Vec::new());
    }
    let sizes = subtree_sizes(bvh2, max_leaf);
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
            let count = sizes.count[child as usize];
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
    let needs_node = |c: u32| sizes.count[c as usize] > max_leaf;
    loop {
        let free = 8 - n;
        let absorbable = children[..n]
            .iter()
            .position(|&c| needs_node(c) && sizes.cover[c as usize] as usize <= free + 1);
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
                let (cl, cr) = (sizes.count[l] as f32, sizes.count[r] as f32);
                let opened = al * (cl + LEAF_VISIT) + ar * (cr + LEAF_VISIT);
                if opened >= area * (sizes.count[c as usize] as f32 + LEAF_VISIT) {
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
        if sizes.count[i as usize] <= max_leaf {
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

/// Per binary node: the primitives under it, and its cover (see [`open_children`]).
struct Sizes {
    count: Vec<u32>,
    cover: Vec<u32>,
}

/// The [`Sizes`] of every binary node.
fn subtree_sizes(bvh2: &Bvh2, max_leaf: u32) -> Sizes {
    let binary = &bvh2.nodes;
    // Parents before children (depth-first preorder), then sizes from the children up.
    let mut preorder = Vec::with_capacity(binary.len());
    let mut stack = vec![0u32];
    while let Some(i) = stack.pop() {
        preorder.push(i);
        let node = &binary[i as usize];
        if !node.is_leaf() {
            stack.push(node.first_index);
            stack.push(node.first_index + 1);
        }
    }
    let mut count = vec![0u32; binary.len()];
    let mut cover = vec![0u32; binary.len()];
    for &i in preorder.iter().rev() {
        let node = &binary[i as usize];
        let i = i as usize;
        if node.is_leaf() {
            count[i] = node.prim_count;
            cover[i] = 1;
        } else {
            let (l, r) = (node.first_index as usize, node.first_index as usize + 1);
            count[i] = count[l] + count[r];
            cover[i] = if count[i] <= max_leaf {
                1
            } else {
                cover[l].saturating_add(cover[r])
            };
        }
    }
    Sizes { count, cover }
}

#[cfg(test)]
mod tests {
    use glam::Vec3A;
    use obvhs::{BvhBuildParams, aabb::Aabb};

    use crate::bvh::WideTree;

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
            let (tree, order) = WideTree::build(&boxes, BvhBuildParams::fast_build());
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
