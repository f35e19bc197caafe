// openmesh_pick.cpp: pick queries on your own mesh files.
//
// Loads an OBJ, OFF, STL or PLY file with OpenMesh (polygon faces become topological faces:
// a quad or an n-gon picks as one face), builds a pickcube scene with one object, and answers
// queries given after the file name or, when there are none, as lines on stdin:
//
//   pick X Y Z               best entity in the pick cube around (X, Y, Z)
//   ray OX OY OZ DX DY DZ    desktop-style ray pick
//   all X Y Z                every entity in the pick cube, best first
//
// One line per result, e.g.
//   pick 1.05 1 1 -> vertex 6 point 1 1 1 distance 0.05
//
// Usage: openmesh_pick [--distance D] [--filter vefi] [--priority topology|nearest]
//                      [--sphere] [--derive-faces] FILE [QUERY ...]
#include <pickcube.h>

#include "mesh_loader.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

namespace {

[[noreturn]] void fail(PickcubeStatus status, const char *what) {
    std::fprintf(stderr, "openmesh_pick: %s failed: %s: %s\n", what,
                 pickcube_status_string(status), pickcube_last_error_message());
    std::exit(1);
}

void check(PickcubeStatus status, const char *what) {
    if (status != PICKCUBE_OK) fail(status, what);
}

const char *kind_name(uint32_t kind) {
    switch (kind) {
    case PICKCUBE_ENTITY_VERTEX: return "vertex";
    case PICKCUBE_ENTITY_EDGE: return "edge";
    case PICKCUBE_ENTITY_FACE: return "face";
    case PICKCUBE_ENTITY_INTERIOR: return "interior";
    default: return "none";
    }
}

// Rounds away float noise (-0 and 1e-17) so that printed results are stable.
double tidy(double v) {
    double r = std::round(v * 1e6) / 1e6;
    return r == 0.0 ? 0.0 : r;
}

std::string vec(const PickcubeVec3d &v) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "%.6g %.6g %.6g", tidy(v.x), tidy(v.y), tidy(v.z));
    return buf;
}

std::string describe(const PickcubeHit &hit) {
    if (hit.kind == PICKCUBE_ENTITY_NONE) return "none";
    char buf[64];
    std::string s = kind_name(hit.kind);
    std::snprintf(buf, sizeof buf, " %u", hit.element);
    s += buf;
    if (hit.kind == PICKCUBE_ENTITY_FACE || hit.kind == PICKCUBE_ENTITY_INTERIOR) {
        std::snprintf(buf, sizeof buf, " triangle %u", hit.triangle);
        s += buf;
    }
    if (hit.kind == PICKCUBE_ENTITY_EDGE) {
        std::snprintf(buf, sizeof buf, " t %.6g", tidy(hit.edge_parameter));
        s += buf;
    }
    s += " point " + vec(hit.point);
    if (hit.kind == PICKCUBE_ENTITY_FACE || hit.kind == PICKCUBE_ENTITY_INTERIOR)
        s += " normal " + vec(hit.normal);
    std::snprintf(buf, sizeof buf, " distance %.6g", tidy(hit.distance));
    return s + buf;
}

struct Picker {
    PickcubeScene *scene = nullptr;
    PickcubeCursor *cursor = nullptr;
    std::vector<PickcubeHit> hits;

    // Runs one query; returns false (with a message) for a malformed one.
    bool run(const std::vector<std::string> &words) {
        std::vector<double> n;
        for (size_t i = 1; i < words.size(); i++) {
            char *end = nullptr;
            double v = std::strtod(words[i].c_str(), &end);
            if (end == words[i].c_str() || *end) {
                std::fprintf(stderr, "openmesh_pick: '%s' is not a number\n", words[i].c_str());
                return false;
            }
            n.push_back(v);
        }
        std::string echo;
        for (const auto &w : words) echo += (echo.empty() ? "" : " ") + w;
        const std::string &cmd = words[0];
        PickcubeHit hit;
        if (cmd == "pick" && n.size() == 3) {
            PickcubeStatus st = pickcube_cursor_pick(cursor, scene, {n[0], n[1], n[2]}, &hit);
            if (st != PICKCUBE_OK) return report_error(st, echo);
            std::printf("%s -> %s\n", echo.c_str(), describe(hit).c_str());
        } else if (cmd == "ray" && n.size() == 6) {
            PickcubeRay ray{{n[0], n[1], n[2]}, {n[3], n[4], n[5]}, INFINITY};
            PickcubeStatus st = pickcube_cursor_pick_ray(cursor, scene, &ray, &hit);
            if (st != PICKCUBE_OK) return report_error(st, echo);
            std::printf("%s -> %s\n", echo.c_str(), describe(hit).c_str());
        } else if (cmd == "all" && n.size() == 3) {
            PickcubeVec3d p{n[0], n[1], n[2]};
            size_t count = 0;
            PickcubeStatus st = pickcube_cursor_pick_all(cursor, scene, p, nullptr, 0, &count);
            if (st != PICKCUBE_OK) return report_error(st, echo);
            hits.resize(count ? count : 1);
            st = pickcube_cursor_pick_all(cursor, scene, p, hits.data(), hits.size(), &count);
            if (st != PICKCUBE_OK) return report_error(st, echo);
            if (count == 0) std::printf("%s -> none\n", echo.c_str());
            for (size_t i = 0; i < count; i++)
                std::printf("%s [%zu/%zu] -> %s\n", echo.c_str(), i + 1, count,
                            describe(hits[i]).c_str());
        } else {
            std::fprintf(stderr,
                         "openmesh_pick: bad query '%s' (pick X Y Z | ray OX OY OZ DX DY DZ | "
                         "all X Y Z)\n",
                         echo.c_str());
            return false;
        }
        return true;
    }

