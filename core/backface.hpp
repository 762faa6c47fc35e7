// Exact back-face culling of closed objects seen from outside.
//
// An object (Scene::objects) qualifies when it is a closed, consistently oriented surface: every
// directed edge (a, b) of its facets' rings (holes included) appears exactly once and its twin
// (b, a) exactly once, vertices compared bit for bit; every facet is opaque; and its signed volume
// is certified positive by interval arithmetic (outward winding). Then, for a view whose eye is
// strictly outside the object's bounding box (exact comparisons) and whose near plane keeps the
// whole box (the box's corners in clip space are strictly beyond it, with a wide margin, so no
// facet of the object is clipped), a facet whose plane has the eye strictly on its back side is
// hidden: the segment from the eye to any of its points enters the solid through a front facet
// first. The facing is an exact orient3d of three vertices of the facet's outer ring at a convex
// corner (the lexicographically smallest vertex and its neighbours) against the eye; for a
// parallel view, the sign of det(b - a, c - a, to_eye) certified by interval arithmetic. Facets
// whose sign is zero or undecided are kept.
//
// The argument assumes the surface does not intersect itself (an embedded surface, whose winding
// number is 0 or 1 everywhere); the edge matching does not prove it. A mask only removes facets
// that are hidden under that assumption, so the VisibleMap's covered area per pixel is unchanged
// up to the rounding slivers of projected vertices (tests/core/exact/test_backface.cpp).
#pragma once

#include "core/camera.hpp"
#include "core/scene.hpp"

#include <cstdint>
#include <vector>

namespace avis {

// The view-independent part: the objects that qualify, with their facet ranges and boxes.
struct ClosedObjects {
    struct Item {
        size_t first = 0, count = 0;  // facets [first, first + count)
        Vec3 lo{0}, hi{0};             // bounding box of their vertices
    };
    std::vector<Item> items;
    size_t objects = 0;  // objects examined
    size_t open = 0;     // not closed or not consistently oriented
    size_t inward = 0;   // closed with a negative (or undecided) signed volume
    size_t transparent = 0;
};
ClosedObjects find_closed_objects(const Scene& scene);

// Per view: mask[f] = 1 for each facet f that is hidden as above. `culled` gets the count and
// `objects_seen_outside` the number of objects the view could cull.
std::vector<uint8_t> back_face_mask(const ClosedObjects& closed, const Scene& scene, const Camera& cam,
                                    size_t* culled = nullptr, size_t* objects_seen_outside = nullptr);

}  // namespace avis
