/*
 * glfw_viewer.c: an interactive pickcube viewer (C99, GLFW, OpenGL 2.1 fixed function).
 *
 *   - Desktop mode: the mouse casts a ray (pickcube_cursor_pick_ray) every frame.
 *   - VR mode: a 3D cursor moved with the keys (pickcube_cursor_pick at its position), as a
 *     hand or a 3D mouse would move it; the pick cube is drawn around it.
 *   - The picked vertex (magenta square), edge (cyan) or face (yellow) is highlighted.
 *   - Filter, priority, shape and pick distance are toggled by keys; the cursor's coherence
 *     statistics (pickcube_cursor_stats) are shown on screen.
 *   - Two of the objects move, so dynamic picking (transform-only updates) is visible.
 *
 * Keys:  TAB desktop/VR   arrows, PAGE_UP/PAGE_DOWN (or W A S D Q E) move the 3D cursor
 *        1 2 3 4 toggle vertex/edge/face/interior in the filter   P priority   C cube/sphere
 *        PLUS/MINUS pick distance   M motion on/off   R reset camera and statistics
 *        H help   ESCAPE quit
 * Mouse: left drag orbit, right drag pan, wheel zoom, left click select (printed).
 *
 * Scripted runs (how the tests run it, e.g. under xvfb-run):
 *   glfw_viewer --script FILE [--screenshot out.png] [--print] [--size WxH]
 * Script commands, one per line ('#' starts a comment):
 *   camera YAW PITCH DISTANCE TX TY TZ   set the orbit camera (degrees, world units)
 *   mouse X Y          move the mouse to pixel (X, Y) (origin top-left)
 *   click X Y          move there and click (prints the selection with --print)
 *   drag left|right DX DY   orbit / pan as a mouse drag would
 *   zoom STEPS         wheel steps
 *   key NAME           press a key (A..Z, 0..9, TAB, UP, PAGE_UP, PLUS, ...)
 *   cursor X Y Z       switch to VR mode and put the 3D cursor there (printed with --print)
 *   frame [N]          render N frames (default 1); objects move when motion is on
 *   print              print the current pick     stats   print the cursor statistics
 *   screenshot FILE    save the current frame
 * At the end of the script the last frame is saved to --screenshot.
 */
#include <pickcube.h>

#include "demo_support.h"

#include <GLFW/glfw3.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

/* Highlight colours: unique in the picture, so tests can find them in screenshots. */
#define COLOR_VERTEX 0xFF00FFu
#define COLOR_EDGE 0x00FFFFu
#define COLOR_FACE 0xFFC800u
#define COLOR_PICK_CUBE 0x30FF30u

static void check(PickcubeStatus status, const char *what) {
    if (status != PICKCUBE_OK) {
        fprintf(stderr, "glfw_viewer: %s failed: %s: %s\n", what, pickcube_status_string(status),
                pickcube_last_error_message());
        exit(1);
    }
}

/* ---- meshes we keep for drawing (pickcube keeps its own copy for picking) --------------- */

#define MAX_VERTS 64
#define MAX_TRIS 64
#define MAX_EDGES 64

typedef struct Mesh {
    float positions[MAX_VERTS * 3];
    int vertex_count;
    uint32_t triangles[MAX_TRIS * 3];
    uint32_t face_ids[MAX_TRIS];
    int triangle_count;
    uint32_t edges[MAX_EDGES * 2]; /* polygon boundaries, for drawing and edge highlight */
    int edge_count;
    PickcubeMeshId id;
} Mesh;

static void mesh_vertex(Mesh *m, float x, float y, float z) {
    float *p = m->positions + 3 * m->vertex_count++;
    p[0] = x; p[1] = y; p[2] = z;
}

/* Adds a convex polygon (counter-clockwise seen from outside) as a fan with one face id. */
static void mesh_polygon(Mesh *m, const uint32_t *corners, int n, uint32_t face) {
    for (int i = 1; i + 1 < n; i++) {
        uint32_t *t = m->triangles + 3 * m->triangle_count;
        t[0] = corners[0]; t[1] = corners[i]; t[2] = corners[i + 1];
        m->face_ids[m->triangle_count++] = face;
    }
    for (int i = 0; i < n; i++) {
        uint32_t a = corners[i], b = corners[(i + 1) % n];
        int seen = 0;
        for (int e = 0; e < m->edge_count; e++)
            if ((m->edges[2 * e] == b && m->edges[2 * e + 1] == a) ||
                (m->edges[2 * e] == a && m->edges[2 * e + 1] == b))
                seen = 1;
        if (!seen) {
            m->edges[2 * m->edge_count] = a;
            m->edges[2 * m->edge_count + 1] = b;
            m->edge_count++;
        }
    }
}

