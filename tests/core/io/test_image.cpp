// core/io/image: PNG and PFM encoding as the README pins them. PNG: 8-bit RGB (gray for one
// channel), rows top to bottom, sRGB-encoded from linear values, decoded here with libpng. PFM:
// "PF" / "Pf", "W H", scale -1.0 (little-endian), then the floats bit for bit, rows bottom to
// top, read back byte by byte. Files are written atomically; a bad extension or directory is
// an error naming the file, and leaves nothing behind.
#include "core/io/image.hpp"
#include "io_test_util.hpp"

#include <png.h>

#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>

using namespace avis;
using namespace avis::test;

namespace {

// A w x h image whose every value differs: channel k of (x, y) = (1 + x + 10 y + 100 k) / 1000.
Image ramp(int w, int h, int c) {
    Image img(w, h, c);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            for (int k = 0; k < c; ++k) img.at(x, y)[k] = float((1 + x + 10 * y + 100 * k) / 1000.0);
    return img;
}

std::string read_bytes(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

// Decodes PNG bytes with libpng's simplified API in the file's own format (no conversion).
struct Decoded {
    int width = 0, height = 0, channels = 0;
    std::vector<unsigned char> pixels;
};
Decoded decode_png(const std::string& bytes) {
    png_image im;
    std::memset(&im, 0, sizeof im);
    im.version = PNG_IMAGE_VERSION;
    REQUIRE(png_image_begin_read_from_memory(&im, bytes.data(), bytes.size()) != 0);
    Decoded d;
    d.width = int(im.width);
    d.height = int(im.height);
    d.channels = int(PNG_IMAGE_PIXEL_CHANNELS(im.format));
    REQUIRE((im.format == PNG_FORMAT_RGB || im.format == PNG_FORMAT_GRAY));
    d.pixels.resize(PNG_IMAGE_SIZE(im));
    REQUIRE(png_image_finish_read(&im, nullptr, d.pixels.data(), 0, nullptr) != 0);
    return d;
}

}  // namespace

TEST_CASE("srgb_encode: the sRGB transfer curve, clamped to [0, 1]", "[image]") {
    CHECK(srgb_encode(0) == 0);
    CHECK(srgb_encode(-1) == 0);
    CHECK(srgb_encode(std::nan("")) == 0);
    CHECK(srgb_encode(1) == 1);
    CHECK(srgb_encode(7) == 1);
    CHECK(srgb_encode(0.002) == Approx(12.92 * 0.002).epsilon(1e-15));
    CHECK(srgb_encode(0.5) == Approx(1.055 * std::pow(0.5, 1 / 2.4) - 0.055).epsilon(1e-15));
}

TEST_CASE("PNG: 8-bit sRGB, rows top to bottom, RGB or gray", "[image][png]") {
    for (int c : {3, 1}) {
        const Image img = ramp(5, 3, c);
        auto bytes = encode_png(img);
        REQUIRE(bytes.ok());
        CHECK(bytes->compare(0, 8, "\x89PNG\r\n\x1a\n") == 0);
        const Decoded d = decode_png(*bytes);
        CHECK(d.width == 5);
        CHECK(d.height == 3);
        REQUIRE(d.channels == c);
        for (int y = 0; y < 3; ++y)
            for (int x = 0; x < 5; ++x)
                for (int k = 0; k < c; ++k) {
                    INFO("channels " << c << " pixel " << x << "," << y << " channel " << k);
                    const long want = std::lround(srgb_encode(img.at(x, y)[k]) * 255.0);
                    CHECK(long(d.pixels[(size_t(y) * 5 + x) * c + k]) == want);
                }
    }
    // Out-of-range and non-finite values are clamped, never wrapped.
    Image e(2, 1, 3);
    e.at(0, 0)[0] = 2.0f, e.at(0, 0)[1] = -1.0f, e.at(0, 0)[2] = std::nanf("");
    e.at(1, 0)[0] = 1.0f, e.at(1, 0)[1] = 0.0f, e.at(1, 0)[2] = INFINITY;
    const Decoded d = decode_png(*encode_png(e));
    CHECK(std::vector<unsigned char>(d.pixels.begin(), d.pixels.end()) == std::vector<unsigned char>{255, 0, 0, 255, 0, 255});
}

TEST_CASE("PFM: header, -1.0 little-endian scale, floats bit for bit, rows bottom to top", "[image][pfm]") {
    for (int c : {3, 1}) {
        const Image img = ramp(4, 3, c);
        const std::string s = encode_pfm(img);
        const std::string header = std::string(c == 3 ? "PF" : "Pf") + "\n4 3\n-1.0\n";
        REQUIRE(s.size() == header.size() + 4 * 3 * size_t(c) * 4);
        CHECK(s.compare(0, header.size(), header) == 0);
        size_t at = header.size();
        for (int y = 2; y >= 0; --y)  // the first stored row is the bottom one
            for (int x = 0; x < 4; ++x)
                for (int k = 0; k < c; ++k) {
                    // Little-endian IEEE 754 single, assembled byte by byte.
                    uint32_t bits = 0;
                    for (int b = 0; b < 4; ++b) bits |= uint32_t(static_cast<unsigned char>(s[at + b])) << (8 * b);
                    float f;
                    std::memcpy(&f, &bits, 4);
                    INFO("channels " << c << " pixel " << x << "," << y << " channel " << k);
                    CHECK(f == img.at(x, y)[k]);
                    at += 4;
                }
        // Round trip through a file.
        const std::string path = (temp_dir("image") / (c == 3 ? "rgb.pfm" : "gray.pfm")).string();
        REQUIRE(write_image(path, img).ok());
        CHECK(read_bytes(path) == s);
        auto back = read_pfm(path);
        REQUIRE(back.ok());
        CHECK(back->width == 4);
        CHECK(back->height == 3);
        CHECK(back->channels == c);
        CHECK(back->data == img.data);
    }
    const std::string bad = write_file(temp_dir("image"), "be.pfm", "PF\n1 1\n1.0\n" + std::string(12, '\0'));
    auto r = read_pfm(bad);
    REQUIRE_FALSE(r.ok());
    CHECK(r.error().what().find("be.pfm") != std::string::npos);  // big-endian scale: refused
}

TEST_CASE("write_image: by extension, atomic, errors name the file", "[image]") {
    const auto dir = temp_dir("image");
    const Image img = ramp(3, 2, 3);
    const std::string png = (dir / "a.PNG").string();
    REQUIRE(write_image(png, img).ok());
    CHECK(read_bytes(png) == *encode_png(img));
    const std::string tga = (dir / "a.tga").string();
    auto e = write_image(tga, img);
    REQUIRE_FALSE(e.ok());
    CHECK(e.error().what().find("a.tga") != std::string::npos);
    CHECK_FALSE(std::filesystem::exists(tga));
    const std::string nodir = (dir / "missing" / "a.png").string();
    auto n = write_image(nodir, img);
    REQUIRE_FALSE(n.ok());
    CHECK(n.error().what().find(nodir) != std::string::npos);
    // Only a.PNG is there: no a.tga, no temporary file.
    size_t files = 0;
    for (const auto& f : std::filesystem::directory_iterator(dir)) files += f.path().filename().string().rfind("a.", 0) == 0;
    CHECK(files == 1);
}
