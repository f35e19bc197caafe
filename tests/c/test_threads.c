/* Conformance: concurrency. Several threads pick one scene with their own cursors while
 * another thread moves objects, adds and removes objects and commits; every result must be
 * consistent with exactly one committed state (no torn reads). One cursor used from two
 * threads at once reports PICKCUBE_ERROR_BUSY and never blocks or corrupts. */
#include "pc_test.h"

#include <pthread.h>
#include <sched.h>

#define PICKERS 3
#define COMMITS 150
#define MIN_PICKS 40

/* Committed state k: object A at (k, 0, 0) with user data k, object B at (k + 0.25, 0, 0)
 * with user data k, and, when k is odd, object D at (k, 5, 0) with user data k. A pick sees
 * a torn state when these disagree. */
static PickcubeScene *scene;
static PickcubeMeshId point_mesh;
static PickcubeObjectId object_a, object_b;

static pthread_mutex_t flag_lock = PTHREAD_MUTEX_INITIALIZER;
static int mover_done = 0;
static int mover_errors = 0;

static int is_done(void) {
    int done;
    pthread_mutex_lock(&flag_lock);
    done = mover_done;
    pthread_mutex_unlock(&flag_lock);
    return done;
}

typedef struct {
    int picks;
    int torn;
    int errors;
    int states_seen_max;
    char first_problem[256];
} PickerResult;

static void note(PickerResult *r, const char *what, double a, double b) {
    if (r->first_problem[0] == '\0')
        snprintf(r->first_problem, sizeof r->first_problem, "%s (%.17g vs %.17g)", what, a, b);
}

static void *picker(void *arg) {
    PickerResult *r = (PickerResult *)arg;
    PickcubeCursor *cursor = NULL;
    PickcubeCursorDesc d = pickcube_cursor_desc_default();
    PickcubeHit hits[8];
    PickcubeHit hit;
    d.pick_distance = 1e6;
    d.priority = PICKCUBE_PRIORITY_NEAREST;
    if (pickcube_cursor_create(&d, &cursor) != PICKCUBE_OK) {
        r->errors++;
        return NULL;
    }
    while (!is_done() || r->picks < MIN_PICKS) {
        size_t count = 0, i;
        double k = -1, xa = NAN, xb = NAN, xd = NAN;
        int seen_a = 0, seen_b = 0, seen_d = 0;
        if (pickcube_cursor_pick_all(cursor, scene, pc_vec(-1, 0, 0), hits, 8, &count) !=
            PICKCUBE_OK) {
            r->errors++;
            note(r, pickcube_last_error_message(), 0, 0);
            break;
        }
        r->picks++;
        for (i = 0; i < count; i++) {
            const PickcubeHit *h = &hits[i];
            if (h->kind != PICKCUBE_ENTITY_VERTEX) {
                r->torn++;
                note(r, "not a vertex", h->kind, 0);
                continue;
            }
            if (k < 0) k = (double)h->user_data;
            if ((double)h->user_data != k) {
                r->torn++;
                note(r, "user data of two states", (double)h->user_data, k);
            }
            if (h->object_id == object_a) {
                seen_a++;
                xa = h->point.x;
            } else if (h->object_id == object_b) {
                seen_b++;
                xb = h->point.x;
            } else {
                seen_d++;
                xd = h->point.x;
                if (h->point.y != 5) note(r, "D off its line", h->point.y, 5);
            }
        }
        if (seen_a != 1 || seen_b != 1 || seen_d != ((long)k % 2 == 1 ? 1 : 0) ||
            count != (size_t)(2 + seen_d)) {
            r->torn++;
            note(r, "objects of two states", (double)count, k);
        } else {
            if (xa != k) { r->torn++; note(r, "A moved with another state", xa, k); }
            if (xb != k + 0.25) { r->torn++; note(r, "B moved with another state", xb, k + 0.25); }
            if (seen_d && xd != k) { r->torn++; note(r, "D of another state", xd, k); }
        }
        if ((int)k > r->states_seen_max) r->states_seen_max = (int)k;
        /* The single pick agrees with its own snapshot too: the nearest to (-1,0,0) is A. */
        if (pickcube_cursor_pick(cursor, scene, pc_vec(-1, 0, 0), &hit) != PICKCUBE_OK) {
            r->errors++;
            break;
        }
        if (hit.object_id != object_a || hit.point.x != (double)hit.user_data ||
            hit.distance != (double)hit.user_data + 1) {
            r->torn++;
            note(r, "single pick", hit.point.x, (double)hit.user_data);
        }
    }
    pickcube_cursor_release(cursor);
    return NULL;
}

