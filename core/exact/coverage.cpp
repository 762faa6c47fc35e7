// Catmull 1978, per pixel, front to back (see coverage.hpp).
#include "core/exact/coverage.hpp"

#include "core/memory.hpp"

#include "core/exact/convex_pieces.hpp"
#include "core/exact/halfplane.hpp"
#include "core/predicates.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>

namespace avis {

CoverageStats& CoverageStats::operator+=(const CoverageStats& o) {
    polygons += o.polygons, culled += o.culled, convex_pieces += o.convex_pieces;
    pixel_visits += o.pixel_visits, free_tested += o.free_tested, line_splits += o.line_splits;
    full_closes += o.full_closes, regions += o.regions;
    slivers += o.slivers, sliver_area += o.sliver_area, pixels_closed += o.pixels_closed;
    return *this;
}

void CoverageStats::write(Stats& s) const {
    s["polygons"] = polygons;
    s["culled"] = culled;
    s["convex_pieces"] = convex_pieces;
    s["pixel_visits"] = pixel_visits;
    s["free_tested"] = free_tested;
    s["line_splits"] = line_splits;
    s["full_closes"] = full_closes;
    s["regions"] = regions;
    s["slivers_dropped"] = slivers;
    s["sliver_area"] = sliver_area;
    s["pixels_closed"] = pixels_closed;
}

namespace {

using Vtx = CoverageAccumulator::Vtx;
using Line = CoverageAccumulator::Line;

using halfplane::canonical;
using halfplane::orient;
using halfplane::split;
using halfplane::tag_x;
using halfplane::tag_y;
using halfplane::kAllIn;
using halfplane::kAllOut;

double area_local(const Vtx* v, size_t n, const Vec2& o) {
    double a = 0;
    for (size_t k = 0; k < n; ++k) {
        const Vec2 p = v[k].p - o, q = v[k + 1 == n ? 0 : k + 1].p - o;
        a += p.x * q.y - q.x * p.y;
    }
    return 0.5 * a;
}

}  // namespace

CoverageAccumulator::CoverageAccumulator(int width, int height)
    : raster_w_(std::max(0, width)), raster_h_(std::max(0, height)), width_(raster_w_), height_(raster_h_) {
    // Rounding of constructed points is about one ulp of the largest raster coordinate; a free piece
    // of a few ulp times the pixel size is a leftover of rounding, not of geometry.
    const double big = std::max(1.0, double(std::max(raster_w_, raster_h_)));
    sliver_ = std::max(1e-15, 4.0 * (std::nextafter(big, 2 * big) - big));
    reserve_huge(state_, size_t(width_) * height_);
    reset();
}

void CoverageAccumulator::set_window(int x0, int y0, int w, int h) {
    x0_ = std::clamp(x0, 0, raster_w_);
    y0_ = std::clamp(y0, 0, raster_h_);
    width_ = std::clamp(w, 0, raster_w_ - x0_);
    height_ = std::clamp(h, 0, raster_h_ - y0_);
    reset();
}

void CoverageAccumulator::set_clip(int x0, int y0, int x1, int y1) {
    cx0_ = std::clamp(x0, x0_, x0_ + width_), cx1_ = std::clamp(x1, cx0_, x0_ + width_);
    cy0_ = std::clamp(y0, y0_, y0_ + height_), cy1_ = std::clamp(y1, cy0_, y0_ + height_);
}

void CoverageAccumulator::reset() {
    cx0_ = x0_, cy0_ = y0_, cx1_ = x0_ + width_, cy1_ = y0_ + height_;
    tiles_x_ = (width_ + kCoverageTile - 1) / kCoverageTile;
    tiles_y_ = (height_ + kCoverageTile - 1) / kCoverageTile;
    seq_ = cur_seq_ = 0;
    any_transparent_ = false;
    open_pixels_ = size_t(width_) * height_;
    state_.assign(open_pixels_, 0);  // in place: the pages written before are reused
    free_.clear();
    free_slots_.clear();
    lines_.clear();
    reserve_huge(lines_, 3 * open_pixels_ + 64);  // grows past it when many pieces are not culled
    stats_ = {};
    // Address space only (pages are touched when written): avoids regrowing and copying.
    raw_.clear();
    reserve_huge(raw_, open_pixels_ + 16);
    raw_pts_.clear();
    raw_lines_.clear();
    reserve_huge(raw_pts_, 4 * open_pixels_ + 64);
    tile_open_.assign(size_t(tiles_x_) * tiles_y_, 0);
    for (int j = 0; j < height_; ++j)
        for (int i = 0; i < width_; ++i) ++tile_open_[size_t(j / kCoverageTile) * tiles_x_ + i / kCoverageTile];
}

bool CoverageAccumulator::occluded(double x0, double y0, double x1, double y1) const {
    if (!(x0 <= x1 && y0 <= y1)) return true;  // empty (or NaN) box: nothing to see
    // Window-local pixel ranges (the raster box clamped far outside before the conversion to int).
    const int i0 = std::max(0, int(std::floor(std::max(x0 - x0_, -1.0))));
    const int i1 = std::min(width_ - 1, int(std::ceil(std::min(x1 - x0_, 1e9))) - 1);
    const int j0 = std::max(0, int(std::floor(std::max(y0 - y0_, -1.0))));
    const int j1 = std::min(height_ - 1, int(std::ceil(std::min(y1 - y0_, 1e9))) - 1);
    if (i0 > i1 || j0 > j1) return true;
    for (int ty = j0 / kCoverageTile; ty <= j1 / kCoverageTile; ++ty)
        for (int tx = i0 / kCoverageTile; tx <= i1 / kCoverageTile; ++tx) {
            if (tile_open_[size_t(ty) * tiles_x_ + tx] == 0) continue;
            const int ja = std::max(j0, ty * kCoverageTile), jb = std::min(j1, ty * kCoverageTile + kCoverageTile - 1);
            const int ia = std::max(i0, tx * kCoverageTile), ib = std::min(i1, tx * kCoverageTile + kCoverageTile - 1);
            for (int j = ja; j <= jb; ++j)
                for (int i = ia; i <= ib; ++i)
                    if (state_[size_t(j) * width_ + i] != 1) return false;
        }
    return true;
}

void CoverageAccumulator::close_pixel(size_t pixel) {
    const uint32_t st = state_[pixel];
    if (st == 1) return;
    if (st >= 2) {
        free_[st - 2].v.clear();
        free_[st - 2].n.clear();
        free_slots_.push_back(st - 2);
    }
    state_[pixel] = 1;
    --open_pixels_;
    ++stats_.pixels_closed;
    const size_t i = pixel % size_t(width_), j = pixel / size_t(width_);
    --tile_open_[(j / kCoverageTile) * tiles_x_ + i / kCoverageTile];
}

void CoverageAccumulator::record(size_t pixel, const Vtx* v, size_t n, int facet, int id, bool transparent) {
    Raw r{uint32_t(pixel), facet, id, cur_seq_, uint32_t(raw_pts_.size()), uint32_t(n), transparent};
    for (size_t k = 0; k < n; ++k) raw_pts_.push_back(v[k].p);
    if (keep_lines_)
        for (size_t k = 0; k < n; ++k) {
            const int32_t t = v[k].tag;
            if (t >= 0) {
                raw_lines_.push_back({lines_[size_t(t)].a, lines_[size_t(t)].b});
            } else {
                const int32_t u = -1 - t;
                const double c = double(u >> 1);
                raw_lines_.push_back((u & 1) == 0 ? MapLine{{c, 0}, {c, 1}} : MapLine{{0, c}, {1, c}});
            }
        }
    raw_.push_back(r);
    any_transparent_ |= transparent;
    ++stats_.regions;
}

void CoverageAccumulator::add(const ScreenFacet& f, bool transparent) {
    thread_local std::vector<Ring2> rings, pieces;
    rings.clear();
    pieces.clear();
    for (const ScreenRing& sr : f.rings) {
        Ring2 r;
        r.reserve(sr.size());
        for (const ScreenVertex& v : sr) r.push_back({v.p.x, v.p.y});
        rings.push_back(std::move(r));
    }
    ++stats_.polygons;
    cur_seq_ = seq_++;
    // Triangles go straight in; other polygons are decomposed (a convex ring is kept whole). The
    // pieces of one facet are disjoint: they share one place in the front-to-back order.
    if (rings.size() == 1 && rings[0].size() == 3) {
        add_piece(rings[0].data(), 3, f.facet, f.id, transparent);
        return;
    }
    convex_pieces(rings, pieces);
    for (const Ring2& p : pieces) add_piece(p.data(), p.size(), f.facet, f.id, transparent);
}

void CoverageAccumulator::add_convex(const Vec2* v, size_t n, int facet, int id, bool transparent) {
    ++stats_.polygons;
    cur_seq_ = seq_++;
    add_piece(v, n, facet, id, transparent);
}

void CoverageAccumulator::add_convex_pieces(const Vec2* pts, const uint32_t* start, size_t count, int facet, int id,
                                            bool transparent) {
    ++stats_.polygons;
    cur_seq_ = seq_++;
    for (size_t k = 0; k < count; ++k) add_piece(pts + start[k], start[k + 1] - start[k], facet, id, transparent);
}

void CoverageAccumulator::add_piece(const Vec2* v0, size_t n0, int facet, int id, bool transparent) {
    thread_local Ring2 v;
    v.assign(v0, v0 + n0);
    clean_ring(v);
    const size_t n = v.size();
    if (n < 3) return;
    if (orient(v[0], v[1], v[2]) < 0) std::reverse(v.begin(), v.end());
    ++stats_.convex_pieces;

    double xmin = v[0].x, xmax = v[0].x, ymin = v[0].y, ymax = v[0].y;
    for (const Vec2& p : v) {
        xmin = std::min(xmin, p.x), xmax = std::max(xmax, p.x);
        ymin = std::min(ymin, p.y), ymax = std::max(ymax, p.y);
    }
    if (!(xmax > cx0_ && ymax > cy0_ && xmin < cx1_ && ymin < cy1_)) return;
    if (occluded(xmin, ymin, xmax, ymax)) {
        ++stats_.culled;
        return;
    }
    const uint32_t line0 = uint32_t(lines_.size());
    for (size_t k = 0; k < n; ++k) lines_.push_back(canonical(v[k], v[(k + 1) % n]));

    const int j0 = std::max(cy0_, int(std::floor(ymin)));
    const int j1 = std::min(cy1_ - 1, int(std::ceil(ymax)) - 1);
    for (int j = j0; j <= j1; ++j) {
        // The polygon's x extent inside the strip [j, j+1] (rounded: widened, it only culls).
        double lo = INFINITY, hi = -INFINITY;
        const double ya = j, yb = j + 1;
        for (size_t k = 0; k < n; ++k) {
            const Vec2& p = v[k];
            const Vec2& q = v[(k + 1) % n];
            const double e0 = std::max(ya, std::min(p.y, q.y)), e1 = std::min(yb, std::max(p.y, q.y));
            if (e0 > e1) continue;
            if (p.y == q.y) {
                lo = std::min({lo, p.x, q.x});
                hi = std::max({hi, p.x, q.x});
                continue;
            }
            const double s = (q.x - p.x) / (q.y - p.y);
            const double x0 = p.x + (e0 - p.y) * s, x1 = p.x + (e1 - p.y) * s;
            lo = std::min({lo, x0, x1});
            hi = std::max({hi, x0, x1});
        }
        if (!(lo <= hi)) continue;
        const double margin = 1e-9 * (1.0 + std::max(std::fabs(lo), std::fabs(hi)));
        const int i0 = std::max(cx0_, int(std::floor(std::max(lo - margin, cx0_ - 1.0))));
        const int i1 = std::min(cx1_ - 1, int(std::ceil(std::min(hi + margin, double(cx1_) + 1))) - 1);
        const size_t trow = size_t((j - y0_) / kCoverageTile) * tiles_x_;
        for (int i = i0; i <= i1; ++i) {
            if (tile_open_[trow + (i - x0_) / kCoverageTile] == 0) {
                i = x0_ + ((i - x0_) / kCoverageTile) * kCoverageTile + kCoverageTile - 1;
                continue;
            }
            visit_pixel(i, j, v.data(), n, line0, facet, id, transparent);
        }
    }
}

void CoverageAccumulator::visit_pixel(int i, int j, const Vec2* v, size_t n, uint32_t line0, int facet, int id,
                                      bool transparent) {
    const size_t pixel = size_t(j - y0_) * width_ + (i - x0_);
    const uint32_t st = state_[pixel];
    if (st == 1) return;
    ++stats_.pixel_visits;
    Scratch& sc = scratch_;
    const Vec2 o(i, j);
    const Vec2 corner[4] = {o, o + Vec2(1, 0), o + Vec2(1, 1), o + Vec2(0, 1)};

    const Vtx* src_v;
    const uint16_t* src_n;
    size_t src_count;
    uint16_t square_n = 4;
    if (st == 0) {
        // Untouched pixel: closed in one step when the four corners are inside every edge.
        bool inside = true;
        for (size_t e = 0; e < n && inside; ++e) {
            const Vec2& a = v[e];
            const Vec2& b = v[e + 1 == n ? 0 : e + 1];
            int outside = 0;
            for (int c = 0; c < 4; ++c)
                if (orient(a, b, corner[c]) < 0) ++outside;
            if (outside == 4) return;  // the pixel is wholly outside this edge
            if (outside) inside = false;
        }
        if (inside) {
            record(pixel, nullptr, 0, facet, id, transparent);
            if (!transparent) {
                close_pixel(pixel);
                ++stats_.full_closes;
            }
            return;
        }
        sc.sq = {{corner[0], tag_y(j)}, {corner[1], tag_x(i + 1)}, {corner[2], tag_y(j + 1)}, {corner[3], tag_x(i)}};
        src_v = sc.sq.data();
        src_n = &square_n;
        src_count = 1;
    } else {
        const FreeList& fl = free_[st - 2];
        src_v = fl.v.data();
        src_n = fl.n.data();
        src_count = fl.n.size();
    }

    sc.next_v.clear();
    sc.next_n.clear();
    bool touched = false;
    const Vtx* piece = src_v;
    stats_.free_tested += src_count;
    for (size_t f = 0; f < src_count; piece += src_n[f], ++f) {
        // The part of the piece still inside every edge so far: the piece itself until a cut.
        const Vtx* cv = piece;
        size_t cn = src_n[f];
        bool inside = true;
        const size_t mark_v = sc.next_v.size(), mark_n = sc.next_n.size();
        auto keep_free = [&](const Vtx* fv, size_t fn) {
            const double ar = area_local(fv, fn, o);
            if (ar >= sliver_) {
                sc.next_v.insert(sc.next_v.end(), fv, fv + fn);
                sc.next_n.push_back(uint16_t(fn));
            } else if (ar != 0) {
                ++stats_.slivers;
                stats_.sliver_area += std::fabs(ar);
            }
        };
        for (size_t e = 0; e < n; ++e) {
            const int32_t l = int32_t(line0 + e);
            const Vec2& a = v[e];
            const Vec2& b = v[e + 1 == n ? 0 : e + 1];
            ++stats_.line_splits;
            const int r = split(lines_, cv, cn, l, a, b, sc.s, sc.in, sc.out);
            if (r == kAllIn) continue;
            if (r == kAllOut) {
                inside = false;
                break;
            }
            if (!sc.out.empty() && !transparent) keep_free(sc.out.data(), sc.out.size());
            if (sc.in.empty()) {
                inside = false;
                break;
            }
            sc.cur.swap(sc.in);
            cv = sc.cur.data();
            cn = sc.cur.size();
        }
        if (inside) {
            touched = true;
            if (area_local(cv, cn, o) > 0) record(pixel, cv, cn, facet, id, transparent);
        } else if (!transparent) {
            // The polygon misses the piece (the edge lines that cut it before one had the rest wholly
            // outside do not bound any of the polygon there): the piece stays free whole, not as the
            // fragments those lines cut it into.
            sc.next_v.resize(mark_v);
            sc.next_n.resize(mark_n);
            sc.next_v.insert(sc.next_v.end(), piece, piece + src_n[f]);
            sc.next_n.push_back(src_n[f]);
        }
    }
    if (transparent || !touched) return;
    if (sc.next_n.empty()) {
        close_pixel(pixel);
        return;
    }
    uint32_t slot;
    if (st >= 2) {
        slot = st - 2;
    } else {
        if (!free_slots_.empty()) {
            slot = free_slots_.back();
            free_slots_.pop_back();
        } else {
            slot = uint32_t(free_.size());
            free_.emplace_back();
        }
        state_[pixel] = slot + 2;
    }
    free_[slot].v.swap(sc.next_v);
    free_[slot].n.swap(sc.next_n);
}

namespace {

// Splits a positively oriented convex ring by the directed line (a, b) with the half-plane
// cutter: `in` gets the part with orient > 0, `out` the rest (either may be empty).
void split_plain(const Ring2& v, const Vec2& a, const Vec2& b, Ring2& in, Ring2& out) {
    thread_local std::vector<Line> lines;
    thread_local std::vector<Vtx> piece, vin, vout;
    thread_local std::vector<int> sides;
    in.clear();
    out.clear();
    const size_t n = v.size();
    lines.clear();
    piece.clear();
    for (size_t k = 0; k < n; ++k) {
        piece.push_back({v[k], int32_t(k)});
        lines.push_back(canonical(v[k], v[(k + 1) % n]));
    }
    const int32_t l = int32_t(n);
    lines.push_back(canonical(a, b));
    const int r = split(lines, piece.data(), n, l, a, b, sides, vin, vout);
    if (r == kAllIn) return void(in = v);
    if (r == kAllOut) return void(out = v);
    for (const Vtx& q : vin) in.push_back(q.p);
    for (const Vtx& q : vout) out.push_back(q.p);
}

}  // namespace

VisibleMap CoverageAccumulator::finish() {
    if (!any_transparent_) return finish_opaque();
    VisibleMap map(width_, height_);
    const size_t np = size_t(width_) * height_;
    // Group the recorded pieces by pixel, keeping their front-to-back order.
    std::vector<uint32_t> start(np + 1, 0);
    for (const Raw& r : raw_) ++start[r.pixel + 1];
    for (size_t p = 0; p < np; ++p) start[p + 1] += start[p];
    std::vector<uint32_t> order(raw_.size());
    {
        std::vector<uint32_t> fill(start.begin(), start.end() - 1);
        for (uint32_t k = 0; k < raw_.size(); ++k) order[fill[raw_[k].pixel]++] = k;
    }
    map.regions.reserve(raw_.size());
    // The recorded vertices become the map's (regions index them); overlay pieces are appended.
    map.points = std::move(raw_pts_);
    raw_pts_ = {};

    Ring2 poly, in, out;
    std::vector<const Raw*> trans;
    std::vector<VisibleLayer> layers;
    auto ring_of = [&](size_t pixel, const Raw& r, Ring2& ring) {
        if (r.count == 0) {
            const Vec2 o(double(x0_ + pixel % width_), double(y0_ + pixel / width_));
            ring = {o, o + Vec2(1, 0), o + Vec2(1, 1), o + Vec2(0, 1)};
        } else {
            ring.assign(map.points.begin() + r.first, map.points.begin() + r.first + r.count);
        }
    };
    auto emit = [&](size_t pixel, const Ring2* ring, int facet, int id) {
        if (facet < 0 && layers.empty()) return;
        VisibleRegion reg;
        reg.facet = facet;
        reg.id = id;
        if (ring) {
            const Vec2 o(double(x0_ + pixel % width_), double(y0_ + pixel / width_));
            if (!(ring_area_local(ring->data(), ring->size(), o) > 0)) return;
            reg.first = uint32_t(map.points.size());
            reg.count = uint32_t(ring->size());
            map.points.insert(map.points.end(), ring->begin(), ring->end());
        }
        reg.layer_first = uint32_t(map.layers.size());
        reg.layer_count = uint32_t(layers.size());
        map.layers.insert(map.layers.end(), layers.begin(), layers.end());
        map.regions.push_back(reg);
    };
    // Splits `ring` by the transparent pieces trans[k..] in front of sequence `limit`.
    std::function<void(size_t, const Ring2&, size_t, uint32_t, int, int)> overlay =
        [&](size_t pixel, const Ring2& ring, size_t k, uint32_t limit, int facet, int id) {
            while (k < trans.size() && trans[k]->seq >= limit) ++k;
            if (k == trans.size()) {
                emit(pixel, &ring, facet, id);
                return;
            }
            const Raw& t = *trans[k];
            Ring2 cur = ring, tr;
            ring_of(pixel, t, tr);
            for (size_t e = 0; e < tr.size() && !cur.empty(); ++e) {
                Ring2 a, b;
                split_plain(cur, tr[e], tr[(e + 1) % tr.size()], a, b);
                if (!b.empty()) overlay(pixel, b, k + 1, limit, facet, id);
                cur.swap(a);
            }
            if (!cur.empty()) {
                layers.push_back({t.facet, t.id});
                overlay(pixel, cur, k + 1, limit, facet, id);
                layers.pop_back();
            }
        };

    for (size_t p = 0; p < np; ++p) {
        map.pixel_first[p] = uint32_t(map.regions.size());
        trans.clear();
        for (uint32_t k = start[p]; k < start[p + 1]; ++k)
            if (raw_[order[k]].transparent) trans.push_back(&raw_[order[k]]);
        if (trans.empty()) {
            for (uint32_t k = start[p]; k < start[p + 1]; ++k) {
                const Raw& r = raw_[order[k]];
                VisibleRegion reg;
                reg.facet = r.facet;
                reg.id = r.id;
                reg.first = r.first;
                reg.count = r.count;
                reg.layer_first = uint32_t(map.layers.size());
                map.regions.push_back(reg);
            }
            continue;
        }
        for (uint32_t k = start[p]; k < start[p + 1]; ++k) {
            const Raw& r = raw_[order[k]];
            if (r.transparent) continue;
            ring_of(p, r, poly);
            overlay(p, poly, 0, r.seq, r.facet, r.id);
        }
        // What is still free is background, seen through the transparent pieces over it.
        const uint32_t st = state_[p];
        if (st == 0) {
            Raw full{uint32_t(p), -1, -1, 0, 0, 0, false};
            ring_of(p, full, poly);
            overlay(p, poly, 0, UINT32_MAX, -1, -1);
        } else if (st >= 2) {
            const FreeList& fl = free_[st - 2];
            const Vtx* pv = fl.v.data();
            for (uint16_t m : fl.n) {
                poly.clear();
                for (uint16_t q = 0; q < m; ++q) poly.push_back(pv[q].p);
                pv += m;
                overlay(p, poly, 0, UINT32_MAX, -1, -1);
            }
        }
    }
    map.pixel_first[np] = uint32_t(map.regions.size());
    reset();
    return map;
}

VisibleMap CoverageAccumulator::finish_opaque() {
    // Nothing transparent was recorded: the map's regions are the recorded pieces, grouped by pixel
    // in front-to-back order (a counting sort: pixel_first[p] counts up to the end of pixel p, then
    // each piece, taken from the last, is put at --pixel_first[its pixel]). The background (the
    // free pieces) is not a region.
    const size_t np = size_t(width_) * height_;
    VisibleMap map(0, 0);
    map.width = width_;
    map.height = height_;
    reserve_huge(map.pixel_first, np + 1);
    map.pixel_first.assign(np + 1, 0);
    uint32_t* pf = map.pixel_first.data();
    for (const Raw& r : raw_) ++pf[r.pixel];
    for (size_t p = 1; p < np; ++p) pf[p] += pf[p - 1];
    pf[np] = np ? pf[np - 1] : 0;
    reserve_huge(map.regions, raw_.size());
    map.regions.resize(raw_.size());
    for (size_t k = raw_.size(); k-- > 0;) {
        const Raw& r = raw_[k];
        VisibleRegion& reg = map.regions[--pf[r.pixel]];
        reg.facet = r.facet;
        reg.id = r.id;
        reg.first = r.first;
        reg.count = r.count;
    }
    map.points = std::move(raw_pts_);
    raw_pts_ = {};
    map.lines = std::move(raw_lines_);
    raw_lines_ = {};
    reset();
    return map;
}

}  // namespace avis
