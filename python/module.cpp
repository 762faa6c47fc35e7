// The Python module `avis` (pybind11, NumPy arrays in and out): a front end over the libraries
// like the avis command, sharing its settings and checks (api/): every keyword argument of
// avis.render is one flag of `avis render`, turned into the flag's text and checked by the same
// code, so that a bad value raises avis.Error with the CLI's message.
#include "api/check.hpp"
#include "api/parse.hpp"
#include "api/render.hpp"

#include "core/exact/pipeline.hpp"
#include "core/io/io.hpp"

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <tbb/global_control.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace py = pybind11;
using namespace avis;
using namespace avis::api;

namespace {

// avis.Error: every error of avis (bad arguments, bad files, bad arrays), with the CLI's message.
struct AvisError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

[[noreturn]] void raise(const std::string& what) { throw AvisError(what); }
template <class T>
T value(Result<T> r) {
    if (!r) raise(r.error().what());
    return std::move(*r);
}

// A scene for Python: the Scene and what it was made from (a file's path, "arrays", the demo).
struct PyScene {
    std::shared_ptr<Scene> scene;
    std::string input;  // the file, or "" (arrays, demo)
    std::string name;
};

// A number as text that parses back to the same double (nan and inf stay nan and inf, so that the
// flag's check rejects them with its message).
std::string num(double v) {
    char b[40];
    std::snprintf(b, sizeof b, "%.17g", v);
    return b;
}

// A Python value given for a flag of the form X,Y,Z (or X,Y,Z,I): a string as on the command line,
// or a sequence of numbers.
std::string flag_text(const py::handle& v, const char* what) {
    if (py::isinstance<py::str>(v)) return v.cast<std::string>();
    if (!py::isinstance<py::sequence>(v)) raise(std::string(what) + ": expected a sequence of numbers or a string 'X,Y,Z'");
    std::string s;
    for (const py::handle& x : v.cast<py::sequence>()) {
        if (!py::isinstance<py::float_>(x) && !py::isinstance<py::int_>(x) && !py::hasattr(x, "__float__"))
            raise(std::string(what) + ": expected numbers, got " + std::string(py::str(py::type::handle_of(x))));
        s += (s.empty() ? "" : ",") + num(x.cast<double>());
    }
    return s;
}

// The scene argument: an avis.Scene, a path (str or os.PathLike), or None (the demo scene); or
// vertices and faces arrays.
PyScene mesh_from(const py::object& vertices, const py::object& faces);

PyScene scene_arg(const py::object& scene, const py::object& vertices, const py::object& faces) {
    const bool arrays = !vertices.is_none() || !faces.is_none();
    if (arrays) {
        if (!scene.is_none()) raise("give a scene or vertices and faces, not both");
        return mesh_from(vertices, faces);
    }
    if (scene.is_none()) return {std::make_shared<Scene>(demo_scene()), "", "(demo scene)"};
    if (py::isinstance<PyScene>(scene)) return scene.cast<PyScene>();
    py::object path = scene;
    if (py::hasattr(scene, "__fspath__")) path = scene.attr("__fspath__")();
    if (!py::isinstance<py::str>(path)) raise("scene: expected an avis.Scene, a path or None (the demo scene)");
    const std::string p = path.cast<std::string>();
    return {std::make_shared<Scene>(value(load_input(p))), p, p};
}

PyScene mesh_from(const py::object& vertices, const py::object& faces) {
    if (vertices.is_none() || faces.is_none()) raise("vertices and faces: both are needed");
    py::array_t<double, py::array::c_style | py::array::forcecast> v;
    try {
        v = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(vertices);
    } catch (const py::error_already_set&) {
    }
    if (!v || v.ndim() != 2 || v.shape(1) != 3) {
        std::string shape = "a " + std::string(py::str(py::type::handle_of(vertices)));
        if (py::isinstance<py::array>(vertices)) shape = "shape " + std::string(py::str(vertices.attr("shape")));
        raise("vertices: expected an (n, 3) array of numbers, got " + shape);
    }
    std::vector<Vec3> points(size_t(v.shape(0)));
    {
        auto a = v.unchecked<2>();
        for (py::ssize_t i = 0; i < v.shape(0); ++i) points[size_t(i)] = Vec3(a(i, 0), a(i, 1), a(i, 2));
    }
    std::vector<int> idx;
    std::vector<size_t> start{0};
    auto add_index = [&](long long k, size_t f) {
        if (k < 0 || k > std::numeric_limits<int>::max())
            raise("arrays: face " + std::to_string(f) + ": vertex index " + std::to_string(k) + " out of range [0, " +
                  std::to_string(points.size()) + ")");
        idx.push_back(int(k));
    };
    if (py::isinstance<py::array>(faces)) {  // (m, k): m faces of k vertices each (triangles: k = 3)
        const py::array fa = faces.cast<py::array>();
        const char kind = fa.dtype().kind();
        if (fa.ndim() != 2 || (kind != 'i' && kind != 'u'))
            raise("faces: expected an (m, k) integer array or a list of index lists, got shape " +
                  std::string(py::str(faces.attr("shape"))) + " of dtype " + std::string(py::str(fa.dtype())));
        const auto f = py::array_t<long long, py::array::c_style | py::array::forcecast>::ensure(faces);
        auto a = f.unchecked<2>();
        for (py::ssize_t i = 0; i < f.shape(0); ++i) {
            for (py::ssize_t j = 0; j < f.shape(1); ++j) add_index(a(i, j), size_t(i));
            start.push_back(idx.size());
        }
    } else if (py::isinstance<py::sequence>(faces) && !py::isinstance<py::str>(faces)) {  // polygons of any size
        size_t f = 0;
        for (const py::handle& face : faces.cast<py::sequence>()) {
            if (!py::isinstance<py::sequence>(face) || py::isinstance<py::str>(face))
                raise("faces: face " + std::to_string(f) + ": expected a sequence of vertex indices");
            for (const py::handle& k : face.cast<py::sequence>()) {
                if (!PyIndex_Check(k.ptr()))  // ints and NumPy integers; not floats
                    raise("faces: face " + std::to_string(f) + ": vertex index " + std::string(py::repr(k)) + " is not an integer");
                const py::object i = py::reinterpret_steal<py::object>(PyNumber_Index(k.ptr()));
                if (!i) throw py::error_already_set();
                int overflow = 0;
                const long long v = PyLong_AsLongLongAndOverflow(i.ptr(), &overflow);
                add_index(overflow ? -1 : v, f);
            }
            start.push_back(idx.size());
            ++f;
        }
    } else {
        raise("faces: expected an (m, k) integer array or a list of index lists");
    }
    return {std::make_shared<Scene>(value(mesh_from_arrays("arrays", points, idx, start))), "", "arrays"};
}

// A float image as a NumPy array without a copy: (H, W) for one channel, (H, W, C) else.
py::array image_array(Image&& img) {
    auto* data = new std::vector<float>(std::move(img.data));
    py::capsule owner(data, [](void* p) { delete static_cast<std::vector<float>*>(p); });
    std::vector<py::ssize_t> shape{img.height, img.width};
    if (img.channels > 1) shape.push_back(img.channels);
    return py::array_t<float>(shape, data->data(), owner);
}

template <class T>
py::array vector_array(std::vector<T>&& v, std::vector<py::ssize_t> shape) {
    auto* data = new std::vector<T>(std::move(v));
    py::capsule owner(data, [](void* p) { delete static_cast<std::vector<T>*>(p); });
    return py::array_t<T>(shape, data->data(), owner);
}

// The flags of avis render from the keyword arguments (see the docstring of avis.render).
RenderSettings settings_from(const py::kwargs& kw, bool exact_only) {
    RenderSettings s;
    static const char* known[] = {"size", "eye", "target", "up", "fov", "ortho", "algo", "aa", "shading", "texture_filter", "lights",
                                  "shadows", "shadow_bias", "shadow_map_size", "threads", "bsp_heuristic", "seed",
                                  "cull_back_faces"};
    for (const auto& [k, v] : kw) {
        const std::string key = k.cast<std::string>();
        bool ok = false;
        for (const char* n : known) ok = ok || key == n;
        if (!ok || (exact_only && key == "aa")) raise("unexpected keyword argument '" + key + "'");
        if (v.is_none()) continue;
        if (key == "size") {
            if (py::isinstance<py::str>(v)) {
                s.size = v.cast<std::string>();
            } else {
                const py::sequence q = v.cast<py::sequence>();
                if (q.size() != 2 || !py::isinstance<py::int_>(q[0]) || !py::isinstance<py::int_>(q[1]))
                    raise("--size: expected (W, H) integers or 'WxH'");
                s.size = std::to_string(q[0].cast<long long>()) + "x" + std::to_string(q[1].cast<long long>());
            }
        } else if (key == "eye") {
            s.eye = flag_text(v, "--eye");
        } else if (key == "target") {
            s.target = flag_text(v, "--target");
        } else if (key == "up") {
            s.up = flag_text(v, "--up");
        } else if (key == "fov") {
            s.fov = v.cast<double>();
            s.fov_set = true;
        } else if (key == "ortho") {
            s.ortho = v.cast<bool>();
        } else if (key == "algo") {
            s.algo = v.cast<std::string>();
        } else if (key == "aa") {
            s.aa = v.cast<std::string>();
        } else if (key == "shading") {
            s.shading = v.cast<std::string>();
        } else if (key == "texture_filter") {
            s.texture_filter = v.cast<std::string>();
        } else if (key == "lights") {
            for (const py::handle& l : v.cast<py::sequence>()) s.lights.push_back(flag_text(l, "--light"));
        } else if (key == "shadows") {
            s.shadows = v.cast<std::string>();
        } else if (key == "shadow_bias") {
            s.shadow_bias = v.cast<double>();
        } else if (key == "shadow_map_size") {
            s.shadow_map_size = v.cast<int>();
        } else if (key == "threads") {
            s.threads = v.cast<int>();
        } else if (key == "bsp_heuristic") {
            s.algo_options.bsp_heuristic = v.cast<std::string>();
        } else if (key == "seed") {
            s.algo_options.seed = v.cast<unsigned>();
        } else if (key == "cull_back_faces") {
            s.algo_options.cull_back_faces = v.cast<bool>();
        }
    }
    if (exact_only) s.aa = "exact";
    return s;
}

// The scene prepared for the plan: a copy of the caller's scene when lights or normals change it.
std::shared_ptr<const Scene> scene_for(const RenderPlan& plan, const PyScene& ps) {
    if (plan.lights.empty() && plan.shading == ShadingMode::flat) return ps.scene;
    auto s = std::make_shared<Scene>(*ps.scene);
    prepare_scene(plan, *s);
    return s;
}

struct Threads {  // --threads N for the duration of a call
    std::unique_ptr<tbb::global_control> gc;
    explicit Threads(int n) {
        if (n > 0) gc = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, n);
    }
};

