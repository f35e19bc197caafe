// CGAL 5 AABB_tree closest-point and ray queries for `pickcube-bench anchors`.
#include "pickcube-bench/cpp/cgal_bridge.h"

#include <cmath>
#include <vector>

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Simple_cartesian.h>

namespace pcbench {
namespace {
typedef CGAL::Simple_cartesian<double> K;
typedef K::Point_3 Point;
typedef K::Vector_3 Vector;
typedef K::Triangle_3 Triangle;
typedef K::Ray_3 Ray;
typedef K::Segment_3 Segment;
typedef std::vector<Triangle>::const_iterator Iterator;
typedef CGAL::AABB_triangle_primitive<K, Iterator> Primitive;
typedef CGAL::AABB_traits<K, Primitive> Traits;
typedef CGAL::AABB_tree<Traits> Tree;
}  // namespace

struct CgalTree::Impl {
  std::vector<Triangle> triangles;
  Tree tree;
};

CgalTree::CgalTree() : impl(new Impl) {}
CgalTree::~CgalTree() = default;

std::unique_ptr<CgalTree> cgal_build(rust::Slice<const float> positions,
                                     rust::Slice<const uint32_t> triangles) {
  std::unique_ptr<CgalTree> out(new CgalTree);
  auto& soup = out->impl->triangles;
  const std::size_t n = triangles.size() / 3;
  soup.reserve(n);
  auto p = [&](uint32_t i) {
    return Point(positions[3 * i], positions[3 * i + 1], positions[3 * i + 2]);
  };
  for (std::size_t t = 0; t < n; ++t) {
    soup.emplace_back(p(triangles[3 * t]), p(triangles[3 * t + 1]), p(triangles[3 * t + 2]));
  }
  out->impl->tree.insert(soup.begin(), soup.end());
  out->impl->tree.build();
  out->impl->tree.accelerate_distance_queries();
  return out;
}

double cgal_closest(const CgalTree& tree, double x, double y, double z, uint32_t& triangle) {
  const Point q(x, y, z);
  const auto pp = tree.impl->tree.closest_point_and_primitive(q);
  triangle = static_cast<uint32_t>(pp.second - tree.impl->triangles.begin());
  return CGAL::squared_distance(q, pp.first);
}

double cgal_closest_hint(const CgalTree& tree, double x, double y, double z,
                         uint32_t hint_triangle, uint32_t& triangle) {
  const Point q(x, y, z);
  const auto& soup = tree.impl->triangles;
  const Iterator hint_it = soup.begin() + hint_triangle;
  // The hint: the previous triangle and a point of it.
  const Tree::Point_and_primitive_id hint(hint_it->vertex(0), hint_it);
  const auto pp = tree.impl->tree.closest_point_and_primitive(q, hint);
  triangle = static_cast<uint32_t>(pp.second - soup.begin());
  return CGAL::squared_distance(q, pp.first);
}

double cgal_ray(const CgalTree& tree, double ox, double oy, double oz, double dx, double dy,
                double dz, uint32_t& triangle) {
  const Point o(ox, oy, oz);
  const Ray ray(o, Vector(dx, dy, dz));
  const auto hit = tree.impl->tree.first_intersection(ray);
  if (!hit) return -1.0;
  triangle = static_cast<uint32_t>(hit->second - tree.impl->triangles.begin());
  if (const Point* p = boost::get<Point>(&hit->first)) {
    return std::sqrt(CGAL::squared_distance(o, *p));
  }
  if (const Segment* s = boost::get<Segment>(&hit->first)) {
    const double a = CGAL::squared_distance(o, s->source());
    const double b = CGAL::squared_distance(o, s->target());
    return std::sqrt(a < b ? a : b);
  }
  return -1.0;
}

}  // namespace pcbench
