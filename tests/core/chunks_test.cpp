// chunks_test.cpp: FrameRenderer::run_chunks, the schedule that lets threads share the ambient
// cache deterministically: every chunk once, each only after the chunks whose records it sees,
// waves reported in order, reading order on one thread, errors and stops.
#include "rtrace_core/frame.h"
#include "rtrace_core/scene.h"

#include <catch2/catch.hpp>

#include <atomic>
#include <chrono>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <vector>

using namespace rt;

namespace {

struct Fixture {
    Scene scene = read_scene_text("void plastic w 0 0 5 .5 .5 .5 0 0\n"
                                  "w sphere ball 0 0 4 0 0 0 1\n",
                                  "chunks.rad");
    Renderer ren{scene, RenderOptions()};
    View view;
    FrameOptions fo;
    FrameRenderer frame{ren, view, fo};
};

} // namespace

TEST_CASE("run_chunks: every chunk once, each after the chunks it sees, waves in order",
          "[frame][chunks]") {
    Fixture f;
    const int waves = 14, per_wave = 5;
    for (int threads : {1, 2, 3, 8}) {
        INFO(threads << " threads");
        std::mutex mu;
        std::vector<int> state(waves * per_wave, 0); // 0 not started, 1 running, 2 done
        std::vector<int> order, reported;
        bool early = false, out_of_cone = false;
        f.frame.run_chunks(
            waves, per_wave, threads,
            [&](int w, int k) {
                {
                    std::lock_guard<std::mutex> lk(mu);
                    CHECK(state[w * per_wave + k] == 0);
                    state[w * per_wave + k] = 1;
                    order.push_back(w * per_wave + k);
                    for (int j = std::max(0, k - 1); w > 0 && j <= std::min(per_wave - 1, k + 1); ++j)
                        if (state[(w - 1) * per_wave + j] != 2) early = true;
                    // Everything the chunk sees is done: its past cone, |dk| <= dw.
                    for (int dw = 1; dw <= w; ++dw)
                        for (int j = std::max(0, k - dw); j <= std::min(per_wave - 1, k + dw); ++j)
                            if (state[(w - dw) * per_wave + j] != 2) out_of_cone = true;
                }
                // Uneven work, so that threads overtake each other.
                std::this_thread::sleep_for(std::chrono::microseconds(((w * 7 + k * 13) % 5) * 300));
                std::lock_guard<std::mutex> lk(mu);
                state[w * per_wave + k] = 2;
            },
            [&](int w) {
                std::lock_guard<std::mutex> lk(mu);
                for (int k = 0; k < per_wave; ++k)
                    CHECK(state[w * per_wave + k] == 2);
                reported.push_back(w);
            },
            nullptr);
        CHECK_FALSE(early);
        CHECK_FALSE(out_of_cone);
        CHECK(order.size() == static_cast<size_t>(waves * per_wave));
        for (int s : state)
            CHECK(s == 2);
        REQUIRE(reported.size() == static_cast<size_t>(waves));
        for (int w = 0; w < waves; ++w)
            CHECK(reported[w] == w);
        if (threads == 1)
            for (size_t i = 0; i < order.size(); ++i)
                CHECK(order[i] == static_cast<int>(i));
    }
}

TEST_CASE("run_chunks: a failing chunk stops the rest and its error comes out; a stop starts no "
          "more chunks",
          "[frame][chunks]") {
    Fixture f;
    std::atomic<int> ran{0};
    CHECK_THROWS_WITH(f.frame.run_chunks(
                          20, 4, 3,
                          [&](int w, int k) {
                              ++ran;
                              if (w == 2 && k == 1) throw std::runtime_error("chunk 2.1 failed");
                          },
                          nullptr, nullptr),
                      "chunk 2.1 failed");
    // Chunks with 2.1 in their cone never start: of wave 3 only the one not beside it, none of
    // wave 4 on.
    CHECK(ran.load() < 4 * 4);
    std::atomic<bool> stop{false};
    std::vector<int> reported;
    ran = 0;
    f.frame.run_chunks(
        20, 4, 2,
        [&](int w, int) {
            ++ran;
            if (w == 5) stop = true;
        },
        [&](int w) { reported.push_back(w); }, &stop);
    CHECK(ran.load() < 20 * 4);
    CHECK(ran.load() >= 5 * 4 + 1);
    REQUIRE_FALSE(reported.empty());
    CHECK(reported.size() < 20);
    for (size_t i = 0; i < reported.size(); ++i)
        CHECK(reported[i] == static_cast<int>(i));
}

TEST_CASE("run_chunks: a slow wave_done holds the threads back, per_wave waves deep at most",
          "[frame][chunks]") {
    // A writer far slower than the chunks (which do nothing): threads that ran on regardless
    // would finish every wave while it writes the first. No chunk may start per_wave waves or
    // more below the last wave handed out.
    Fixture f;
    const int waves = 40, per_wave = 3;
    for (int threads : {1, 2, 4}) {
        INFO(threads << " threads");
        std::mutex mu;
        int handed = 0, deepest = 0;
        f.frame.run_chunks(
            waves, per_wave, threads,
            [&](int w, int) {
                std::lock_guard<std::mutex> lk(mu);
                deepest = std::max(deepest, w - handed);
            },
            [&](int w) {
                std::this_thread::sleep_for(std::chrono::milliseconds(2)); // the writer at work
                std::lock_guard<std::mutex> lk(mu);
                handed = w + 1;
            },
            nullptr);
        REQUIRE(handed == waves);
        REQUIRE(deepest < per_wave);
        REQUIRE(deepest >= 1); // the threads ran ahead of the writer, as far as they may
    }
}