static void *mover(void *arg) {
    int k;
    PickcubeObjectId d_object = 0;
    (void)arg;
    for (k = 1; k <= COMMITS; k++) {
        PickcubeTransform ta = pc_translation(k, 0, 0);
        PickcubeTransform tb = pc_translation(k + 0.25, 0, 0);
        int bad = 0;
        bad |= pickcube_object_set_transform(scene, object_a, &ta) != PICKCUBE_OK;
        bad |= pickcube_object_set_user_data(scene, object_a, (uint64_t)k) != PICKCUBE_OK;
        bad |= pickcube_object_set_transform(scene, object_b, &tb) != PICKCUBE_OK;
        bad |= pickcube_object_set_user_data(scene, object_b, (uint64_t)k) != PICKCUBE_OK;
        if (k % 2 == 1) {
            PickcubeTransform td = pc_translation(k, 5, 0);
            bad |= pickcube_scene_add_object(scene, point_mesh, &td, (uint64_t)k, &d_object) !=
                   PICKCUBE_OK;
        } else {
            bad |= pickcube_scene_remove_object(scene, d_object) != PICKCUBE_OK;
        }
        bad |= pickcube_scene_commit(scene) != PICKCUBE_OK;
        if (bad) mover_errors++;
    }
    pthread_mutex_lock(&flag_lock);
    mover_done = 1;
    pthread_mutex_unlock(&flag_lock);
    return NULL;
}

static void test_pickers_see_only_committed_states(void) {
    static const float origin[3] = {0, 0, 0};
    PickcubeMeshDesc d = pickcube_mesh_desc_default();
    PickcubeTransform tb = pc_translation(0.25, 0, 0);
    pthread_t pickers[PICKERS], edit_thread;
    PickerResult results[PICKERS];
    int i, total = 0;
    d.positions_f32 = origin;
    d.position_count = 1;
    CHECK_OK(pickcube_scene_create(&scene));
    CHECK_OK(pickcube_scene_add_mesh(scene, &d, &point_mesh));
    CHECK_OK(pickcube_scene_add_object(scene, point_mesh, NULL, 0, &object_a));
    CHECK_OK(pickcube_scene_add_object(scene, point_mesh, &tb, 0, &object_b));
    CHECK_OK(pickcube_scene_commit(scene));
    memset(results, 0, sizeof results);
    for (i = 0; i < PICKERS; i++) CHECK(pthread_create(&pickers[i], NULL, picker, &results[i]) == 0);
    CHECK(pthread_create(&edit_thread, NULL, mover, NULL) == 0);
    CHECK(pthread_join(edit_thread, NULL) == 0);
    for (i = 0; i < PICKERS; i++) CHECK(pthread_join(pickers[i], NULL) == 0);
    CHECK(mover_errors == 0);
    for (i = 0; i < PICKERS; i++) {
        if (results[i].first_problem[0]) fprintf(stderr, "picker %d: %s\n", i, results[i].first_problem);
        CHECK(results[i].errors == 0);
        CHECK(results[i].torn == 0);
        CHECK(results[i].picks >= MIN_PICKS);
        total += results[i].picks;
    }
    printf("    %d picks on %d threads during %d commits\n", total, PICKERS, COMMITS);
    /* After the last commit every picker would see state COMMITS. */
    {
        PickcubeCursor *cursor = pc_cursor(1e6);
        PickcubeHit hit;
        CHECK_OK(pickcube_cursor_pick(cursor, scene, pc_vec(-1, 0, 0), &hit));
        CHECK(hit.object_id == object_a && hit.user_data == COMMITS && hit.point.x == COMMITS);
        pickcube_cursor_release(cursor);
    }
    pickcube_scene_release(scene);
    scene = NULL;
}

