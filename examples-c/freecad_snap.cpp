// freecad_snap.cpp: a snapping demo in the spirit of FreeCAD's Draft workbench.
//
//   - A CAD-like model by default (a plate with two round holes and a rib through it: planar
//     faces, circular edges, straight edges that cross); any OBJ/OFF/STL/PLY file given on the
//     command line instead (needs OpenMesh).
//   - A snap toolbar toggled by keys (1 endpoint, 2 midpoint, 3 centre, 4 angle,
//     5 intersection, 6 perpendicular, 7 extension, 8 parallel, 9 near, 0 grid, O ortho and
//     polar, S special points; L = lock, the master switch).
//   - Markers per mode as in Draft: square endpoint, triangle midpoint, circle centre, diamond
//     angle, cross intersection, perpendicular sign, plus extension, "//" parallel, small
//     diamond near, filled square special, square-and-plus ortho/polar; dotted guide lines for
//     extension, parallel, perpendicular, ortho and polar, a dotted circle for centre and angle;
//     a status line with the snap mode and the coordinates.
//   - A polyline tool (Draft's Wire): click to add a point at the snapped position, ENTER or
//     right click to finish. The last point is the snap's reference point (perpendicular,
//     parallel, ortho and polar are measured from it, like Draft's "last point").
//
// Snapping itself is pickcube's snapping C ABI: every frame, pickcube_cursor_snap_ray() with
// the mouse ray, a tolerance of SNAP_RADIUS_PX pixels (converted by pickcube at the cursor's
// depth with the camera's view-projection and viewport, as Draft's snapRange), the last
// polyline point as reference and a working plane (the plate's top, for grid snaps, apparent
// intersections and rays that miss the model). This file only asks pickcube and draws the
// answer; it never computes a snap itself. The holes' circles are passed as exact circles
// (pickcube_cursor_set_edge_circles) and four datum points on the plate as special points
// (pickcube_cursor_set_special_points), drawn as small lilac crosses.
//
// Scripted runs: freecad_snap [MESHFILE] --script FILE [--screenshot out.png] [--print]
//                [--size WxH]. Script commands as in glfw_viewer (camera, mouse, click, drag,
//                zoom, key, frame, print, screenshot) plus `finish` (end the polyline).
//                --print writes one line per mouse move, click and print command:
//                  EVENT -> snap MODE point X Y Z screen PX PY [guide line X0 Y0 Z0 X1 Y1 Z1 |
//                           guide circle CX CY CZ NX NY NZ R]
//                or `EVENT -> snap none`.
#include <pickcube.h>

#include "demo_support.h"
#ifdef PICKCUBE_WITH_OPENMESH
#include "mesh_loader.h"
#endif

#include <GLFW/glfw3.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

namespace {

constexpr unsigned COLOR_MARKER = 0xFF6A00;  // snap marker (unique colour: tests look for it)
constexpr unsigned COLOR_GUIDE = 0xFFFF80;   // dotted guide lines and circles
constexpr unsigned COLOR_SPECIAL = 0xC080FF; // the special points, always shown
constexpr unsigned COLOR_PRESELECT = 0x00FFFF;
constexpr unsigned COLOR_WIRE = 0xFFFFFF;

void check(PickcubeStatus status, const char *what) {
    if (status != PICKCUBE_OK) {
        std::fprintf(stderr, "freecad_snap: %s failed: %s: %s\n", what,
                     pickcube_status_string(status), pickcube_last_error_message());
        std::exit(1);
    }
}

using Vec3 = std::array<double, 3>;

// ---- model --------------------------------------------------------------------------------

struct Model {
    std::vector<float> positions;
    std::vector<uint32_t> triangles, face_ids;
    std::vector<uint32_t> edge_offsets{0}, edge_indices;  // explicit polylines (may be empty)
    std::vector<uint32_t> vertices;                       // explicit vertices (may be empty)
    bool explicit_topology = false;
    unsigned color = 0x8CA0C0;
    // Snapping extras, in mesh coordinates: exact circles of edges known to be circles (a
    // B-rep would have them), and special points (Draft's object SnapPoints).
    std::vector<PickcubeEdgeCircle> circles;
    std::vector<PickcubeVec3d> special_points;

