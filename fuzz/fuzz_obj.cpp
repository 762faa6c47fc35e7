// libFuzzer target: the OBJ parser (core/io/mesh_soup.hpp parse_obj) on arbitrary bytes, then the soup
// into a scene. Run: build-fuzz/fuzz/fuzz_obj fuzz/corpus/obj (see README, "Fuzzing").
#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    auto soup = avis::parse_obj("fuzz.obj", avis::fuzz::bytes(data, size));
    if (soup) avis::fuzz::consume(*soup);
    return 0;
}
