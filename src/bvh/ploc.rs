//! The binary tree under each wide tree: PLOC (locally-ordered clustering, Meister and
//! Bittner 2018) over boxes sorted by their centres' Morton codes.
//!
//! The same clustering as obvhs's `PlocBuilder` with a search over the 2 nearest neighbours in
//! Morton order (over 1 in the first two passes), producing the same [`Bvh2`] layout (children
//! stored after their parents, the root at index 0, a leaf per box), so obvhs's reinsertion
//! pass and our collapse run on it unchanged. What differs is the sort of the codes: obvhs
//! uses a comparison sort up to 250 000 boxes and a general-purpose radix sort beyond; here a
//! pass by the codes' top 8 bits and radix passes of 11-bit digits within each of its buckets
//! ([`sort_keys`]). With the rest of the clustering written for this one search distance, a
//! million-triangle mesh build takes 7 % fewer instructions (see docs/PERFORMANCE.md). The
//! sort is stable, so boxes with equal codes keep their input order (obvhs's unstable sorts
//! order them arbitrarily: the trees may differ in such ties, and only there).
//!
//! The phases are kept out of line (`#[inline(never)]`; each runs once per tree) so that
//! profiles of mesh builds show them apart.

use glam::DVec3;
use obvhs::{
    aabb::Aabb,
    bvh2::{Bvh2, DEFAULT_MAX_STACK_DEPTH, node::Bvh2Node},
};

/// Neighbours searched on each side in Morton order after the first passes (obvhs's
/// `PlocSearchDistance::VeryLow`; see `mesh_build_params` for why 2).
const SEARCH_DISTANCE: usize = 2;
/// Passes that search one neighbour on each side: the first passes hold the most nodes, and
/// a pair is found faster and agreed on more often with one candidate per side.
const NARROW_PASSES: usize = 2;

/// Working memory of PLOC builds, reused across the trees of a mesh (largest first, so later
/// builds fit in it). The sort's second buffer and the merge offsets, written at scattered
/// places, are replaced by fresh zeroed ones when too small; the others are cleared and
/// reserved (reallocated when too small).
#[derive(Default)]
pub(crate) struct PlocBuffers {
    /// `[Morton code, box index]`, and the radix sort's second buffer.
    keys: Vec<[u64; 2]>,
    scratch: Vec<[u64; 2]>,
    current: Vec<Bvh2Node>,
    next: Vec<Bvh2Node>,
    /// Per node of a pass: the offset of the neighbour it would merge with.
    merge: Vec<i8>,
}

