// What machine and build a benchmark ran on: every benchmark's JSON carries this block.
#pragma once

#include <nlohmann/json.hpp>

#include <CGAL/version.h>
#include <tbb/version.h>

#include <fstream>
#include <string>
#include <thread>

namespace avis::bench {

inline std::string cpu_model() {
    std::ifstream in("/proc/cpuinfo");
    std::string line;
    while (std::getline(in, line))
        if (line.rfind("model name", 0) == 0) return line.substr(line.find(':') + 2);
    return "unknown";
}

inline nlohmann::ordered_json machine() {
    nlohmann::ordered_json m;
    m["cpu"] = cpu_model();
    m["nproc"] = std::thread::hardware_concurrency();
#ifdef NDEBUG
    m["build_type"] = "Release";
#else
    m["build_type"] = "Debug";
#endif
    m["compiler"] = std::string("g++ ") + __VERSION__;
    m["avis"] = AVIS_VERSION;
    m["cgal"] = CGAL_VERSION_STR;
    m["tbb"] = std::to_string(TBB_VERSION_MAJOR) + "." + std::to_string(TBB_VERSION_MINOR);
    return m;
}

}  // namespace avis::bench