RenderedView render_view(const PyScene& ps, const RenderSettings& settings, bool depth, bool frame, std::string& camera,
                         std::vector<double>* areas) {
    const RenderPlan plan = value(plan_render(settings));
    const std::shared_ptr<const Scene> scene = scene_for(plan, ps);
    py::gil_scoped_release release;
    Threads threads(plan.threads);
    Stats build;
    const Renderer renderer = value(Renderer::create(plan, *scene, build));
    bool fitted = false;
    const CameraSpec spec = renderer.camera(fitted);
    camera = spec.flags();
    auto view = renderer.render(spec, {frame, depth});
    if (!view) {
        const Error& e = view.error();
        raise(e.file.empty() && !ps.input.empty() ? ps.input + ": " + e.what() : e.what());
    }
    if (areas) *areas = visible_area_by_id(view->map, *scene);
    return std::move(*view);
}

const char* kRenderDoc = R"(render(scene=None, *, vertices=None, faces=None, **flags) -> dict

Renders a scene: an avis.Scene, a mesh or scene file path, None (the demo scene), or vertices
(n, 3) and faces ((m, k) integer array or a list of index lists). The keyword arguments are the
flags of `avis render`, with the same defaults and checks:
  size=(W, H) or 'WxH', eye, target, up (3 numbers or 'X,Y,Z'), fov (degrees), ortho (bool),
  algo (zbuffer, raycast, scanline, scanline-zbuf, bsp, warnock, depthsort, tiles),
  aa ('none', 'ssaa:N', 'bartlett:N', 'exact'), shading ('flat', 'gouraud', 'phong'),
  texture_filter ('none', 'bilinear', 'mipmap', 'ripmap', 'sat', 'exact'),
  lights (a list of (X, Y, Z[, I])), shadows ('none', 'volume', 'object', 'map'), shadow_bias,
  shadow_map_size, threads, bsp_heuristic, seed, cull_back_faces.