    uint32_t add(double x, double y, double z) {
        positions.insert(positions.end(), {float(x), float(y), float(z)});
        return uint32_t(positions.size() / 3 - 1);
    }
    void quad(uint32_t a, uint32_t b, uint32_t c, uint32_t d, uint32_t face) {
        triangles.insert(triangles.end(), {a, b, c, a, c, d});
        face_ids.insert(face_ids.end(), {face, face});
    }
    void polyline(const std::vector<uint32_t> &points) {
        edge_indices.insert(edge_indices.end(), points.begin(), points.end());
        edge_offsets.push_back(uint32_t(edge_indices.size()));
    }
    size_t edge_count() const { return edge_offsets.size() - 1; }
};

// A box with six quad faces; edges and vertices derived by pickcube.
Model make_box(double x0, double y0, double z0, double x1, double y1, double z1) {
    Model m;
    uint32_t v[8];
    for (int i = 0; i < 8; i++)
        v[i] = m.add(i & 1 ? x1 : x0, i & 2 ? y1 : y0, i & 4 ? z1 : z0);
    m.quad(v[0], v[2], v[3], v[1], 0);  // bottom
    m.quad(v[4], v[5], v[7], v[6], 1);  // top
    m.quad(v[0], v[1], v[5], v[4], 2);  // y0
    m.quad(v[2], v[6], v[7], v[3], 3);  // y1
    m.quad(v[0], v[4], v[6], v[2], 4);  // x0
    m.quad(v[1], v[3], v[7], v[5], 5);  // x1
    // Drawing edges: the 12 box edges.
    const int e[12][2] = {{0, 1}, {2, 3}, {4, 5}, {6, 7}, {0, 2}, {1, 3},
                          {4, 6}, {5, 7}, {0, 4}, {1, 5}, {2, 6}, {3, 7}};
    for (auto &p : e) m.polyline({v[p[0]], v[p[1]]});
    return m;
}

// The plate [0,6] x [0,4] x [0,1] with two through holes of radius 0.6 at (1.5, 2) and
// (4.5, 2). Faces: top 0, bottom 1, sides 2..5, hole walls 6 and 7. Explicit edges: the 12
// plate edges and the 4 hole circles (closed polylines of 32 segments); explicit vertices:
// the 8 corners (so the circles have no spurious end points).
Model make_plate() {
    Model m;
    m.explicit_topology = true;
    const double X = 6, Y = 4, Z = 1, R = 0.6;
    const int N = 32;
    const double hole_x[2] = {1.5, 4.5}, hole_y = 2.0;
    uint32_t c[8];
    for (int i = 0; i < 8; i++) c[i] = m.add(i & 1 ? X : 0, i & 2 ? Y : 0, i & 4 ? Z : 0);
    // Top and bottom: quads around each hole inside its 2x2 cell, plain quads elsewhere.
    struct Rect { double x0, y0, x1, y1; };
    const Rect plain[] = {{0, 0, 0.5, 4},   {2.5, 0, 3.5, 4}, {5.5, 0, 6, 4}, {0.5, 0, 2.5, 1},
                          {0.5, 3, 2.5, 4}, {3.5, 0, 5.5, 1}, {3.5, 3, 5.5, 4}};
    for (int level = 0; level < 2; level++) {
        double z = level ? Z : 0;
        uint32_t face = level ? 0 : 1;
        for (const Rect &r : plain) {
            uint32_t a = m.add(r.x0, r.y0, z), b = m.add(r.x1, r.y0, z), cc = m.add(r.x1, r.y1, z),
                     d = m.add(r.x0, r.y1, z);
            if (level) m.quad(a, b, cc, d, face);
            else m.quad(a, d, cc, b, face);
        }
    }
    std::vector<uint32_t> ring[2][2];  // [hole][level]
    for (int h = 0; h < 2; h++) {
        for (int level = 0; level < 2; level++) {
            double z = level ? Z : 0;
            std::vector<uint32_t> inner, outer;
            for (int k = 0; k < N; k++) {
                double t = 2 * M_PI * k / N, ct = std::cos(t), st = std::sin(t);
                double s = 1.0 / std::fmax(std::fabs(ct), std::fabs(st));
                inner.push_back(m.add(hole_x[h] + R * ct, hole_y + R * st, z));
                outer.push_back(m.add(hole_x[h] + s * ct, hole_y + s * st, z));
            }
            for (int k = 0; k < N; k++) {
                int k1 = (k + 1) % N;
                if (level) m.quad(outer[k], outer[k1], inner[k1], inner[k], 0);
                else m.quad(outer[k], inner[k], inner[k1], outer[k1], 1);
            }
            ring[h][level] = inner;
        }
        for (int k = 0; k < N; k++) {  // the hole wall, facing the axis
            int k1 = (k + 1) % N;
            m.quad(ring[h][0][k], ring[h][1][k], ring[h][1][k1], ring[h][0][k1], 6 + h);
        }
    }
    m.quad(c[0], c[1], c[5], c[4], 2);  // y = 0
    m.quad(c[2], c[6], c[7], c[3], 3);  // y = Y
    m.quad(c[0], c[4], c[6], c[2], 4);  // x = 0
    m.quad(c[1], c[3], c[7], c[5], 5);  // x = X
    const int e[12][2] = {{0, 1}, {2, 3}, {4, 5}, {6, 7}, {0, 2}, {1, 3},
                          {4, 6}, {5, 7}, {0, 4}, {1, 5}, {2, 6}, {3, 7}};
    for (auto &p : e) m.polyline({c[p[0]], c[p[1]]});
    for (int h = 0; h < 2; h++)
        for (int level = 0; level < 2; level++) {
            std::vector<uint32_t> loop = ring[h][level];
            loop.push_back(loop.front());  // a closed loop repeats its first index
            // The polygon's vertices lie on the true circle: give pickcube the exact circle.
            PickcubeEdgeCircle circle{};
            circle.edge = uint32_t(m.edge_count());
            circle.centre = {hole_x[h], hole_y, level ? Z : 0};
            circle.normal = {0, 0, 1};
            circle.radius = R;
            m.circles.push_back(circle);
            m.polyline(loop);
        }
    m.vertices.assign(c, c + 8);
    // Four datum points on the top face (as a part's mounting marks): special snap points.
    m.special_points = {{0.5, 0.5, Z}, {5.5, 0.5, Z}, {0.5, 3.5, Z}, {5.5, 3.5, Z}};
    return m;
}

// ---- snap modes as shown in the toolbar ---------------------------------------------------

// Snap radius in pixels (Draft's snapRange default is 8 px).
constexpr double SNAP_RADIUS_PX = 8;

enum class Marker { Square, Triangle, Circle, Diamond, Cross, Perpendicular, Plus, Parallel, Near,
                    Grid, Special, Ortho };

// What the demo shows for each mode pickcube can return. The --print names have no spaces.
struct ModeInfo {
    uint32_t flag;     // one PICKCUBE_SNAP_* flag
    const char *name;  // status line and --print
    Marker marker;
};

const ModeInfo MODES[] = {
    {PICKCUBE_SNAP_ENDPOINT, "endpoint", Marker::Square},
    {PICKCUBE_SNAP_MIDPOINT, "midpoint", Marker::Triangle},
    {PICKCUBE_SNAP_CENTER, "center", Marker::Circle},
    {PICKCUBE_SNAP_ANGLE, "angle", Marker::Diamond},
    {PICKCUBE_SNAP_INTERSECTION, "intersection", Marker::Cross},
    {PICKCUBE_SNAP_PERPENDICULAR, "perpendicular", Marker::Perpendicular},
    {PICKCUBE_SNAP_EXTENSION, "extension", Marker::Plus},
    {PICKCUBE_SNAP_PARALLEL, "parallel", Marker::Parallel},
    {PICKCUBE_SNAP_NEAR_EDGE, "near-edge", Marker::Near},
    {PICKCUBE_SNAP_NEAR_FACE, "near-face", Marker::Near},
    {PICKCUBE_SNAP_GRID, "grid", Marker::Grid},
    {PICKCUBE_SNAP_SPECIAL, "special", Marker::Special},
    {PICKCUBE_SNAP_ORTHO, "ortho", Marker::Ortho},
    {PICKCUBE_SNAP_POLAR, "polar", Marker::Ortho},
};

const ModeInfo *mode_info(uint32_t flag) {
    for (const ModeInfo &m : MODES)
        if (m.flag == flag) return &m;
    return nullptr;
}

struct ToolbarButton {
    int key;            // GLFW key code
    const char *label;  // toolbar text
    uint32_t flags;     // PICKCUBE_SNAP_* flags it enables
    bool on;
};

// The order follows FreeCAD's snap toolbar; each button enables pickcube snap modes.
std::vector<ToolbarButton> make_toolbar() {
    return {
        {GLFW_KEY_1, "1 END", PICKCUBE_SNAP_ENDPOINT, true},
        {GLFW_KEY_2, "2 MID", PICKCUBE_SNAP_MIDPOINT, true},
        {GLFW_KEY_3, "3 CEN", PICKCUBE_SNAP_CENTER, true},
        {GLFW_KEY_4, "4 ANG", PICKCUBE_SNAP_ANGLE, false},
        {GLFW_KEY_5, "5 INT", PICKCUBE_SNAP_INTERSECTION, true},
        {GLFW_KEY_6, "6 PERP", PICKCUBE_SNAP_PERPENDICULAR, true},
        {GLFW_KEY_7, "7 EXT", PICKCUBE_SNAP_EXTENSION, true},
        {GLFW_KEY_8, "8 PAR", PICKCUBE_SNAP_PARALLEL, false},
        {GLFW_KEY_9, "9 NEAR", PICKCUBE_SNAP_NEAR_EDGE | PICKCUBE_SNAP_NEAR_FACE, true},
        {GLFW_KEY_0, "0 GRID", PICKCUBE_SNAP_GRID, false},
        {GLFW_KEY_O, "O ORT", PICKCUBE_SNAP_ORTHO | PICKCUBE_SNAP_POLAR, false},
        {GLFW_KEY_S, "S SPC", PICKCUBE_SNAP_SPECIAL, true},
    };
}

Vec3 vec(const PickcubeVec3d &v) { return {v.x, v.y, v.z}; }

struct SnapResult {
    bool valid = false;
    const ModeInfo *mode = nullptr;  // the winning mode
    uint32_t index = 0;              // PickcubeSnap::index
    Vec3 point{};
    uint32_t guide = PICKCUBE_SNAP_GUIDE_NONE;
    Vec3 guide_from{}, guide_to{};        // line guide
    Vec3 guide_centre{}, guide_normal{};  // circle guide
    double guide_radius = 0;
};

struct Object {
    Model model;
    PickcubeTransform transform;
    PickcubeMeshId mesh = 0;
    PickcubeObjectId id = 0;
};

struct Demo {
    GLFWwindow *window = nullptr;
    DsCamera camera{};
    PickcubeScene *scene = nullptr;
    PickcubeCursor *cursor = nullptr;
    std::vector<Object> objects;
    std::vector<ToolbarButton> toolbar = make_toolbar();
    bool lock = true;  // FreeCAD's master switch
    double mouse_x = -1, mouse_y = -1;
    bool mouse_inside = false;
    PickcubeHit hover{};
    SnapResult snap;
    std::vector<Vec3> wire;       // the polyline being drawn
    std::vector<std::vector<Vec3>> finished;
    bool print = false;
    bool dragging = false, drag_moved = false;
    int drag_button = 0;
    double drag_x = 0, drag_y = 0;
    std::string model_name = "built-in plate";
    // Working plane (Draft's working plane): z = plane_z, u = +x, grid spacing `grid`.
    double plane_z = 1, grid = 0.5;
    std::vector<Vec3> special_points;  // world positions, drawn always