/// Builds the binary tree over `boxes` into `bvh` (its buffers reused): one leaf per box,
/// whose `first_index` is the box's index (`bvh.primitive_indices` is the identity).
///
/// Boxes whose merge costs all tie (equal, evenly spaced boxes) merge one pair per pass, in
/// quadratic time and a chain as deep as the box count, as obvhs's build does: the caller
/// varies each box's padding with its index to break such ties (`WideTree::build_with`).
#[inline(never)]
pub(crate) fn build(buffers: &mut PlocBuffers, bvh: &mut Bvh2, boxes: &[Aabb]) {
    let n = boxes.len();
    let mut indices = std::mem::take(&mut bvh.primitive_indices);
    indices.clear();
    indices.extend(0..n as u32);
    bvh.reset_for_reuse(n, Some(indices));
    if n == 0 {
        return;
    }
    if buffers.scratch.len() < n {
        // Written at scattered places, so it needs a value everywhere first.
        buffers.scratch = vec![[0; 2]; n];
        buffers.merge = vec![0; n];
    }
    morton_keys(boxes, &mut buffers.keys);
    sort_keys(&mut buffers.keys, &mut buffers.scratch[..n]);

    let PlocBuffers {
        keys,
        current,
        next,
        merge,
        ..
    } = buffers;
    // Reserved whole, so that no push reallocates (a copy, and twice the fresh pages).
    current.clear();
    current.reserve(n);
    next.clear();
    next.reserve(n);
    current.extend(
        keys[..n]
            .iter()
            .map(|&[_, i]| Bvh2Node::new(boxes[i as usize], 1, i as u32)),
    );
    // Merged pairs are stored from the end of the node array towards its start, so every
    // node's children come after it and the last pair lands at indices 1 and 2.
    let mut insert = 2 * n - 1;
    let mut passes = 0;
    while current.len() > 1 {
        // Every pass merges at least the cheapest pair, which chose each other: a pass that
        // merged nothing would repeat forever.
        assert!(passes < n, "PLOC pass {passes} of {n} boxes merged nothing");
        let count = current.len();
        let merge = &mut merge[..count];
        if passes < NARROW_PASSES {
            nearest_neighbour_of_one(current, merge);
        } else {
            nearest_neighbour_of_two(current, merge);
        }
        // Nodes that chose each other merge; the others go on to the next pass in order.
        next.clear();
        for index in 0..count {
            let partner = (index as isize + isize::from(merge[index])) as usize;
            if (partner as isize + isize::from(merge[partner])) as usize != index {
                next.push(current[index]);
                continue;
            }
            // Each pair is merged once, at its second node.
            if partner > index {
                continue;
            }
            let (left, right) = (current[index], current[partner]);
            insert -= 2;
            bvh.nodes[insert] = left;
            bvh.nodes[insert + 1] = right;
            next.push(Bvh2Node::new(
                left.aabb().union(right.aabb()),
                0,
                insert as u32,
            ));
        }
        std::mem::swap(current, next);
        passes += 1;
    }
    debug_assert_eq!(insert, 1);
    bvh.nodes[0] = current[0];
    bvh.max_depth = DEFAULT_MAX_STACK_DEPTH.max(passes + 1);
    bvh.children_are_ordered_after_parents = true;
}

/// The cost of merging two nodes: the half surface area of their union.
#[inline(always)]
fn merge_cost(a: &Bvh2Node, b: &Bvh2Node) -> f32 {
    a.aabb().union(b.aabb()).half_area()
}

/// `merge[i]`: −1 or +1, the cheaper of the two neighbours of node `i` (the next one on a tie;
/// the last node takes its predecessor).
#[inline(never)]
fn nearest_neighbour_of_one(nodes: &[Bvh2Node], merge: &mut [i8]) {
    let count = nodes.len();
    let mut previous = f32::INFINITY;
    for i in 0..count - 1 {
        let cost = merge_cost(&nodes[i], &nodes[i + 1]);
        merge[i] = if previous < cost { -1 } else { 1 };
        previous = cost;
    }
    merge[count - 1] = -1;
}

/// `merge[i]`: the offset (−2 … +2) of the cheapest of the nodes within two places of node
/// `i`, the later one on ties. Each pair's cost is computed once, at its first node, and kept
/// for its second.
#[inline(never)]
fn nearest_neighbour_of_two(nodes: &[Bvh2Node], merge: &mut [i8]) {
    const _: () = assert!(SEARCH_DISTANCE == 2);
    let count = nodes.len();
    // Costs of the pairs (i − 2, i), (i − 1, i) and (i − 1, i + 1) seen from node i.
    let (mut back_two, mut back_one, mut ahead_of_previous) =
        (f32::INFINITY, f32::INFINITY, f32::INFINITY);
    for i in 0..count {
        // A neighbour even if no cost compares (NaN boxes): a node never pairs with itself.
        let (mut best, mut best_cost) = (if i + 1 < count { 1i8 } else { -1 }, f32::INFINITY);
        if i >= 2 && back_two <= best_cost {
            (best, best_cost) = (-2, back_two);
        }
        if i >= 1 && back_one <= best_cost {
            (best, best_cost) = (-1, back_one);
        }
        let one = if i + 1 < count {
            merge_cost(&nodes[i], &nodes[i + 1])
        } else {
            f32::INFINITY
        };
        let two = if i + 2 < count {
            merge_cost(&nodes[i], &nodes[i + 2])
        } else {
            f32::INFINITY
        };
        if i + 1 < count && one <= best_cost {
            (best, best_cost) = (1, one);
        }
        if i + 2 < count && two <= best_cost {
            best = 2;
        }
        merge[i] = best;
        // For node i + 1: (i − 1, i + 1) is two back, (i, i + 1) one back.
        back_two = ahead_of_previous;
        back_one = one;
        ahead_of_previous = two;
    }
}

