// Whole-scene checks done once a loader has added every face (internal to the loaders).
#pragma once

#include "core/scene.hpp"

namespace avis {

// Counts duplicate faces (the same vertex set as a face with a smaller id; the pieces of a
// triangulated face count as one face) into scene.report.duplicate, and writes one warning line
// per non-zero count of the report.
void finish_report(Scene& scene);

}  // namespace avis