    // A rejected query (NaN, zero direction, ...) is reported and the session goes on.
    bool report_error(PickcubeStatus st, const std::string &echo) {
        std::printf("%s -> error %s: %s\n", echo.c_str(), pickcube_status_string(st),
                    pickcube_last_error_message());
        return true;
    }
};

void usage() {
    std::fprintf(stderr,
                 "usage: openmesh_pick [--distance D] [--filter vefi] "
                 "[--priority topology|nearest] [--sphere] [--derive-faces] FILE [QUERY ...]\n"
                 "queries: pick X Y Z | ray OX OY OZ DX DY DZ | all X Y Z "
                 "(on the command line, or one per line on stdin)\n");
    std::exit(2);
}

}  // namespace

int main(int argc, char **argv) {
    PickcubeCursorDesc desc = pickcube_cursor_desc_default();
    double distance = -1.0;  // default: 1% of the bounding-box diagonal
    bool derive_faces = false;
    int i = 1;
    for (; i < argc && argv[i][0] == '-' && argv[i][1] == '-'; i++) {
        std::string opt = argv[i];
        if (opt == "--distance" && i + 1 < argc) {
            distance = std::atof(argv[++i]);
        } else if (opt == "--filter" && i + 1 < argc) {
            desc.filter = 0;
            for (const char *c = argv[++i]; *c; c++) {
                switch (*c) {
                case 'v': desc.filter |= PICKCUBE_FILTER_VERTEX; break;
                case 'e': desc.filter |= PICKCUBE_FILTER_EDGE; break;
                case 'f': desc.filter |= PICKCUBE_FILTER_FACE; break;
                case 'i': desc.filter |= PICKCUBE_FILTER_INTERIOR; break;
                default: usage();
                }
            }
        } else if (opt == "--priority" && i + 1 < argc) {
            std::string p = argv[++i];
            if (p == "topology") desc.priority = PICKCUBE_PRIORITY_TOPOLOGY;
            else if (p == "nearest") desc.priority = PICKCUBE_PRIORITY_NEAREST;
            else usage();
        } else if (opt == "--sphere") {
            desc.shape = PICKCUBE_SHAPE_SPHERE;
        } else if (opt == "--derive-faces") {
            derive_faces = true;
        } else {
            usage();
        }
    }
    if (i >= argc) usage();
    const std::string path = argv[i++];

    LoadedMesh loaded;
    std::string error;
    if (!load_mesh(path, derive_faces, loaded, error)) {
        std::fprintf(stderr, "openmesh_pick: %s\n", error.c_str());
        return 1;
    }
    const size_t vertex_count = loaded.positions.size() / 3;
    std::fprintf(stderr, "openmesh_pick: %s: %zu vertices, %zu polygons (up to %zu corners), "
                 "%zu triangles, faces %s\n",
                 path.c_str(), vertex_count, loaded.polygon_count, loaded.largest_polygon,
                 loaded.triangles.size() / 3,
                 loaded.face_ids.empty() ? "derived (coplanar groups)" : "= polygons");

    Picker picker;
    check(pickcube_scene_create(&picker.scene), "pickcube_scene_create");
    PickcubeMeshDesc mesh = pickcube_mesh_desc_default();
    mesh.positions_f32 = loaded.positions.data();
    mesh.position_count = vertex_count;
    mesh.triangles = loaded.triangles.data();
    mesh.triangle_index_count = loaded.triangles.size();
    mesh.face_ids = loaded.face_ids.empty() ? nullptr : loaded.face_ids.data();
    PickcubeMeshId mesh_id = 0;
    check(pickcube_scene_add_mesh(picker.scene, &mesh, &mesh_id), "pickcube_scene_add_mesh");
    PickcubeObjectId object = 0;
    check(pickcube_scene_add_object(picker.scene, mesh_id, nullptr, 1, &object),
          "pickcube_scene_add_object");
    check(pickcube_scene_commit(picker.scene), "pickcube_scene_commit");

    if (distance < 0) {
        float lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
        for (size_t v = 0; v < vertex_count; v++)
            for (int k = 0; k < 3; k++) {
                lo[k] = std::fmin(lo[k], loaded.positions[3 * v + k]);
                hi[k] = std::fmax(hi[k], loaded.positions[3 * v + k]);
            }
        double d2 = 0;
        for (int k = 0; k < 3 && vertex_count; k++) d2 += double(hi[k] - lo[k]) * (hi[k] - lo[k]);
        distance = d2 > 0 ? 0.01 * std::sqrt(d2) : 0.01;
    }
    desc.pick_distance = distance;
    check(pickcube_cursor_create(&desc, &picker.cursor), "pickcube_cursor_create");

    int bad = 0;
    if (i < argc) {
        // Queries on the command line: a command word starts each one.
        std::vector<std::string> words;
        for (; i <= argc; i++) {
            bool is_command = i == argc || std::isalpha(static_cast<unsigned char>(argv[i][0]));
            if (is_command && !words.empty()) {
                bad += !picker.run(words);
                words.clear();
            }
            if (i < argc) words.push_back(argv[i]);
        }
    } else {
        std::string line;
        while (std::getline(std::cin, line)) {
            auto hash = line.find('#');
            if (hash != std::string::npos) line.resize(hash);
            std::istringstream in(line);
            std::vector<std::string> words;
            for (std::string w; in >> w;) words.push_back(w);
            if (!words.empty()) bad += !picker.run(words);
        }
    }
    pickcube_cursor_release(picker.cursor);
    pickcube_scene_release(picker.scene);
    return bad ? 2 : 0;
}
