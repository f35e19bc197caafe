/*
 * demo_support.h: small pieces shared by the windowed pickcube examples (glfw_viewer.c,
 * freecad_snap.cpp). Nothing here knows about pickcube:
 *
 *   - an orbit camera (double precision matrices, project / unproject, mouse rays),
 *   - 2D overlay drawing in pixel coordinates with OpenGL 2.1 (lines, markers, text with a
 *     built-in 5x7 bitmap font: no font library needed),
 *   - a PNG writer (uncompressed deflate blocks, CRC-32, Adler-32: no libpng needed),
 *   - a reader for the scripted mode (--script FILE): one command per line, '#' comments,
 *   - key names for scripts ("A", "1", "TAB", "UP", ...) mapped to GLFW key codes.
 */
#ifndef DEMO_SUPPORT_H
#define DEMO_SUPPORT_H

#include <stdio.h>

#ifdef __cplusplus
extern "C" {
#endif

/* ---- camera --------------------------------------------------------------------------- */

/* An orbit camera around `target`, z up. Angles in degrees. */
typedef struct DsCamera {
    double target[3];
    double yaw_degrees;   /* rotation around z; 0 looks along -x... see ds_camera_eye */
    double pitch_degrees; /* elevation above the xy plane, in (-89, 89) */
    double distance;      /* from the eye to the target, > 0 */
    double fov_y_degrees; /* vertical field of view */
    int width, height;    /* viewport in pixels */
} DsCamera;

void ds_camera_eye(const DsCamera *camera, double eye[3]);
/* Column-major 4x4 matrices (OpenGL layout), ready for glLoadMatrixd. */
void ds_camera_view(const DsCamera *camera, double view[16]);
void ds_camera_projection(const DsCamera *camera, double projection[16]);
/* World point -> pixel (origin top-left, y down, as GLFW mouse coordinates). Returns 0 when
 * the point is behind the camera. */
int ds_camera_project(const DsCamera *camera, const double world[3], double *px, double *py);
/* Pixel -> world ray (origin on the near plane, unit direction). */
void ds_camera_ray(const DsCamera *camera, double px, double py, double origin[3],
                   double direction[3]);
/* Orbit / pan / zoom by mouse deltas in pixels. */
void ds_camera_orbit(DsCamera *camera, double dx, double dy);
void ds_camera_pan(DsCamera *camera, double dx, double dy);
void ds_camera_zoom(DsCamera *camera, double steps);
/* Loads projection and modelview into the fixed-function pipeline. */
void ds_camera_load_gl(const DsCamera *camera);

/* 4x4 column-major helpers. */
void ds_mat4_mul(const double a[16], const double b[16], double out[16]);
int ds_mat4_invert(const double m[16], double out[16]);

/* ---- 2D overlay (pixel coordinates, origin top-left) ---------------------------------- */

void ds_begin_overlay(int width, int height);
void ds_end_overlay(void);
void ds_color(unsigned rgb); /* 0xRRGGBB */
void ds_fill_rect(double x, double y, double w, double h);
void ds_line(double x0, double y0, double x1, double y1, double width);
void ds_dotted_line(double x0, double y0, double x1, double y1, double width, double dash);
/* Text: 5x7 glyphs on a 6x9 cell times `scale` pixels. Lower case is drawn as upper case. */
void ds_text(double x, double y, double scale, const char *text);
double ds_text_width(const char *text, double scale);

/* Marker shapes, centred at (x, y), `r` = half-size in pixels, outline `width`. */
void ds_marker_square(double x, double y, double r, double width);
void ds_marker_filled_square(double x, double y, double r);
void ds_marker_triangle(double x, double y, double r, double width);
void ds_marker_circle(double x, double y, double r, double width);
void ds_marker_cross(double x, double y, double r, double width);
void ds_marker_diamond(double x, double y, double r, double width);
void ds_marker_perpendicular(double x, double y, double r, double width);
void ds_marker_plus(double x, double y, double r, double width);     /* "+" */
void ds_marker_parallel(double x, double y, double r, double width); /* "//" */

/* ---- PNG ------------------------------------------------------------------------------ */

/* Writes 8-bit RGB rows, top row first. Returns 0 on success. */
int ds_write_png(const char *path, int width, int height, const unsigned char *rgb);
/* Reads the current GL read buffer and writes it as PNG. Returns 0 on success. */
int ds_screenshot(const char *path, int width, int height);

/* ---- scripts -------------------------------------------------------------------------- */

#define DS_SCRIPT_MAX_ARGS 16
typedef struct DsScript {
    FILE *file;
    int line_number;
    char line[1024];
    int argc;
    char *argv[DS_SCRIPT_MAX_ARGS];
} DsScript;

/* Opens a script ("-" reads stdin). Returns 0 on success. */
int ds_script_open(DsScript *script, const char *path);
/* Reads the next non-empty command into argc/argv. Returns 1 on a command, 0 at the end. */
int ds_script_next(DsScript *script);
void ds_script_close(DsScript *script);

/* GLFW key code for a script key name ("A".."Z", "0".."9", "TAB", "SPACE", "ENTER",
 * "ESCAPE", "BACKSPACE", "UP", "DOWN", "LEFT", "RIGHT", "PAGE_UP", "PAGE_DOWN", "PLUS",
 * "MINUS", "F1".."F12"); -1 when unknown. */
int ds_key_from_name(const char *name);

#ifdef __cplusplus
}
#endif

#endif /* DEMO_SUPPORT_H */
