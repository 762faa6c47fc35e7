// What machine and build a measurement ran on: every benchmark's JSON carries this block
// (bench/*, `avis bench`). Header-only: it reports the build of the file that includes it.
#pragma once

#include <nlohmann/json.hpp>

#include <CGAL/version.h>
#include <glm/detail/setup.hpp>
#include <tbb/version.h>

#include <ctime>
#include <sys/resource.h>
#include <fstream>
#include <string>
#include <thread>

namespace avis {

inline std::string cpu_model() {
    std::ifstream in("/proc/cpuinfo");
    std::string line;
    while (std::getline(in, line))
        if (line.rfind("model name", 0) == 0) return line.substr(line.find(':') + 2);
    return "unknown";
}

inline nlohmann::ordered_json machine_info() {
    nlohmann::ordered_json m;
    m["cpu"] = cpu_model();
    m["nproc"] = std::thread::hardware_concurrency();
#ifdef NDEBUG
    m["build_type"] = "Release";
#else
    m["build_type"] = "Debug";
#endif
#if defined(__clang__)
    m["compiler"] = std::string("clang++ ") + __clang_version__;
#else
    m["compiler"] = std::string("g++ ") + __VERSION__;
#endif
#if defined(__SANITIZE_ADDRESS__)
    m["sanitizers"] = "address";
#endif
    m["avis"] = AVIS_VERSION;
    m["cgal"] = CGAL_VERSION_STR;
    m["tbb"] = std::to_string(TBB_VERSION_MAJOR) + "." + std::to_string(TBB_VERSION_MINOR);
    m["glm"] = GLM_VERSION;
    char date[32];
    const std::time_t now = std::time(nullptr);
    std::strftime(date, sizeof date, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
    m["date"] = date;
    return m;
}

}  // namespace avis

namespace avis::bench {

inline nlohmann::ordered_json machine() { return machine_info(); }

// The process's peak resident set so far, in MiB (getrusage: ru_maxrss is in KiB on Linux).
inline double peak_rss_mib() {
    rusage u{};
    getrusage(RUSAGE_SELF, &u);
    return double(u.ru_maxrss) / 1024.0;
}

// The first two keys of every benchmark's JSON: its name and the machine block.
inline nlohmann::ordered_json run_header(const char* benchmark) {
    nlohmann::ordered_json out;
    out["benchmark"] = benchmark;
    out["machine"] = machine();
    return out;
}

}  // namespace avis::bench
