/*
 * demo_support.c: camera, overlay drawing, bitmap font, PNG writer and script reader shared by
 * the windowed pickcube examples. C99 + OpenGL 2.1 (fixed function) + GLFW key codes.
 */
#include "demo_support.h"

#include <GLFW/glfw3.h>

#include <ctype.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

static double radians(double degrees) { return degrees * M_PI / 180.0; }

/* ======================================================================================== */
/* camera                                                                                    */
/* ======================================================================================== */

void ds_camera_eye(const DsCamera *c, double eye[3]) {
    double yaw = radians(c->yaw_degrees), pitch = radians(c->pitch_degrees);
    eye[0] = c->target[0] + c->distance * cos(pitch) * cos(yaw);
    eye[1] = c->target[1] + c->distance * cos(pitch) * sin(yaw);
    eye[2] = c->target[2] + c->distance * sin(pitch);
}

static void normalize3(double v[3]) {
    double l = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    if (l > 0) { v[0] /= l; v[1] /= l; v[2] /= l; }
}

static void cross3(const double a[3], const double b[3], double out[3]) {
    out[0] = a[1] * b[2] - a[2] * b[1];
    out[1] = a[2] * b[0] - a[0] * b[2];
    out[2] = a[0] * b[1] - a[1] * b[0];
}

/* Camera basis: forward f (eye -> target), right s, up u. */
static void camera_basis(const DsCamera *c, double f[3], double s[3], double u[3]) {
    double eye[3], up[3] = {0, 0, 1};
    ds_camera_eye(c, eye);
    for (int i = 0; i < 3; i++) f[i] = c->target[i] - eye[i];
    normalize3(f);
    cross3(f, up, s);
    normalize3(s);
    cross3(s, f, u);
}

void ds_camera_view(const DsCamera *c, double m[16]) {
    double f[3], s[3], u[3], eye[3];
    camera_basis(c, f, s, u);
    ds_camera_eye(c, eye);
    /* gluLookAt, column-major. */
    m[0] = s[0]; m[4] = s[1]; m[8] = s[2];
    m[1] = u[0]; m[5] = u[1]; m[9] = u[2];
    m[2] = -f[0]; m[6] = -f[1]; m[10] = -f[2];
    m[3] = 0; m[7] = 0; m[11] = 0; m[15] = 1;
    m[12] = -(s[0] * eye[0] + s[1] * eye[1] + s[2] * eye[2]);
    m[13] = -(u[0] * eye[0] + u[1] * eye[1] + u[2] * eye[2]);
    m[14] = (f[0] * eye[0] + f[1] * eye[1] + f[2] * eye[2]);
}

void ds_camera_projection(const DsCamera *c, double m[16]) {
    double aspect = (double)c->width / (double)(c->height > 0 ? c->height : 1);
    double zn = c->distance * 0.01, zf = c->distance * 100.0;
    double t = 1.0 / tan(radians(c->fov_y_degrees) * 0.5);
    memset(m, 0, 16 * sizeof m[0]);
    m[0] = t / aspect;
    m[5] = t;
    m[10] = (zf + zn) / (zn - zf);
    m[11] = -1.0;
    m[14] = 2.0 * zf * zn / (zn - zf);
}

void ds_mat4_mul(const double a[16], const double b[16], double out[16]) {
    double r[16];
    for (int col = 0; col < 4; col++)
        for (int row = 0; row < 4; row++) {
            double sum = 0;
            for (int k = 0; k < 4; k++) sum += a[4 * k + row] * b[4 * col + k];
            r[4 * col + row] = sum;
        }
    memcpy(out, r, sizeof r);
}