    // ---- queries --------------------------------------------------------------------------

    bool ray_pick(PickcubeHit &out) {
        if (!mouse_inside) return false;
        double o[3], d[3];
        ds_camera_ray(&camera, mouse_x, mouse_y, o, d);
        PickcubeRay ray{{o[0], o[1], o[2]}, {d[0], d[1], d[2]}, INFINITY};
        PickcubeStatus st = pickcube_cursor_pick_ray(cursor, scene, &ray, &out);
        if (st != PICKCUBE_OK) {
            std::fprintf(stderr, "freecad_snap: pickcube_cursor_pick_ray failed: %s: %s\n",
                         pickcube_status_string(st), pickcube_last_error_message());
            return false;
        }
        return out.kind != PICKCUBE_ENTITY_NONE;
    }

    uint32_t enabled_modes() const {
        uint32_t modes = 0;
        if (lock)
            for (const ToolbarButton &b : toolbar)
                if (b.on) modes |= b.flags;
        return modes;
    }

    // The snap at the mouse, from pickcube's snapping C ABI. Invalid when snapping is off
    // (lock or every mode off) or nothing is within the snap radius.
    SnapResult query_snap() {
        SnapResult r;
        uint32_t modes = enabled_modes();
        if (!mouse_inside || modes == 0) return r;
        PickcubeSnapDesc desc = pickcube_snap_desc_default();
        desc.modes = modes;
        // Pixel tolerance: pickcube converts it to world units at the cursor's depth.
        desc.tolerance = SNAP_RADIUS_PX;
        desc.tolerance_unit = PICKCUBE_TOLERANCE_PIXELS;
        desc.has_camera = 1;
        double view[16], projection[16];
        ds_camera_view(&camera, view);
        ds_camera_projection(&camera, projection);
        ds_mat4_mul(projection, view, desc.view_projection);  // column-major, as OpenGL
        desc.viewport[0] = camera.width;
        desc.viewport[1] = camera.height;
        // Draft's "last point": perpendicular, parallel, ortho and polar start from it.
        if (!wire.empty()) {
            desc.has_reference = 1;
            desc.reference = {wire.back()[0], wire.back()[1], wire.back()[2]};
        }
        // The working plane: grid nodes, apparent intersections, and where a ray that misses
        // the model places the cursor. pickcube also snaps where the ray crosses the plane
        // in front of the surface it meets, and at the ray's closest approaches to nearby
        // edges and centres, so a hole's rim and centre snap although the ray meets the far
        // wall behind them.
        desc.has_working_plane = 1;
        desc.plane_origin = {0, 0, plane_z};
        desc.plane_normal = {0, 0, 1};
        desc.plane_u_axis = {1, 0, 0};
        desc.grid_spacing[0] = desc.grid_spacing[1] = grid;
        desc.polar_step_degrees = 45;  // Draft's polarAngles 90, 45

        double o[3], d[3];
        ds_camera_ray(&camera, mouse_x, mouse_y, o, d);
        PickcubeRay ray{{o[0], o[1], o[2]}, {d[0], d[1], d[2]}, INFINITY};
        PickcubeSnap snap;
        PickcubeStatus st = pickcube_cursor_snap_ray(cursor, scene, &ray, &desc, &snap);
        if (st != PICKCUBE_OK) {
            std::fprintf(stderr, "freecad_snap: pickcube_cursor_snap_ray failed: %s: %s\n",
                         pickcube_status_string(st), pickcube_last_error_message());
            return r;
        }
        if (snap.mode == PICKCUBE_SNAP_NONE) return r;
        r.mode = mode_info(snap.mode);
        if (!r.mode) return r;  // a mode this demo does not know (newer library)
        r.valid = true;
        r.index = snap.index;
        r.point = vec(snap.point);
        r.guide = snap.guide_kind;
        r.guide_from = vec(snap.guide_from);
        r.guide_to = vec(snap.guide_to);
        r.guide_centre = vec(snap.guide_centre);
        r.guide_normal = vec(snap.guide_normal);
        r.guide_radius = snap.guide_radius;
        return r;
    }

