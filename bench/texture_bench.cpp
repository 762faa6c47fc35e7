// Texture filters measured against the exact reference: per filter, the RMSE and the largest
// error against `exact` over the pixels of a textured plane, in bands of compression rate C (the
// Williams level's C = max(Cu, Cv), which grows with the distance), on a checkerboard plane
// receding to the horizon and on the same plane turned by 35 degrees about the vertical (the
// footprint's anisotropy no longer along the texture's axes); `exact` itself against 64 x 64
// supersampling with nearest texels on a sample of pixels; the cost of each filter per pixel (the
// filter alone, after visibility) and the memory of each prefiltered structure. Prints JSON.
//   texture_bench [--size WxH] [--texture N] [--levels-image F.png] [--images DIR]
// --levels-image writes the first scene coloured by the mip level chosen per pixel (level k: its
// own colour, bilinear between); --images writes the receding plane rendered with each filter.
#include "core/io/image.hpp"
#include "core/render.hpp"
#include "core/shading.hpp"
#include "core/texture.hpp"
#include "core/zbuffer.hpp"
#include "machine.hpp"

#include <glm/gtc/matrix_transform.hpp>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <string>

using namespace avis;
using json = nlohmann::ordered_json;

namespace {

TexturePtr checker(int n, int squares) {
    std::vector<Vec3> t(size_t(n) * n);
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) t[size_t(j) * n + i] = Vec3(((i * squares / n) + (j * squares / n)) % 2);
    return std::make_shared<Texture>("checker", n, n, std::move(t));
}

// A plane y = 0, x in [-40, 40], z in [-60, 2], turned by `angle` degrees about the y axis, with
// uv = (x, z) / 8 (repeat); lit so that a pixel's colour is its texture value.
Scene plane_scene(const TexturePtr& tex, double angle) {
    Scene s;
    s.textures.push_back(tex);
    Material m;
    m.texture = 0, m.color = Vec3(1), m.ka = 1, m.kd = 0, m.ks = 0;
    s.materials.push_back(m);
    s.ambient = Vec3(1);
    const Mat4 rot = glm::rotate(Mat4(1.0), glm::radians(angle), Vec3(0, 1, 0));
    Facet f;
    f.material = 1;
    const Vec2 xz[4] = {{-40, 2}, {40, 2}, {40, -60}, {-40, -60}};
    Ring3 ring;
    std::vector<Vec2> uv;
    for (const Vec2& p : xz) {
        ring.push_back(Vec3(rot * Vec4(p.x, 0, p.y, 1)));
        uv.push_back(p / 8.0);
    }
    f.rings = {ring};
    f.uvs = {uv};
    s.facets.push_back(f);
    s.objects.push_back(Object{"plane", Mat4(1.0), 0, 1});
    return s;
}

Camera view(const Scene& s, int w, int h) {
    CameraSpec spec;
    spec.eye = Vec3(0, 1, 3);
    spec.target = Vec3(0, 0.55, -10);
    spec.up = Vec3(0, 1, 0);
    spec.fov_deg = 50;
    spec.width = w, spec.height = h;
    return *make_camera(spec, s.bounds());
}

double now() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

const TextureFilter kFilters[] = {TextureFilter::none, TextureFilter::bilinear, TextureFilter::mipmap,
                                  TextureFilter::ripmap, TextureFilter::sat, TextureFilter::exact};