int ds_mat4_invert(const double m[16], double out[16]) {
    /* Gauss-Jordan elimination with partial pivoting on [m | I]. */
    double a[4][8];
    for (int r = 0; r < 4; r++)
        for (int c = 0; c < 4; c++) {
            a[r][c] = m[4 * c + r];
            a[r][c + 4] = r == c ? 1.0 : 0.0;
        }
    for (int c = 0; c < 4; c++) {
        int pivot = c;
        for (int r = c + 1; r < 4; r++)
            if (fabs(a[r][c]) > fabs(a[pivot][c])) pivot = r;
        if (fabs(a[pivot][c]) < 1e-300) return 0;
        if (pivot != c)
            for (int k = 0; k < 8; k++) {
                double t = a[c][k]; a[c][k] = a[pivot][k]; a[pivot][k] = t;
            }
        double d = a[c][c];
        for (int k = 0; k < 8; k++) a[c][k] /= d;
        for (int r = 0; r < 4; r++)
            if (r != c) {
                double f = a[r][c];
                for (int k = 0; k < 8; k++) a[r][k] -= f * a[c][k];
            }
    }
    for (int r = 0; r < 4; r++)
        for (int c = 0; c < 4; c++) out[4 * c + r] = a[r][c + 4];
    return 1;
}

static void view_projection(const DsCamera *c, double vp[16]) {
    double v[16], p[16];
    ds_camera_view(c, v);
    ds_camera_projection(c, p);
    ds_mat4_mul(p, v, vp);
}

int ds_camera_project(const DsCamera *c, const double w[3], double *px, double *py) {
    double vp[16], clip[4];
    view_projection(c, vp);
    for (int r = 0; r < 4; r++)
        clip[r] = vp[r] * w[0] + vp[4 + r] * w[1] + vp[8 + r] * w[2] + vp[12 + r];
    if (clip[3] <= 0) return 0;
    *px = (clip[0] / clip[3] + 1.0) * 0.5 * c->width;
    *py = (1.0 - clip[1] / clip[3]) * 0.5 * c->height;
    return 1;
}

static void unproject(const double inv[16], double nx, double ny, double nz, double out[3]) {
    double v[4];
    for (int r = 0; r < 4; r++) v[r] = inv[r] * nx + inv[4 + r] * ny + inv[8 + r] * nz + inv[12 + r];
    for (int i = 0; i < 3; i++) out[i] = v[i] / v[3];
}

void ds_camera_ray(const DsCamera *c, double px, double py, double origin[3], double dir[3]) {
    double vp[16], inv[16], far_point[3];
    double nx = 2.0 * px / c->width - 1.0, ny = 1.0 - 2.0 * py / c->height;
    view_projection(c, vp);
    ds_mat4_invert(vp, inv);
    unproject(inv, nx, ny, -1.0, origin);
    unproject(inv, nx, ny, 1.0, far_point);
    for (int i = 0; i < 3; i++) dir[i] = far_point[i] - origin[i];
    normalize3(dir);
}

void ds_camera_orbit(DsCamera *c, double dx, double dy) {
    c->yaw_degrees -= 0.4 * dx;
    c->pitch_degrees += 0.4 * dy;
    if (c->pitch_degrees > 89.0) c->pitch_degrees = 89.0;
    if (c->pitch_degrees < -89.0) c->pitch_degrees = -89.0;
}

void ds_camera_pan(DsCamera *c, double dx, double dy) {
    double f[3], s[3], u[3];
    double scale = 2.0 * c->distance * tan(radians(c->fov_y_degrees) * 0.5) / c->height;
    camera_basis(c, f, s, u);
    for (int i = 0; i < 3; i++) c->target[i] += scale * (-dx * s[i] + dy * u[i]);
}

void ds_camera_zoom(DsCamera *c, double steps) {
    c->distance *= pow(0.9, steps);
    if (c->distance < 1e-3) c->distance = 1e-3;
}

void ds_camera_load_gl(const DsCamera *c) {
    double m[16];
    glViewport(0, 0, c->width, c->height);
    glMatrixMode(GL_PROJECTION);
    ds_camera_projection(c, m);
    glLoadMatrixd(m);
    glMatrixMode(GL_MODELVIEW);
    ds_camera_view(c, m);
    glLoadMatrixd(m);
}

/* ======================================================================================== */
/* overlay drawing                                                                           */
/* ======================================================================================== */

void ds_begin_overlay(int width, int height) {
    glMatrixMode(GL_PROJECTION);
    glPushMatrix();
    glLoadIdentity();
    glOrtho(0, width, height, 0, -1, 1);
    glMatrixMode(GL_MODELVIEW);
    glPushMatrix();
    glLoadIdentity();
    glDisable(GL_DEPTH_TEST);
    glDisable(GL_LIGHTING);
}