    void update() {
        hover = PickcubeHit{};
        ray_pick(hover);
        snap = query_snap();
    }

    // Where a click puts the next polyline point: the snap, else the picked surface point.
    bool placement(Vec3 &p) const {
        if (snap.valid) {
            p = snap.point;
            return true;
        }
        if (hover.kind != PICKCUBE_ENTITY_NONE) {
            p = {hover.point.x, hover.point.y, hover.point.z};
            return true;
        }
        return false;
    }

    // ---- text for --print and the status line -------------------------------------------

    static double tidy(double x) {
        double r = std::floor(x * 1e4 + 0.5) / 1e4;
        return r == 0.0 ? 0.0 : r;
    }

    std::string describe() const {
        if (!snap.valid) return "snap none";
        char buf[512];
        double px = -1, py = -1;
        ds_camera_project(&camera, snap.point.data(), &px, &py);
        int n = std::snprintf(buf, sizeof buf, "snap %s point %.4f %.4f %.4f screen %.1f %.1f",
                              snap.mode->name, tidy(snap.point[0]), tidy(snap.point[1]),
                              tidy(snap.point[2]), px, py);
        const Vec3 &a = snap.guide_from, &b = snap.guide_to, &c = snap.guide_centre,
                   &nn = snap.guide_normal;
        if (snap.guide == PICKCUBE_SNAP_GUIDE_LINE)
            std::snprintf(buf + n, sizeof buf - n, " guide line %.4f %.4f %.4f %.4f %.4f %.4f",
                          tidy(a[0]), tidy(a[1]), tidy(a[2]), tidy(b[0]), tidy(b[1]), tidy(b[2]));
        else if (snap.guide == PICKCUBE_SNAP_GUIDE_CIRCLE)
            std::snprintf(buf + n, sizeof buf - n, " guide circle %.4f %.4f %.4f %.4f %.4f %.4f %.4f",
                          tidy(c[0]), tidy(c[1]), tidy(c[2]), tidy(nn[0]), tidy(nn[1]), tidy(nn[2]),
                          tidy(snap.guide_radius));
        return buf;
    }

    // ---- drawing ----------------------------------------------------------------------------

