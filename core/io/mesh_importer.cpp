#include "core/io/internal/mesh_importer.hpp"

namespace avis {

void SoupImporter::finish() {
    const size_t nh = he_to.size();
    for (size_t f = 0; f < faces.size(); ++f) {
        const int start = face_he[f];
        if (start < 0) continue;
        std::vector<int> ring;
        int h = start;
        for (size_t steps = 0;; ++steps) {
            if (h < 0 || size_t(h) >= nh || steps > nh) {
                bad_topology = true;
                ring.clear();
                break;
            }
            ring.push_back(he_to[size_t(h ^ 1)]);  // from-vertex of h
            h = he_next[size_t(h)];
            if (h == start) break;
        }
        faces[f] = std::move(ring);
        face_he[f] = -1;
    }
}

}  // namespace avis
