// OpenEXR output (`avis render -o out.exr`): the linear colour and, when asked, named layers in
// the same file, the way compositors read them. Written through write_file_atomic like every image.
#pragma once

#include "core/error.hpp"
#include "core/io/image.hpp"

#include <string>

namespace avis {

struct ExrImage {
    const Image* color = nullptr;   // R, G, B: the linear colour of the PFM output (required)
    const Image* alpha = nullptr;   // A: the covered fraction (--alpha's values)
    const Image* depth = nullptr;   // Z (always 32-bit float): view-space depth, +inf where no facet
    const Image* ids = nullptr;     // id (32-bit unsigned int): the facet id at the pixel centre,
                                    // 4294967295 (uint32 of --ids' -1) where none
    const Image* shadow = nullptr;  // shadow: the --shadow-mask fraction
    bool half = true;               // R, G, B, A and shadow as 16-bit half floats (else 32-bit floats)
};

// Whether this build writes EXR (OpenEXR found at configure time).
bool exr_supported();
// The file's bytes (ZIP compression, scanlines, rows top to bottom as in every avis image).
Result<std::string> encode_exr(const ExrImage& img);
Status write_exr(const std::string& path, const ExrImage& img);

}  // namespace avis
