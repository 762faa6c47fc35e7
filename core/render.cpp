// Supersampling of the course ("anticrénelage"): n x n sub-pixels per pixel, filtered with
// C = (1 / sum Hij) sum Hij Cij; box weights (ssaa) or Bartlett's tent (largest at the centre).
#include "core/render.hpp"

#include "core/progress.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <charconv>
#include <numeric>

namespace avis {

Result<AntiAlias> AntiAlias::parse(const std::string& s) {
    AntiAlias aa;
    if (s == "none") return aa;
    if (s == "exact") {
        aa.mode = AAMode::exact;
        return aa;
    }
    const auto colon = s.find(':');
    const std::string kind = s.substr(0, colon);
    if ((kind == "ssaa" || kind == "bartlett") && colon != std::string::npos) {
        int n = 0;
        const char* b = s.data() + colon + 1;
        const char* e = s.data() + s.size();
        const auto r = std::from_chars(b, e, n);
        if (r.ec == std::errc() && r.ptr == e && n >= 1 && n <= 16) {
            aa.mode = kind == "ssaa" ? AAMode::ssaa : AAMode::bartlett;
            aa.n = n;
            return aa;
        }
    }
    return Error{"", 0, "--aa '" + s + "': expected none, exact, ssaa:N or bartlett:N with N in 1..16"};
}

std::string AntiAlias::str() const {
    switch (mode) {
        case AAMode::none: return "none";
        case AAMode::exact: return "exact";
        case AAMode::ssaa: return "ssaa:" + std::to_string(n);
        case AAMode::bartlett: return "bartlett:" + std::to_string(n);
    }
    return "none";
}

Progress& progress() {
    static Progress p;
    return p;
}

void parallel_for_each(size_t count, int threads, const std::function<void(size_t)>& body) {
    auto run = [&] {
        tbb::parallel_for(tbb::blocked_range<size_t>(0, count, 1), [&](const tbb::blocked_range<size_t>& r) {
            for (size_t k = r.begin(); k < r.end(); ++k) body(k);
        });
    };
    if (threads == 1) {
        for (size_t k = 0; k < count; ++k) body(k);
    } else if (threads > 1) {
        tbb::task_arena arena(threads);
        arena.execute(run);
    } else {
        run();
    }
}

void parallel_rows(int height, int threads, const std::function<void(int, int)>& body) {
    const int blocks = (height + kRowBlock - 1) / kRowBlock;
    Progress& pr = progress();
    pr.total += blocks;
    parallel_for_each(size_t(blocks), threads, [&](size_t b) {
        body(int(b) * kRowBlock, std::min(height, (int(b) + 1) * kRowBlock));
        pr.done.fetch_add(1, std::memory_order_relaxed);
    });
}

Frame render_samples(const Scene& scene, const Camera& cam, const RenderOptions& opt, const SampleRenderer& algo) {
    Frame fr;
    const int n = (opt.aa.mode == AAMode::ssaa || opt.aa.mode == AAMode::bartlett) ? opt.aa.n : 1;
    const Camera sc = cam.scaled(n);
    const int W = cam.width, H = cam.height;
    std::vector<double> w(n);
    double wsum = 0;
    for (int i = 0; i < n; ++i) w[i] = opt.aa.mode == AAMode::bartlett ? std::min(i + 1, n - i) : 1;
    for (double a : w)
        for (double b : w) wsum += a * b;
    // Filters the pixel rows [py0, py1) from the samples of `s` (which holds their sample rows).
    auto resolve = [&](const SampleImage& s, int py0, int py1) {
        PhaseTimer timer(fr.stats, "resolve");
        if (fr.color.data.empty()) {  // allocated at the first band (or after the whole grid's context is gone)
            fr.color = Image(W, H, 3);
            fr.alpha = Image(W, H, 1);
            fr.ids = Image(W, H, 1, -1.f);
        }
        const bool shadow = !s.shadow.empty();
        if (shadow && fr.shadow.data.empty()) fr.shadow = Image(W, H, 1);
        parallel_rows(py1 - py0, opt.threads, [&](int r0, int r1) {
            if (n == 1) {  // the general loop with its weights of 1 (0 + v * 1 / 1): the same floats
                for (int y = py0 + r0; y < py0 + r1; ++y) {
                    const size_t k0 = size_t(y - s.row0) * s.width;
                    for (int x = 0; x < W; ++x) {
                        const size_t k = k0 + size_t(x);
                        const Vec3 c = Vec3(0) + s.color[k];
                        float* p = fr.color.at(x, y);
                        for (int ch = 0; ch < 3; ++ch) p[ch] = float(c[ch]);
                        *fr.alpha.at(x, y) = float(0.0 + double(s.cover[k]));
                        if (shadow) *fr.shadow.at(x, y) = float(0.0 + double(s.shadow[k]));
                        *fr.ids.at(x, y) = float(s.id[k]);
                    }
                }
                return;
            }
            for (int y = py0 + r0; y < py0 + r1; ++y)
                for (int x = 0; x < W; ++x) {
                    Vec3 c(0);
                    double a = 0, sh = 0;
                    for (int j = 0; j < n; ++j)
                        for (int i = 0; i < n; ++i) {
                            const size_t k = size_t(y * n + j - s.row0) * s.width + (x * n + i);
                            c += s.color[k] * (w[i] * w[j]);
                            a += s.cover[k] * (w[i] * w[j]);
                            if (shadow) sh += s.shadow[k] * (w[i] * w[j]);
                        }
                    float* p = fr.color.at(x, y);
                    for (int ch = 0; ch < 3; ++ch) p[ch] = float(c[ch] / wsum);
                    *fr.alpha.at(x, y) = float(a / wsum);
                    if (shadow) *fr.shadow.at(x, y) = float(sh / wsum);
                    if (n % 2 == 1)
                        *fr.ids.at(x, y) = float(s.id[size_t(y * n + n / 2 - s.row0) * s.width + (x * n + n / 2)]);
                }
        });
    };
    SampleImage whole;  // the whole grid, filtered once its context (and projection) is released
    {
        RenderContext ctx(scene, sc, opt.shading);
        ctx.set_texture_filter(opt.texture_filter);
        if (opt.shadows) ctx.set_shadows(opt.shadows(ctx, fr.stats));
        // Bands of sample rows: whole pixel rows (a multiple of n) starting on row blocks (a
        // multiple of kRowBlock), about half as many samples as the 1-spp grid each.
        const int unit = std::lcm(kRowBlock, n);
        const int band = n > 1 && !ctx.shadows() ? unit * std::max(1, (H / (2 * n) + unit - 1) / unit) : sc.height;
        for (int y0 = 0; y0 < sc.height; y0 += band) {
            ctx.set_rows(y0, std::min(sc.height, y0 + band));
            SampleImage s = algo(ctx, fr.stats);
            if (s.row0 == 0 && s.height == sc.height) {  // the whole grid (one band, or an algorithm without bands)
                whole = std::move(s);
                break;
            }
            resolve(s, y0 / n, std::min(sc.height, y0 + band) / n);
        }
    }
    if (whole.height == sc.height) resolve(whole, 0, H);
    if (n % 2 == 0) {  // no sample at the pixel centre: one more pass at one sample per pixel
        RenderContext ctx(scene, cam, opt.shading);
        Stats ignored;
        const SampleImage one = algo(ctx, ignored);
        for (size_t k = 0; k < one.id.size(); ++k) fr.ids.data[k] = float(one.id[k]);
        fr.stats["ids_pass"] = ignored["time"];
    }
    fr.stats["samples_per_pixel"] = n * n;
    return fr;
}

}  // namespace avis
