/*
 * follow.c: the MTR camera following a scripted group, from C (C99).
 *
 * Loads a .mtr file, creates a planner in memory this program allocates,
 * and runs the runtime's golden scenario for FRAMES frames: a group of 8
 * whose centre walks along MTR 0's supporting path and back at 90 % of the
 * targets' top speed, each member steering to its place around the centre,
 * moved with mtr_advance; the camera sees by mtr_sees. One line per frame:
 * "frame x y heading", the pose's float bits in hex, the format of
 * `cargo run -p mtr-capi --example golden_poses` (CI compares the two).
 *
 *   cc -std=c99 -Wall -Wextra -Werror -I mtr-capi/include mtr-capi/examples/follow.c \
 *      target/release/libmtr_capi.a -lpthread -ldl -lm -o follow
 *   ./follow tests/golden/bars.mtr 300
 *
 * Exit status: 0 success, 2 bad input (unreadable or invalid file), 1 an
 * unexpected error code.
 */
#include "mtr.h"

#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define GROUP 8

static uint32_t bits(float f) {
    uint32_t u;
    memcpy(&u, &f, sizeof u);
    return u;
}

/* Stops with the library's message for an unexpected error code. */
static void ok(MtrError e, const char *what) {
    if (e != MTR_ERROR_OK) {
        fprintf(stderr, "error: %s: %s\n", what, mtr_error_message((int)e));
        exit(1);
    }
}

static unsigned char *read_file(const char *path, size_t *len) {
    FILE *f = fopen(path, "rb");
    unsigned char *buf = NULL;
    long n;
    if (!f) return NULL;
    if (fseek(f, 0, SEEK_END) == 0 && (n = ftell(f)) >= 0 && fseek(f, 0, SEEK_SET) == 0) {
        buf = malloc(n > 0 ? (size_t)n : 1);
        if (buf && fread(buf, 1, (size_t)n, f) != (size_t)n) {
            free(buf);
            buf = NULL;
        }
        *len = (size_t)n;
    }
    fclose(f);
    return buf;
}

/* The group's centre at path parameter s (the map's centre without MTRs). */
static MtrVec2 centre_at(const MtrMap *map, const MtrMapInfo *info, int has_path, float s) {
    MtrVec2 c;
    if (has_path) {
        ok(mtr_path_point(map, 0, s, &c), "mtr_path_point");
    } else {
        c.x = info->origin_x + 0.5f * info->cell_size * (float)info->width;
        c.y = info->origin_y + 0.5f * info->cell_size * (float)info->height;
    }
    return c;
}

