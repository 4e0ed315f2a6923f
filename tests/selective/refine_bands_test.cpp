// refine_bands_test.cpp: -Ed's refinement band by band (qsr::RefinedBands over a PlanStream) gives
// refine_plan's tree, samples, values, counts and pictures on the plan made whole, on any number of
// threads, holding a few bands at a time.
#include "render_setup.h"
#include "selective/plan_picture_rows.h"
#include "selective/plan_pictures.h"
#include "selective/plan_stream.h"
#include "selective/refine.h"
#include "selective/refine_bands.h"
#include "test_guides.h"

#include <catch2/catch.hpp>

#include <cstdio>
#include <fstream>
#include <iterator>
#include <vector>

using qsr_test::temp_path;

namespace {

std::string bytes_of(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

struct Rows {
    std::vector<float> rgb;
    std::vector<uint8_t> sampled;
};

} // namespace

TEST_CASE("refined band by band: refine_plan's plan, values and pictures", "[refine]") {
    struct Case {
        int w, h, max_leaf, min_leaf, threads;
        double contrast, pj;
        bool lined;
    };
    for (const Case& c : {Case{64, 32, 8, 1, 2, 0.3, 0.67, false}, Case{61, 77, 8, 1, 3, 0.3, 0.67, true},
                          Case{64, 70, 16, 2, 1, 0.2, 0.0, true}, Case{40, 50, 4, 1, 2, 0.1, 0.5, false},
                          Case{33, 9, 8, 1, 1, 1e9, 0.67, true}}) {
        INFO(c.w << "x" << c.h << " -Ex " << c.max_leaf << " -En " << c.min_leaf << " -n " << c.threads
                 << " -Ed " << c.contrast);
        const rt::Guide g = c.lined ? qsr_test::lined_guide(c.w, c.h, 7) : qsr_test::constant_guide(c.w, c.h, 0);
        qsr::SelectiveOptions o;
        o.qt.max_leaf = c.max_leaf, o.qt.min_leaf = c.min_leaf, o.refine = c.contrast;
        o.quadtree_image = temp_path("bands_whole_tree.pgm");
        o.samples_image = temp_path("bands_whole_samples.pgm");
        // The plan made whole, refined in memory.
        qsr_test::Setup a(c.w, c.h, {}, c.threads);
        qsr::Plan whole = qsr::make_plan(g, o, c.pj, 0);
        qsr::refine_plan(*a.frame, whole, c.contrast, c.min_leaf, c.pj, 0, c.threads);
        qsr::write_plan_pictures(o, whole, "test");
        // The plan made as it is traced, refined band by band.
        qsr_test::Setup b(c.w, c.h, {}, 4 - c.threads);
        rt::GuideRows rows(g);
        qsr::PlanStream stream(rows, o, c.pj, 0, rt::TileRect());
        const qsr::RefinedBands bands(*b.frame, stream, rows, o, c.pj, 0, 4 - c.threads);
        CHECK(bands.samples() == whole.samples);
        CHECK(bands.refined_samples() == whole.refined_samples);
        CHECK(bands.passes() == whole.refine_passes);
        if (c.contrast < 1e6) CHECK(bands.passes() > 0);
        CHECK(bands.most_held() <= 3);
        Rows got{std::vector<float>(3 * static_cast<size_t>(c.w) * c.h, -1.0f),
                 std::vector<uint8_t>(static_cast<size_t>(c.w) * c.h, 9)};
        int next = 2;
        bands.emit(2, [&](int r, const float* rgb, const uint8_t* sampled) {
            REQUIRE(r == next++);
            std::copy(rgb, rgb + 3 * c.w, &got.rgb[3 * static_cast<size_t>(r) * c.w]);
            std::copy(sampled, sampled + c.w, &got.sampled[static_cast<size_t>(r) * c.w]);
        }, nullptr, nullptr);
        REQUIRE(next == c.h);
        const size_t skip = 2 * static_cast<size_t>(c.w); // rows before first_row are not emitted
        CHECK(std::equal(got.rgb.begin() + 3 * skip, got.rgb.end(), whole.traced_rgb.begin() + 3 * skip));
        CHECK(std::equal(got.sampled.begin() + skip, got.sampled.end(), whole.sampled.begin() + skip));
        qsr::SelectiveOptions s = o;
        s.quadtree_image = temp_path("bands_tree.pgm");
        s.samples_image = temp_path("bands_samples.pgm");
        {
            qsr::PlanPictureRows pics(s, c.w, c.h, "test");
            bands.draw(pics);
        }
        CHECK(bytes_of(s.quadtree_image) == bytes_of(o.quadtree_image));
        CHECK(bytes_of(s.samples_image) == bytes_of(o.samples_image));
        for (const std::string& f : {o.quadtree_image, o.samples_image, s.quadtree_image, s.samples_image})
            std::remove(f.c_str());
    }
}

TEST_CASE("refined band by band: a tall picture holds three bands at a time", "[refine]") {
    const int W = 32, H = 400;
    qsr::SelectiveOptions o;
    o.refine = 0.3;
    qsr_test::Setup s(W, H, {}, 2);
    rt::GuideRows rows(qsr_test::constant_guide(W, H, 0));
    qsr::PlanStream stream(rows, o, 0.67, 0, rt::TileRect());
    const qsr::RefinedBands bands(*s.frame, stream, rows, o, 0.67, 0, 2);
    REQUIRE(bands.passes() > 0);
    REQUIRE(bands.most_held() == 3);
}