    void draw_model(const Object &o) {
        const Model &m = o.model;
        auto world = [&](uint32_t i) {
            const float *p = &m.positions[3 * i];
            Vec3 w;
            for (int r = 0; r < 3; r++)
                w[r] = o.transform.m[r] * p[0] + o.transform.m[4 + r] * p[1] +
                       o.transform.m[8 + r] * p[2] + o.transform.m[12 + r];
            return w;
        };
        glBegin(GL_TRIANGLES);
        for (size_t t = 0; t + 2 < m.triangles.size(); t += 3) {
            Vec3 a = world(m.triangles[t]), b = world(m.triangles[t + 1]), c = world(m.triangles[t + 2]);
            double u[3], v[3], n[3];
            for (int i = 0; i < 3; i++) { u[i] = b[i] - a[i]; v[i] = c[i] - a[i]; }
            n[0] = u[1] * v[2] - u[2] * v[1];
            n[1] = u[2] * v[0] - u[0] * v[2];
            n[2] = u[0] * v[1] - u[1] * v[0];
            double l = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
            double k = l > 0 ? 0.45 + 0.55 * std::fabs((0.35 * n[0] - 0.45 * n[1] + 0.82 * n[2]) / l) : 1;
            glColor3d(k * ((m.color >> 16) & 255) / 255.0, k * ((m.color >> 8) & 255) / 255.0,
                      k * (m.color & 255) / 255.0);
            glVertex3dv(a.data());
            glVertex3dv(b.data());
            glVertex3dv(c.data());
        }
        glEnd();
        ds_color(0x1A1A1A);
        glBegin(GL_LINES);
        for (size_t e = 0; e < m.edge_count(); e++)
            for (uint32_t i = m.edge_offsets[e]; i + 1 < m.edge_offsets[e + 1]; i++) {
                glVertex3dv(world(m.edge_indices[i]).data());
                glVertex3dv(world(m.edge_indices[i + 1]).data());
            }
        glEnd();
    }

    void draw_marker(Marker marker, double x, double y) {
        ds_color(COLOR_MARKER);
        switch (marker) {
        case Marker::Square: ds_marker_square(x, y, 7, 2.5); break;
        case Marker::Triangle: ds_marker_triangle(x, y, 8, 2.5); break;
        case Marker::Circle: ds_marker_circle(x, y, 7, 2.5); break;
        case Marker::Diamond: ds_marker_diamond(x, y, 8, 2.5); break;
        case Marker::Cross: ds_marker_cross(x, y, 7, 2.5); break;
        case Marker::Perpendicular: ds_marker_perpendicular(x, y, 8, 2.5); break;
        case Marker::Plus: ds_marker_plus(x, y, 8, 2.5); break;
        case Marker::Parallel: ds_marker_parallel(x, y, 7, 2.5); break;
        case Marker::Near: ds_marker_diamond(x, y, 5, 2); break;
        case Marker::Grid: ds_marker_cross(x, y, 5, 1.5); ds_marker_square(x, y, 5, 1.5); break;
        case Marker::Special: ds_marker_filled_square(x, y, 5); break;
        case Marker::Ortho: ds_marker_plus(x, y, 9, 2); ds_marker_square(x, y, 4.5, 2); break;
        }
    }

    // A dotted circle guide: every other chord of a 72-gon, projected.
    void draw_circle_guide(const Vec3 &c, const Vec3 &n, double radius) {
        // Two unit vectors spanning the circle's plane.
        Vec3 a = std::fabs(n[0]) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
        Vec3 e1 = {n[1] * a[2] - n[2] * a[1], n[2] * a[0] - n[0] * a[2], n[0] * a[1] - n[1] * a[0]};
        double l = std::sqrt(e1[0] * e1[0] + e1[1] * e1[1] + e1[2] * e1[2]);
        if (l <= 0) return;
        for (double &v : e1) v /= l;
        Vec3 e2 = {n[1] * e1[2] - n[2] * e1[1], n[2] * e1[0] - n[0] * e1[2], n[0] * e1[1] - n[1] * e1[0]};
        const int N = 72;
        auto at = [&](int k) {
            double t = 2 * M_PI * k / N;
            Vec3 p;
            for (int i = 0; i < 3; i++) p[i] = c[i] + radius * (std::cos(t) * e1[i] + std::sin(t) * e2[i]);
            return p;
        };
        ds_color(COLOR_GUIDE);
        for (int k = 0; k < N; k += 2) {
            double ax, ay, bx, by;
            Vec3 p = at(k), q = at(k + 1);
            if (ds_camera_project(&camera, p.data(), &ax, &ay) && ds_camera_project(&camera, q.data(), &bx, &by))
                ds_line(ax, ay, bx, by, 1.5);
        }
    }

