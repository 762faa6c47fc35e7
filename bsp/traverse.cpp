// Traversal of the course's BSP (course notes, "Affichage", procédure visu; Fuchs, Kedem &
// Naylor 1980, section 3): at each node, the subtree not on the eye's side, the node's polygons,
// then the subtree on the eye's side (painter's order); front to back is the reverse. An explicit
// stack replaces the recursion.
#include "bsp/bsp.hpp"

#include "bsp/kernel.hpp"

namespace avis {

BspView BspView::of(const Camera& cam) {
    BspView v;
    v.eye = cam.eye;
    v.parallel = cam.ortho();
    if (v.parallel) v.to_eye = cam.to_eye(cam.eye);
    return v;
}

void traverse_bsp(const BspTree& tree, const BspView& view, BspOrder order,
                  const std::function<void(const BspFragment&)>& visit) {
    if (tree.nodes.empty()) return;
    const bsp::Kernel k(tree);
    // Entries: node index * 2, plus 1 for "visit the node's own fragments".
    std::vector<uint64_t> stack{0};
    while (!stack.empty()) {
        const uint64_t e = stack.back();
        stack.pop_back();
        const BspNode& n = tree.nodes[e >> 1];
        if (e & 1) {
            for (uint32_t i = n.first, end = n.first + n.same + n.opposite; i < end; ++i) visit(tree.fragments[i]);
            continue;
        }
        // side > 0: the eye is in front, so the back subtree is far. On the plane: any order.
        const int side = view.parallel ? k.side_direction(view.to_eye, n.plane) : k.side(view.eye, n.plane);
        int far = side >= 0 ? n.back : n.front, near = side >= 0 ? n.front : n.back;
        if (order == BspOrder::front_to_back) std::swap(far, near);
        // Pushed in reverse: far first out.
        if (near >= 0) stack.push_back(uint64_t(near) << 1);
        stack.push_back(e | 1);
        if (far >= 0) stack.push_back(uint64_t(far) << 1);
    }
}

std::vector<uint32_t> bsp_order(const BspTree& tree, const BspView& view, BspOrder order) {
    std::vector<uint32_t> out;
    out.reserve(tree.fragments.size());
    const BspFragment* base = tree.fragments.data();
    traverse_bsp(tree, view, order, [&](const BspFragment& f) { out.push_back(uint32_t(&f - base)); });
    return out;
}

Ring3 fragment_ring(const BspTree& tree, const BspFragment& f) {
    Ring3 r(f.count);
    for (uint32_t i = 0; i < f.count; ++i) r[i] = tree.rounded[tree.ring[f.first + i]];
    return r;
}

}  // namespace avis