Returns a dict of NumPy arrays, row 0 at the top: 'color' (H, W, 3) float32 linear RGB, 'alpha'
(H, W) float32 covered fraction, 'ids' (H, W) int32 facet id at the pixel centre or -1, 'depth'
(H, W) float32 view-space depth of that facet or inf, 'shadow_mask' (H, W) float32 or None
without shadows; and 'camera', the camera as avis render flags.)";

const char* kMapDoc = R"(visible_map(scene=None, *, vertices=None, faces=None, **flags) -> dict

The exact visible map (avis render --aa exact) of a scene, with the flags of avis.render but aa.
Returns a dict: 'width', 'height', 'camera'; 'area' (float64, one entry per facet id: the exact
visible area in px^2, as avis render --areas); and the regions, one entry each: 'x', 'y' (int32,
the pixel), 'id' (int32, the facet id seen), 'shadow' (uint32, bit j: in the shadow of light j),
'region_area' (float64 px^2), and their polygons: 'points' (P, 2) float64 raster coordinates,
region r being points[offsets[r]:offsets[r + 1]] ('offsets', int64, regions + 1 entries).)";

const char* kCheckDoc = R"(check(scene=None, *, vertices=None, faces=None, **flags) -> dict

avis check: every algorithm against the z-buffer at one sample per pixel (exact depth ties told
apart) and the exact producers against each other. Keyword arguments: size, eye, target, up,
fov, ortho, lights, algos ('a,b,...'), shadows, exact (bool, default True), threads,
bsp_heuristic, seed. Returns the report of `avis check --json` as a dict ('pass': bool, ...).)";

}  // namespace