/* One cursor, two threads: the slow thread's pick_all over many points keeps the cursor busy;
 * the other thread's calls on it return BUSY at once (or OK when they get in between). */
typedef struct {
    PickcubeCursor *cursor;
    const PickcubeScene *scene;
    int calls;
    int ok;
    int busy;
    int other;
    int stop;
} BusyShared;

static pthread_mutex_t busy_lock = PTHREAD_MUTEX_INITIALIZER;

static int should_stop(BusyShared *s) {
    int stop;
    pthread_mutex_lock(&busy_lock);
    stop = s->stop;
    pthread_mutex_unlock(&busy_lock);
    return stop;
}

static void *slow_user(void *arg) {
    BusyShared *s = (BusyShared *)arg;
    size_t count = 0;
    while (!should_stop(s)) {
        PickcubeStatus st =
            pickcube_cursor_pick_all(s->cursor, s->scene, pc_vec(50, 50, 0), NULL, 0, &count);
        pthread_mutex_lock(&busy_lock);
        s->calls++;
        if (st == PICKCUBE_OK) s->ok++;
        else if (st == PICKCUBE_ERROR_BUSY) s->busy++;
        else s->other++;
        pthread_mutex_unlock(&busy_lock);
    }
    return NULL;
}

static void test_cursor_busy_from_two_threads(void) {
    enum { SIDE = 100 };
    static float grid[SIDE * SIDE * 3];
    PickcubeMeshDesc d = pickcube_mesh_desc_default();
    PickcubeScene *points = NULL;
    PickcubeMeshId mesh;
    PickcubeObjectId object;
    PickcubeCursor *shared = pc_cursor(1e3);
    PickcubeCursorDesc cd = pickcube_cursor_desc_default();
    BusyShared s;
    pthread_t thread;
    int i, attempts = 0, busy = 0, ok = 0, other = 0;
    size_t count = 0;
    for (i = 0; i < SIDE * SIDE; i++) {
        grid[3 * i] = (float)(i % SIDE);
        grid[3 * i + 1] = (float)(i / SIDE);
        grid[3 * i + 2] = 0;
    }
    d.positions_f32 = grid;
    d.position_count = SIDE * SIDE;
    CHECK_OK(pickcube_scene_create(&points));
    CHECK_OK(pickcube_scene_add_mesh(points, &d, &mesh));
    CHECK_OK(pickcube_scene_add_object(points, mesh, NULL, 1, &object));
    CHECK_OK(pickcube_scene_commit(points));
    CHECK_OK(pickcube_cursor_pick_all(shared, points, pc_vec(50, 50, 0), NULL, 0, &count));
    CHECK(count == SIDE * SIDE);
    cd.pick_distance = 1e3;

    memset(&s, 0, sizeof s);
    s.cursor = shared;
    s.scene = points;
    CHECK(pthread_create(&thread, NULL, slow_user, &s) == 0);
    /* Until BUSY has been seen (and the other thread got some calls through), at most a
     * generous number of attempts. Every status must be OK or BUSY. */
    while (attempts < 2000000) {
        PickcubeHit hit;
        PickcubeCursorStats stats;
        PickcubeStatus st;
        switch (attempts % 3) {
        case 0: st = pickcube_cursor_pick(shared, points, pc_vec(3.1, 4.1, 0), &hit); break;
        case 1: st = pickcube_cursor_stats(shared, &stats); break;
        default: st = pickcube_cursor_set_desc(shared, &cd); break;
        }
        attempts++;
        if (st == PICKCUBE_OK) ok++;
        else if (st == PICKCUBE_ERROR_BUSY) {
            busy++;
            if (busy == 1) CHECK_MESSAGE("cursor is in use by another thread");
        } else other++;
        if (attempts % 64 == 0 || busy >= 3) {
            int calls, other_busy, other_ok;
            pthread_mutex_lock(&busy_lock);
            calls = s.calls;
            other_busy = s.busy;
            other_ok = s.ok;
            pthread_mutex_unlock(&busy_lock);
            /* Contention seen from either side, and calls through on both sides or many. */
            if (busy + other_busy >= 3 && calls >= 2 && (ok >= 1 || other_ok >= 1)) break;
            sched_yield(); /* let the other thread run (valgrind runs one thread at a time) */
        }
    }
    pthread_mutex_lock(&busy_lock);
    s.stop = 1;
    pthread_mutex_unlock(&busy_lock);
    CHECK(pthread_join(thread, NULL) == 0);
    printf("    main thread: %d attempts, %d ok, %d busy; other thread: %d calls, %d ok, %d busy\n",
           attempts, ok, busy, s.calls, s.ok, s.busy);
    /* Which thread sees BUSY depends on the scheduler (under valgrind, which runs one thread
     * at a time, the other thread meets the lock held by this one): require that the
     * contention was seen from some side, that calls got through, and nothing else. The
     * exact BUSY behaviour with the lock held is tested deterministically in Rust
     * (src/ffi/tests.rs). */
    CHECK(busy + s.busy >= 1);
    CHECK(other == 0);
    CHECK(s.other == 0);
    CHECK(ok + s.ok >= 1);
    /* Afterwards the cursor is fine. */
    {
        PickcubeHit hit;
        CHECK_OK(pickcube_cursor_pick(shared, points, pc_vec(3.1, 4.1, 0), &hit));
        CHECK(hit.kind == PICKCUBE_ENTITY_VERTEX && hit.element == 4 * SIDE + 3);
    }
    pickcube_cursor_release(shared);
    pickcube_scene_release(points);
}

