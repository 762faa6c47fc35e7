#include "core/io/exr.hpp"

#ifdef AVIS_HAVE_OPENEXR
#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfIO.h>
#include <ImfOutputFile.h>
#include <half.h>
#endif

#include <cstdint>
#include <cstring>
#include <exception>
#include <vector>

namespace avis {

#ifdef AVIS_HAVE_OPENEXR

namespace {

// OpenEXR's output stream into a string (the bytes then go through write_file_atomic).
class StringStream : public Imf::OStream {
public:
    StringStream() : Imf::OStream("memory") {}
    void write(const char c[], int n) override {
        if (pos_ + size_t(n) > bytes.size()) bytes.resize(pos_ + size_t(n));
        std::memcpy(bytes.data() + pos_, c, size_t(n));
        pos_ += size_t(n);
    }
    uint64_t tellp() override { return pos_; }
    void seekp(uint64_t pos) override { pos_ = size_t(pos); }
    std::string bytes;

private:
    size_t pos_ = 0;
};

}  // namespace

bool exr_supported() { return true; }

Result<std::string> encode_exr(const ExrImage& img) {
    const Image& c = *img.color;
    const int W = c.width, H = c.height;
    const size_t n = size_t(W) * H;
    for (const Image* layer : {img.alpha, img.depth, img.ids, img.shadow})
        if (layer && (layer->width != W || layer->height != H || layer->channels != 1))
            return Error{"", 0, "EXR layers must be one-channel images of the colour's size"};
    Imf::Header header(W, H);
    header.compression() = Imf::ZIP_COMPRESSION;
    Imf::FrameBuffer fb;
    // The samples, converted where needed; kept alive until the file is written.
    std::vector<std::vector<half>> halves;
    std::vector<std::vector<float>> floats;
    std::vector<uint32_t> ids;
    halves.reserve(5);
    floats.reserve(5);
    auto add = [&](const char* name, const float* data, size_t stride, bool as_half) {
        if (as_half) {
            std::vector<half>& h = halves.emplace_back(n);
            for (size_t k = 0; k < n; ++k) h[k] = half(data[k * stride]);
            header.channels().insert(name, Imf::Channel(Imf::HALF));
            fb.insert(name, Imf::Slice(Imf::HALF, reinterpret_cast<char*>(h.data()), sizeof(half), sizeof(half) * size_t(W)));
        } else {
            std::vector<float>& f = floats.emplace_back(n);
            for (size_t k = 0; k < n; ++k) f[k] = data[k * stride];
            header.channels().insert(name, Imf::Channel(Imf::FLOAT));
            fb.insert(name, Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(f.data()), sizeof(float), sizeof(float) * size_t(W)));
        }
    };
    const size_t cs = size_t(c.channels);
    add("R", c.data.data(), cs, img.half);
    add("G", c.data.data() + (cs > 1 ? 1 : 0), cs, img.half);
    add("B", c.data.data() + (cs > 2 ? 2 : 0), cs, img.half);
    if (img.alpha) add("A", img.alpha->data.data(), 1, img.half);
    if (img.depth) add("Z", img.depth->data.data(), 1, false);
    if (img.shadow) add("shadow", img.shadow->data.data(), 1, img.half);
    if (img.ids) {
        ids.resize(n);
        for (size_t k = 0; k < n; ++k) ids[k] = uint32_t(int64_t(img.ids->data[k]));  // -1 -> 4294967295
        header.channels().insert("id", Imf::Channel(Imf::UINT));
        fb.insert("id", Imf::Slice(Imf::UINT, reinterpret_cast<char*>(ids.data()), sizeof(uint32_t), sizeof(uint32_t) * size_t(W)));
    }
    try {
        StringStream out;
        {
            Imf::OutputFile file(out, header);
            file.setFrameBuffer(fb);
            file.writePixels(H);
        }
        return std::move(out.bytes);
    } catch (const std::exception& e) {
        return Error{"", 0, std::string("OpenEXR: ") + e.what()};
    }
}

#else

bool exr_supported() { return false; }

Result<std::string> encode_exr(const ExrImage&) {
    return Error{"", 0, "this build of avis has no EXR output (install libopenexr-dev and configure again)"};
}

#endif

Status write_exr(const std::string& path, const ExrImage& img) {
    auto bytes = encode_exr(img);
    if (!bytes) return Error{path, 0, bytes.error().message};
    return write_file_atomic(path, *bytes);
}

}  // namespace avis