void ds_end_overlay(void) {
    glMatrixMode(GL_PROJECTION);
    glPopMatrix();
    glMatrixMode(GL_MODELVIEW);
    glPopMatrix();
    glEnable(GL_DEPTH_TEST);
}

void ds_color(unsigned rgb) {
    glColor3ub((GLubyte)(rgb >> 16), (GLubyte)(rgb >> 8), (GLubyte)rgb);
}

void ds_fill_rect(double x, double y, double w, double h) {
    glBegin(GL_QUADS);
    glVertex2d(x, y);
    glVertex2d(x + w, y);
    glVertex2d(x + w, y + h);
    glVertex2d(x, y + h);
    glEnd();
}

/* A line as a quad, so widths work the same on every OpenGL implementation. */
void ds_line(double x0, double y0, double x1, double y1, double width) {
    double dx = x1 - x0, dy = y1 - y0, l = sqrt(dx * dx + dy * dy);
    if (l <= 0) return;
    double nx = -dy / l * width * 0.5, ny = dx / l * width * 0.5;
    glBegin(GL_QUADS);
    glVertex2d(x0 + nx, y0 + ny);
    glVertex2d(x1 + nx, y1 + ny);
    glVertex2d(x1 - nx, y1 - ny);
    glVertex2d(x0 - nx, y0 - ny);
    glEnd();
}

void ds_dotted_line(double x0, double y0, double x1, double y1, double width, double dash) {
    double dx = x1 - x0, dy = y1 - y0, l = sqrt(dx * dx + dy * dy);
    if (l <= 0 || dash <= 0) return;
    for (double t = 0; t < l; t += 2 * dash) {
        double t1 = t + dash < l ? t + dash : l;
        ds_line(x0 + dx * t / l, y0 + dy * t / l, x0 + dx * t1 / l, y0 + dy * t1 / l, width);
    }
}

/* 5x7 glyphs for ASCII 32..95, one byte per row (top first), bit 4 = leftmost column.
 * Drawn by hand for these examples. */
