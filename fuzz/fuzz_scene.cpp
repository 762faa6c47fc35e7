// libFuzzer target: the JSON scene-file reader (core/io/io.hpp load_scene_file) on arbitrary bytes,
// through a file in a private temporary directory (the reader takes a path; meshes it names are
// looked up next to it, where there are none).
#include "fuzz_common.hpp"

#include <filesystem>
#include <fstream>
#include <string>
#include <system_error>
#include <unistd.h>

namespace {

// The private directory, removed with its file when the fuzzer exits normally (libFuzzer ends a
// -max_total_time or -runs session with exit(), which runs this destructor; a crash keeps it).
struct ScratchDir {
    std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                ("avis_fuzz_scene_" + std::to_string(::getpid()));
    std::string path = (dir / "scene.json").string();
    ScratchDir() { std::filesystem::create_directories(dir); }
    ~ScratchDir() {
        std::error_code ec;
        std::filesystem::remove_all(dir, ec);
    }
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    static const ScratchDir scratch;
    const std::string& path = scratch.path;
    {
        std::ofstream out(path, std::ios::binary | std::ios::trunc);
        out.write(reinterpret_cast<const char*>(data), std::streamsize(size));
    }
    auto scene = avis::load_scene_file(path);
    if (scene) {
        for (const avis::Facet& f : scene->facets) {
            avis::fuzz::require(!f.rings.empty());
            avis::fuzz::require(f.material >= 0 && size_t(f.material) < scene->materials.size());
        }
        if (scene->camera) {  // the scene's camera must be accepted or refused, never crash
            auto cam = avis::make_camera(*scene->camera, scene->bounds());
            (void)cam;
        }
    }
    return 0;
}