/* A box [x0,x1] x [y0,y1] x [z0,z1] with six quad faces. */
static void make_box(Mesh *m, float x0, float y0, float z0, float x1, float y1, float z1) {
    static const uint32_t quads[6][4] = {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4},
                                         {2, 3, 7, 6}, {1, 2, 6, 5}, {3, 0, 4, 7}};
    memset(m, 0, sizeof *m);
    mesh_vertex(m, x0, y0, z0); mesh_vertex(m, x1, y0, z0);
    mesh_vertex(m, x1, y1, z0); mesh_vertex(m, x0, y1, z0);
    mesh_vertex(m, x0, y0, z1); mesh_vertex(m, x1, y0, z1);
    mesh_vertex(m, x1, y1, z1); mesh_vertex(m, x0, y1, z1);
    for (int f = 0; f < 6; f++) mesh_polygon(m, quads[f], 4, (uint32_t)f);
}

/* A square pyramid: base [-s,s]^2 at z = 0, apex at height h. */
static void make_pyramid(Mesh *m, float s, float h) {
    static const uint32_t base[4] = {0, 3, 2, 1};
    memset(m, 0, sizeof *m);
    mesh_vertex(m, -s, -s, 0); mesh_vertex(m, s, -s, 0);
    mesh_vertex(m, s, s, 0); mesh_vertex(m, -s, s, 0);
    mesh_vertex(m, 0, 0, h);
    mesh_polygon(m, base, 4, 0);
    for (uint32_t i = 0; i < 4; i++) {
        uint32_t tri[3] = {i, (i + 1) % 4, 4};
        mesh_polygon(m, tri, 3, i + 1);
    }
}

/* ---- objects ------------------------------------------------------------------------- */

typedef enum Motion { STATIC, SPIN, BOB } Motion;

typedef struct Object {
    int mesh;
    double base[3];       /* position */
    Motion motion;
    unsigned color;
    PickcubeTransform transform;
    PickcubeObjectId id;
} Object;

#define OBJECT_COUNT 4

typedef struct Viewer {
    GLFWwindow *window;
    DsCamera camera;
    PickcubeScene *scene;
    PickcubeCursor *cursor;
    PickcubeCursorDesc desc;
    Mesh meshes[3];
    Object objects[OBJECT_COUNT];
    int vr_mode;
    double cursor_pos[3];
    double mouse_x, mouse_y;
    int mouse_inside;
    int motion_on;
    double time;
    long frame;
    int show_help;
    PickcubeHit hit;
    PickcubeStatus hit_status;
    PickcubeHit selected;
    int has_selection;
    int print;
    /* interactive mouse dragging */
    int dragging, drag_button, drag_moved;
    double drag_x, drag_y;
} Viewer;

static void reset_camera(DsCamera *c, int width, int height) {
    c->target[0] = 0; c->target[1] = 0; c->target[2] = 0.5;
    c->yaw_degrees = -60;
    c->pitch_degrees = 30;
    c->distance = 9;
    c->fov_y_degrees = 45;
    c->width = width;
    c->height = height;
}

static void transform_point(const PickcubeTransform *t, const float *p, double out[3]) {
    for (int r = 0; r < 3; r++)
        out[r] = t->m[r] * p[0] + t->m[4 + r] * p[1] + t->m[8 + r] * p[2] + t->m[12 + r];
}

static void update_transform(Viewer *v, Object *o) {
    PickcubeTransform t = pickcube_transform_identity();
    double angle = 0, lift = 0;
    if (o->motion == SPIN) angle = 0.6 * v->time;
    if (o->motion == BOB) lift = 0.6 * (0.5 - 0.5 * cos(1.5 * v->time));
    t.m[0] = cos(angle); t.m[1] = sin(angle);
    t.m[4] = -sin(angle); t.m[5] = cos(angle);
    t.m[12] = o->base[0]; t.m[13] = o->base[1]; t.m[14] = o->base[2] + lift;
    o->transform = t;
}

