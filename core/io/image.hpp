// Images and their files: PNG (8-bit sRGB), PFM (linear float, pinned layout). Every file is
// written atomically: a temporary file beside the target, then a rename, so a failed run
// leaves no partial output.
#pragma once

#include "core/memory.hpp"
#include "core/error.hpp"
#include "core/geometry.hpp"
#include "core/texture.hpp"

#include <string>
#include <vector>

namespace avis {

// Row-major, row 0 at the top, `channels` floats per pixel.
struct Image {
    int width = 0, height = 0, channels = 1;
    std::vector<float> data;

    Image() = default;
    Image(int w, int h, int c, float fill = 0) : width(w), height(h), channels(c) {
        reserve_huge(data, size_t(w) * h * c);
        data.assign(size_t(w) * h * c, fill);
    }
    float* at(int x, int y) { return &data[(size_t(y) * width + x) * channels]; }
    const float* at(int x, int y) const { return &data[(size_t(y) * width + x) * channels]; }
};

// Linear [0, 1] to the sRGB transfer curve.
double srgb_encode(double linear);

// Writes `bytes` to `path` through a temporary file and a rename.
Status write_file_atomic(const std::string& path, const std::string& bytes);

// PFM: "PF" (3 channels) or "Pf" (1), "W H", "-1.0", little-endian floats, rows bottom to top.
std::string encode_pfm(const Image& img);
Result<Image> read_pfm(const std::string& path);
// PNG: 8-bit RGB (or gray for one channel), sRGB-encoded from linear values.
Result<std::string> encode_png(const Image& img);
// Reads a PNG texture (any PNG libpng reads: gray, palette, 16-bit, alpha dropped) as 8-bit RGB,
// decoded from sRGB to linear unless `linear` (the values are then linear already). Rows are
// flipped so that v = 0 is the image's bottom row. Errors name the file.
Result<TexturePtr> load_texture(const std::string& path, bool linear = false, TextureWrap wrap = TextureWrap::repeat);
// sRGB transfer curve to linear [0, 1].
double srgb_decode(double encoded);
// By extension: .png or .pfm.
Status write_image(const std::string& path, const Image& img);

}  // namespace avis