PYBIND11_MODULE(_avis, m) {
    m.doc() = "avis: exact hidden-surface rendering (the Python front end of the avis libraries)";
    m.attr("__version__") = AVIS_VERSION;
    py::register_exception<AvisError>(m, "Error", PyExc_ValueError);

    py::class_<PyScene>(m, "Scene", "A scene: planar facets with their ids (avis.load, avis.mesh, avis.demo)")
        .def_property_readonly("facets", [](const PyScene& s) { return s.scene->facets.size(); })
        .def_property_readonly("faces", [](const PyScene& s) { return s.scene->report.input_faces; })
        .def_property_readonly("max_id", [](const PyScene& s) { return s.scene->max_id(); })
        .def_property_readonly("bounds",
                               [](const PyScene& s) {
                                   const Bounds b = s.scene->bounds();
                                   return py::make_tuple(py::make_tuple(b.lo.x, b.lo.y, b.lo.z), py::make_tuple(b.hi.x, b.hi.y, b.hi.z));
                               })
        .def_property_readonly("warnings", [](const PyScene& s) { return s.scene->report.warnings; })
        .def("__repr__", [](const PyScene& s) {
            return "<avis.Scene " + s.name + ": " + std::to_string(s.scene->facets.size()) + " facets>";
        });

    m.def(
        "load", [](const py::object& path) { return scene_arg(path, py::none(), py::none()); }, py::arg("path"),
        "Loads a mesh (.obj .off .ply .stl .om) or scene file (.json); face f of the file gets id f.");
    m.def(
        "mesh", [](const py::object& vertices, const py::object& faces) { return mesh_from(vertices, faces); }, py::arg("vertices"),
        py::arg("faces"),
        "A scene from vertices (n, 3) and faces ((m, k) integer array or a list of index lists); face f gets id f.");
    m.def("demo", [] { return PyScene{std::make_shared<Scene>(demo_scene()), "", "(demo scene)"}; }, "The built-in demo scene.");

    m.def(
        "render",
        [](const py::object& scene, const py::object& vertices, const py::object& faces, const py::kwargs& kw) {
            const PyScene ps = scene_arg(scene, vertices, faces);
            const RenderSettings settings = settings_from(kw, false);
            std::string camera;
            RenderedView v = render_view(ps, settings, true, true, camera, nullptr);
            py::dict out;
            const int W = v.frame.ids.width, H = v.frame.ids.height;
            std::vector<int32_t> ids(size_t(W) * H);
            for (size_t k = 0; k < ids.size(); ++k) ids[k] = int32_t(v.frame.ids.data[k]);
            out["color"] = image_array(std::move(v.frame.color));
            out["alpha"] = image_array(std::move(v.frame.alpha));
            out["ids"] = vector_array(std::move(ids), {H, W});
            out["depth"] = image_array(std::move(v.depth));
            out["shadow_mask"] = v.frame.shadow.data.empty() ? py::object(py::none()) : py::object(image_array(std::move(v.frame.shadow)));
            out["camera"] = camera;
            return out;
        },
        py::arg("scene") = py::none(), py::kw_only(), py::arg("vertices") = py::none(), py::arg("faces") = py::none(), kRenderDoc);

    m.def(
        "visible_map",
        [](const py::object& scene, const py::object& vertices, const py::object& faces, const py::kwargs& kw) {
            const PyScene ps = scene_arg(scene, vertices, faces);
            const RenderSettings settings = settings_from(kw, true);
            std::string camera;
            std::vector<double> areas;
            RenderedView v = render_view(ps, settings, false, false, camera, &areas);
            const VisibleMap& map = v.map;
            std::vector<int32_t> xs, ys, ids;
            std::vector<uint32_t> shadow;
            std::vector<double> region_area, points;
            std::vector<int64_t> offsets{0};
            Ring2 ring;
            for (size_t p = 0; p < map.pixel_count(); ++p)
                for (uint32_t k = map.begin(p); k < map.end(p); ++k) {
                    const VisibleRegion& r = map.regions[k];
                    xs.push_back(int32_t(p % size_t(map.width)));
                    ys.push_back(int32_t(p / size_t(map.width)));
                    ids.push_back(r.id);
                    shadow.push_back(r.shadow);
                    region_area.push_back(map.area(p, r));
                    map.ring(p, r, ring);
                    for (const Vec2& q : ring) points.insert(points.end(), {q.x, q.y});
                    offsets.push_back(int64_t(points.size() / 2));
                }
            const py::ssize_t n = py::ssize_t(xs.size()), np = py::ssize_t(points.size() / 2);
            py::dict out;
            out["width"] = map.width;
            out["height"] = map.height;
            out["camera"] = camera;
            out["area"] = vector_array(std::move(areas), {py::ssize_t(areas.size())});
            out["x"] = vector_array(std::move(xs), {n});
            out["y"] = vector_array(std::move(ys), {n});
            out["id"] = vector_array(std::move(ids), {n});
            out["shadow"] = vector_array(std::move(shadow), {n});
            out["region_area"] = vector_array(std::move(region_area), {n});
            out["points"] = vector_array(std::move(points), {np, 2});
            out["offsets"] = vector_array(std::move(offsets), {n + 1});
            return out;
        },
        py::arg("scene") = py::none(), py::kw_only(), py::arg("vertices") = py::none(), py::arg("faces") = py::none(), kMapDoc);

    m.def(
        "check",
        [](const py::object& scene, const py::object& vertices, const py::object& faces, const py::kwargs& kw) {
            const PyScene ps = scene_arg(scene, vertices, faces);
            CheckSettings c;
            for (const auto& [k, v] : kw) {
                const std::string key = k.cast<std::string>();
                if (v.is_none()) continue;
                if (key == "size") {
                    c.size = py::isinstance<py::str>(v) ? v.cast<std::string>()
                                                        : std::to_string(v.cast<py::sequence>()[0].cast<long long>()) + "x" +
                                                              std::to_string(v.cast<py::sequence>()[1].cast<long long>());
                } else if (key == "eye") {
                    c.eye = flag_text(v, "--eye");
                } else if (key == "target") {
                    c.target = flag_text(v, "--target");
                } else if (key == "up") {
                    c.up = flag_text(v, "--up");
                } else if (key == "fov") {
                    c.fov = v.cast<double>();
                    c.fov_set = true;
                } else if (key == "ortho") {
                    c.ortho = v.cast<bool>();
                } else if (key == "lights") {
                    for (const py::handle& l : v.cast<py::sequence>()) c.lights.push_back(flag_text(l, "--light"));
                } else if (key == "algos") {
                    c.algos = v.cast<std::string>();
                } else if (key == "shadows") {
                    c.shadows = v.cast<std::string>();
                } else if (key == "exact") {
                    c.no_exact = !v.cast<bool>();
                } else if (key == "threads") {
                    c.threads = v.cast<int>();
                } else if (key == "bsp_heuristic") {
                    c.algo_options.bsp_heuristic = v.cast<std::string>();
                } else if (key == "seed") {
                    c.algo_options.seed = v.cast<unsigned>();
                } else {
                    raise("unexpected keyword argument '" + key + "'");
                }
            }
            const CheckPlan plan = value(plan_check(c));
            Stats report;
            {
                Scene s = *ps.scene;
                if (!plan.lights.empty()) s.lights = plan.lights;
                py::gil_scoped_release release;
                Threads threads(c.threads);
                auto r = run_check(plan, s, ps.input);
                if (!r) raise(r.error().what());
                report = check_json(*r, ps.input);
            }
            return py::module_::import("json").attr("loads")(report.dump());
        },
        py::arg("scene") = py::none(), py::kw_only(), py::arg("vertices") = py::none(), py::arg("faces") = py::none(), kCheckDoc);
}