static void build_scene(Viewer *v) {
    check(pickcube_scene_create(&v->scene), "pickcube_scene_create");
    make_box(&v->meshes[0], -0.5f, -0.5f, 0.0f, 0.5f, 0.5f, 1.0f); /* unit cube on the floor */
    make_pyramid(&v->meshes[1], 0.6f, 1.2f);
    make_box(&v->meshes[2], -4.0f, -3.0f, -0.1f, 4.0f, 3.0f, 0.0f); /* floor slab */
    for (int i = 0; i < 3; i++) {
        Mesh *m = &v->meshes[i];
        PickcubeMeshDesc d = pickcube_mesh_desc_default();
        d.positions_f32 = m->positions;
        d.position_count = (size_t)m->vertex_count;
        d.triangles = m->triangles;
        d.triangle_index_count = (size_t)m->triangle_count * 3;
        d.face_ids = m->face_ids;
        check(pickcube_scene_add_mesh(v->scene, &d, &m->id), "pickcube_scene_add_mesh");
    }
    static const struct { int mesh; double x, y, z; Motion motion; unsigned color; } layout[] = {
        {0, 0.0, 0.0, 0.0, STATIC, 0x7A8FB0}, /* the cube in the middle */
        {0, 2.2, 0.0, 0.0, SPIN, 0x8FB07A},   /* a spinning cube */
        {1, -2.2, 0.0, 0.0, BOB, 0xB08F7A},   /* a pyramid moving up and down */
        {2, 0.0, 0.0, 0.0, STATIC, 0x606060}, /* the floor */
    };
    for (int i = 0; i < OBJECT_COUNT; i++) {
        Object *o = &v->objects[i];
        o->mesh = layout[i].mesh;
        o->base[0] = layout[i].x; o->base[1] = layout[i].y; o->base[2] = layout[i].z;
        o->motion = layout[i].motion;
        o->color = layout[i].color;
        update_transform(v, o);
        /* user_data = our object index, so a hit leads straight back to our drawing data. */
        check(pickcube_scene_add_object(v->scene, v->meshes[o->mesh].id, &o->transform,
                                        (uint64_t)i, &o->id),
              "pickcube_scene_add_object");
    }
    check(pickcube_scene_commit(v->scene), "pickcube_scene_commit");
}

static void apply_desc(Viewer *v) { check(pickcube_cursor_set_desc(v->cursor, &v->desc), "pickcube_cursor_set_desc"); }

/* ---- picking ---------------------------------------------------------------------------- */

static void do_pick(Viewer *v) {
    if (v->vr_mode) {
        PickcubeVec3d p = {v->cursor_pos[0], v->cursor_pos[1], v->cursor_pos[2]};
        v->hit_status = pickcube_cursor_pick(v->cursor, v->scene, p, &v->hit);
    } else if (v->mouse_inside) {
        double o[3], d[3];
        PickcubeRay ray;
        ds_camera_ray(&v->camera, v->mouse_x, v->mouse_y, o, d);
        ray.origin.x = o[0]; ray.origin.y = o[1]; ray.origin.z = o[2];
        ray.direction.x = d[0]; ray.direction.y = d[1]; ray.direction.z = d[2];
        ray.max_distance = INFINITY;
        v->hit_status = pickcube_cursor_pick_ray(v->cursor, v->scene, &ray, &v->hit);
    } else {
        memset(&v->hit, 0, sizeof v->hit);
        v->hit_status = PICKCUBE_OK;
    }
    if (v->hit_status != PICKCUBE_OK) {
        fprintf(stderr, "glfw_viewer: pick failed: %s: %s\n", pickcube_status_string(v->hit_status),
                pickcube_last_error_message());
        memset(&v->hit, 0, sizeof v->hit);
    }
}

static const char *kind_name(uint32_t kind) {
    switch (kind) {
    case PICKCUBE_ENTITY_VERTEX: return "vertex";
    case PICKCUBE_ENTITY_EDGE: return "edge";
    case PICKCUBE_ENTITY_FACE: return "face";
    case PICKCUBE_ENTITY_INTERIOR: return "interior";
    default: return "none";
    }
}

static double tidy(double x) {
    double r = floor(x * 1e4 + 0.5) / 1e4;
    return r == 0.0 ? 0.0 : r;
}

static void describe_hit(const Viewer *v, const PickcubeHit *h, char *buf, size_t size) {
    if (h->kind == PICKCUBE_ENTITY_NONE) {
        snprintf(buf, size, "none");
        return;
    }
    double w[3] = {h->point.x, h->point.y, h->point.z}, px = -1, py = -1;
    ds_camera_project(&v->camera, w, &px, &py);
    snprintf(buf, size, "%s %u object %llu point %.4f %.4f %.4f screen %.1f %.1f", kind_name(h->kind),
             h->element, (unsigned long long)h->user_data, tidy(w[0]), tidy(w[1]), tidy(w[2]),
             px, py);
}

static void print_pick(Viewer *v, const char *event) {
    char buf[256];
    describe_hit(v, &v->hit, buf, sizeof buf);
    printf("%s -> %s\n", event, buf);
    fflush(stdout);
}

/* ---- drawing ---------------------------------------------------------------------------- */

