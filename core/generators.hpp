// Generated scenes shared by the benchmarks (`avis bench`) and the tests: random triangle soups,
// grids of quads that pierce each other, large concave facets with many holes, terrains, and
// closed meshes at rising subdivision. Deterministic: the same arguments give the same scene on
// every machine (std::mt19937 and a fixed construction order). Facet ids are 0, 1, 2, ... in
// facet order.
#pragma once

#include "core/scene.hpp"

#include <string>
#include <vector>

namespace avis::gen {

// `n` random triangles in the cube [-1, 1]^3, of half-size up to `size`: large ones pierce.
Scene random_triangles(int n, unsigned seed, double size = 0.8);

// A closed UV sphere of radius r, `m` segments from pole to pole (2m around): 4m(m-1) triangles.
Scene uv_sphere(int m, double r = 1, Vec3 c = Vec3(0));

// A closed, outward-oriented, star-shaped (so self-intersection free) bumpy UV sphere of about
// `facets` triangles (4m(m-1) for m = the nearest integer to (1 + sqrt(1 + facets)) / 2, at least 2):
// the unit sphere's vertices pushed radially by smooth random bumps (seeded) and a small per-vertex
// jitter, so that bumps hide each other near the silhouette. The seam and the poles are single
// vertices, shared bit for bit by every triangle that uses them (every edge is shared by exactly
// two triangles in opposite directions).
Scene bumpy_sphere(int facets, unsigned seed = 1);

// A closed icosphere: the icosahedron with each triangle split in four `level` times (20 * 4^level
// triangles), vertices pushed to the unit sphere.
Scene icosphere(int level);

// A closed torus about the z axis (major radius R, minor r), nu x nv cells of two triangles each
// (2 nu nv triangles, every edge shared by exactly two): the wrap-around vertices are computed from
// the same indices modulo nu and nv, so they are bit-identical.
Scene torus(int nu, int nv, double R = 1, double r = 0.4);

// An n x n grid of quads in [-1, 1]^2, each larger than its cell and tilted in z about its x edges
// (exactly planar: two edges parallel to x), alternately forwards and backwards, so that every quad
// pierces its neighbours: 2n(n-1) piercing lines.
Scene piercing_quads(int n);

// Two large concave facets (stars with `spikes` points) with `holes` square holes each, the second
// behind the first and shifted, plus a triangle piercing both. Exactly planar (constant z).
Scene holey_facets(int holes, int spikes = 24);

// A height field over an n x n grid of [-1, 1]^2 (two triangles per cell), smooth hills plus noise.
Scene terrain(int n, unsigned seed);

// A checkerboard texture of n x n texels and `squares` x `squares` squares (black and white).
TexturePtr checkerboard(int n, int squares);

// terrain(n, seed) textured: uv = (x, y) * 2 (repeat) on a 256 x 256 checkerboard of 16 squares.
Scene textured_terrain(int n, unsigned seed);

// A generated scene by name, for `avis bench`: soup, quads, holes, terrain, textured (terrain),
// sphere, icosphere, bumpy, with `size` the generator's size parameter (triangles, grid side, holes, grid side,
// segments, level, about that many triangles).
struct Generated {
    std::string name;  // e.g. "soup:1000"
    Scene scene;
};
Generated generate(const std::string& kind, int size, unsigned seed = 1);

}  // namespace avis::gen