    void render() {
        int w, h;
        glfwGetFramebufferSize(window, &w, &h);
        camera.width = w;
        camera.height = h;
        glClearColor(0.20f, 0.22f, 0.27f, 1);
        glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
        glEnable(GL_DEPTH_TEST);
        glDisable(GL_LIGHTING);
        glShadeModel(GL_FLAT);
        ds_camera_load_gl(&camera);
        glEnable(GL_POLYGON_OFFSET_FILL);
        glPolygonOffset(1, 1);
        glLineWidth(1.5f);
        for (const Object &o : objects) draw_model(o);
        glDisable(GL_POLYGON_OFFSET_FILL);

        ds_begin_overlay(w, h);
        auto project = [&](const Vec3 &p, double &x, double &y) {
            return ds_camera_project(&camera, p.data(), &x, &y) != 0;
        };
        // Finished and current polylines (Draft's Wire), drawn over the model.
        ds_color(COLOR_WIRE);
        auto draw_wire = [&](const std::vector<Vec3> &pts) {
            for (size_t i = 0; i + 1 < pts.size(); i++) {
                double ax, ay, bx, by;
                if (project(pts[i], ax, ay) && project(pts[i + 1], bx, by)) ds_line(ax, ay, bx, by, 2);
            }
            for (const Vec3 &p : pts) {
                double x, y;
                if (project(p, x, y)) ds_fill_rect(x - 2.5, y - 2.5, 5, 5);
            }
        };
        for (const auto &f : finished) draw_wire(f);
        draw_wire(wire);
        Vec3 next;
        if (!wire.empty() && placement(next)) {  // rubber band to the next point
            double ax, ay, bx, by;
            if (project(wire.back(), ax, ay) && project(next, bx, by)) ds_dotted_line(ax, ay, bx, by, 1.5, 6);
        }
        // Preselection: where the mouse ray meets the model.
        if (hover.kind != PICKCUBE_ENTITY_NONE) {
            double x, y;
            if (project({hover.point.x, hover.point.y, hover.point.z}, x, y)) {
                ds_color(COLOR_PRESELECT);
                ds_fill_rect(x - 1.5, y - 1.5, 3, 3);
            }
        }
        // Special points: always shown (small lilac crosses).
        ds_color(COLOR_SPECIAL);
        for (const Vec3 &p : special_points) {
            double x, y;
            if (project(p, x, y)) ds_marker_cross(x, y, 3.5, 1.5);
        }
        // The snap: guide (dotted line or circle), then the marker of the winning mode.
        if (snap.valid) {
            double ax, ay, bx, by, x, y;
            if (snap.guide == PICKCUBE_SNAP_GUIDE_LINE && project(snap.guide_from, ax, ay) &&
                project(snap.guide_to, bx, by)) {
                ds_color(COLOR_GUIDE);
                ds_dotted_line(ax, ay, bx, by, 1.5, 5);
            } else if (snap.guide == PICKCUBE_SNAP_GUIDE_CIRCLE) {
                draw_circle_guide(snap.guide_centre, snap.guide_normal, snap.guide_radius);
            }
            if (project(snap.point, x, y)) draw_marker(snap.mode->marker, x, y);
        }
        // Toolbar.
        ds_color(0x000000);
        ds_fill_rect(0, 0, w, 34);
        double x = 8;
        for (const ToolbarButton &b : toolbar) {
            double bw = ds_text_width(b.label, 2) + 8;
            ds_color(b.on && lock ? 0x3C78D8 : 0x404040);
            ds_fill_rect(x, 4, bw, 26);
            ds_color(b.on && lock ? 0xFFFFFF : 0x909090);
            ds_text(x + 4, 10, 2, b.label);
            x += bw + 3;
        }
        ds_color(lock ? 0x3CA03C : 0xA03C3C);
        ds_fill_rect(x + 8, 4, 90, 26);
        ds_color(0xFFFFFF);
        ds_text(x + 14, 10, 2, lock ? "L LOCK" : "L OFF");
        // Status line.
        ds_color(0x000000);
        ds_fill_rect(0, h - 52, w, 52);
        ds_color(0xFFFFFF);
        char line[300];
        Vec3 p;
        if (placement(p))
            std::snprintf(line, sizeof line, "%s   X %.3f  Y %.3f  Z %.3f",
                          snap.valid ? snap.mode->name : "no snap", p[0], p[1], p[2]);
        else
            std::snprintf(line, sizeof line, "no snap");
        ds_text(8, h - 46, 2, line);
        std::snprintf(line, sizeof line, "%s   WIRE %zu POINTS   CLICK: ADD POINT  ENTER: FINISH  L: LOCK",
                      model_name.c_str(), wire.size());
        ds_color(0xC0C0C0);
        ds_text(8, h - 24, 2, line);
        ds_end_overlay();
    }

    // ---- events -------------------------------------------------------------------------------

    void key(int k) {
        for (ToolbarButton &b : toolbar)
            if (b.key == k) b.on = !b.on;
        if (k == GLFW_KEY_L) lock = !lock;
        if (k == GLFW_KEY_ENTER || k == GLFW_KEY_KP_ENTER) finish();
        if (k == GLFW_KEY_ESCAPE) {
            if (wire.empty()) glfwSetWindowShouldClose(window, 1);
            wire.clear();
        }
        if (k == GLFW_KEY_BACKSPACE && !wire.empty()) wire.pop_back();
    }

    void click() {
        update();
        Vec3 p;
        if (placement(p)) wire.push_back(p);
        if (print) {
            char head[64];
            std::snprintf(head, sizeof head, "click %.0f %.0f", mouse_x, mouse_y);
            std::printf("%s -> %s\n", head, describe().c_str());
            std::fflush(stdout);
        }
    }

