// Helpers shared by the I/O tests: a per-process temporary directory and file writers.
#pragma once

#include "temp_dir.hpp"

#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>

namespace avis::test {

// `<tmp>/avis_<name>_<pid>`, created on first use and removed with its files when the process ends.
inline std::filesystem::path temp_dir(const std::string& name) { return process_temp_dir(name); }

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