static const unsigned char FONT_5X7[64][7] = {
    {0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00}, /* ' ' */
    {0x04, 0x04, 0x04, 0x04, 0x04, 0x00, 0x04}, /* '!' */
    {0x0A, 0x0A, 0x00, 0x00, 0x00, 0x00, 0x00}, /* '"' */
    {0x0A, 0x0A, 0x1F, 0x0A, 0x1F, 0x0A, 0x0A}, /* '#' */
    {0x04, 0x0F, 0x14, 0x0E, 0x05, 0x1E, 0x04}, /* '$' */
    {0x18, 0x19, 0x02, 0x04, 0x08, 0x13, 0x03}, /* '%' */
    {0x0C, 0x12, 0x14, 0x08, 0x15, 0x12, 0x0D}, /* '&' */
    {0x04, 0x04, 0x00, 0x00, 0x00, 0x00, 0x00}, /* "'" */
    {0x02, 0x04, 0x08, 0x08, 0x08, 0x04, 0x02}, /* '(' */
    {0x08, 0x04, 0x02, 0x02, 0x02, 0x04, 0x08}, /* ')' */
    {0x00, 0x04, 0x15, 0x0E, 0x15, 0x04, 0x00}, /* 0x2A */
    {0x00, 0x04, 0x04, 0x1F, 0x04, 0x04, 0x00}, /* '+' */
    {0x00, 0x00, 0x00, 0x00, 0x0C, 0x04, 0x08}, /* ',' */
    {0x00, 0x00, 0x00, 0x1F, 0x00, 0x00, 0x00}, /* '-' */
    {0x00, 0x00, 0x00, 0x00, 0x00, 0x0C, 0x0C}, /* '.' */
    {0x00, 0x01, 0x02, 0x04, 0x08, 0x10, 0x00}, /* 0x2F */
    {0x0E, 0x11, 0x13, 0x15, 0x19, 0x11, 0x0E}, /* '0' */
    {0x04, 0x0C, 0x04, 0x04, 0x04, 0x04, 0x0E}, /* '1' */
    {0x0E, 0x11, 0x01, 0x02, 0x04, 0x08, 0x1F}, /* '2' */
    {0x1F, 0x02, 0x04, 0x02, 0x01, 0x11, 0x0E}, /* '3' */
    {0x02, 0x06, 0x0A, 0x12, 0x1F, 0x02, 0x02}, /* '4' */
    {0x1F, 0x10, 0x1E, 0x01, 0x01, 0x11, 0x0E}, /* '5' */
    {0x06, 0x08, 0x10, 0x1E, 0x11, 0x11, 0x0E}, /* '6' */
    {0x1F, 0x01, 0x02, 0x04, 0x08, 0x08, 0x08}, /* '7' */
    {0x0E, 0x11, 0x11, 0x0E, 0x11, 0x11, 0x0E}, /* '8' */
    {0x0E, 0x11, 0x11, 0x0F, 0x01, 0x02, 0x0C}, /* '9' */
    {0x00, 0x0C, 0x0C, 0x00, 0x0C, 0x0C, 0x00}, /* ':' */
    {0x00, 0x0C, 0x0C, 0x00, 0x0C, 0x04, 0x08}, /* ';' */
    {0x02, 0x04, 0x08, 0x10, 0x08, 0x04, 0x02}, /* '<' */
    {0x00, 0x00, 0x1F, 0x00, 0x1F, 0x00, 0x00}, /* '=' */
    {0x08, 0x04, 0x02, 0x01, 0x02, 0x04, 0x08}, /* '>' */
    {0x0E, 0x11, 0x01, 0x02, 0x04, 0x00, 0x04}, /* '?' */
    {0x0E, 0x11, 0x01, 0x0D, 0x15, 0x15, 0x0E}, /* '@' */
    {0x0E, 0x11, 0x11, 0x1F, 0x11, 0x11, 0x11}, /* 'A' */
    {0x1E, 0x11, 0x11, 0x1E, 0x11, 0x11, 0x1E}, /* 'B' */
    {0x0E, 0x11, 0x10, 0x10, 0x10, 0x11, 0x0E}, /* 'C' */
    {0x1C, 0x12, 0x11, 0x11, 0x11, 0x12, 0x1C}, /* 'D' */
    {0x1F, 0x10, 0x10, 0x1E, 0x10, 0x10, 0x1F}, /* 'E' */
    {0x1F, 0x10, 0x10, 0x1E, 0x10, 0x10, 0x10}, /* 'F' */
    {0x0E, 0x11, 0x10, 0x17, 0x11, 0x11, 0x0F}, /* 'G' */
    {0x11, 0x11, 0x11, 0x1F, 0x11, 0x11, 0x11}, /* 'H' */
    {0x0E, 0x04, 0x04, 0x04, 0x04, 0x04, 0x0E}, /* 'I' */
    {0x07, 0x02, 0x02, 0x02, 0x02, 0x12, 0x0C}, /* 'J' */
    {0x11, 0x12, 0x14, 0x18, 0x14, 0x12, 0x11}, /* 'K' */
    {0x10, 0x10, 0x10, 0x10, 0x10, 0x10, 0x1F}, /* 'L' */
    {0x11, 0x1B, 0x15, 0x15, 0x11, 0x11, 0x11}, /* 'M' */
    {0x11, 0x11, 0x19, 0x15, 0x13, 0x11, 0x11}, /* 'N' */
    {0x0E, 0x11, 0x11, 0x11, 0x11, 0x11, 0x0E}, /* 'O' */
    {0x1E, 0x11, 0x11, 0x1E, 0x10, 0x10, 0x10}, /* 'P' */
    {0x0E, 0x11, 0x11, 0x11, 0x15, 0x12, 0x0D}, /* 'Q' */
    {0x1E, 0x11, 0x11, 0x1E, 0x14, 0x12, 0x11}, /* 'R' */
    {0x0F, 0x10, 0x10, 0x0E, 0x01, 0x01, 0x1E}, /* 'S' */
    {0x1F, 0x04, 0x04, 0x04, 0x04, 0x04, 0x04}, /* 'T' */
    {0x11, 0x11, 0x11, 0x11, 0x11, 0x11, 0x0E}, /* 'U' */
    {0x11, 0x11, 0x11, 0x11, 0x11, 0x0A, 0x04}, /* 'V' */
    {0x11, 0x11, 0x11, 0x15, 0x15, 0x15, 0x0A}, /* 'W' */
    {0x11, 0x11, 0x0A, 0x04, 0x0A, 0x11, 0x11}, /* 'X' */
    {0x11, 0x11, 0x0A, 0x04, 0x04, 0x04, 0x04}, /* 'Y' */
    {0x1F, 0x01, 0x02, 0x04, 0x08, 0x10, 0x1F}, /* 'Z' */
    {0x0E, 0x08, 0x08, 0x08, 0x08, 0x08, 0x0E}, /* '[' */
    {0x00, 0x10, 0x08, 0x04, 0x02, 0x01, 0x00}, /* 0x5C */
    {0x0E, 0x02, 0x02, 0x02, 0x02, 0x02, 0x0E}, /* ']' */
    {0x04, 0x0A, 0x11, 0x00, 0x00, 0x00, 0x00}, /* '^' */
    {0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x1F}, /* '_' */
};

