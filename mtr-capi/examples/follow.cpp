// follow.cpp: the MTR camera following a scripted group, from C++17.
//
// The same scenario as follow.c (the runtime's golden scenario: a group of
// 8 walking MTR 0's supporting path and back), written the way an engine
// would hold the runtime: a Map that owns the file's bytes, a Camera that
// owns its planner memory (aligned operator new), exceptions for error
// codes. One line per frame, "frame x y heading" as float bits in hex.
//
//   c++ -std=c++17 -Wall -Wextra -Werror -I mtr-capi/include mtr-capi/examples/follow.cpp
//       target/release/libmtr_capi.a -lpthread -ldl -lm -o follow_cpp   (one line)
//   ./follow_cpp tests/golden/bars.mtr 300
//
// Exit status: 0 success, 2 bad input, 1 an unexpected error code.
#include "mtr.h"

#include <array>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <memory>
#include <new>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

struct MtrFailure : std::runtime_error {
    MtrError code;
    MtrFailure(MtrError c, const std::string &what) : std::runtime_error(what + ": " + mtr_error_message(c)), code(c) {}
};

void check(MtrError e, const char *what) {
    if (e != MTR_ERROR_OK) throw MtrFailure(e, what);
}

std::uint32_t bits(float f) {
    std::uint32_t u;
    std::memcpy(&u, &f, sizeof u);
    return u;
}

// A loaded map: owns the bytes the runtime borrows.
class Map {
  public:
    explicit Map(std::vector<unsigned char> bytes) : bytes_(std::move(bytes)) {
        MtrLoadFailure why{};
        MtrError e = mtr_map_load(bytes_.data(), bytes_.size(), &map_, &why);
        if (e == MTR_ERROR_INVALID_MAP)
            throw std::invalid_argument("byte " + std::to_string(why.offset) + ": " + why.message);
        check(e, "mtr_map_load");
        check(mtr_map_info(&map_, &info_), "mtr_map_info");
    }
    Map(const Map &) = delete;
    Map &operator=(const Map &) = delete;
    const MtrMap *get() const { return &map_; }
    const MtrMapInfo &info() const { return info_; }

  private:
    std::vector<unsigned char> bytes_;  // must outlive map_ (declared first)
    MtrMap map_{};
    MtrMapInfo info_{};
};

// A planner in memory this object owns.
class Camera {
  public:
    Camera(const Map &map, const MtrPlannerConfig &cfg, MtrPose start, std::uint32_t capacity) {
        check(mtr_planner_layout(capacity, cfg.horizon, &layout_), "mtr_planner_layout");
        mem_ = ::operator new(layout_.bytes, std::align_val_t(layout_.align));
        MtrError e = mtr_planner_create(map.get(), &cfg, &start, capacity, mem_, layout_.bytes, &planner_);
        if (e != MTR_ERROR_OK) {
            ::operator delete(mem_, std::align_val_t(layout_.align));
            throw MtrFailure(e, "mtr_planner_create");
        }
    }
    ~Camera() { ::operator delete(mem_, std::align_val_t(layout_.align)); }
    Camera(const Camera &) = delete;
    Camera &operator=(const Camera &) = delete;

    MtrStepOutput step(const MtrTarget *seen, std::size_t n, std::uint32_t group) {
        MtrStepOutput out{};
        check(mtr_planner_step(planner_, seen, n, group, &out), "mtr_planner_step");
        return out;
    }

  private:
    MtrPlannerLayout layout_{};
    void *mem_ = nullptr;
    MtrPlanner *planner_ = nullptr;
};

constexpr int kGroup = 8;

