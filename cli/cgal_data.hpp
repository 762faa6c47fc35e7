// libcgal-demo's meshes for `avis bench` (the default of --data): Debian ships them as a tarball,
// /usr/share/doc/libcgal-dev/data.tar.gz; it is unpacked once into the user's cache,
// ${XDG_CACHE_HOME:-~/.cache}/avis/cgal-data (the meshes in data/meshes/), the place
// scripts/cgal_data.sh also uses.
#pragma once

#include "core/error.hpp"

#include <string>

namespace avis::cli {

// The mesh directory, unpacked first when the cache does not hold it yet (a line on stderr says
// so unless `quiet`). An error when the package's tarball is not installed or cannot be unpacked.
Result<std::string> cgal_meshes_dir(bool quiet);

}  // namespace avis::cli