static int glyph_index(int ch) {
    if (ch >= 'a' && ch <= 'z') ch = ch - 'a' + 'A';
    if (ch == '{') ch = '(';
    if (ch == '}') ch = ')';
    if (ch == '|') ch = '!';
    if (ch == '~') ch = '-';
    if (ch == '`') ch = '\'';
    if (ch < 32 || ch > 95) ch = '?';
    return ch - 32;
}

double ds_text_width(const char *text, double scale) { return strlen(text) * 6.0 * scale; }

void ds_text(double x, double y, double scale, const char *text) {
    glBegin(GL_QUADS);
    for (double cx = x; *text; text++, cx += 6 * scale) {
        const unsigned char *g = FONT_5X7[glyph_index((unsigned char)*text)];
        for (int row = 0; row < 7; row++)
            for (int col = 0; col < 5; col++)
                if (g[row] & (0x10 >> col)) {
                    double px = cx + col * scale, py = y + row * scale;
                    glVertex2d(px, py);
                    glVertex2d(px + scale, py);
                    glVertex2d(px + scale, py + scale);
                    glVertex2d(px, py + scale);
                }
    }
    glEnd();
}

void ds_marker_square(double x, double y, double r, double w) {
    ds_line(x - r, y - r, x + r, y - r, w);
    ds_line(x + r, y - r, x + r, y + r, w);
    ds_line(x + r, y + r, x - r, y + r, w);
    ds_line(x - r, y + r, x - r, y - r, w);
}

void ds_marker_filled_square(double x, double y, double r) { ds_fill_rect(x - r, y - r, 2 * r, 2 * r); }

void ds_marker_triangle(double x, double y, double r, double w) {
    double h = r * 0.866;
    ds_line(x, y - r, x + r, y + h, w);
    ds_line(x + r, y + h, x - r, y + h, w);
    ds_line(x - r, y + h, x, y - r, w);
}

void ds_marker_circle(double x, double y, double r, double w) {
    for (int i = 0; i < 24; i++) {
        double a0 = 2 * M_PI * i / 24, a1 = 2 * M_PI * (i + 1) / 24;
        ds_line(x + r * cos(a0), y + r * sin(a0), x + r * cos(a1), y + r * sin(a1), w);
    }
}

void ds_marker_cross(double x, double y, double r, double w) {
    ds_line(x - r, y - r, x + r, y + r, w);
    ds_line(x - r, y + r, x + r, y - r, w);
}

void ds_marker_diamond(double x, double y, double r, double w) {
    ds_line(x, y - r, x + r, y, w);
    ds_line(x + r, y, x, y + r, w);
    ds_line(x, y + r, x - r, y, w);
    ds_line(x - r, y, x, y - r, w);
}

void ds_marker_plus(double x, double y, double r, double w) {
    ds_line(x - r, y, x + r, y, w);
    ds_line(x, y - r, x, y + r, w);
}

void ds_marker_parallel(double x, double y, double r, double w) {
    ds_line(x - 0.9 * r, y + r, x - 0.1 * r, y - r, w);
    ds_line(x + 0.1 * r, y + r, x + 0.9 * r, y - r, w);
}

void ds_marker_perpendicular(double x, double y, double r, double w) {
    /* The perpendicular sign: a base line with an upright at its middle, plus the
     * right-angle box. */
    ds_line(x - r, y + r, x + r, y + r, w);
    ds_line(x, y + r, x, y - r, w);
    ds_line(x, y + r * 0.4, x + r * 0.6, y + r * 0.4, w);
    ds_line(x + r * 0.6, y + r * 0.4, x + r * 0.6, y + r, w);
}

