#include "core/io/image.hpp"

#include <png.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <unistd.h>

namespace avis {

double srgb_encode(double v) {
    if (!(v > 0)) return 0;
    if (v >= 1) return 1;
    return v <= 0.0031308 ? 12.92 * v : 1.055 * std::pow(v, 1 / 2.4) - 0.055;
}

double srgb_decode(double v) {
    if (!(v > 0)) return 0;
    if (v >= 1) return 1;
    return v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4);
}

Result<TexturePtr> load_texture(const std::string& path, bool linear, TextureWrap wrap) {
    png_image img{};
    img.version = PNG_IMAGE_VERSION;
    if (!png_image_begin_read_from_file(&img, path.c_str())) {
        const std::string why = img.message[0] ? img.message : "unreadable";
        png_image_free(&img);
        std::FILE* f = std::fopen(path.c_str(), "rb");
        if (!f) return Error{path, 0, std::string("cannot open texture: ") + std::strerror(errno)};
        std::fclose(f);
        return Error{path, 0, "not a readable PNG texture: " + why};
    }
    // Texels are held in doubles and the pyramids round each side up to a power of two (the
    // ripmap four times that): at most 2^24 texels after the rounding.
    auto pow2 = [](size_t n) { size_t p = 1; while (p < n) p <<= 1; return p; };
    if (img.width == 0 || img.height == 0 || img.width > (1u << 24) || img.height > (1u << 24) ||
        pow2(img.width) * pow2(img.height) > (size_t(1) << 24)) {
        png_image_free(&img);
        return Error{path, 0, "texture of " + std::to_string(img.width) + " x " + std::to_string(img.height) +
                                  " texels (at most 2^24, each side rounded up to a power of two)"};
    }
    img.format = PNG_FORMAT_RGB;
    std::vector<unsigned char> px(PNG_IMAGE_SIZE(img));
    if (!png_image_finish_read(&img, nullptr, px.data(), 0, nullptr)) {
        const std::string why = img.message;
        png_image_free(&img);
        return Error{path, 0, "cannot decode PNG texture: " + why};
    }
    const int w = int(img.width), h = int(img.height);
    double lut[256];
    for (int i = 0; i < 256; ++i) lut[i] = linear ? i / 255.0 : srgb_decode(i / 255.0);
    std::vector<Vec3> texels(size_t(w) * h);
    for (int j = 0; j < h; ++j)
        for (int i = 0; i < w; ++i) {
            const unsigned char* p = &px[(size_t(h - 1 - j) * w + i) * 3];
            texels[size_t(j) * w + i] = Vec3(lut[p[0]], lut[p[1]], lut[p[2]]);
        }
    return TexturePtr(std::make_shared<Texture>(path, w, h, std::move(texels), wrap));
}

Status write_file_atomic(const std::string& path, const std::string& bytes) {
    const std::string tmp = path + ".tmp" + std::to_string(::getpid());
    std::FILE* f = std::fopen(tmp.c_str(), "wb");
    if (!f) return Error{path, 0, std::string("cannot write: ") + std::strerror(errno)};
    const bool ok = std::fwrite(bytes.data(), 1, bytes.size(), f) == bytes.size();
    const bool closed = std::fclose(f) == 0;
    if (!ok || !closed) {
        std::remove(tmp.c_str());
        return Error{path, 0, "write failed (disk full?)"};
    }
    if (std::rename(tmp.c_str(), path.c_str()) != 0) {
        const std::string why = std::strerror(errno);
        std::remove(tmp.c_str());
        return Error{path, 0, "cannot rename the temporary file into place: " + why};
    }
    return Ok{};
}

