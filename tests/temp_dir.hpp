// Per-process temporary directories for the tests, removed with their contents when the process
// ends normally (RAII: the owners are function-local statics, destroyed after main returns).
// ctest runs every test case in its own process, and under ctest -j the processes run at once:
// the pid in the name keeps them apart, and a leftover directory with our pid (from a crashed
// earlier process with the same pid) is emptied first. A process killed by a signal or aborted
// by a sanitizer keeps its directory, with the files that show what it was doing.
#pragma once

#include <filesystem>
#include <map>
#include <mutex>
#include <string>
#include <system_error>
#include <unistd.h>

namespace avis::test {

// A directory that lives as long as this object.
class TempDir {
public:
    explicit TempDir(std::filesystem::path path) : path_(std::move(path)) {
        std::error_code ec;
        std::filesystem::remove_all(path_, ec);
        std::filesystem::create_directories(path_);
    }
    ~TempDir() {
        std::error_code ec;  // never throw from a destructor; a failed removal only leaves the directory
        std::filesystem::remove_all(path_, ec);
    }
    TempDir(const TempDir&) = delete;
    TempDir& operator=(const TempDir&) = delete;
    const std::filesystem::path& path() const { return path_; }

private:
    std::filesystem::path path_;
};

// The directory `<tmp>/avis_<name>_<pid>` of this process, created on first use and removed at exit.
inline const std::filesystem::path& process_temp_dir(const std::string& name) {
    static std::mutex m;
    static std::map<std::string, TempDir> dirs;
    const std::lock_guard<std::mutex> lock(m);
    auto it = dirs.find(name);
    if (it == dirs.end())
        it = dirs.try_emplace(name, std::filesystem::temp_directory_path() /
                                        ("avis_" + name + "_" + std::to_string(::getpid())))
                 .first;
    return it->second.path();
}

}  // namespace avis::test