/// `[code, index]` for each box, into `keys` (cleared first): the Morton code of its centre in
/// the boxes' overall extent, 21 bits per axis (the codes of obvhs's `SortPrecision::U64`).
#[inline(never)]
fn morton_keys(boxes: &[Aabb], keys: &mut Vec<[u64; 2]>) {
    let mut total = Aabb::empty();
    for b in boxes {
        total = total.union(b);
    }
    let scale = 1.0 / total.diagonal().as_dvec3();
    let offset = -total.min.as_dvec3() * scale;
    keys.clear();
    keys.extend(boxes.iter().enumerate().map(|(i, b)| {
        let unit = b.center().as_dvec3() * scale + offset;
        [morton_code(unit), i as u64]
    }));
}

/// The 63-bit Morton code of a point in the unit cube: its coordinates scaled to 21 bits
/// (truncated, and clamped to the cube: a centre on the overall box's upper face, possible
/// only for a box flat there, would scale to 2²¹) with their bits interleaved, x lowest.
fn morton_code(unit: DVec3) -> u64 {
    let p = unit * f64::from(1u32 << 21);
    let cell = |v: f64| (v as u32).min(0x1f_ffff);
    spread_bits(cell(p.x)) | spread_bits(cell(p.y)) << 1 | spread_bits(cell(p.z)) << 2
}

/// The low 21 bits of `a`, bit `k` moved to bit `3k`.
fn spread_bits(a: u32) -> u64 {
    let mut x = u64::from(a) & 0x1f_ffff;
    x = (x | x << 32) & 0x1f_0000_0000_ffff;
    x = (x | x << 16) & 0x1f_0000_ff00_00ff;
    x = (x | x << 8) & 0x100f_00f0_0f00_f00f;
    x = (x | x << 4) & 0x10c3_0c30_c30c_30c3;
    x = (x | x << 2) & 0x1249_2492_4924_9249;
    x
}

/// Sorts `keys` by code, stably (the indices are in input order, so that is the order of the
/// `[code, index]` pairs), using `scratch` (as long) as the second buffer.
///
/// A first pass distributes the keys by the code's top 8 bits; each of those 256 buckets is
/// then sorted on its own by the remaining 55 bits, in 11-bit digits from the lowest. A
/// single pass over 2 048 buckets of the whole array waits on memory (every bucket's next
/// slot on its own page, far more than the address translation caches hold); a bucket of a
/// million keys' first pass is about 64 KB, so its passes run in the core's caches.
#[inline(never)]
fn sort_keys(keys: &mut [[u64; 2]], scratch: &mut [[u64; 2]]) {
    let n = keys.len();
    if n < RADIX_MIN {
        keys.sort_unstable();
        return;
    }
    let mut next = [0u32; TOP_BUCKETS];
    for k in keys.iter() {
        next[top_digit(k[0])] += 1;
    }
    counts_to_starts(&mut next);
    let starts = next;
    scatter_by(keys, scratch, &mut next, top_digit);
    // Bucket `b` now spans `starts[b]` up to `next[b]`.
    let mut counts = vec![[0u32; BUCKETS]; LOW_DIGITS];
    for (&start, &end) in starts.iter().zip(&next) {
        let range = start as usize..end as usize;
        let (bucket, out) = (&mut scratch[range.clone()], &mut keys[range]);
        if bucket.len() < BUCKET_RADIX_MIN {
            bucket.sort_unstable();
            out.copy_from_slice(bucket);
        } else if sort_low_digits(bucket, out, &mut counts) {
            out.copy_from_slice(bucket);
        }
    }
}