    void finish() {
        if (wire.size() >= 2) finished.push_back(wire);
        wire.clear();
    }
};

Demo *demo_of(GLFWwindow *w) { return static_cast<Demo *>(glfwGetWindowUserPointer(w)); }

void on_key(GLFWwindow *w, int key, int, int action, int) {
    if (action == GLFW_PRESS) demo_of(w)->key(key);
}

void on_move(GLFWwindow *w, double x, double y) {
    Demo *d = demo_of(w);
    if (d->dragging) {
        double dx = x - d->drag_x, dy = y - d->drag_y;
        if (std::fabs(dx) + std::fabs(dy) > 2) d->drag_moved = true;
        if (d->drag_moved) {
            if (d->drag_button == GLFW_MOUSE_BUTTON_MIDDLE) ds_camera_pan(&d->camera, dx, dy);
            else ds_camera_orbit(&d->camera, dx, dy);
            d->drag_x = x;
            d->drag_y = y;
        }
    }
    d->mouse_x = x;
    d->mouse_y = y;
    d->mouse_inside = true;
}

void on_button(GLFWwindow *w, int button, int action, int) {
    Demo *d = demo_of(w);
    if (action == GLFW_PRESS) {
        d->dragging = true;
        d->drag_moved = false;
        d->drag_button = button;
        glfwGetCursorPos(w, &d->drag_x, &d->drag_y);
    } else if (action == GLFW_RELEASE) {
        if (!d->drag_moved && button == GLFW_MOUSE_BUTTON_LEFT) d->click();
        if (!d->drag_moved && button == GLFW_MOUSE_BUTTON_RIGHT) d->finish();
        d->dragging = false;
    }
}

void on_scroll(GLFWwindow *w, double, double dy) { ds_camera_zoom(&demo_of(w)->camera, dy); }

int run_script(Demo &d, const char *path, const char *screenshot) {
    DsScript s;
    if (ds_script_open(&s, path) != 0) {
        std::fprintf(stderr, "freecad_snap: cannot open script %s\n", path);
        return 1;
    }
    auto frame = [&] {
        d.update();
        d.render();
    };
    frame();
    int rc = 0;
    while (rc == 0 && ds_script_next(&s)) {
        std::string cmd = s.argv[0];
        int n = s.argc - 1;
        double a[6] = {0, 0, 0, 0, 0, 0};
        for (int i = 0; i < n && i < 6; i++) a[i] = std::atof(s.argv[i + 1]);
        if (cmd == "camera" && n == 6) {
            d.camera.yaw_degrees = a[0];
            d.camera.pitch_degrees = a[1];
            d.camera.distance = a[2];
            d.camera.target[0] = a[3];
            d.camera.target[1] = a[4];
            d.camera.target[2] = a[5];
        } else if ((cmd == "mouse" || cmd == "click") && n == 2) {
            d.mouse_x = a[0];
            d.mouse_y = a[1];
            d.mouse_inside = true;
            if (cmd == "click") {
                d.click();
            } else {
                d.update();  // a mouse move snaps (and feeds pickcube's hover history)
                if (d.print) std::printf("mouse %s %s -> %s\n", s.argv[1], s.argv[2], d.describe().c_str());
            }
        } else if (cmd == "drag" && n == 3) {
            if (std::strcmp(s.argv[1], "left") == 0) ds_camera_orbit(&d.camera, a[1], a[2]);
            else ds_camera_pan(&d.camera, a[1], a[2]);
        } else if (cmd == "zoom" && n == 1) {
            ds_camera_zoom(&d.camera, a[0]);
        } else if (cmd == "key" && n == 1) {
            int k = ds_key_from_name(s.argv[1]);
            if (k < 0) {
                std::fprintf(stderr, "freecad_snap: %s:%d: unknown key %s\n", path, s.line_number, s.argv[1]);
                rc = 1;
            } else {
                d.key(k);
            }
        } else if (cmd == "finish" && n == 0) {
            d.finish();
        } else if (cmd == "frame" && n <= 1) {
            for (int i = 0; i < (n ? int(a[0]) : 1); i++) frame();
        } else if (cmd == "print" && n == 0) {
            d.update();
            std::printf("print -> %s\n", d.describe().c_str());
        } else if (cmd == "screenshot" && n == 1) {
            frame();
            if (ds_screenshot(s.argv[1], d.camera.width, d.camera.height) != 0) {
                std::fprintf(stderr, "freecad_snap: cannot write %s\n", s.argv[1]);
                rc = 1;
            }
        } else {
            std::fprintf(stderr, "freecad_snap: %s:%d: bad command '%s' with %d arguments\n", path,
                         s.line_number, cmd.c_str(), n);
            rc = 1;
        }
    }
    ds_script_close(&s);
    std::fflush(stdout);
    if (rc) return rc;
    frame();
    if (screenshot) {
        if (ds_screenshot(screenshot, d.camera.width, d.camera.height) != 0) {
            std::fprintf(stderr, "freecad_snap: cannot write %s\n", screenshot);
            return 1;
        }
        std::fprintf(stderr, "freecad_snap: wrote %s (%dx%d)\n", screenshot, d.camera.width, d.camera.height);
    }
    return 0;
}

void add_object(Demo &d, Model model, PickcubeTransform transform) {
    Object o;
    o.model = std::move(model);
    o.transform = transform;
    const Model &m = o.model;
    PickcubeMeshDesc desc = pickcube_mesh_desc_default();
    desc.positions_f32 = m.positions.data();
    desc.position_count = m.positions.size() / 3;
    desc.triangles = m.triangles.data();
    desc.triangle_index_count = m.triangles.size();
    desc.face_ids = m.face_ids.empty() ? nullptr : m.face_ids.data();
    if (m.explicit_topology) {
        desc.edge_offsets = m.edge_offsets.data();
        desc.edge_count = m.edge_count();
        desc.edge_indices = m.edge_indices.data();
        desc.edge_index_count = m.edge_indices.size();
        desc.vertices = m.vertices.data();
        desc.vertex_count = m.vertices.size();
        desc.closed_mode = PICKCUBE_CLOSED_MODE_CLOSED;
    }
    check(pickcube_scene_add_mesh(d.scene, &desc, &o.mesh), "pickcube_scene_add_mesh");
    check(pickcube_scene_add_object(d.scene, o.mesh, &o.transform, d.objects.size(), &o.id),
          "pickcube_scene_add_object");
    d.objects.push_back(std::move(o));
}

void on_error(int code, const char *text) { std::fprintf(stderr, "freecad_snap: GLFW error %d: %s\n", code, text); }

}  // namespace