static void draw_triangle_shaded(const double a[3], const double b[3], const double c[3],
                                 unsigned color, int shade) {
    double u[3], w[3], n[3];
    for (int i = 0; i < 3; i++) { u[i] = b[i] - a[i]; w[i] = c[i] - a[i]; }
    n[0] = u[1] * w[2] - u[2] * w[1];
    n[1] = u[2] * w[0] - u[0] * w[2];
    n[2] = u[0] * w[1] - u[1] * w[0];
    double l = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    double k = 1.0;
    if (shade && l > 0) {
        /* light from up front; both sides lit */
        double d = (0.35 * n[0] - 0.45 * n[1] + 0.82 * n[2]) / l;
        k = 0.45 + 0.55 * fabs(d);
    }
    glColor3d(k * ((color >> 16) & 255) / 255.0, k * ((color >> 8) & 255) / 255.0,
              k * (color & 255) / 255.0);
    glVertex3dv(a);
    glVertex3dv(b);
    glVertex3dv(c);
}

static void draw_object(const Viewer *v, int index, int highlight_face) {
    const Object *o = &v->objects[index];
    const Mesh *m = &v->meshes[o->mesh];
    glBegin(GL_TRIANGLES);
    for (int t = 0; t < m->triangle_count; t++) {
        double p[3][3];
        for (int k = 0; k < 3; k++)
            transform_point(&o->transform, m->positions + 3 * m->triangles[3 * t + k], p[k]);
        int lit = highlight_face >= 0 && m->face_ids[t] == (uint32_t)highlight_face;
        draw_triangle_shaded(p[0], p[1], p[2], lit ? COLOR_FACE : o->color, !lit);
    }
    glEnd();
}

static void draw_object_edges(const Viewer *v, int index) {
    const Object *o = &v->objects[index];
    const Mesh *m = &v->meshes[o->mesh];
    ds_color(0x202020);
    glBegin(GL_LINES);
    for (int e = 0; e < m->edge_count; e++) {
        double a[3], b[3];
        transform_point(&o->transform, m->positions + 3 * m->edges[2 * e], a);
        transform_point(&o->transform, m->positions + 3 * m->edges[2 * e + 1], b);
        glVertex3dv(a);
        glVertex3dv(b);
    }
    glEnd();
}

static void draw_wire_cube(const double c[3], double h) {
    static const int corners[8][3] = {{-1, -1, -1}, {1, -1, -1}, {1, 1, -1}, {-1, 1, -1},
                                      {-1, -1, 1},  {1, -1, 1},  {1, 1, 1},  {-1, 1, 1}};
    static const int edges[12][2] = {{0, 1}, {1, 2}, {2, 3}, {3, 0}, {4, 5}, {5, 6},
                                     {6, 7}, {7, 4}, {0, 4}, {1, 5}, {2, 6}, {3, 7}};
    glBegin(GL_LINES);
    for (int e = 0; e < 12; e++)
        for (int k = 0; k < 2; k++) {
            const int *q = corners[edges[e][k]];
            glVertex3d(c[0] + h * q[0], c[1] + h * q[1], c[2] + h * q[2]);
        }
    glEnd();
}

/* The polygon edge of the hit object nearest to the hit point (our own drawing data). */
static int nearest_edge(const Viewer *v, const PickcubeHit *h, double a_out[3], double b_out[3]) {
    if (h->user_data >= OBJECT_COUNT) return 0;
    const Object *o = &v->objects[h->user_data];
    const Mesh *m = &v->meshes[o->mesh];
    double best = INFINITY, p[3] = {h->point.x, h->point.y, h->point.z};
    for (int e = 0; e < m->edge_count; e++) {
        double a[3], b[3], ab[3], ap[3], t, dd = 0, l2 = 0;
        transform_point(&o->transform, m->positions + 3 * m->edges[2 * e], a);
        transform_point(&o->transform, m->positions + 3 * m->edges[2 * e + 1], b);
        for (int i = 0; i < 3; i++) { ab[i] = b[i] - a[i]; ap[i] = p[i] - a[i]; l2 += ab[i] * ab[i]; }
        t = l2 > 0 ? (ab[0] * ap[0] + ab[1] * ap[1] + ab[2] * ap[2]) / l2 : 0;
        t = t < 0 ? 0 : t > 1 ? 1 : t;
        for (int i = 0; i < 3; i++) { double d = a[i] + t * ab[i] - p[i]; dd += d * d; }
        if (dd < best) {
            best = dd;
            memcpy(a_out, a, sizeof a);
            memcpy(b_out, b, sizeof b);
        }
    }
    return best < INFINITY;
}

