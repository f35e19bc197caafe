//! CGAL 5 `AABB_tree` (the C++ bridge in `cpp/cgal_bridge.cpp`, built by build.rs with
//! `cxx-build` when CGAL is installed).

#[cxx::bridge(namespace = "pcbench")]
mod ffi {
    unsafe extern "C++" {
        include!("pickcube-bench/cpp/cgal_bridge.h");

        type CgalTree;

        fn cgal_build(positions: &[f32], triangles: &[u32]) -> UniquePtr<CgalTree>;
        fn cgal_closest(tree: &CgalTree, x: f64, y: f64, z: f64, triangle: &mut u32) -> f64;
        fn cgal_closest_hint(
            tree: &CgalTree,
            x: f64,
            y: f64,
            z: f64,
            hint_triangle: u32,
            triangle: &mut u32,
        ) -> f64;
        #[allow(clippy::too_many_arguments)]
        fn cgal_ray(
            tree: &CgalTree,
            ox: f64,
            oy: f64,
            oz: f64,
            dx: f64,
            dy: f64,
            dz: f64,
            triangle: &mut u32,
        ) -> f64;
    }
}

use glam::DVec3;

/// A built CGAL tree over one triangle mesh.
pub struct Cgal {
    tree: cxx::UniquePtr<ffi::CgalTree>,
}

impl Cgal {
    /// `AABB_tree::insert` + `build` + `accelerate_distance_queries` over the triangles.
    pub fn build(positions: &[f32], triangles: &[u32]) -> Self {
        Self {
            tree: ffi::cgal_build(positions, triangles),
        }
    }

    /// `closest_point_and_primitive`: (distance, triangle). CGAL has no distance limit.
    pub fn closest(&self, p: DVec3) -> (f64, u32) {
        let mut t = 0;
        let d2 = ffi::cgal_closest(&self.tree, p.x, p.y, p.z, &mut t);
        (d2.sqrt(), t)
    }

    /// The same with the previous triangle as the hint.
    pub fn closest_with_hint(&self, p: DVec3, hint: u32) -> (f64, u32) {
        let mut t = 0;
        let d2 = ffi::cgal_closest_hint(&self.tree, p.x, p.y, p.z, hint, &mut t);
        (d2.sqrt(), t)
    }

    /// `first_intersection`: distance from the origin to the first hit and its triangle.
    pub fn ray(&self, origin: DVec3, direction: DVec3) -> Option<(f64, u32)> {
        let mut t = 0;
        let d = ffi::cgal_ray(
            &self.tree,
            origin.x,
            origin.y,
            origin.z,
            direction.x,
            direction.y,
            direction.z,
            &mut t,
        );
        (d >= 0.0).then_some((d, t))
    }
}