std::string encode_pfm(const Image& img) {
    std::string s = img.channels == 1 ? "Pf\n" : "PF\n";
    s += std::to_string(img.width);
    s += ' ';
    s += std::to_string(img.height);
    s += "\n-1.0\n";
    const size_t row = size_t(img.width) * (img.channels == 1 ? 1 : 3);
    const size_t header = s.size();
    s.resize(header + row * img.height * sizeof(float));
    char* out = s.data() + header;
    for (int y = img.height - 1; y >= 0; --y) {  // bottom row first
        for (int x = 0; x < img.width; ++x) {
            const float* p = img.at(x, y);
            float v[3] = {p[0], img.channels > 1 ? p[1] : p[0], img.channels > 2 ? p[2] : p[0]};
            const int n = img.channels == 1 ? 1 : 3;
            std::memcpy(out, v, n * sizeof(float));  // x86-64 is little-endian, as "-1.0" says
            out += n * sizeof(float);
        }
    }
    return s;
}

Result<Image> read_pfm(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) return Error{path, 0, "cannot open"};
    std::string magic;
    int w = 0, h = 0;
    double scale = 0;
    in >> magic >> w >> h >> scale;
    if (!in || (magic != "PF" && magic != "Pf") || w <= 0 || h <= 0 || scale >= 0 || size_t(w) * h > (size_t(1) << 32))
        return Error{path, 0, "not a little-endian PFM image"};
    in.get();
    const int c = magic == "PF" ? 3 : 1;
    Image img(w, h, c);
    for (int y = h - 1; y >= 0; --y)
        if (!in.read(reinterpret_cast<char*>(img.at(0, y)), std::streamsize(sizeof(float)) * w * c))
            return Error{path, 0, "truncated PFM data"};
    return img;
}

namespace {
void png_append(png_structp png, png_bytep data, png_size_t n) {
    static_cast<std::string*>(png_get_io_ptr(png))->append(reinterpret_cast<char*>(data), n);
}

// libpng reports errors by longjmp: this frame holds nothing but what libpng owns.
bool png_encode_rows(std::string& out, const Image& img, const std::vector<png_byte>& pixels) {
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
    png_infop info = png ? png_create_info_struct(png) : nullptr;
    if (!info) {
        png_destroy_write_struct(&png, nullptr);
        return false;
    }
    if (setjmp(png_jmpbuf(png))) {
        png_destroy_write_struct(&png, &info);
        return false;
    }
    const int c = img.channels >= 3 ? 3 : 1;
    png_set_write_fn(png, &out, png_append, nullptr);
    png_set_IHDR(png, info, img.width, img.height, 8, c == 3 ? PNG_COLOR_TYPE_RGB : PNG_COLOR_TYPE_GRAY,
                 PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_set_sRGB(png, info, PNG_sRGB_INTENT_PERCEPTUAL);
    png_write_info(png, info);
    for (int y = 0; y < img.height; ++y)
        png_write_row(png, const_cast<png_bytep>(&pixels[size_t(y) * img.width * c]));
    png_write_end(png, nullptr);
    png_destroy_write_struct(&png, &info);
    return true;
}

}  // namespace

Result<std::string> encode_png(const Image& img) {
    const int c = img.channels >= 3 ? 3 : 1;
    std::vector<png_byte> pixels(size_t(img.width) * img.height * c);
    for (int y = 0; y < img.height; ++y)
        for (int x = 0; x < img.width; ++x)
            for (int k = 0; k < c; ++k)
                pixels[(size_t(y) * img.width + x) * c + k] = png_byte(std::lround(srgb_encode(img.at(x, y)[k]) * 255.0));
    std::string out;
    if (!png_encode_rows(out, img, pixels)) return Error{"", 0, "libpng failed to encode the image"};
    return out;
}

Status write_image(const std::string& path, const Image& img) {
    const auto dot = path.rfind('.');
    std::string ext = dot == std::string::npos ? "" : path.substr(dot + 1);
    for (char& ch : ext) ch = char(std::tolower((unsigned char)ch));
    if (ext == "pfm") return write_file_atomic(path, encode_pfm(img));
    if (ext == "png") {
        auto bytes = encode_png(img);
        if (!bytes) return Error{path, 0, bytes.error().message};
        return write_file_atomic(path, *bytes);
    }
    return Error{path, 0, "unknown image extension '." + ext + "' (use .png or .pfm)"};
}

}  // namespace avis