/// Sorts `from` by the code's low 55 bits, stably, in 11-bit digits from the lowest, through
/// `to` (as long); `counts` is working memory. Returns whether the result is in `from` (else
/// it is in `to`).
fn sort_low_digits<'a>(
    mut from: &'a mut [[u64; 2]],
    mut to: &'a mut [[u64; 2]],
    counts: &mut [[u32; BUCKETS]],
) -> bool {
    for c in counts.iter_mut() {
        c.fill(0);
    }
    // All digits' counts in one pass over the keys.
    for k in from.iter() {
        for (d, c) in counts.iter_mut().enumerate() {
            c[digit(k[0], d)] += 1;
        }
    }
    let n = from.len();
    let mut in_from = true;
    for (d, c) in counts.iter_mut().enumerate() {
        // A digit that every key shares leaves the order as it is.
        if c[digit(from[0][0], d)] as usize == n {
            continue;
        }
        counts_to_starts(c);
        scatter_by(from, to, c, |code| digit(code, d));
        std::mem::swap(&mut from, &mut to);
        in_from = !in_from;
    }
    in_from
}

/// Turns per-digit key counts into each digit's first slot in the sorted order.
#[inline(always)]
fn counts_to_starts(counts: &mut [u32]) {
    let mut start = 0;
    for slot in counts {
        let count = *slot;
        *slot = start;
        start += count;
    }
}

/// Moves each key of `from` to `to` at the next slot of its digit (`next`: each digit's first
/// slot, advanced as keys land, so it ends at the digit's last slot plus one), keeping the
/// order of keys that share a digit.
#[inline(always)]
fn scatter_by(
    from: &[[u64; 2]],
    to: &mut [[u64; 2]],
    next: &mut [u32],
    digit_of: impl Fn(u64) -> usize,
) {
    for &k in from {
        let slot = &mut next[digit_of(k[0])];
        to[*slot as usize] = k;
        *slot += 1;
    }
}

/// Bits per digit of the buckets' passes: 2 048 counters per digit, five digits for the 55
/// bits below the top 8.
const DIGIT_BITS: u32 = 11;
const BUCKETS: usize = 1 << DIGIT_BITS;
const LOW_BITS: u32 = 55;
const LOW_DIGITS: usize = LOW_BITS.div_ceil(DIGIT_BITS) as usize;
const TOP_BUCKETS: usize = 1 << (63 - LOW_BITS);
/// Below this many keys the whole array is sorted by comparison: the first pass's and the
/// buckets' counters cost more than they save.
const RADIX_MIN: usize = 4096;
/// Below this many keys a bucket of the first pass is sorted by comparison: its five digits'
/// 10 240 counters, cleared and summed, cost about what a comparison sort of that many keys
/// does (of 512, 1 024, 2 048 and 4 096, the fewest instructions for the 100k and 1M torus
/// builds).
const BUCKET_RADIX_MIN: usize = 1024;

#[inline(always)]
fn top_digit(code: u64) -> usize {
    (code >> LOW_BITS) as usize
}