/* Meshes built on several threads at once into one scene: each gets its own id. */
typedef struct {
    PickcubeMeshId ids[10];
    int errors;
} BuilderResult;

static PickcubeScene *build_scene;

static void *builder(void *arg) {
    BuilderResult *r = (BuilderResult *)arg;
    PickcubeMeshDesc d = pc_cube_desc();
    int i;
    for (i = 0; i < 10; i++)
        if (pickcube_scene_add_mesh(build_scene, &d, &r->ids[i]) != PICKCUBE_OK) r->errors++;
    return NULL;
}

static void test_concurrent_edits(void) {
    pthread_t threads[3];
    BuilderResult results[3];
    int i, j, k, l;
    memset(results, 0, sizeof results);
    CHECK_OK(pickcube_scene_create(&build_scene));
    for (i = 0; i < 3; i++) CHECK(pthread_create(&threads[i], NULL, builder, &results[i]) == 0);
    for (i = 0; i < 3; i++) CHECK(pthread_join(threads[i], NULL) == 0);
    for (i = 0; i < 3; i++) {
        CHECK(results[i].errors == 0);
        for (j = 0; j < 10; j++)
            for (k = 0; k < 3; k++)
                for (l = 0; l < 10; l++)
                    if (i != k || j != l) CHECK(results[i].ids[j] != results[k].ids[l]);
    }
    pickcube_scene_release(build_scene);
}

int main(void) {
    printf("test_threads\n");
    RUN(test_pickers_see_only_committed_states);
    RUN(test_cursor_busy_from_two_threads);
    RUN(test_concurrent_edits);
    return pc_finish("test_threads");
}
