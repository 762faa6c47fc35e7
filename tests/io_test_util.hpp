// Helpers shared by the I/O tests: a per-test temporary directory and file writers.
#pragma once

#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>

namespace avis::test {

inline std::filesystem::path temp_dir(const std::string& name) {
    auto d = std::filesystem::temp_directory_path() / ("avis_" + name + "_" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d;
}

inline std::string write_file(const std::filesystem::path& dir, const std::string& name, const std::string& bytes) {
    const auto p = dir / name;
    std::ofstream(p, std::ios::binary) << bytes;
    return p.string();
}

template <class T>
void put(std::string& s, T v) {
    s.append(reinterpret_cast<const char*>(&v), sizeof v);  // little-endian hosts (x86, arm)
}

}  // namespace avis::test