json measure(const std::string& name, const Scene& scene, const Camera& cam, const std::string& images) {
    const SampleRenderer zb = [](const RenderContext& ctx, Stats& st) { return render_zbuffer(ctx, st, 0); };
    RenderOptions opt;
    opt.shading = ShadingMode::flat;
    std::vector<Frame> frames;
    std::vector<double> seconds;
    for (TextureFilter f : kFilters) {
        opt.texture_filter = f;
        const double t0 = now();
        frames.push_back(render_samples(scene, cam, opt, zb));
        seconds.push_back(now() - t0);
        if (!images.empty()) (void)write_image(images + "/texture_" + texture_filter_name(f) + ".png", frames.back().color);
    }
    const Frame& ref = frames.back();
    RenderContext ctx(scene, cam, ShadingMode::flat);
    const UvMap& map = ctx.uv_map(0);
    const Texture& tex = *scene.textures[0];
    // Bands of C in texels per pixel.
    const double edges[] = {0, 1, 2, 4, 8, 16, 1e300};
    const char* band_names[] = {"C<1", "1-2", "2-4", "4-8", "8-16", ">=16"};
    const int nb = 6;
    std::vector<int> band_of(size_t(cam.width) * cam.height, -1);
    std::vector<long long> band_count(nb, 0);
    for (int y = 0; y < cam.height; ++y)
        for (int x = 0; x < cam.width; ++x) {
            const size_t p = size_t(y) * cam.width + x;
            if (ref.ids.data[p] < 0 || *ref.alpha.at(x, y) < 1) continue;
            const Vec2 at(x + 0.5, y + 0.5);
            if (!(map.q(at) > 0)) continue;
            const UvJacobian J = map.jacobian(at);
            const double W = tex.level_width(0), H = tex.level_height(0);
            const double C = std::max(std::hypot(J.du_dx * W, J.dv_dx * H), std::hypot(J.du_dy * W, J.dv_dy * H));
            int b = 0;
            while (!(C < edges[b + 1])) ++b;
            band_of[p] = b;
            ++band_count[size_t(b)];
        }
    json out;
    out["scene"] = name;
    out["pixels"] = cam.width * cam.height;
    json bands = json::array();
    for (int b = 0; b < nb; ++b) bands.push_back({{"band", band_names[b]}, {"pixels", band_count[size_t(b)]}});
    out["bands"] = bands;
    json filters = json::array();
    for (size_t k = 0; k + 1 < std::size(kFilters); ++k) {
        std::vector<double> se(nb, 0), mx(nb, 0);
        double se_all = 0, mx_all = 0;
        long long n_all = 0;
        for (size_t p = 0; p < band_of.size(); ++p) {
            if (band_of[p] < 0) continue;
            double e2 = 0, em = 0;
            for (int c = 0; c < 3; ++c) {
                const double d = double(frames[k].color.data[p * 3 + c]) - ref.color.data[p * 3 + c];
                e2 += d * d / 3, em = std::max(em, std::abs(d));
            }
            se[size_t(band_of[p])] += e2, mx[size_t(band_of[p])] = std::max(mx[size_t(band_of[p])], em);
            se_all += e2, mx_all = std::max(mx_all, em), ++n_all;
        }
        json fb = json::array();
        for (int b = 0; b < nb; ++b)
            fb.push_back({{"band", band_names[b]},
                          {"rmse", band_count[size_t(b)] ? std::sqrt(se[size_t(b)] / band_count[size_t(b)]) : 0.0},
                          {"max", mx[size_t(b)]}});
        filters.push_back({{"filter", texture_filter_name(kFilters[k])},
                           {"rmse", n_all ? std::sqrt(se_all / n_all) : 0.0},
                           {"max", mx_all},
                           {"bands", fb}});
    }
    out["error_vs_exact"] = filters;
    // exact against 64 x 64 supersampling with nearest texels, on every 37th textured pixel.
    double ss_max = 0, ss_sum = 0;
    long long ss_n = 0;
    for (size_t p = 0; p < band_of.size(); p += 37) {
        if (band_of[p] < 0) continue;
        const double x = double(p % cam.width), y = double(p / cam.width);
        Vec3 s(0);
        for (int b = 0; b < 64; ++b)
            for (int a = 0; a < 64; ++a) s += tex.nearest(map.uv(Vec2(x + (a + 0.5) / 64, y + (b + 0.5) / 64)));
        s /= 4096.0;
        const Vec3 e = tex.exact_mean(map, Ring2{{x, y}, {x + 1, y}, {x + 1, y + 1}, {x, y + 1}});
        const double d = glm::length(e - s) / std::sqrt(3.0);
        ss_max = std::max(ss_max, d), ss_sum += d;
        ++ss_n;
    }
    out["exact_vs_supersampling_64"] = {{"pixels", ss_n}, {"max_rms_channel_error", ss_max}, {"mean_rms_channel_error", ss_n ? ss_sum / ss_n : 0.0}};
    // The filter alone per textured pixel (uv and Jacobian from the map, as shading does).
    json cost = json::array();
    for (size_t k = 0; k < std::size(kFilters); ++k) {
        ctx.set_texture_filter(kFilters[k]);
        double best = INFINITY;  // the fastest of 5 passes
        Vec3 sink(0);
        long long n = 0;
        for (int rep = 0; rep < 5; ++rep) {
            const double t0 = now();
            n = 0;
            for (size_t p = 0; p < band_of.size(); ++p) {
                if (band_of[p] < 0) continue;
                const Vec2 at(double(p % cam.width) + 0.5, double(p / cam.width) + 0.5);
                sink += ctx.texture_color(0, map.uv(at), at);
                ++n;
            }
            best = std::min(best, now() - t0);
        }
        if (sink.x < 0) std::cerr << "";  // keeps the loop
        cost.push_back({{"filter", texture_filter_name(kFilters[k])},
                        {"ns_per_pixel", n ? best / double(n) * 1e9 : 0.0},
                        {"render_seconds", seconds[k]}});
    }
    out["cost"] = cost;
    return out;
}

}  // namespace

