// The peers this build does not have: every entry point reports that the peer was not built.
#include "peers.hpp"

namespace avis::peers {

#ifndef AVIS_PEER_EMBREE
bool embree_built() { return false; }
struct EmbreePeer::Impl {};
EmbreePeer::EmbreePeer(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
EmbreePeer::~EmbreePeer() = default;
double EmbreePeer::build_seconds() const { return 0; }
std::string EmbreePeer::version() { return ""; }
Result<std::unique_ptr<EmbreePeer>> EmbreePeer::build(const TriangleSoup&, int) {
    return Error{"", 0, "the Embree peer was not built: " + how_to_enable()};
}
EmbreePeer::Trace EmbreePeer::trace(const Camera&, int) const { return {}; }
#endif

#ifndef AVIS_PEER_GL
bool gl_built() { return false; }
struct GlPeer::Impl {};
GlPeer::GlPeer(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
GlPeer::~GlPeer() = default;
Result<std::unique_ptr<GlPeer>> GlPeer::create(int, int, int) {
    return Error{"", 0, "the llvmpipe peer was not built: " + how_to_enable()};
}
void GlPeer::upload(const TriangleSoup&) {}
double GlPeer::upload_seconds() const { return 0; }
int GlPeer::max_samples() const { return 0; }
std::string GlPeer::renderer() const { return ""; }
GlPeer::Frames GlPeer::render(const Camera&, int, int) { return {}; }
#endif

}  // namespace avis::peers
