// The Shadows of one camera over object-space fragments (bsp/shadow_fragments.hpp): a facet in a
// light's shadow whole takes the light's bit without geometry; every shadowed fragment of a facet
// partly in shadow is projected once (clipped by the view volume, the convex hull of its projected
// vertices) and binned into tiles; a VisibleMap region of facet F is cut by the edge lines of F's
// shadowed fragments over it (core's half-plane cutter), the part inside one of light j's gets bit j.
#include "bsp/shadow_fragments.hpp"

#include "core/project.hpp"
#include "core/render.hpp"
#include "core/shading.hpp"
#include "core/exact/halfplane.hpp"
#include "core/exact/visible_map.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

namespace avis {
namespace {

using halfplane::orient;
using halfplane::Vtx;

constexpr int kTile = 8;

struct ScreenFrag : ProjectedHull {
    int facet = -1, light = 0;
};


class FragmentShadows final : public Shadows {
public:
    FragmentShadows(const RenderContext& ctx, std::shared_ptr<const ShadowFragments> frag, Stats& stats)
        : frag_(std::move(frag)), W_(ctx.camera().width), H_(ctx.camera().height) {
        const auto t0 = std::chrono::steady_clock::now();
        const Camera& cam = ctx.camera();
        // A facet all of whose fragments are in light j's shadow is in it whole: bit j of whole_,
        // no geometry. Only the shadowed fragments of facets partly in shadow are projected.
        whole_.assign(ctx.scene().facets.size(), 0);
        std::vector<char> mixed;
        for (size_t j = 0; j < frag_->per_light.size(); ++j) {
            const LightFragments& lf = frag_->per_light[j];
            mixed.assign(whole_.size(), 0);
            for (size_t f = 0; f + 1 < lf.facet_first.size() && f < whole_.size(); ++f) {
                const uint32_t b = lf.facet_first[f], e = lf.facet_first[f + 1];
                uint32_t shadowed = 0;
                for (uint32_t k = b; k < e; ++k) shadowed += lf.fragments[k].shadowed;
                if (shadowed > 0 && shadowed == e - b) whole_[f] |= 1u << j;
                else if (shadowed > 0) mixed[f] = 1;
            }
            for (const LightFragments::Fragment& f : lf.fragments) {
                if (!f.shadowed || size_t(f.facet) >= mixed.size() || !mixed[size_t(f.facet)]) continue;
                ScreenFrag s;
                if (!project_hull(cam, lf.points.data() + f.first, f.count, s)) continue;
                if (s.x1 < 0 || s.y1 < 0 || s.x0 > W_ || s.y0 > H_) continue;
                s.facet = f.facet;
                s.light = int(j);
                frags_.push_back(std::move(s));
            }
        }
        tx_ = (W_ + kTile - 1) / kTile;
        ty_ = (H_ + kTile - 1) / kTile;
        std::vector<std::vector<std::pair<int, uint32_t>>> bins(size_t(tx_) * ty_);
        for (uint32_t k = 0; k < frags_.size(); ++k) {
            const ScreenFrag& s = frags_[k];
            const int i0 = std::clamp(int(std::floor(s.x0)) / kTile, 0, tx_ - 1), i1 = std::clamp(int(std::floor(s.x1)) / kTile, 0, tx_ - 1);
            const int j0 = std::clamp(int(std::floor(s.y0)) / kTile, 0, ty_ - 1), j1 = std::clamp(int(std::floor(s.y1)) / kTile, 0, ty_ - 1);
            for (int b = j0; b <= j1; ++b)
                for (int a = i0; a <= i1; ++a) bins[size_t(b) * tx_ + a].push_back({s.facet, k});
        }
        tile_first_.assign(bins.size() + 1, 0);
        for (size_t t = 0; t < bins.size(); ++t) {
            std::sort(bins[t].begin(), bins[t].end());
            tile_first_[t + 1] = tile_first_[t] + uint32_t(bins[t].size());
            for (const auto& e : bins[t]) tile_.push_back(e);
        }
        Stats& s = stats["shadows"];
        s["method"] = "object";
        s["fragments"] = fragment_stats(*frag_);
        s["shadowed_fragments_in_view"] = frags_.size();
        s["projection_seconds"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    }

    ShadowMethod method() const override { return ShadowMethod::object; }
    const std::vector<ShadowPolygon>& polygons() const override { return none_; }
    int start_count(int, double, double) const override { return 0; }

    void classify(const RenderContext&, const ProjectedScene&, const std::vector<int>& winner, const std::vector<double>&,
                  std::vector<uint32_t>& mask, Stats& stats, int threads) const override {
        const auto t0 = std::chrono::steady_clock::now();
        mask.assign(winner.size(), 0);
        const int W = W_, H = int(winner.size() / size_t(std::max(W_, 1)));
        parallel_rows(H, threads, [&](int y0, int y1) {
            for (int j = y0; j < y1; ++j)
                for (int i = 0; i < W; ++i) {
                    const size_t k = size_t(j) * W + i;
                    if (winner[k] < 0) continue;
                    mask[k] = whole_[size_t(winner[k])];
                    const Vec2 q(i + 0.5, j + 0.5);
                    const auto [b, e] = candidates(i, j, winner[k]);
                    for (uint32_t c = b; c < e; ++c) {
                        const ScreenFrag& s = frags_[tile_[c].second];
                        if (mask[k] >> s.light & 1u) continue;
                        if (q.x < s.x0 || q.x > s.x1 || q.y < s.y0 || q.y > s.y1) continue;
                        bool in = true;
                        for (size_t v = 0; v < s.v.size() && in; ++v) in = orient(s.v[v], s.v[(v + 1) % s.v.size()], q) > 0;
                        if (in) mask[k] |= 1u << s.light;
                    }
                }
        });
        stats["shadows"]["classify_seconds"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    }

    VisibleMap split(const VisibleMap& map, const RenderContext&, Stats& stats, int threads = 0) const override {
        const auto t0 = std::chrono::steady_clock::now();
        const int W = map.width, H = map.height;
        std::vector<Block> blocks((H + kRowBlock - 1) / kRowBlock);
        parallel_rows(H, threads, [&](int y0, int y1) {
            Block& out = blocks[y0 / kRowBlock];
            out.per_pixel.assign(size_t(y1 - y0) * W, 0);
            Splitter sp(*this, map, out, size_t(y0) * W);
            for (int j = y0; j < y1; ++j)
                for (int i = 0; i < W; ++i) sp.pixel(size_t(j) * W + i, i, j);
        });
        VisibleMap res = concat_row_blocks(W, H, map.layers, blocks);
        size_t split = 0, shadowed = 0, cands = 0;
        for (const Block& b : blocks) split += b.split, shadowed += b.shadowed, cands += b.candidates;
        Stats& s = stats["shadows"];
        s["split"] = "object";
        s["regions_in"] = map.regions.size();
        s["regions_split"] = split;
        s["regions_out"] = res.regions.size();
        s["regions_shadowed"] = shadowed;
        s["candidates"] = cands;
        s["split_seconds"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        return res;
    }

private:
    struct Block {
        std::vector<uint32_t> per_pixel;
        std::vector<VisibleRegion> regions;
        std::vector<Vec2> points;
        size_t split = 0, shadowed = 0, candidates = 0;
    };

    // The entries of the tile of pixel (i, j) whose fragment lies on facet f.
    std::pair<uint32_t, uint32_t> candidates(int i, int j, int f) const {
        const size_t t = size_t(j / kTile) * tx_ + size_t(i / kTile);
        const auto b = tile_.begin() + tile_first_[t], e = tile_.begin() + tile_first_[t + 1];
        const auto lo = std::lower_bound(b, e, std::pair<int, uint32_t>{f, 0});
        const auto hi = std::lower_bound(lo, e, std::pair<int, uint32_t>{f + 1, 0});
        return {uint32_t(lo - tile_.begin()), uint32_t(hi - tile_.begin())};
    }

    class Splitter {
    public:
        Splitter(const FragmentShadows& s, const VisibleMap& map, Block& out, size_t first_pixel)
            : s_(s), map_(map), out_(out), first_(first_pixel) {}

        void pixel(size_t p, int i, int j) {
            for (uint32_t r = map_.begin(p); r < map_.end(p); ++r) {
                const VisibleRegion& reg = map_.regions[r];
                if (reg.facet < 0) {
                    emit(p, reg, nullptr, reg.shadow);
                    continue;
                }
                const uint32_t whole = s_.whole_[size_t(reg.facet)];
                const auto [b, e] = s_.candidates(i, j, reg.facet);
                if (b == e) {
                    emit(p, reg, nullptr, whole);
                    continue;
                }
                map_.ring(p, reg, ring_);
                double x0 = ring_[0].x, x1 = x0, y0 = ring_[0].y, y1 = y0;
                for (const Vec2& q : ring_) x0 = std::min(x0, q.x), x1 = std::max(x1, q.x), y0 = std::min(y0, q.y), y1 = std::max(y1, q.y);
                lines_.clear();
                pieces_.clear();
                pieces_.push_back({{}, whole});
                for (size_t k = 0; k < ring_.size(); ++k) {
                    pieces_.back().v.push_back({ring_[k], int32_t(lines_.size())});
                    lines_.push_back(halfplane::canonical(ring_[k], ring_[(k + 1) % ring_.size()]));
                }
                for (uint32_t c = b; c < e; ++c) {
                    const ScreenFrag& sf = s_.frags_[s_.tile_[c].second];
                    if (sf.x1 < x0 || sf.x0 > x1 || sf.y1 < y0 || sf.y0 > y1) continue;
                    ++out_.candidates;
                    cut(sf);
                }
                uint32_t m0 = pieces_.empty() ? 0 : pieces_[0].mask;
                bool same = true;
                for (const Piece& pc : pieces_) same &= pc.mask == m0;
                if (same) {
                    emit(p, reg, nullptr, m0);
                    continue;
                }
                ++out_.split;
                for (const Piece& pc : pieces_) {
                    bool flat = true;
                    for (size_t k = 1; k + 1 < pc.v.size() && flat; ++k) flat = orient(pc.v[0].p, pc.v[k].p, pc.v[k + 1].p) == 0;
                    if (!flat) emit(p, reg, &pc.v, pc.mask);
                }
            }
        }

    private:
        struct Piece {
            std::vector<Vtx> v;
            uint32_t mask;
        };

        // Every piece not yet in the shadow of sf's light cut by sf's edge lines: the part inside
        // gets the light's bit.
        void cut(const ScreenFrag& sf) {
            const uint32_t bit = 1u << sf.light;
            const int32_t l0 = int32_t(lines_.size());
            for (size_t e = 0; e < sf.v.size(); ++e) lines_.push_back(halfplane::canonical(sf.v[e], sf.v[(e + 1) % sf.v.size()]));
            next_.clear();
            for (Piece& pc : pieces_) {
                if (pc.mask & bit) {
                    next_.push_back(std::move(pc));
                    continue;
                }
                // Outside one edge line (every vertex on its outer side or on it): no cut at all,
                // so edges that cross the piece before that one do not split it for nothing.
                bool out = false;
                for (size_t e = 0; e < sf.v.size() && !out; ++e) {
                    const Vec2& a = sf.v[e];
                    const Vec2& b = sf.v[e + 1 == sf.v.size() ? 0 : e + 1];
                    out = true;
                    for (size_t q = 0; q < pc.v.size() && out; ++q) out = orient(a, b, pc.v[q].p) <= 0;
                }
                if (out) {
                    next_.push_back(std::move(pc));
                    continue;
                }
                bool alive = true;
                for (size_t e = 0; e < sf.v.size() && alive; ++e) {
                    const Vec2& a = sf.v[e];
                    const Vec2& b = sf.v[e + 1 == sf.v.size() ? 0 : e + 1];
                    const int res = halfplane::split(lines_, pc.v.data(), pc.v.size(), l0 + int32_t(e), a, b, sides_, in_, outside_);
                    if (res == halfplane::kAllIn) continue;
                    if (res == halfplane::kAllOut) {
                        alive = false;
                        break;
                    }
                    if (in_.empty()) {  // only a rounding sliver inside: all out
                        if (!outside_.empty()) pc.v.swap(outside_);
                        alive = false;
                        break;
                    }
                    if (!outside_.empty()) next_.push_back(Piece{outside_, pc.mask});
                    pc.v.swap(in_);
                }
                if (alive) pc.mask |= bit;
                next_.push_back(std::move(pc));
            }
            pieces_.swap(next_);
        }

        void emit(size_t p, const VisibleRegion& reg, const std::vector<Vtx>* v, uint32_t mask) {
            VisibleRegion o = reg;
            o.shadow = mask;
            if (v) {
                o.first = uint32_t(out_.points.size());
                o.count = uint32_t(v->size());
                for (const Vtx& q : *v) out_.points.push_back(q.p);
            } else if (reg.count > 0) {
                o.first = uint32_t(out_.points.size());
                for (uint32_t k = 0; k < reg.count; ++k) out_.points.push_back(map_.points[reg.first + k]);
            }
            if (mask && reg.facet >= 0) ++out_.shadowed;
            out_.regions.push_back(o);
            ++out_.per_pixel[p - first_];
        }

        const FragmentShadows& s_;
        const VisibleMap& map_;
        Block& out_;
        size_t first_;
        Ring2 ring_;
        std::vector<halfplane::Line> lines_;
        std::vector<Piece> pieces_, next_;
        std::vector<Vtx> in_, outside_;
        std::vector<int> sides_;
    };

    std::shared_ptr<const ShadowFragments> frag_;
    int W_, H_;
    std::vector<ScreenFrag> frags_;
    std::vector<uint32_t> whole_;  // per facet: the lights whose shadow covers it whole
    int tx_ = 0, ty_ = 0;
    std::vector<uint32_t> tile_first_;
    std::vector<std::pair<int, uint32_t>> tile_;  // per tile, (facet, fragment) sorted
    std::vector<ShadowPolygon> none_;
};

}  // namespace

ShadowsPtr make_fragment_shadows(const RenderContext& ctx, std::shared_ptr<const ShadowFragments> frag, Stats& stats) {
    return std::make_shared<FragmentShadows>(ctx, std::move(frag), stats);
}

}  // namespace avis
