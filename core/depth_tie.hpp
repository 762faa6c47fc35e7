// The exact rule that `avis check` uses to tell a depth tie from a real disagreement between two
// sample algorithms at one sample.
//
// Both algorithms see the same projected scene (core/samples.hpp, project_scene): raster-space
// facets whose vertices are doubles. On that input, at sample point s (a pixel centre):
//  - facet f covers s when s is inside f's rings by the even-odd rule, or on one of their edges
//    (exact orientation tests on the doubles, so an edge sample counts for both facets sharing it);
//  - f's depth at s is the ndc z at s of the plane through three well-conditioned vertices of f
//    (core/project's depth_triple: not a sliver of world-space collinear vertices), evaluated
//    exactly in rational arithmetic.
// Two ids tie at s when a facet of each covers s and the nearest such depths are exactly equal, or
// when those two facets are coplanar in world space (every vertex of one on the plane of three
// non-collinear vertices of the other, by exact orient3d): their depths are then equal everywhere
// in exact arithmetic, and only the rounding of the projection separates them.
// Ties are where the pinned rules (not geometry) decide, e.g. duplicate coplanar facets; every
// other disagreement is real: at least one of the two algorithms is wrong at s by this rule, or
// lost a sample to rounding that this rule does not forgive.
#pragma once

#include "core/samples.hpp"
#include "core/scene.hpp"

#include <string>
#include <vector>

namespace avis {

struct SampleTruth {
    bool a_covers = false, b_covers = false;  // a facet with that id covers the sample
    int order = 0;     // both cover: -1 a is nearer, 0 exactly equal depth, +1 b is nearer
    bool coplanar = false;  // both cover, with world-space coplanar facets
    bool tie() const { return a_covers && b_covers && (order == 0 || coplanar); }
    // "tie", "coplanar tie", "a nearer", "b nearer", "a only", "b only", "neither".
    std::string str() const;
};

class DepthTieRule {
public:
    // `scene` and `proj` (its projection) must outlive the rule.
    DepthTieRule(const Scene& scene, const ProjectedScene& proj);
    // Ids a and b (-1: background) at the centre of pixel (x, y) of the raster.
    SampleTruth classify(int x, int y, int id_a, int id_b) const;

    // Exact tests on one projected facet at raster point s (exposed for tests).
    static bool covers(const ScreenFacet& f, const Vec2& s);
    // Compares the depths of two facets at s: -1 f nearer, 0 equal, +1 g nearer. False when either
    // has no three non-collinear vertices (it covers no area).
    static bool compare_depth(const ScreenFacet& f, const ScreenFacet& g, const Vec2& s, int& order);
    // True when every vertex of g lies on the plane of three non-collinear vertices of f (exact).
    static bool coplanar(const Facet& f, const Facet& g);

private:
    const Scene& scene_;
    const ProjectedScene& proj_;
    std::vector<std::vector<int>> by_id_;  // id -> facet indices in view
};

}  // namespace avis