static void render(Viewer *v) {
    int w, h;
    glfwGetFramebufferSize(v->window, &w, &h);
    v->camera.width = w;
    v->camera.height = h;
    glClearColor(0.13f, 0.14f, 0.17f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glEnable(GL_DEPTH_TEST);
    glDisable(GL_LIGHTING);
    glDisable(GL_BLEND);
    glShadeModel(GL_FLAT);
    ds_camera_load_gl(&v->camera);

    const PickcubeHit *hit = &v->hit;
    glEnable(GL_POLYGON_OFFSET_FILL);
    glPolygonOffset(1.0f, 1.0f);
    for (int i = 0; i < OBJECT_COUNT; i++) {
        int face = (hit->kind == PICKCUBE_ENTITY_FACE && hit->user_data == (uint64_t)i)
                       ? (int)hit->element
                       : -1;
        draw_object(v, i, face);
    }
    glDisable(GL_POLYGON_OFFSET_FILL);
    glLineWidth(1.5f);
    for (int i = 0; i < OBJECT_COUNT; i++) draw_object_edges(v, i);

    /* The pick cube: around the 3D cursor (VR), or where the ray met the surface (desktop). */
    double pd = v->desc.pick_distance;
    if (v->vr_mode) {
        ds_color(COLOR_PICK_CUBE);
        draw_wire_cube(v->cursor_pos, pd);
    } else if (hit->kind != PICKCUBE_ENTITY_NONE) {
        double c[3] = {hit->point.x, hit->point.y, hit->point.z};
        ds_color(COLOR_PICK_CUBE);
        draw_wire_cube(c, pd);
    }

    /* 2D overlay: highlight markers, then text. */
    ds_begin_overlay(w, h);
    if (hit->kind == PICKCUBE_ENTITY_EDGE) {
        double a[3], b[3], ax, ay, bx, by;
        if (nearest_edge(v, hit, a, b) && ds_camera_project(&v->camera, a, &ax, &ay) &&
            ds_camera_project(&v->camera, b, &bx, &by)) {
            ds_color(COLOR_EDGE);
            ds_line(ax, ay, bx, by, 4.0);
        }
    }
    if (hit->kind == PICKCUBE_ENTITY_VERTEX) {
        double p[3] = {hit->point.x, hit->point.y, hit->point.z}, px, py;
        if (ds_camera_project(&v->camera, p, &px, &py)) {
            ds_color(COLOR_VERTEX);
            ds_marker_filled_square(px, py, 6);
        }
    }
    if (v->vr_mode) {
        double px, py;
        if (ds_camera_project(&v->camera, v->cursor_pos, &px, &py)) {
            ds_color(COLOR_PICK_CUBE);
            ds_marker_cross(px, py, 5, 1.5);
        }
    }

    char line[256], desc[200];
    PickcubeCursorStats stats;
    check(pickcube_cursor_stats(v->cursor, &stats), "pickcube_cursor_stats");
    ds_color(0x000000);
    ds_fill_rect(0, 0, w, 86);
    ds_color(0xFFFFFF);
    snprintf(line, sizeof line, "MODE %s   FILTER %s%s%s%s   PRIORITY %s   SHAPE %s   DISTANCE %.3f   MOTION %s",
             v->vr_mode ? "VR (3D CURSOR)" : "DESKTOP (MOUSE RAY)",
             v->desc.filter & PICKCUBE_FILTER_VERTEX ? "V" : "-",
             v->desc.filter & PICKCUBE_FILTER_EDGE ? "E" : "-",
             v->desc.filter & PICKCUBE_FILTER_FACE ? "F" : "-",
             v->desc.filter & PICKCUBE_FILTER_INTERIOR ? "I" : "-",
             v->desc.priority == PICKCUBE_PRIORITY_TOPOLOGY ? "TOPOLOGY" : "NEAREST",
             v->desc.shape == PICKCUBE_SHAPE_CUBE ? "CUBE" : "SPHERE", pd, v->motion_on ? "ON" : "OFF");
    ds_text(8, 8, 2, line);
    describe_hit(v, hit, desc, sizeof desc);
    snprintf(line, sizeof line, "PICK %s", desc);
    ds_text(8, 30, 2, line);
    snprintf(line, sizeof line, "STATS picks %llu  cache hits %llu (%.0f%%)  exact %llu  nodes %llu",
             (unsigned long long)stats.picks, (unsigned long long)stats.cache_hits,
             stats.picks ? 100.0 * (double)stats.cache_hits / (double)stats.picks : 0.0,
             (unsigned long long)stats.exact_computations, (unsigned long long)stats.nodes_visited);
    ds_text(8, 52, 2, line);
    if (v->vr_mode) {
        snprintf(line, sizeof line, "CURSOR %.3f %.3f %.3f", v->cursor_pos[0], v->cursor_pos[1],
                 v->cursor_pos[2]);
        ds_text(8, 70, 2, line);
    }
    if (v->show_help) {
        static const char *help[] = {
            "TAB desktop/VR   ARROWS PGUP PGDN (WASDQE) move 3D cursor   1 2 3 4 filter V E F I",
            "P priority   C cube/sphere   +/- distance   M motion   R reset   H help   ESC quit",
            "MOUSE: left drag orbit, right drag pan, wheel zoom, click select",
        };
        ds_color(0x000000);
        ds_fill_rect(0, h - 64, w, 64);
        ds_color(0xC0C0C0);
        for (int i = 0; i < 3; i++) ds_text(8, h - 58 + 19 * i, 2, help[i]);
    }
    ds_end_overlay();
}

/* ---- events (shared by the window callbacks and the script) ---------------------------- */

static void step(Viewer *v) {
    if (v->motion_on) {
        v->time += 1.0 / 60.0;
        for (int i = 0; i < OBJECT_COUNT; i++) {
            Object *o = &v->objects[i];
            if (o->motion == STATIC) continue;
            update_transform(v, o);
            check(pickcube_object_set_transform(v->scene, o->id, &o->transform),
                  "pickcube_object_set_transform");
        }
        check(pickcube_scene_commit(v->scene), "pickcube_scene_commit");
    }
    v->frame++;
    do_pick(v);
    render(v);
}

static void move_cursor(Viewer *v, double dx, double dy, double dz) {
    v->cursor_pos[0] += dx; v->cursor_pos[1] += dy; v->cursor_pos[2] += dz;
}

static void handle_key(Viewer *v, int key) {
    double s = 0.05;
    switch (key) {
    case GLFW_KEY_TAB: v->vr_mode = !v->vr_mode; break;
    case GLFW_KEY_LEFT: case GLFW_KEY_A: move_cursor(v, -s, 0, 0); break;
    case GLFW_KEY_RIGHT: case GLFW_KEY_D: move_cursor(v, s, 0, 0); break;
    case GLFW_KEY_UP: case GLFW_KEY_W: move_cursor(v, 0, s, 0); break;
    case GLFW_KEY_DOWN: case GLFW_KEY_S: move_cursor(v, 0, -s, 0); break;
    case GLFW_KEY_PAGE_UP: case GLFW_KEY_E: move_cursor(v, 0, 0, s); break;
    case GLFW_KEY_PAGE_DOWN: case GLFW_KEY_Q: move_cursor(v, 0, 0, -s); break;
    case GLFW_KEY_1: v->desc.filter ^= PICKCUBE_FILTER_VERTEX; apply_desc(v); break;
    case GLFW_KEY_2: v->desc.filter ^= PICKCUBE_FILTER_EDGE; apply_desc(v); break;
    case GLFW_KEY_3: v->desc.filter ^= PICKCUBE_FILTER_FACE; apply_desc(v); break;
    case GLFW_KEY_4: v->desc.filter ^= PICKCUBE_FILTER_INTERIOR; apply_desc(v); break;
    case GLFW_KEY_P:
        v->desc.priority = v->desc.priority == PICKCUBE_PRIORITY_TOPOLOGY ? PICKCUBE_PRIORITY_NEAREST
                                                                           : PICKCUBE_PRIORITY_TOPOLOGY;
        apply_desc(v);
        break;
    case GLFW_KEY_C:
        v->desc.shape = v->desc.shape == PICKCUBE_SHAPE_CUBE ? PICKCUBE_SHAPE_SPHERE : PICKCUBE_SHAPE_CUBE;
        apply_desc(v);
        break;
    case GLFW_KEY_EQUAL: case GLFW_KEY_KP_ADD: v->desc.pick_distance *= 1.25; apply_desc(v); break;
    case GLFW_KEY_MINUS: case GLFW_KEY_KP_SUBTRACT: v->desc.pick_distance /= 1.25; apply_desc(v); break;
    case GLFW_KEY_M: v->motion_on = !v->motion_on; break;
    case GLFW_KEY_R:
        reset_camera(&v->camera, v->camera.width, v->camera.height);
        check(pickcube_cursor_reset(v->cursor), "pickcube_cursor_reset");
        break;
    case GLFW_KEY_H: v->show_help = !v->show_help; break;
    case GLFW_KEY_ESCAPE: glfwSetWindowShouldClose(v->window, 1); break;
    default: break;
    }
}

static void handle_click(Viewer *v) {
    do_pick(v);
    v->selected = v->hit;
    v->has_selection = 1;
    if (v->print) {
        char event[64];
        snprintf(event, sizeof event, "click %.0f %.0f", v->mouse_x, v->mouse_y);
        print_pick(v, event);
    }
}

static void on_key(GLFWwindow *w, int key, int scancode, int action, int mods) {
    (void)scancode; (void)mods;
    if (action == GLFW_PRESS || action == GLFW_REPEAT) handle_key((Viewer *)glfwGetWindowUserPointer(w), key);
}

static void on_mouse_move(GLFWwindow *w, double x, double y) {
    Viewer *v = (Viewer *)glfwGetWindowUserPointer(w);
    if (v->dragging) {
        double dx = x - v->drag_x, dy = y - v->drag_y;
        if (fabs(dx) + fabs(dy) > 2) v->drag_moved = 1;
        if (v->drag_moved) {
            if (v->drag_button == GLFW_MOUSE_BUTTON_LEFT) ds_camera_orbit(&v->camera, dx, dy);
            else ds_camera_pan(&v->camera, dx, dy);
            v->drag_x = x;
            v->drag_y = y;
        }
    }
    v->mouse_x = x;
    v->mouse_y = y;
    v->mouse_inside = 1;
}

static void on_mouse_button(GLFWwindow *w, int button, int action, int mods) {
    Viewer *v = (Viewer *)glfwGetWindowUserPointer(w);
    (void)mods;
    if (action == GLFW_PRESS) {
        v->dragging = 1;
        v->drag_button = button;
        v->drag_moved = 0;
        glfwGetCursorPos(w, &v->drag_x, &v->drag_y);
    } else if (action == GLFW_RELEASE) {
        if (!v->drag_moved && button == GLFW_MOUSE_BUTTON_LEFT) handle_click(v);
        v->dragging = 0;
    }
}

static void on_scroll(GLFWwindow *w, double dx, double dy) {
    (void)dx;
    ds_camera_zoom(&((Viewer *)glfwGetWindowUserPointer(w))->camera, dy);
}

/* ---- script ------------------------------------------------------------------------- */

static int run_script(Viewer *v, const char *path, const char *screenshot) {
    DsScript s;
    if (ds_script_open(&s, path) != 0) {
        fprintf(stderr, "glfw_viewer: cannot open script %s\n", path);
        return 1;
    }
    step(v);
    while (ds_script_next(&s)) {
        const char *cmd = s.argv[0];
        int n = s.argc - 1;
        double a[6] = {0};
        for (int i = 0; i < n && i < 6; i++) a[i] = atof(s.argv[i + 1]);
        if (strcmp(cmd, "camera") == 0 && n == 6) {
            v->camera.yaw_degrees = a[0]; v->camera.pitch_degrees = a[1]; v->camera.distance = a[2];
            v->camera.target[0] = a[3]; v->camera.target[1] = a[4]; v->camera.target[2] = a[5];
        } else if (strcmp(cmd, "mouse") == 0 && n == 2) {
            v->mouse_x = a[0]; v->mouse_y = a[1]; v->mouse_inside = 1; v->vr_mode = 0;
        } else if (strcmp(cmd, "click") == 0 && n == 2) {
            v->mouse_x = a[0]; v->mouse_y = a[1]; v->mouse_inside = 1; v->vr_mode = 0;
            handle_click(v);
        } else if (strcmp(cmd, "drag") == 0 && n == 3) {
            if (strcmp(s.argv[1], "left") == 0) ds_camera_orbit(&v->camera, a[1], a[2]);
            else ds_camera_pan(&v->camera, a[1], a[2]);
        } else if (strcmp(cmd, "zoom") == 0 && n == 1) {
            ds_camera_zoom(&v->camera, a[0]);
        } else if (strcmp(cmd, "key") == 0 && n == 1) {
            int key = ds_key_from_name(s.argv[1]);
            if (key < 0) {
                fprintf(stderr, "glfw_viewer: %s:%d: unknown key %s\n", path, s.line_number, s.argv[1]);
                ds_script_close(&s);
                return 1;
            }
            handle_key(v, key);
        } else if (strcmp(cmd, "cursor") == 0 && n == 3) {
            v->vr_mode = 1;
            v->cursor_pos[0] = a[0]; v->cursor_pos[1] = a[1]; v->cursor_pos[2] = a[2];
            if (v->print) {
                char event[96];
                do_pick(v);
                snprintf(event, sizeof event, "cursor %s %s %s", s.argv[1], s.argv[2], s.argv[3]);
                print_pick(v, event);
            }
        } else if (strcmp(cmd, "frame") == 0 && n <= 1) {
            int frames = n == 1 ? (int)a[0] : 1;
            for (int i = 0; i < frames; i++) step(v);
        } else if (strcmp(cmd, "print") == 0 && n == 0) {
            do_pick(v);
            print_pick(v, "print");
        } else if (strcmp(cmd, "stats") == 0 && n == 0) {
            PickcubeCursorStats st;
            check(pickcube_cursor_stats(v->cursor, &st), "pickcube_cursor_stats");
            printf("stats picks %llu cache_hits %llu exact %llu nodes %llu\n",
                   (unsigned long long)st.picks, (unsigned long long)st.cache_hits,
                   (unsigned long long)st.exact_computations, (unsigned long long)st.nodes_visited);
            fflush(stdout);
        } else if (strcmp(cmd, "screenshot") == 0 && n == 1) {
            step(v);
            if (ds_screenshot(s.argv[1], v->camera.width, v->camera.height) != 0) {
                fprintf(stderr, "glfw_viewer: cannot write %s\n", s.argv[1]);
                ds_script_close(&s);
                return 1;
            }
        } else {
            fprintf(stderr, "glfw_viewer: %s:%d: bad command '%s' with %d arguments\n", path,
                    s.line_number, cmd, n);
            ds_script_close(&s);
            return 1;
        }
    }
    ds_script_close(&s);
    step(v);
    if (screenshot) {
        if (ds_screenshot(screenshot, v->camera.width, v->camera.height) != 0) {
            fprintf(stderr, "glfw_viewer: cannot write %s\n", screenshot);
            return 1;
        }
        fprintf(stderr, "glfw_viewer: wrote %s (%dx%d)\n", screenshot, v->camera.width, v->camera.height);
    }
    return 0;
}

static void on_glfw_error(int code, const char *text) { fprintf(stderr, "glfw_viewer: GLFW error %d: %s\n", code, text); }

int main(int argc, char **argv) {
    const char *script = NULL, *screenshot = NULL;
    int width = 1024, height = 640;
    static Viewer v; /* zero-initialised */
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--script") == 0 && i + 1 < argc) script = argv[++i];
        else if (strcmp(argv[i], "--screenshot") == 0 && i + 1 < argc) screenshot = argv[++i];
        else if (strcmp(argv[i], "--print") == 0) v.print = 1;
        else if (strcmp(argv[i], "--size") == 0 && i + 1 < argc && sscanf(argv[i + 1], "%dx%d", &width, &height) == 2) i++;
        else {
            fprintf(stderr, "usage: glfw_viewer [--script FILE] [--screenshot out.png] [--print] [--size WxH]\n");
            return 2;
        }
    }
    if (screenshot && !script) script = "/dev/null"; /* render one frame and save it */

    glfwSetErrorCallback(on_glfw_error);
    if (!glfwInit()) return 1;
    glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 2);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 1);
    glfwWindowHint(GLFW_RESIZABLE, script ? GLFW_FALSE : GLFW_TRUE);
    glfwWindowHint(GLFW_SAMPLES, 0);
    v.window = glfwCreateWindow(width, height, "pickcube viewer", NULL, NULL);
    if (!v.window) {
        glfwTerminate();
        return 1;
    }
    glfwMakeContextCurrent(v.window);
    glfwSwapInterval(script ? 0 : 1);
    glfwSetWindowUserPointer(v.window, &v);

    int fw, fh;
    glfwGetFramebufferSize(v.window, &fw, &fh);
    reset_camera(&v.camera, fw, fh);
    build_scene(&v);
    v.desc = pickcube_cursor_desc_default();
    v.desc.pick_distance = 0.08;
    check(pickcube_cursor_create(&v.desc, &v.cursor), "pickcube_cursor_create");
    v.cursor_pos[0] = 0.3; v.cursor_pos[1] = -0.3; v.cursor_pos[2] = 1.3;
    v.show_help = 1;
    v.motion_on = script ? 0 : 1; /* scripts start still, for reproducible pictures */

    int rc = 0;
    if (script) {
        rc = run_script(&v, script, screenshot);
    } else {
        glfwSetKeyCallback(v.window, on_key);
        glfwSetCursorPosCallback(v.window, on_mouse_move);
        glfwSetMouseButtonCallback(v.window, on_mouse_button);
        glfwSetScrollCallback(v.window, on_scroll);
        while (!glfwWindowShouldClose(v.window)) {
            step(&v);
            glfwSwapBuffers(v.window);
            glfwPollEvents();
        }
    }
    pickcube_cursor_release(v.cursor);
    pickcube_scene_release(v.scene);
    glfwDestroyWindow(v.window);
    glfwTerminate();
    return rc;
}