int main(int argc, char** argv) {
    int w = 320, h = 200, n = 256;
    std::string levels_image, images;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--size" && i + 1 < argc) std::sscanf(argv[++i], "%dx%d", &w, &h);
        else if (a == "--texture" && i + 1 < argc) n = std::atoi(argv[++i]);
        else if (a == "--levels-image" && i + 1 < argc) levels_image = argv[++i];
        else if (a == "--images" && i + 1 < argc) images = argv[++i];
        else {
            std::cerr << "usage: texture_bench [--size WxH] [--texture N] [--levels-image F.png] [--images DIR]\n";
            return 2;
        }
    }
    if (w < 1 || h < 1 || n < 2) {
        std::cerr << "texture_bench: bad --size or --texture\n";
        return 2;
    }
    const TexturePtr tex = checker(n, 16);
    json out;
    out["machine"] = machine_info();
    out["texture"] = {{"size", n},
                      {"checks", 16},
                      {"base_bytes", size_t(n) * n * sizeof(Vec3)},
                      {"mipmap_bytes", tex->mip_bytes()},
                      {"ripmap_bytes", tex->rip_bytes()},
                      {"sat_bytes", tex->sat_bytes()}};
    const Scene recede = plane_scene(tex, 0), tilted = plane_scene(tex, 35);
    const Camera cam = view(recede, w, h);
    out["scenes"] = {measure("receding", recede, cam, images), measure("turned_35deg", tilted, cam, "")};
    if (!levels_image.empty()) {  // the receding plane coloured by the mip level chosen
        RenderContext ctx(recede, cam, ShadingMode::flat);
        const UvMap& map = ctx.uv_map(0);
        const Vec3 palette[] = {{1, 0, 0}, {1, 0.5, 0}, {1, 1, 0}, {0, 1, 0}, {0, 1, 1}, {0, 0, 1}, {0.5, 0, 1}, {1, 0, 1}, {1, 1, 1}};
        Image img(w, h, 3);
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) {
                const Vec2 at(x + 0.5, y + 0.5);
                const Vec2 uv = map.uv(at);
                if (!(map.q(at) > 0) || uv.x < -5 || uv.x > 5 || uv.y < -7.5 || uv.y > 0.25) continue;
                const double l = std::min(tex->mip_level(map.jacobian(at)), 8.0);
                const int k = int(l);
                const Vec3 c = palette[k] * (1 - (l - k)) + palette[std::min(k + 1, 8)] * (l - k);
                for (int ch = 0; ch < 3; ++ch) img.at(x, y)[ch] = float(c[ch]);
            }
        if (auto st = write_image(levels_image, img); !st) {
            std::cerr << st.error().what() << "\n";
            return 1;
        }
    }
    std::cout << out.dump(2) << "\n";
}
