#include "cli/cgal_data.hpp"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <system_error>
#include <unistd.h>

namespace avis::cli {

namespace fs = std::filesystem;

namespace {

constexpr const char* kTarball = "/usr/share/doc/libcgal-dev/data.tar.gz";

// A path as one shell word.
std::string quoted(const std::string& s) {
    std::string q = "'";
    for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return q + "'";
}

}  // namespace

Result<std::string> cgal_meshes_dir(bool quiet) {
    const char* xdg = std::getenv("XDG_CACHE_HOME");
    const char* home = std::getenv("HOME");
    fs::path cache;
    if (xdg && *xdg) cache = xdg;
    else if (home && *home) cache = fs::path(home) / ".cache";
    else return Error{"", 0, "--data: neither XDG_CACHE_HOME nor HOME is set (give --data DIR)"};
    const fs::path root = cache / "avis" / "cgal-data", meshes = root / "data" / "meshes";
    if (fs::is_directory(meshes)) return meshes.string();
    if (!fs::is_regular_file(kTarball))
        return Error{"", 0, std::string("--data: libcgal-demo's meshes are not installed (") + kTarball +
                                "; apt-get install libcgal-demo, or give --data DIR)"};
    // Unpacked beside the cache entry, then renamed into place: an interrupted run leaves no half tree.
    const fs::path tmp = cache / "avis" / ("cgal-data.tmp" + std::to_string(::getpid()));
    std::error_code ec;
    fs::create_directories(tmp, ec);
    if (ec) return Error{tmp.string(), 0, "cannot create the cache directory: " + ec.message()};
    if (!quiet) std::fprintf(stderr, "avis: unpacking libcgal-demo's meshes into %s (once)\n", root.c_str());
    const std::string cmd = "tar xzf " + quoted(kTarball) + " -C " + quoted(tmp.string()) + " data/meshes";
    const int rc = std::system(cmd.c_str());
    if (rc != 0 || !fs::is_directory(tmp / "data" / "meshes")) {
        fs::remove_all(tmp, ec);
        return Error{kTarball, 0, "could not unpack data/meshes (tar exit status " + std::to_string(rc) + ")"};
    }
    fs::rename(tmp, root, ec);
    if (ec && !fs::is_directory(meshes)) {  // another process may have put it there first
        fs::remove_all(tmp, ec);
        return Error{root.string(), 0, "cannot move the unpacked meshes into place"};
    }
    fs::remove_all(tmp, ec);
    return meshes.string();
}

}  // namespace avis::cli
