// libFuzzer target: the PLY parser (core/io/mesh_soup.hpp parse_ply) on arbitrary bytes, then the soup
// into a scene. Run: build-fuzz/fuzz/fuzz_ply fuzz/corpus/ply (see README, "Fuzzing").
#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    auto soup = avis::parse_ply("fuzz.ply", avis::fuzz::bytes(data, size));
    if (soup) avis::fuzz::consume(*soup);
    return 0;
}