/// Digit `d` of the low 55 bits of `code` (the last digit holds their top 11 bits).
#[inline(always)]
fn digit(code: u64, d: usize) -> usize {
    ((code >> (d as u32 * DIGIT_BITS)) as usize) & (BUCKETS - 1)
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3A;

    fn random_boxes(n: usize, seed: u64) -> Vec<Aabb> {
        let mut s = seed;
        let mut next = move || {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (s >> 40) as f32 / (1u64 << 24) as f32
        };
        (0..n)
            .map(|_| {
                let c = Vec3A::new(next(), next(), next()) * 100.0;
                let h = Vec3A::new(next(), next(), next()) * 0.5 + 0.01;
                Aabb::new(c - h, c + h)
            })
            .collect()
    }

    #[test]
    fn radix_sort_orders_keys_as_a_stable_sort_does() {
        let check = |keys: Vec<[u64; 2]>, what: &str| {
            let mut expected = keys.clone();
            expected.sort_by_key(|k| k[0]);
            let mut sorted = keys;
            let mut scratch = vec![[0; 2]; sorted.len()];
            sort_keys(&mut sorted, &mut scratch);
            assert_eq!(sorted, expected, "{what}");
        };
        let random_codes = |n: usize, seed: u64, code: &dyn Fn(u64, u64) -> u64| {
            let mut s = seed;
            (0..n as u64)
                .map(|i| {
                    s = s.wrapping_mul(6364136223846793005).wrapping_add(1);
                    [code(s >> 1, i), i]
                })
                .collect::<Vec<_>>()
        };
        for (n, seed) in [
            (5000, 1u64),
            (70_000, 2),
            (RADIX_MIN, 3),
            (RADIX_MIN - 1, 4),
        ] {
            // Many ties in one top bucket, a few crowded top buckets (sorted by every low
            // digit, an odd number of passes), and codes spread over all of them.
            let mixed =
                |r: u64, i: u64| r & [0x7ff, u64::MAX >> 6, u64::MAX >> 1][(i % 3) as usize];
            check(random_codes(n, seed, &mixed), &format!("mixed, n = {n}"));
        }
        // One bucket sorted by two digit passes (its result lands back in the buffer it
        // started in and is copied out), and ties below the radix sort's minimum.
        let two_digits = |r: u64, _| (r & 0x3f_ffff) | 3 << LOW_BITS;
        check(random_codes(5000, 5, &two_digits), "one bucket, two digits");
        let few = |r: u64, _| r % 7;
        check(
            random_codes(RADIX_MIN - 1, 6, &few),
            "ties, comparison sort",
        );
        check(
            random_codes(3 * BUCKET_RADIX_MIN, 7, &few),
            "ties, small buckets",
        );
        // Every digit shared: nothing moves.
        check(random_codes(5000, 8, &|_, _| 42), "every digit shared");
    }

    #[test]
    fn morton_codes_interleave_the_coordinates_bits() {
        assert_eq!(spread_bits(0b1011), 0b1_000_001_001);
        assert_eq!(spread_bits(0x1f_ffff), 0x1249_2492_4924_9249);
        let top = morton_code(DVec3::splat(1.0 - 1e-12));
        assert_eq!(top, (1u64 << 63) - 1);
        assert_eq!(
            morton_code(DVec3::ONE),
            top,
            "the upper face stays in the top cell"
        );
        assert_eq!(morton_code(DVec3::new(0.5, 0.0, 0.0)), 1 << 60);
        assert_eq!(morton_code(DVec3::new(0.0, 0.0, 0.5)), 1 << 62);
    }

    /// Checks the tree obvhs's reinsertion and our collapse expect: every node's children after
    /// it and in bounds, every box in exactly one leaf, parents' boxes holding their children.
    fn check_tree(bvh: &Bvh2, boxes: &[Aabb]) {
        let n = boxes.len();
        assert_eq!(bvh.nodes.len(), 2 * n - 1);
        let mut seen = vec![false; n];
        let mut stack = vec![0usize];
        let mut reached = 0;
        while let Some(i) = stack.pop() {
            reached += 1;
            let node = &bvh.nodes[i];
            if node.prim_count > 0 {
                assert_eq!(node.prim_count, 1);
                let p = bvh.primitive_indices[node.first_index as usize] as usize;
                assert!(!seen[p], "box {p} in two leaves");
                seen[p] = true;
                assert_eq!(node.aabb(), &boxes[p]);
                continue;
            }
            let c = node.first_index as usize;
            assert!(c > i && c + 1 < bvh.nodes.len(), "children of {i} at {c}");
            for child in [c, c + 1] {
                let b = bvh.nodes[child].aabb();
                assert!(node.aabb().min.cmple(b.min).all() && b.max.cmple(node.aabb().max).all());
                stack.push(child);
            }
        }
        assert_eq!(reached, 2 * n - 1);
        assert!(seen.iter().all(|&s| s));
        // Traversals size their stacks by the recorded depth.
        let mut depth = 0;
        let mut levels = vec![(0usize, 1usize)];
        while let Some((i, d)) = levels.pop() {
            depth = depth.max(d);
            let node = &bvh.nodes[i];
            if node.prim_count == 0 {
                let c = node.first_index as usize;
                levels.extend([(c, d + 1), (c + 1, d + 1)]);
            }
        }
        assert!(
            bvh.max_depth >= depth,
            "max_depth {} < depth {depth}",
            bvh.max_depth
        );
    }

    #[test]
    fn trees_hold_every_box_once_with_children_after_parents() {
        let mut buffers = PlocBuffers::default();
        let mut bvh = Bvh2::default();
        // Largest first, as a mesh's trees are built: later builds reuse the buffers.
        for (n, seed) in [(9000, 7), (1, 8), (2, 9), (3, 10), (17, 11), (4097, 12)] {
            let boxes = random_boxes(n, seed);
            build(&mut buffers, &mut bvh, &boxes);
            check_tree(&bvh, &boxes);
        }
        // All boxes equal: every merge cost ties.
        let boxes = vec![Aabb::new(Vec3A::ZERO, Vec3A::ONE); 300];
        build(&mut buffers, &mut bvh, &boxes);
        check_tree(&bvh, &boxes);
    }

    #[test]
    fn trees_equal_obvhs_ploc_builds_where_no_morton_codes_tie() {
        use obvhs::ploc::{PlocBuilder, PlocSearchDistance, SortPrecision};
        let lattice: Vec<Aabb> = {
            // Equal boxes on a shuffled integer lattice: merge costs tie everywhere.
            let mut cells: Vec<(u64, Vec3A)> = (0..2000u64)
                .map(|i| {
                    let c = Vec3A::new((i % 13) as f32, (i / 13 % 11) as f32, (i / 143) as f32);
                    (i.wrapping_mul(0x9E37_79B9_7F4A_7C15), c)
                })
                .collect();
            cells.sort_by_key(|&(k, _)| k);
            cells
                .iter()
                .map(|&(_, c)| Aabb::new(c - 0.25, c + 0.25))
                .collect()
        };
        let mut cases: Vec<Vec<Aabb>> = [2, 3, 17, 1000, RADIX_MIN + 1, 20_000]
            .iter()
            .enumerate()
            .map(|(k, &n)| random_boxes(n, 40 + k as u64))
            .collect();
        cases.push(lattice);
        let mut buffers = PlocBuffers::default();
        for boxes in &cases {
            let mut ours = Bvh2::default();
            build(&mut buffers, &mut ours, boxes);
            let mut theirs = Bvh2::default();
            PlocBuilder::new().build_with_bvh(
                &mut theirs,
                PlocSearchDistance::VeryLow,
                boxes,
                (0..boxes.len() as u32).collect(),
                SortPrecision::U64,
                // obvhs's `search_depth_threshold`: passes searching one neighbour.
                2,
            );
            let fields = |b: &Bvh2| -> Vec<_> {
                b.nodes
                    .iter()
                    .map(|n| (n.min, n.max, n.prim_count, n.first_index))
                    .collect()
            };
            assert_eq!(fields(&ours), fields(&theirs), "{} boxes", boxes.len());
            assert_eq!(ours.max_depth, theirs.max_depth);
            assert_eq!(ours.primitive_indices, theirs.primitive_indices);
        }
    }

    #[test]
    fn neighbour_choices_are_the_cheapest_within_reach() {
        let boxes = random_boxes(400, 5);
        let nodes: Vec<Bvh2Node> = boxes
            .iter()
            .enumerate()
            .map(|(i, b)| Bvh2Node::new(*b, 1, i as u32))
            .collect();
        for (reach, choose) in [
            (
                1usize,
                nearest_neighbour_of_one as fn(&[Bvh2Node], &mut [i8]),
            ),
            (2, nearest_neighbour_of_two),
        ] {
            let mut merge = vec![0i8; nodes.len()];
            choose(&nodes, &mut merge);
            for i in 0..nodes.len() {
                let lo = i.saturating_sub(reach);
                let hi = (i + reach).min(nodes.len() - 1);
                let cheapest = (lo..=hi)
                    .filter(|&j| j != i)
                    .map(|j| merge_cost(&nodes[i], &nodes[j]))
                    .fold(f32::INFINITY, f32::min);
                let j = (i as isize + isize::from(merge[i])) as usize;
                assert_ne!(j, i);
                assert!((lo..=hi).contains(&j));
                assert_eq!(
                    merge_cost(&nodes[i], &nodes[j]),
                    cheapest,
                    "node {i}, reach {reach}"
                );
            }
        }
    }
}
