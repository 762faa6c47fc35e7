// Textures and their filters (see texture.hpp).
#include "core/texture.hpp"

#include <cmath>

namespace avis {

Result<TextureFilter> parse_texture_filter(const std::string& s) {
    static const std::pair<const char*, TextureFilter> names[] = {
        {"none", TextureFilter::none}, {"bilinear", TextureFilter::bilinear}, {"mipmap", TextureFilter::mipmap},
        {"ripmap", TextureFilter::ripmap}, {"sat", TextureFilter::sat}, {"exact", TextureFilter::exact}};
    for (const auto& [n, f] : names)
        if (s == n) return f;
    return Error{"", 0, "--texture-filter '" + s + "': expected none, bilinear, mipmap, ripmap, sat or exact"};
}

const char* texture_filter_name(TextureFilter f) {
    switch (f) {
        case TextureFilter::none: return "none";
        case TextureFilter::bilinear: return "bilinear";
        case TextureFilter::mipmap: return "mipmap";
        case TextureFilter::ripmap: return "ripmap";
        case TextureFilter::sat: return "sat";
        case TextureFilter::exact: return "exact";
    }
    return "?";
}

Vec2 UvMap::uv(const Vec2& p) const {
    const Vec3 x(p, 1.0);
    const double Q = glm::dot(m[2], x);
    return Vec2(glm::dot(m[0], x), glm::dot(m[1], x)) / Q;
}

UvJacobian UvMap::jacobian(const Vec2& p) const {
    if (!valid) return {};
    const Vec3 x(p, 1.0);
    const double U = glm::dot(m[0], x), V = glm::dot(m[1], x), Q = glm::dot(m[2], x);
    const double q2 = Q * Q;
    // d(U/Q) = (dU Q - U dQ) / Q^2.
    return {(m[0].x * Q - U * m[2].x) / q2, (m[0].y * Q - U * m[2].y) / q2, (m[1].x * Q - V * m[2].x) / q2,
            (m[1].y * Q - V * m[2].y) / q2};
}

namespace {

int ceil_log2(int n) {
    int k = 0;
    while ((1 << k) < n) ++k;
    return k;
}

// Sutherland-Hodgman: the part of the convex polygon where dot(l, (x, y, 1)) >= 0.
void clip_half(const std::vector<Vec2>& in, const Vec3& l, std::vector<Vec2>& out) {
    out.clear();
    const size_t n = in.size();
    for (size_t i = 0; i < n; ++i) {
        const Vec2& a = in[i];
        const Vec2& b = in[(i + 1) % n];
        const double la = glm::dot(l, Vec3(a, 1.0)), lb = glm::dot(l, Vec3(b, 1.0));
        if (la >= 0) out.push_back(a);
        if ((la >= 0) != (lb >= 0)) out.push_back(a + (b - a) * (la / (la - lb)));
    }
}

double area(const std::vector<Vec2>& p) {
    double s = 0;
    for (size_t i = 0, n = p.size(); i < n; ++i) {
        const Vec2 a = p[i] - p[0], b = p[(i + 1) % n] - p[0];
        s += a.x * b.y - a.y * b.x;
    }
    return std::abs(s) * 0.5;
}

}  // namespace

const Vec3& Texture::Level::at(long long i, long long j, TextureWrap wrap) const {
    if (wrap == TextureWrap::repeat) {
        i %= w, j %= h;
        if (i < 0) i += w;
        if (j < 0) j += h;
    } else {
        i = std::clamp<long long>(i, 0, w - 1);
        j = std::clamp<long long>(j, 0, h - 1);
    }
    return t[size_t(j) * w + size_t(i)];
}

Vec3 Texture::Level::nearest(const Vec2& uv, TextureWrap wrap) const {
    return at((long long)std::floor(uv.x * w), (long long)std::floor(uv.y * h), wrap);
}

Vec3 Texture::Level::bilinear(const Vec2& uv, TextureWrap wrap) const {
    const double s = uv.x * w - 0.5, t = uv.y * h - 0.5;
    const double i0 = std::floor(s), j0 = std::floor(t);
    const double fs = s - i0, ft = t - j0;
    const long long i = (long long)i0, j = (long long)j0;
    return (at(i, j, wrap) * (1 - fs) + at(i + 1, j, wrap) * fs) * (1 - ft) +
           (at(i, j + 1, wrap) * (1 - fs) + at(i + 1, j + 1, wrap) * fs) * ft;
}

Texture::Texture(std::string name, int w, int h, std::vector<Vec3> texels, TextureWrap wrap)
    : name_(std::move(name)), wrap_(wrap) {
    base_.w = w, base_.h = h, base_.t = std::move(texels);
    log_w_ = ceil_log2(w), log_h_ = ceil_log2(h);
}

Texture::Level Texture::pow2() const {
    const int W = 1 << log_w_, H = 1 << log_h_;
    if (W == base_.w && H == base_.h) return base_;
    Level l;
    l.w = W, l.h = H;
    l.t.resize(size_t(W) * H);
    for (int j = 0; j < H; ++j)
        for (int i = 0; i < W; ++i) l.t[size_t(j) * W + i] = base_.bilinear(Vec2((i + 0.5) / W, (j + 0.5) / H), wrap_);
    return l;
}

namespace {
// The level halved along u (du) and/or v (dv): each texel the mean of its 2x1, 1x2 or 2x2 block.
template <class L>
L halve(const L& a, bool du, bool dv) {
    L b;
    b.w = du ? a.w / 2 : a.w, b.h = dv ? a.h / 2 : a.h;
    b.t.resize(size_t(b.w) * b.h);
    const int si = du ? 2 : 1, sj = dv ? 2 : 1;
    for (int j = 0; j < b.h; ++j)
        for (int i = 0; i < b.w; ++i) {
            Vec3 s(0);
            for (int y = 0; y < sj; ++y)
                for (int x = 0; x < si; ++x) s += a.t[size_t(j * sj + y) * a.w + size_t(i * si + x)];
            b.t[size_t(j) * b.w + i] = s / double(si * sj);
        }
    return b;
}
}  // namespace

const std::vector<Texture::Level>& Texture::mip() const {
    std::call_once(mip_once_, [&] {
        mip_.push_back(pow2());
        while (mip_.back().w > 1 || mip_.back().h > 1) mip_.push_back(halve(mip_.back(), mip_.back().w > 1, mip_.back().h > 1));
    });
    return mip_;
}

const std::vector<Texture::Level>& Texture::rip() const {
    std::call_once(rip_once_, [&] {
        rip_.resize(size_t(log_w_ + 1) * (log_h_ + 1));
        for (int p = 0; p <= log_w_; ++p)
            for (int q = 0; q <= log_h_; ++q) {
                Level& l = rip_[size_t(p) * (log_h_ + 1) + q];
                if (p == 0 && q == 0) l = pow2();
                else if (q == 0) l = halve(rip_[size_t(p - 1) * (log_h_ + 1)], true, false);
                else l = halve(rip_[size_t(p) * (log_h_ + 1) + q - 1], false, true);
            }
    });
    return rip_;
}

const std::vector<Vec3>& Texture::sat_table() const {
    std::call_once(sat_once_, [&] {
        const int w = base_.w, h = base_.h;
        sat_.assign(size_t(w + 1) * (h + 1), Vec3(0));
        for (int j = 0; j < h; ++j)
            for (int i = 0; i < w; ++i)
                sat_[size_t(j + 1) * (w + 1) + i + 1] = base_.t[size_t(j) * w + i] + sat_[size_t(j) * (w + 1) + i + 1] +
                                                        sat_[size_t(j + 1) * (w + 1) + i] - sat_[size_t(j) * (w + 1) + i];
    });
    return sat_;
}

int Texture::mip_levels() const { return std::max(log_w_, log_h_) + 1; }
int Texture::level_width(int k) const { return std::max(1, (1 << log_w_) >> k); }
int Texture::level_height(int k) const { return std::max(1, (1 << log_h_) >> k); }
Vec3 Texture::mip_bilinear(int k, const Vec2& uv) const { return mip()[size_t(k)].bilinear(uv, wrap_); }

double Texture::mip_level(const UvJacobian& J) const {
    const double W = 1 << log_w_, H = 1 << log_h_;
    const double cu = std::hypot(J.du_dx * W, J.dv_dx * H), cv = std::hypot(J.du_dy * W, J.dv_dy * H);
    const double c = std::max(cu, cv);
    return c > 1 ? std::min(std::log2(c), double(mip_levels() - 1)) : 0.0;
}

Vec3 Texture::mipmap(const Vec2& uv, const UvJacobian& J) const {
    const double lvl = mip_level(J);
    const int k = int(lvl);
    const double t = lvl - k;
    const Vec3 a = mip_bilinear(k, uv);
    return t > 0 ? a * (1 - t) + mip_bilinear(k + 1, uv) * t : a;
}

Vec2 Texture::rip_levels(const UvJacobian& J) const {
    const double ru = std::max(std::abs(J.du_dx), std::abs(J.du_dy)) * double(1 << log_w_);
    const double rv = std::max(std::abs(J.dv_dx), std::abs(J.dv_dy)) * double(1 << log_h_);
    return {ru > 1 ? std::min(std::log2(ru), double(log_w_)) : 0.0, rv > 1 ? std::min(std::log2(rv), double(log_h_)) : 0.0};
}

Vec3 Texture::ripmap(const Vec2& uv, const UvJacobian& J) const {
    const Vec2 l = rip_levels(J);
    const int p = int(l.x), q = int(l.y);
    const double fp = l.x - p, fq = l.y - q;
    const auto& r = rip();
    auto at = [&](int a, int b) { return r[size_t(std::min(a, log_w_)) * (log_h_ + 1) + std::min(b, log_h_)].bilinear(uv, wrap_); };
    Vec3 c = at(p, q) * ((1 - fp) * (1 - fq));
    if (fp > 0) c += at(p + 1, q) * (fp * (1 - fq));
    if (fq > 0) c += at(p, q + 1) * ((1 - fp) * fq);
    if (fp > 0 && fq > 0) c += at(p + 1, q + 1) * (fp * fq);
    return c;
}

Vec3 Texture::sat_integral(double s, double t) const {
    const int w = base_.w, h = base_.h;
    const std::vector<Vec3>& S = sat_table();
    // Inside [0, w] x [0, h]: bilinear in the prefix sums is the exact integral of the texels as
    // constant squares.
    auto inner = [&](double x, double y) {
        const int i = std::min(int(x), w - 1), j = std::min(int(y), h - 1);
        const double fx = x - i, fy = y - j;
        auto s_ = [&](int a, int b) { return S[size_t(b) * (w + 1) + a]; };
        return (s_(i, j) * (1 - fx) + s_(i + 1, j) * fx) * (1 - fy) + (s_(i, j + 1) * (1 - fx) + s_(i + 1, j + 1) * fx) * fy;
    };
    if (wrap_ == TextureWrap::repeat) {  // whole periods, then the rest
        const double kx = std::floor(s / w), ky = std::floor(t / h);
        const double rx = std::clamp(s - kx * w, 0.0, double(w)), ry = std::clamp(t - ky * h, 0.0, double(h));
        return inner(w, h) * (kx * ky) + inner(w, ry) * kx + inner(rx, h) * ky + inner(rx, ry);
    }
    // Clamp: beyond an edge the edge texels extend, so the integral grows linearly there.
    const double cs = std::clamp(s, 0.0, double(w)), ct = std::clamp(t, 0.0, double(h));
    const double es = s - cs, et = t - ct;
    Vec3 r = inner(cs, ct);
    if (es != 0) r += (es > 0 ? inner(w, ct) - inner(w - 1, ct) : inner(1, ct) - inner(0, ct)) * es;
    if (et != 0) r += (et > 0 ? inner(cs, h) - inner(cs, h - 1) : inner(cs, 1) - inner(cs, 0)) * et;
    if (es != 0 && et != 0) r += base_.at(es > 0 ? w - 1 : 0, et > 0 ? h - 1 : 0, wrap_) * (es * et);
    return r;
}

Vec3 Texture::box_mean(double s0, double s1, double t0, double t1) const {
    const Vec3 sum = sat_integral(s1, t1) - sat_integral(s0, t1) - sat_integral(s1, t0) + sat_integral(s0, t0);
    return sum / ((s1 - s0) * (t1 - t0));
}

Vec3 Texture::sat(const Vec2& uv, const UvJacobian& J) const {
    const double s = uv.x * base_.w, t = uv.y * base_.h;
    // A footprint wider than 2^20 texels (or unbounded: a sample near the vanishing line) is the
    // box of 2^20 texels, the mean of the whole texture for all purposes.
    auto half = [](double extent) { return std::isfinite(extent) ? std::clamp(extent, 0.5, 0x1p20) : 0x1p20; };
    const double hs = half(0.5 * (std::abs(J.du_dx) + std::abs(J.du_dy)) * base_.w);
    const double ht = half(0.5 * (std::abs(J.dv_dx) + std::abs(J.dv_dy)) * base_.h);
    return box_mean(s - hs, s + hs, t - ht, t + ht);
}

Vec3 Texture::sample(TextureFilter f, const Vec2& uv, const UvJacobian& J) const {
    switch (f) {
        case TextureFilter::none: return nearest(uv);
        case TextureFilter::bilinear: return bilinear(uv);
        case TextureFilter::mipmap: return mipmap(uv, J);
        case TextureFilter::ripmap: return ripmap(uv, J);
        case TextureFilter::sat: return sat(uv, J);
        case TextureFilter::exact: return bilinear(uv);  // no square known: see exact_mean
    }
    return nearest(uv);
}

Vec3 Texture::exact_mean(const UvMap& map, const std::vector<Vec2>& poly) const {
    if (poly.empty()) return Vec3(0);
    if (!map.valid || poly.size() < 3) return nearest(map.uv(poly[0]));
    const double w = base_.w, h = base_.h;
    // The texel coordinates s = w U / Q and t = h V / Q; the line s = c is (w m0 - c m2) . X = 0.
    double s_lo = INFINITY, s_hi = -INFINITY;
    for (const Vec2& p : poly) {
        const double s = map.uv(p).x * w;
        s_lo = std::min(s_lo, s), s_hi = std::max(s_hi, s);
    }
    if (!std::isfinite(s_lo) || !std::isfinite(s_hi)) return nearest(map.uv(poly[0]));
    // A preimage over more than 2^20 texel cells (a small far piece with tiled coordinates) is
    // averaged as the box of its bounding rectangle (the summed-area table) instead of cell by
    // cell, so that the cost per piece stays bounded.
    {
        double t_lo = INFINITY, t_hi = -INFINITY;
        for (const Vec2& p : poly) {
            const double t = map.uv(p).y * h;
            t_lo = std::min(t_lo, t), t_hi = std::max(t_hi, t);
        }
        if (!std::isfinite(t_lo) || !std::isfinite(t_hi)) return nearest(map.uv(poly[0]));
        if ((s_hi - s_lo + 1) * (t_hi - t_lo + 1) > 0x1p20)
            return box_mean(s_lo, std::max(s_hi, s_lo + 0.5), t_lo, std::max(t_hi, t_lo + 0.5));
    }
    std::vector<Vec2> a, strip, b, cell;
    Vec3 sum(0);
    double total = 0;
    for (double c = std::floor(s_lo); c <= s_hi; ++c) {
        clip_half(poly, w * map.m[0] - c * map.m[2], a);
        clip_half(a, (c + 1) * map.m[2] - w * map.m[0], strip);
        if (strip.size() < 3) continue;
        double t_lo = INFINITY, t_hi = -INFINITY;
        for (const Vec2& p : strip) {
            const double t = map.uv(p).y * h;
            t_lo = std::min(t_lo, t), t_hi = std::max(t_hi, t);
        }
        for (double r = std::floor(t_lo); r <= t_hi; ++r) {
            clip_half(strip, h * map.m[1] - r * map.m[2], b);
            clip_half(b, (r + 1) * map.m[2] - h * map.m[1], cell);
            if (cell.size() < 3) continue;
            const double ar = area(cell);
            sum += texel((long long)c, (long long)r) * ar;
            total += ar;
        }
    }
    return total > 0 ? sum / total : nearest(map.uv(poly[0]));
}

size_t Texture::mip_bytes() const {
    size_t n = 0;
    for (const Level& l : mip()) n += l.t.size() * sizeof(Vec3);
    return n;
}
size_t Texture::rip_bytes() const {
    size_t n = 0;
    for (const Level& l : rip()) n += l.t.size() * sizeof(Vec3);
    return n;
}
size_t Texture::sat_bytes() const { return sat_table().size() * sizeof(Vec3); }

}  // namespace avis