int main(int argc, char **argv) {
    size_t len = 0;
    unsigned char *bytes;
    MtrMap map;
    MtrLoadFailure why;
    MtrMapInfo info;
    MtrPlannerConfig cfg;
    MtrPlannerLayout layout;
    MtrPlanner *planner = NULL;
    MtrTarget group[GROUP], seen[GROUP];
    MtrVec2 offs[GROUP];
    MtrPose pose;
    MtrError e;
    float cs, path_len = 0.0f, ds, s = 0.0f, dir = 1.0f;
    int has_path, k;
    long frames;
    unsigned char *raw;
    void *mem;
    uintptr_t at;

    if (argc != 3 || (frames = strtol(argv[2], NULL, 10)) < 0) {
        fprintf(stderr, "usage: follow FILE.mtr FRAMES\n");
        return 2;
    }
    if (mtr_api_version() != MTR_API_VERSION) {
        fprintf(stderr, "error: library ABI %u, header %u\n", mtr_api_version(), MTR_API_VERSION);
        return 1;
    }
    bytes = read_file(argv[1], &len);
    if (!bytes) {
        fprintf(stderr, "error: %s: cannot read\n", argv[1]);
        return 2;
    }
    /* The map borrows `bytes`: they stay alive until the end. */
    e = mtr_map_load(bytes, len, &map, &why);
    if (e != MTR_ERROR_OK) {
        if (e == MTR_ERROR_INVALID_MAP)
            fprintf(stderr, "error: %s: byte %u: %s\n", argv[1], why.offset, why.message);
        else
            fprintf(stderr, "error: %s: %s\n", argv[1], mtr_error_message((int)e));
        free(bytes);
        return 2;
    }
    ok(mtr_map_info(&map, &info), "mtr_map_info");
    cs = info.cell_size;

    /* The scenario's configuration (mtr_runtime::scenario::config). */
    ok(mtr_planner_config_default(&cfg), "mtr_planner_config_default");
    cfg.horizon = 20;
    cfg.dt = 0.1f;
    cfg.camera_speed = 20.0f * cs;
    cfg.target_speed = 10.0f * cs;
    cfg.view.angle = 1.6f;
    cfg.view.r_near = 0.0f;
    cfg.view.r_far = 25.0f * cs;
    cfg.ghosts = 1;
    cfg.unlimited_speed = 0;
    cfg.standoff = 1;
    cfg.search = 1;

    if (info.mtr_count > 0) ok(mtr_path_length(&map, 0, &path_len), "mtr_path_length");
    has_path = info.mtr_count > 0 && path_len > 0.0f;
    ds = has_path ? 0.9f * cfg.target_speed * cfg.dt / path_len : 0.0f;
    for (k = 0; k < GROUP; k++) {
        offs[k].x = ((float)(k % 3) - 1.0f) * 0.8f * cs;
        offs[k].y = ((float)(k / 3) - 1.0f) * 0.8f * cs;
    }
    {
        MtrVec2 c0 = centre_at(&map, &info, has_path, 0.0f);
        for (k = 0; k < GROUP; k++) {
            group[k].x = c0.x;
            group[k].y = c0.y;
            group[k].vx = 0.0f;
            group[k].vy = 0.0f;
        }
        pose.x = c0.x;
        pose.y = c0.y;
        pose.heading = 0.0f;
    }

    /* Planner memory: ours, aligned as the layout asks (capacity 16 as in
     * the runtime's scenario; up to MTR_MAX_CAPACITY works the same). */
    ok(mtr_planner_layout(16, cfg.horizon, &layout), "mtr_planner_layout");
    raw = malloc(layout.bytes + layout.align);
    if (!raw) {
        fprintf(stderr, "error: out of memory\n");
        return 1;
    }
    at = ((uintptr_t)raw + layout.align - 1) & ~(uintptr_t)(layout.align - 1);
    mem = raw + (at - (uintptr_t)raw);
    ok(mtr_planner_create(&map, &cfg, &pose, 16, mem, layout.bytes, &planner), "mtr_planner_create");

    for (long f = 0; f < frames; f++) {
        size_t n = 0;
        MtrStepOutput out;
        MtrVec2 c;
        for (k = 0; k < GROUP; k++) {
            uint8_t vis = 0;
            ok(mtr_sees(&map, &pose, &cfg.view, group[k].x, group[k].y, &vis), "mtr_sees");
            if (vis) seen[n++] = group[k];
        }
        ok(mtr_planner_step(planner, seen, n, GROUP, &out), "mtr_planner_step");
        pose = out.pose;
        printf("%ld %08x %08x %08x\n", f, (unsigned)bits(pose.x), (unsigned)bits(pose.y),
               (unsigned)bits(pose.heading));

        /* Move the group. */
        s += dir * ds;
        if (s >= 1.0f) {
            s = 1.0f;
            dir = -1.0f;
        } else if (s <= 0.0f) {
            s = 0.0f;
            dir = 1.0f;
        }
        c = centre_at(&map, &info, has_path, s);
        for (k = 0; k < GROUP; k++) {
            MtrVec2 v;
            float gx = c.x + offs[k].x, gy = c.y + offs[k].y;
            ok(mtr_clip_speed((gx - group[k].x) / cfg.dt, (gy - group[k].y) / cfg.dt, cfg.target_speed, &v),
               "mtr_clip_speed");
            group[k].vx = v.x;
            group[k].vy = v.y;
            ok(mtr_advance(&map, &group[k], cfg.dt, &group[k]), "mtr_advance");
        }
    }
    free(raw);
    free(bytes);
    return 0;
}
