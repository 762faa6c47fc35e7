// Running the `avis` binary (AVIS_BINARY) from a test: exit code, stdout and stderr, and files in
// a per-process temporary directory (removed when the test process ends).
#pragma once

#include "temp_dir.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <unistd.h>

namespace avis::test {

namespace fs = std::filesystem;

struct Run {
    int code;
    std::string out, err;
};

// The temporary directory of this test process (`<tmp>/avis_<name>_<pid>`), removed at exit.
inline fs::path tmpdir(const std::string& name = "test") { return process_temp_dir(name); }

inline std::string slurp(const fs::path& p) {
    std::ifstream in(p);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

// Runs `avis ARGS` with no standard input.
inline Run run_avis(const std::string& args) {
    const fs::path o = tmpdir() / "stdout", e = tmpdir() / "stderr";
    const std::string cmd = std::string(AVIS_BINARY) + " " + args + " >" + o.string() + " 2>" + e.string() + " </dev/null";
    const int st = std::system(cmd.c_str());
    return {WIFEXITED(st) ? WEXITSTATUS(st) : 128, slurp(o), slurp(e)};
}

// Writes `text` to a file of the temporary directory and returns its path.
inline fs::path write(const std::string& name, const std::string& text) {
    const fs::path p = tmpdir() / name;
    std::ofstream(p) << text;
    return p;
}

// A failed run: non-zero exit, one line on stderr naming `name`, and no output file.
inline void check_fails(const std::string& args, const std::string& name, const fs::path& output) {
    fs::remove(output);
    const Run r = run_avis(args);
    INFO("avis " << args << "\nstderr: " << r.err);
    CHECK(r.code != 0);
    CHECK(r.err.find(name) != std::string::npos);
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
    CHECK_FALSE(fs::exists(output));
}

}  // namespace avis::test
