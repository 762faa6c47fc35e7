// Shared by the libFuzzer targets: what every parsed mesh must satisfy, and its conversion into
// a scene (add_soup: planarity, ear clipping, hole bridging), so that the whole input path runs.
// A broken invariant is a crash (__builtin_trap), which libFuzzer records with its input.
#pragma once

#include "core/io/io.hpp"
#include "core/io/mesh_soup.hpp"

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string_view>

namespace avis::fuzz {

inline std::string_view bytes(const uint8_t* data, size_t size) { return {reinterpret_cast<const char*>(data), size}; }

inline void require(bool ok) {
    if (!ok) __builtin_trap();
}

// The soup invariants of core/io/mesh_soup.hpp, then the soup as a scene (small soups only, to keep
// the fuzzer fast: the triangulation of a face is quadratic in its size).
inline void consume(const MeshSoup& m) {
    for (const Vec3& p : m.points) require(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z));
    size_t corners = 0;
    for (const auto& f : m.faces) {
        corners += f.size();
        for (int i : f) require(i >= 0 && size_t(i) < m.points.size());
    }
    require(m.face_normals.empty() || m.face_normals.size() == m.faces.size());
    require(m.face_uvs.empty() || m.face_uvs.size() == m.faces.size());
    for (size_t f = 0; f < m.face_normals.size(); ++f) {
        require(m.face_normals[f].empty() || m.face_normals[f].size() == m.faces[f].size());
        for (int i : m.face_normals[f]) require(i >= 0 && size_t(i) < m.normals.size());
    }
    for (size_t f = 0; f < m.face_uvs.size(); ++f) {
        require(m.face_uvs[f].empty() || m.face_uvs[f].size() == m.faces[f].size());
        for (int i : m.face_uvs[f]) require(i >= 0 && size_t(i) < m.uvs.size());
    }
    if (corners > 4096) return;
    Scene scene;
    add_soup(scene, m, 0, 0, 0, Mat4(1.0));
    for (const Facet& f : scene.facets) require(f.id >= 0 && size_t(f.id) < m.faces.size());
}

}  // namespace avis::fuzz