/* ======================================================================================== */
/* PNG writer: stored (uncompressed) deflate blocks in a zlib stream                         */
/* ======================================================================================== */

static unsigned long crc_table[256];
static int crc_table_ready = 0;

static unsigned long crc_update(unsigned long crc, const unsigned char *buf, size_t len) {
    if (!crc_table_ready) {
        for (unsigned long n = 0; n < 256; n++) {
            unsigned long c = n;
            for (int k = 0; k < 8; k++) c = (c & 1) ? 0xEDB88320UL ^ (c >> 1) : c >> 1;
            crc_table[n] = c;
        }
        crc_table_ready = 1;
    }
    for (size_t i = 0; i < len; i++) crc = crc_table[(crc ^ buf[i]) & 0xFF] ^ (crc >> 8);
    return crc;
}

static void put32(unsigned char *p, unsigned long v) {
    p[0] = (unsigned char)(v >> 24); p[1] = (unsigned char)(v >> 16);
    p[2] = (unsigned char)(v >> 8); p[3] = (unsigned char)v;
}

static int write_chunk(FILE *f, const char *type, const unsigned char *data, size_t len) {
    unsigned char head[8], tail[4];
    put32(head, (unsigned long)len);
    memcpy(head + 4, type, 4);
    unsigned long crc = crc_update(0xFFFFFFFFUL, head + 4, 4);
    crc = crc_update(crc, data, len) ^ 0xFFFFFFFFUL;
    put32(tail, crc);
    return fwrite(head, 1, 8, f) == 8 && (len == 0 || fwrite(data, 1, len, f) == len) &&
                   fwrite(tail, 1, 4, f) == 4
               ? 0
               : -1;
}

int ds_write_png(const char *path, int width, int height, const unsigned char *rgb) {
    static const unsigned char signature[8] = {137, 80, 78, 71, 13, 10, 26, 10};
    size_t row = (size_t)width * 3 + 1; /* filter byte + RGB */
    size_t raw_len = row * (size_t)height;
    size_t blocks = raw_len / 65535 + 1;
    size_t zlen = 2 + blocks * 5 + raw_len + 4;
    unsigned char *z = (unsigned char *)malloc(zlen), ihdr[13];
    if (!z) return -1;
    /* zlib header: deflate, 32K window, no dictionary, fastest level; check bits. */
    size_t pos = 0;
    z[pos++] = 0x78;
    z[pos++] = 0x01;
    unsigned long a = 1, b = 0; /* Adler-32 of the raw (uncompressed) bytes */
    size_t done = 0;
    unsigned char *block_start = NULL;
    size_t block_left = 0;
    for (int y = 0; y < height; y++) {
        for (size_t x = 0; x < row; x++) {
            if (block_left == 0) {
                size_t n = raw_len - done < 65535 ? raw_len - done : 65535;
                block_start = z + pos;
                block_start[0] = (unsigned char)(done + n == raw_len ? 1 : 0); /* BFINAL, stored */
                block_start[1] = (unsigned char)(n & 0xFF);
                block_start[2] = (unsigned char)(n >> 8);
                block_start[3] = (unsigned char)(~n & 0xFF);
                block_start[4] = (unsigned char)((~n >> 8) & 0xFF);
                pos += 5;
                block_left = n;
            }
            unsigned char byte = x == 0 ? 0 : rgb[(size_t)y * width * 3 + (x - 1)];
            z[pos++] = byte;
            a = (a + byte) % 65521;
            b = (b + a) % 65521;
            done++;
            block_left--;
        }
    }
    if (raw_len == 0) { /* an empty image still needs one final block */
        z[pos++] = 1; z[pos++] = 0; z[pos++] = 0; z[pos++] = 0xFF; z[pos++] = 0xFF;
    }
    put32(z + pos, (b << 16) | a);
    pos += 4;
    put32(ihdr, (unsigned long)width);
    put32(ihdr + 4, (unsigned long)height);
    ihdr[8] = 8;  /* bit depth */
    ihdr[9] = 2;  /* colour type: RGB */
    ihdr[10] = 0; /* deflate */
    ihdr[11] = 0; /* adaptive filtering (we use filter 0 everywhere) */
    ihdr[12] = 0; /* no interlace */
    FILE *f = fopen(path, "wb");
    int rc = -1;
    if (f) {
        rc = fwrite(signature, 1, 8, f) == 8 && write_chunk(f, "IHDR", ihdr, 13) == 0 &&
                     write_chunk(f, "IDAT", z, pos) == 0 && write_chunk(f, "IEND", NULL, 0) == 0
                 ? 0
                 : -1;
        if (fclose(f) != 0) rc = -1;
    }
    free(z);
    return rc;
}

