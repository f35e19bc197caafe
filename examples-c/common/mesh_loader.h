// mesh_loader.h: reads OBJ, OFF, STL and PLY files with OpenMesh into the arrays that
// pickcube_scene_add_mesh() takes. Shared by openmesh_pick.cpp and freecad_snap.cpp.
//
// Polygon faces stay topological faces: each polygon is triangulated as a fan and all of its
// triangles get the polygon's index as face id, so a quad or an n-gon picks as one face.
// STL files only hold triangles; for them (or with derive_faces) no face ids are passed and
// pickcube groups adjacent coplanar triangles into faces itself.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

struct LoadedMesh {
    std::vector<float> positions;       // x, y, z per vertex (OpenMesh vertex order)
    std::vector<uint32_t> triangles;    // 3 indices per triangle
    std::vector<uint32_t> face_ids;     // one per triangle; empty = let pickcube derive faces
    std::vector<std::array<uint32_t, 2>> polygon_edges;  // polygon boundary edges (drawing)
    size_t polygon_count = 0;
    size_t largest_polygon = 0;         // most corners of any polygon
};

// Returns true on success; on failure `error` says why.
bool load_mesh(const std::string &path, bool derive_faces, LoadedMesh &out, std::string &error);
