// C++ side of the CGAL anchor of `pickcube-bench anchors` (bridge declared in src/cgal.rs).
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>

#include "rust/cxx.h"

namespace pcbench {

// A CGAL 5 AABB_tree over a triangle soup (Simple_cartesian<double>, AABB_triangle_primitive),
// with accelerate_distance_queries() (the internal KD-tree of reference points).
struct CgalTree {
  struct Impl;
  std::unique_ptr<Impl> impl;
  CgalTree();
  ~CgalTree();
};

// Builds the tree from packed float xyz positions and index triples.
std::unique_ptr<CgalTree> cgal_build(rust::Slice<const float> positions,
                                     rust::Slice<const uint32_t> triangles);

// closest_point_and_primitive(q): returns the squared distance, writes the triangle index.
double cgal_closest(const CgalTree& tree, double x, double y, double z, uint32_t& triangle);

// Same, with the previous answer (closest point of `hint_triangle` to the query) as the hint.
double cgal_closest_hint(const CgalTree& tree, double x, double y, double z,
                         uint32_t hint_triangle, uint32_t& triangle);

// first_intersection(ray): the distance from the origin to the first hit (< 0 when the ray
// misses), writes the triangle index.
double cgal_ray(const CgalTree& tree, double ox, double oy, double oz, double dx, double dy,
                double dz, uint32_t& triangle);

}  // namespace pcbench