int run(const char *path, long frames) {
    std::ifstream in(path, std::ios::binary);
    if (!in) {
        std::fprintf(stderr, "error: %s: cannot read\n", path);
        return 2;
    }
    std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::unique_ptr<Map> owned;
    try {
        owned = std::make_unique<Map>(std::move(bytes));
    } catch (const std::exception &e) {
        std::fprintf(stderr, "error: %s: %s\n", path, e.what());
        return 2;
    }
    const Map &map = *owned;
    const MtrMapInfo &info = map.info();
    const float cs = info.cell_size;

    MtrPlannerConfig cfg{};
    check(mtr_planner_config_default(&cfg), "mtr_planner_config_default");
    cfg.horizon = 20;
    cfg.dt = 0.1f;
    cfg.camera_speed = 20.0f * cs;
    cfg.target_speed = 10.0f * cs;
    cfg.view = MtrView{1.6f, 0.0f, 25.0f * cs};
    cfg.ghosts = 1;
    cfg.unlimited_speed = 0;
    cfg.standoff = 1;
    cfg.search = 1;

    float len = 0.0f;
    if (info.mtr_count > 0) check(mtr_path_length(map.get(), 0, &len), "mtr_path_length");
    const bool has_path = info.mtr_count > 0 && len > 0.0f;
    auto centre_at = [&](float s) {
        MtrVec2 c{};
        if (has_path) {
            check(mtr_path_point(map.get(), 0, s, &c), "mtr_path_point");
        } else {
            c.x = info.origin_x + 0.5f * cs * static_cast<float>(info.width);
            c.y = info.origin_y + 0.5f * cs * static_cast<float>(info.height);
        }
        return c;
    };
    const float ds = has_path ? 0.9f * cfg.target_speed * cfg.dt / len : 0.0f;
    std::array<MtrVec2, kGroup> offs{};
    for (int k = 0; k < kGroup; ++k)
        offs[k] = MtrVec2{(static_cast<float>(k % 3) - 1.0f) * 0.8f * cs, (static_cast<float>(k / 3) - 1.0f) * 0.8f * cs};
    const MtrVec2 c0 = centre_at(0.0f);
    std::array<MtrTarget, kGroup> group{};
    group.fill(MtrTarget{c0.x, c0.y, 0.0f, 0.0f});
    MtrPose pose{c0.x, c0.y, 0.0f};
    Camera camera(map, cfg, pose, 256);  // 256 targets: the same poses as 16 for this group

    float s = 0.0f, dir = 1.0f;
    std::vector<MtrTarget> seen;
    seen.reserve(kGroup);
    for (long f = 0; f < frames; ++f) {
        seen.clear();
        for (const MtrTarget &t : group) {
            std::uint8_t vis = 0;
            check(mtr_sees(map.get(), &pose, &cfg.view, t.x, t.y, &vis), "mtr_sees");
            if (vis) seen.push_back(t);
        }
        pose = camera.step(seen.data(), seen.size(), kGroup).pose;
        std::printf("%ld %08x %08x %08x\n", f, static_cast<unsigned>(bits(pose.x)), static_cast<unsigned>(bits(pose.y)),
                    static_cast<unsigned>(bits(pose.heading)));
        s += dir * ds;
        if (s >= 1.0f) {
            s = 1.0f;
            dir = -1.0f;
        } else if (s <= 0.0f) {
            s = 0.0f;
            dir = 1.0f;
        }
        const MtrVec2 c = centre_at(s);
        for (int k = 0; k < kGroup; ++k) {
            MtrTarget &t = group[k];
            MtrVec2 v{};
            check(mtr_clip_speed((c.x + offs[k].x - t.x) / cfg.dt, (c.y + offs[k].y - t.y) / cfg.dt, cfg.target_speed, &v),
                  "mtr_clip_speed");
            t.vx = v.x;
            t.vy = v.y;
            check(mtr_advance(map.get(), &t, cfg.dt, &t), "mtr_advance");
        }
    }
    return 0;
}

}  // namespace

int main(int argc, char **argv) {
    if (argc != 3) {
        std::fprintf(stderr, "usage: follow_cpp FILE.mtr FRAMES\n");
        return 2;
    }
    char *end = nullptr;
    long frames = std::strtol(argv[2], &end, 10);
    if (*argv[2] == '\0' || *end != '\0' || frames < 0) {
        std::fprintf(stderr, "error: FRAMES must be a whole number, found '%s'\n", argv[2]);
        return 2;
    }
    try {
        return run(argv[1], frames);
    } catch (const std::exception &e) {
        std::fprintf(stderr, "error: %s\n", e.what());
        return 1;
    }
}
