// EXR output read back with the OpenEXR library: `avis render -o F.exr --layers ...` holds the
// same values as the PFM outputs of the same view (colour, --alpha, --depth, --ids,
// --shadow-mask): exactly as 32-bit floats, rounded to half as 16-bit halves; ids as uint32 with
// uint32(-1) where no facet is seen, depth as Z (+inf where none).
#include "cli_testing.hpp"
#include "core/io/exr.hpp"
#include "core/io/image.hpp"

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <half.h>

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

using namespace avis;
using namespace avis::test;

namespace {

struct Exr {
    int width = 0, height = 0;
    std::map<std::string, Imf::PixelType> types;
    std::map<std::string, std::vector<float>> floats;  // FLOAT and HALF channels, as floats
    std::vector<uint32_t> ids;
};

Exr read_exr(const std::string& path) {
    Imf::InputFile file(path.c_str());
    const Imath::Box2i dw = file.header().dataWindow();
    Exr e;
    e.width = dw.max.x - dw.min.x + 1;
    e.height = dw.max.y - dw.min.y + 1;
    const size_t n = size_t(e.width) * e.height;
    Imf::FrameBuffer fb;
    for (auto it = file.header().channels().begin(); it != file.header().channels().end(); ++it) {
        const std::string name = it.name();
        e.types[name] = it.channel().type;
        if (it.channel().type == Imf::UINT) {
            e.ids.assign(n, 0);
            fb.insert(name, Imf::Slice(Imf::UINT, reinterpret_cast<char*>(e.ids.data()), sizeof(uint32_t), sizeof(uint32_t) * e.width));
        } else {  // OpenEXR converts HALF to the FLOAT slice
            std::vector<float>& v = e.floats[name];
            v.assign(n, 0.f);
            fb.insert(name, Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(v.data()), sizeof(float), sizeof(float) * e.width));
        }
    }
    file.setFrameBuffer(fb);
    file.readPixels(dw.min.y, dw.max.y);
    return e;
}

float as_half(float v) { return float(half(v)); }

}  // namespace

TEST_CASE("EXR output: colour and layers equal the PFM outputs of the same view", "[exr][cli]") {
    const fs::path d = tmpdir("exr");
    const std::string view = "render --size 40x30 --aa exact --shadows volume --light 2,5,3 -q";
    const std::string pfm = view + " -o " + (d / "c.pfm").string() + " --alpha " + (d / "a.pfm").string() + " --ids " +
                            (d / "i.pfm").string() + " --depth " + (d / "z.pfm").string() + " --shadow-mask " +
                            (d / "s.pfm").string();
    REQUIRE(run_avis(pfm).code == 0);
    const Image c = *read_pfm((d / "c.pfm").string()), a = *read_pfm((d / "a.pfm").string()), i = *read_pfm((d / "i.pfm").string()),
                z = *read_pfm((d / "z.pfm").string()), s = *read_pfm((d / "s.pfm").string());
    const size_t n = 40 * 30;
    REQUIRE(c.data.size() == 3 * n);

    for (const std::string type : {"float", "half"}) {
        INFO(type);
        const std::string out = (d / ("o_" + type + ".exr")).string();
        REQUIRE(run_avis(view + " -o " + out + " --layers ids,depth,alpha,shadow --exr-type " + type).code == 0);
        const Exr e = read_exr(out);
        REQUIRE(e.width == 40);
        REQUIRE(e.height == 30);
        const Imf::PixelType colour = type == "half" ? Imf::HALF : Imf::FLOAT;
        CHECK(e.types.size() == 7);
        for (const char* ch : {"R", "G", "B", "A", "shadow"}) CHECK(e.types.at(ch) == colour);
        CHECK(e.types.at("Z") == Imf::FLOAT);
        CHECK(e.types.at("id") == Imf::UINT);
        auto same = [&](float exr, float pfm) { return exr == (type == "half" ? as_half(pfm) : pfm); };
        size_t seen = 0, background = 0, fractional = 0;
        for (size_t k = 0; k < n; ++k) {
            for (int ch = 0; ch < 3; ++ch) REQUIRE(same(e.floats.at(std::string(1, "RGB"[ch]))[k], c.data[3 * k + size_t(ch)]));
            REQUIRE(same(e.floats.at("A")[k], a.data[k]));
            REQUIRE(same(e.floats.at("shadow")[k], s.data[k]));
            REQUIRE((e.floats.at("Z")[k] == z.data[k]));  // +inf stays +inf
            const int id = int(i.data[k]);
            REQUIRE(e.ids[k] == uint32_t(id));
            if (id < 0) {
                ++background;
                REQUIRE(e.ids[k] == 4294967295u);
                REQUIRE(std::isinf(e.floats.at("Z")[k]));
            } else {
                ++seen;
                REQUIRE(std::isfinite(e.floats.at("Z")[k]));
            }
            fractional += a.data[k] > 0 && a.data[k] < 1;
        }
        CHECK(seen > 100);
        CHECK(background > 10);
        CHECK(fractional > 10);
    }
    // Without --layers: the colour only.
    const std::string plain = (d / "plain.exr").string();
    REQUIRE(run_avis(view + " -o " + plain).code == 0);
    const Exr p = read_exr(plain);
    CHECK(p.types.size() == 3);
    CHECK(p.types.count("R") == 1);
    CHECK(p.ids.empty());
}

TEST_CASE("EXR flag errors leave no file", "[exr][cli][bad]") {
    const fs::path d = tmpdir("exr");
    struct Case {
        std::string args, words;
    } cases[] = {
        {"-o " + (d / "x.png").string() + " --layers ids", "--layers"},
        {"-o " + (d / "x.exr").string() + " --layers ids,colour", "unknown layer 'colour'"},
        {"-o " + (d / "x.exr").string() + " --shadows none --layers shadow", "--shadows"},
        {"-o " + (d / "x.exr").string() + " --exr-type double", "--exr-type"},
    };
    for (const Case& k : cases) {
        INFO(k.args);
        const Run r = run_avis("render --size 8x6 -q " + k.args);
        CHECK(r.code == 2);
        CHECK(r.err.find(k.words) != std::string::npos);
        CHECK(r.err.find('\n') == r.err.size() - 1);
    }
    CHECK_FALSE(fs::exists(d / "x.exr"));
    CHECK_FALSE(fs::exists(d / "x.png"));
}