int main(int argc, char **argv) {
    const char *script = nullptr, *screenshot = nullptr, *mesh_file = nullptr;
    int width = 1024, height = 640;
    Demo d;
    for (int i = 1; i < argc; i++) {
        if (!std::strcmp(argv[i], "--script") && i + 1 < argc) script = argv[++i];
        else if (!std::strcmp(argv[i], "--screenshot") && i + 1 < argc) screenshot = argv[++i];
        else if (!std::strcmp(argv[i], "--print")) d.print = true;
        else if (!std::strcmp(argv[i], "--size") && i + 1 < argc &&
                 std::sscanf(argv[i + 1], "%dx%d", &width, &height) == 2) i++;
        else if (argv[i][0] != '-' && !mesh_file) mesh_file = argv[i];
        else {
            std::fprintf(stderr, "usage: freecad_snap [MESHFILE] [--script FILE] [--screenshot out.png] "
                                 "[--print] [--size WxH]\n");
            return 2;
        }
    }
    if (screenshot && !script) script = "/dev/null";

    check(pickcube_scene_create(&d.scene), "pickcube_scene_create");
    double extent = 6;
    if (mesh_file) {
#ifdef PICKCUBE_WITH_OPENMESH
        LoadedMesh loaded;
        std::string error;
        if (!load_mesh(mesh_file, false, loaded, error)) {
            std::fprintf(stderr, "freecad_snap: %s\n", error.c_str());
            return 1;
        }
        Model m;
        m.positions = loaded.positions;
        m.triangles = loaded.triangles;
        m.face_ids = loaded.face_ids;
        for (auto &e : loaded.polygon_edges) m.polyline({e[0], e[1]});  // drawing only
        add_object(d, std::move(m), pickcube_transform_identity());
        d.model_name = mesh_file;
        float lo[3] = {1e30f, 1e30f, 1e30f}, hi[3] = {-1e30f, -1e30f, -1e30f};
        for (size_t i = 0; i < loaded.positions.size(); i++) {
            lo[i % 3] = std::fmin(lo[i % 3], loaded.positions[i]);
            hi[i % 3] = std::fmax(hi[i % 3], loaded.positions[i]);
        }
        extent = std::sqrt(double(hi[0] - lo[0]) * (hi[0] - lo[0]) + double(hi[1] - lo[1]) * (hi[1] - lo[1]) +
                           double(hi[2] - lo[2]) * (hi[2] - lo[2]));
        for (int k = 0; k < 3; k++) d.camera.target[k] = 0.5 * (lo[k] + hi[k]);
        // Working plane at the model's top, grid a round step of about a twentieth of it.
        d.plane_z = hi[2];
        d.grid = extent > 0 ? std::pow(10.0, std::floor(std::log10(extent / 20))) : 1;
#else
        std::fprintf(stderr, "freecad_snap: built without OpenMesh; mesh files are not supported\n");
        return 1;
#endif
    } else {
        add_object(d, make_plate(), pickcube_transform_identity());
        Model rib = make_box(2.8, -0.5, 0, 3.2, 4.5, 1.5);
        rib.color = 0xB09070;
        add_object(d, std::move(rib), pickcube_transform_identity());
        d.camera.target[0] = 3;
        d.camera.target[1] = 2;
        d.camera.target[2] = 0.5;
    }
    check(pickcube_scene_commit(d.scene), "pickcube_scene_commit");
    PickcubeCursorDesc cd = pickcube_cursor_desc_default();
    cd.pick_distance = 0.01 * extent;
    check(pickcube_cursor_create(&cd, &d.cursor), "pickcube_cursor_create");
    // Snapping extras belong to the cursor: exact circles per mesh, special points per object.
    for (const Object &o : d.objects) {
        const Model &m = o.model;
        if (!m.circles.empty())
            check(pickcube_cursor_set_edge_circles(d.cursor, o.mesh, m.circles.data(), m.circles.size()),
                  "pickcube_cursor_set_edge_circles");
        if (!m.special_points.empty()) {
            check(pickcube_cursor_set_special_points(d.cursor, o.id, m.special_points.data(),
                                                     m.special_points.size()),
                  "pickcube_cursor_set_special_points");
            for (const PickcubeVec3d &p : m.special_points) {
                Vec3 w;
                for (int r = 0; r < 3; r++)
                    w[r] = o.transform.m[r] * p.x + o.transform.m[4 + r] * p.y + o.transform.m[8 + r] * p.z +
                           o.transform.m[12 + r];
                d.special_points.push_back(w);
            }
        }
    }

    glfwSetErrorCallback(on_error);
    if (!glfwInit()) return 1;
    glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 2);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 1);
    glfwWindowHint(GLFW_RESIZABLE, script ? GLFW_FALSE : GLFW_TRUE);
    d.window = glfwCreateWindow(width, height, "pickcube: FreeCAD-style snapping", nullptr, nullptr);
    if (!d.window) {
        glfwTerminate();
        return 1;
    }
    glfwMakeContextCurrent(d.window);
    glfwSwapInterval(script ? 0 : 1);
    glfwSetWindowUserPointer(d.window, &d);
    glfwGetFramebufferSize(d.window, &d.camera.width, &d.camera.height);
    d.camera.yaw_degrees = -70;
    d.camera.pitch_degrees = 40;
    d.camera.distance = 1.5 * extent;
    d.camera.fov_y_degrees = 45;

    int rc = 0;
    if (script) {
        rc = run_script(d, script, screenshot);
    } else {
        glfwSetKeyCallback(d.window, on_key);
        glfwSetCursorPosCallback(d.window, on_move);
        glfwSetMouseButtonCallback(d.window, on_button);
        glfwSetScrollCallback(d.window, on_scroll);
        while (!glfwWindowShouldClose(d.window)) {
            d.update();
            d.render();
            glfwSwapBuffers(d.window);
            glfwPollEvents();
        }
    }
    pickcube_cursor_release(d.cursor);
    pickcube_scene_release(d.scene);
    glfwDestroyWindow(d.window);
    glfwTerminate();
    return rc;
}
