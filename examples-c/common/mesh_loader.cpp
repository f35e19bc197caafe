// mesh_loader.cpp: see mesh_loader.h.
#include "mesh_loader.h"

// OpenMesh wants its IO header before the mesh kernel. Its property code trips GCC 12's
// -Wmaybe-uninitialized when inlined (a false positive in /usr/include/OpenMesh); silence it
// for this file only.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/Mesh/PolyMesh_ArrayKernelT.hh>

#include <algorithm>
#include <cctype>

namespace {
using PolyMesh = OpenMesh::PolyMesh_ArrayKernelT<>;

std::string lower_extension(const std::string &path) {
    auto dot = path.find_last_of('.');
    std::string ext = dot == std::string::npos ? "" : path.substr(dot + 1);
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return ext;
}
}  // namespace

bool load_mesh(const std::string &path, bool derive_faces, LoadedMesh &out, std::string &error) {
    const std::string ext = lower_extension(path);
    if (ext != "obj" && ext != "off" && ext != "stl" && ext != "ply") {
        error = path + ": unsupported extension '." + ext + "' (use .obj, .off, .stl or .ply)";
        return false;
    }
    PolyMesh mesh;
    OpenMesh::IO::Options options;
    if (!OpenMesh::IO::read_mesh(mesh, path, options)) {
        error = path + ": OpenMesh could not read the file";
        return false;
    }
    if (mesh.n_vertices() == 0) {
        error = path + ": no vertices were read (is the file empty or malformed?)";
        return false;
    }
    out = LoadedMesh{};
    out.positions.reserve(mesh.n_vertices() * 3);
    for (auto vh : mesh.vertices()) {
        const auto &p = mesh.point(vh);
        out.positions.insert(out.positions.end(), {p[0], p[1], p[2]});
    }
    // STL has no polygons, only triangles: let pickcube group coplanar ones into faces.
    const bool polygon_faces = !derive_faces && ext != "stl";
    uint32_t polygon = 0;
    for (auto fh : mesh.faces()) {
        std::vector<uint32_t> corners;
        for (auto vh : mesh.fv_range(fh)) corners.push_back(static_cast<uint32_t>(vh.idx()));
        if (corners.size() < 3) continue;
        out.largest_polygon = std::max(out.largest_polygon, corners.size());
        // A fan from the first corner: exact for convex polygons (the usual CAD export).
        for (size_t i = 1; i + 1 < corners.size(); i++) {
            out.triangles.insert(out.triangles.end(), {corners[0], corners[i], corners[i + 1]});
            if (polygon_faces) out.face_ids.push_back(polygon);
        }
        polygon++;
    }
    out.polygon_count = polygon;
    for (auto eh : mesh.edges()) {
        auto heh = mesh.halfedge_handle(eh, 0);
        out.polygon_edges.push_back({static_cast<uint32_t>(mesh.from_vertex_handle(heh).idx()),
                                     static_cast<uint32_t>(mesh.to_vertex_handle(heh).idx())});
    }
    return true;
}