int ds_screenshot(const char *path, int width, int height) {
    size_t stride = (size_t)width * 3;
    unsigned char *pixels = (unsigned char *)malloc(stride * height);
    unsigned char *flipped = (unsigned char *)malloc(stride * height);
    int rc = -1;
    if (pixels && flipped) {
        glPixelStorei(GL_PACK_ALIGNMENT, 1);
        glReadPixels(0, 0, width, height, GL_RGB, GL_UNSIGNED_BYTE, pixels);
        for (int y = 0; y < height; y++) /* OpenGL rows are bottom-up */
            memcpy(flipped + stride * y, pixels + stride * (height - 1 - y), stride);
        rc = ds_write_png(path, width, height, flipped);
    }
    free(pixels);
    free(flipped);
    return rc;
}

/* ======================================================================================== */
/* scripts                                                                                   */
/* ======================================================================================== */

int ds_script_open(DsScript *s, const char *path) {
    memset(s, 0, sizeof *s);
    s->file = strcmp(path, "-") == 0 ? stdin : fopen(path, "r");
    return s->file ? 0 : -1;
}

int ds_script_next(DsScript *s) {
    while (fgets(s->line, sizeof s->line, s->file)) {
        s->line_number++;
        char *hash = strchr(s->line, '#');
        if (hash) *hash = 0;
        s->argc = 0;
        char *p = s->line;
        while (*p && s->argc < DS_SCRIPT_MAX_ARGS) {
            while (*p && isspace((unsigned char)*p)) p++;
            if (!*p) break;
            s->argv[s->argc++] = p;
            while (*p && !isspace((unsigned char)*p)) p++;
            if (*p) *p++ = 0;
        }
        if (s->argc > 0) return 1;
    }
    return 0;
}

void ds_script_close(DsScript *s) {
    if (s->file && s->file != stdin) fclose(s->file);
    s->file = NULL;
}

int ds_key_from_name(const char *name) {
    static const struct { const char *name; int key; } named[] = {
        {"TAB", GLFW_KEY_TAB},         {"SPACE", GLFW_KEY_SPACE},
        {"ENTER", GLFW_KEY_ENTER},     {"ESCAPE", GLFW_KEY_ESCAPE},
        {"BACKSPACE", GLFW_KEY_BACKSPACE}, {"UP", GLFW_KEY_UP},
        {"DOWN", GLFW_KEY_DOWN},       {"LEFT", GLFW_KEY_LEFT},
        {"RIGHT", GLFW_KEY_RIGHT},     {"PAGE_UP", GLFW_KEY_PAGE_UP},
        {"PAGE_DOWN", GLFW_KEY_PAGE_DOWN}, {"PLUS", GLFW_KEY_EQUAL},
        {"MINUS", GLFW_KEY_MINUS},
    };
    size_t n = strlen(name);
    if (n == 1 && isalpha((unsigned char)name[0])) return GLFW_KEY_A + (toupper((unsigned char)name[0]) - 'A');
    if (n == 1 && isdigit((unsigned char)name[0])) return GLFW_KEY_0 + (name[0] - '0');
    if ((n == 2 || n == 3) && (name[0] == 'F' || name[0] == 'f') && isdigit((unsigned char)name[1])) {
        int k = atoi(name + 1);
        if (k >= 1 && k <= 12) return GLFW_KEY_F1 + k - 1;
    }
    for (size_t i = 0; i < sizeof named / sizeof named[0]; i++) {
        const char *a = named[i].name, *b = name;
        while (*a && toupper((unsigned char)*b) == *a) { a++; b++; }
        if (!*a && !*b) return named[i].key;
    }
    return -1;
}
