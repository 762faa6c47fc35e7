// The llvmpipe peer: an OSMesa OpenGL 3.3 core context rendering into framebuffer objects.
#define GL_GLEXT_PROTOTYPES 1
#include "peers.hpp"

#include <GL/osmesa.h>
#include <GL/gl.h>
#include <GL/glext.h>
#include <glm/gtc/type_ptr.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>

namespace avis::peers {

namespace {

double since(std::chrono::steady_clock::time_point t) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

const char* kVertex = R"(#version 330 core
layout(location = 0) in vec3 position;
layout(location = 1) in vec3 normal;
layout(location = 2) in int facet;
uniform mat4 viewproj;
uniform vec3 eye;
flat out float shade;
flat out int id;
void main() {
    gl_Position = viewproj * vec4(position, 1.0);
    shade = 0.1 + 0.9 * abs(dot(normalize(normal), normalize(eye - position)));
    id = facet;
}
)";

const char* kFragment = R"(#version 330 core
flat in float shade;
flat in int id;
layout(location = 0) out vec4 color;
layout(location = 1) out int facet;
void main() {
    color = vec4(shade, shade, shade, 1.0);
    facet = id;
}
)";

GLuint compile(GLenum kind, const char* src, std::string& log) {
    GLuint s = glCreateShader(kind);
    glShaderSource(s, 1, &src, nullptr);
    glCompileShader(s);
    GLint ok = 0;
    glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
    if (!ok) {
        char buf[1024];
        glGetShaderInfoLog(s, sizeof buf, nullptr, buf);
        log = buf;
    }
    return s;
}

}  // namespace

bool gl_built() { return true; }

struct GlPeer::Impl {
    OSMesaContext ctx = nullptr;
    std::vector<unsigned char> buffer;  // the context's own (unused) colour buffer
    int width = 0, height = 0;
    GLuint program = 0, vao = 0, vbo = 0;
    GLuint fbo = 0, color_rb = 0, id_rb = 0, depth_rb = 0;  // 1 spp: colour + id + depth
    GLuint ms_fbo = 0, ms_color = 0, ms_depth = 0;          // MSAA coverage, `ms_samples`
    GLuint resolve_fbo = 0, resolve_rb = 0;
    int ms_samples = 0;
    GLsizei vertices = 0;
    double upload_seconds = 0;
    ~Impl() {
        if (ctx) OSMesaDestroyContext(ctx);
    }
};

GlPeer::GlPeer(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
GlPeer::~GlPeer() = default;
double GlPeer::upload_seconds() const { return impl_->upload_seconds; }

Result<std::unique_ptr<GlPeer>> GlPeer::create(int width, int height, int threads) {
    if (threads > 0) setenv("LP_NUM_THREADS", std::to_string(threads).c_str(), 0);
    auto impl = std::make_unique<Impl>();
    impl->width = width;
    impl->height = height;
    const int attribs[] = {OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 0, OSMESA_PROFILE, OSMESA_CORE_PROFILE,
                           OSMESA_CONTEXT_MAJOR_VERSION, 3, OSMESA_CONTEXT_MINOR_VERSION, 3, 0};
    impl->ctx = OSMesaCreateContextAttribs(attribs, nullptr);
    if (!impl->ctx) return Error{"", 0, "osmesa: cannot create an OpenGL 3.3 core context"};
    impl->buffer.resize(4);
    if (!OSMesaMakeCurrent(impl->ctx, impl->buffer.data(), GL_UNSIGNED_BYTE, 1, 1))
        return Error{"", 0, "osmesa: OSMesaMakeCurrent failed"};
    GLint max_size = 0;
    glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &max_size);
    if (width > max_size || height > max_size)
        return Error{"", 0, "osmesa: " + std::to_string(width) + "x" + std::to_string(height) +
                                " exceeds GL_MAX_RENDERBUFFER_SIZE " + std::to_string(max_size)};
    std::string log;
    GLuint vs = compile(GL_VERTEX_SHADER, kVertex, log), fs = compile(GL_FRAGMENT_SHADER, kFragment, log);
    if (!log.empty()) return Error{"", 0, "osmesa: shader: " + log};
    impl->program = glCreateProgram();
    glAttachShader(impl->program, vs);
    glAttachShader(impl->program, fs);
    glLinkProgram(impl->program);
    GLint ok = 0;
    glGetProgramiv(impl->program, GL_LINK_STATUS, &ok);
    if (!ok) return Error{"", 0, "osmesa: the shader program does not link"};

    glGenFramebuffers(1, &impl->fbo);
    glBindFramebuffer(GL_FRAMEBUFFER, impl->fbo);
    GLuint rb[3];
    glGenRenderbuffers(3, rb);
    impl->color_rb = rb[0], impl->id_rb = rb[1], impl->depth_rb = rb[2];
    glBindRenderbuffer(GL_RENDERBUFFER, impl->color_rb);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, width, height);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, impl->color_rb);
    glBindRenderbuffer(GL_RENDERBUFFER, impl->id_rb);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_R32I, width, height);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT1, GL_RENDERBUFFER, impl->id_rb);
    glBindRenderbuffer(GL_RENDERBUFFER, impl->depth_rb);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT32F, width, height);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, impl->depth_rb);
    const GLenum bufs[] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1};
    glDrawBuffers(2, bufs);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
        return Error{"", 0, "osmesa: the colour + id framebuffer is incomplete"};

    glGenFramebuffers(1, &impl->resolve_fbo);
    glBindFramebuffer(GL_FRAMEBUFFER, impl->resolve_fbo);
    glGenRenderbuffers(1, &impl->resolve_rb);
    glBindRenderbuffer(GL_RENDERBUFFER, impl->resolve_rb);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, width, height);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, impl->resolve_rb);

    glViewport(0, 0, width, height);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    glDisable(GL_CULL_FACE);
    glGenVertexArrays(1, &impl->vao);
    glGenBuffers(1, &impl->vbo);
    if (glGetError() != GL_NO_ERROR) return Error{"", 0, "osmesa: setting up the framebuffers failed"};
    return std::unique_ptr<GlPeer>(new GlPeer(std::move(impl)));
}

int GlPeer::max_samples() const {
    GLint n = 0;
    glGetIntegerv(GL_MAX_SAMPLES, &n);
    return n;
}

std::string GlPeer::renderer() const {
    return std::string(reinterpret_cast<const char*>(glGetString(GL_RENDERER))) + ", OpenGL " +
           reinterpret_cast<const char*>(glGetString(GL_VERSION));
}

void GlPeer::upload(const TriangleSoup& soup) {
    const auto t0 = std::chrono::steady_clock::now();
    // Interleaved per vertex: position (3 floats), the triangle's normal (3 floats), the facet id.
    struct Vertex {
        float p[3], n[3];
        int id;
    };
    std::vector<Vertex> v(3 * soup.triangles());
    for (size_t t = 0; t < soup.triangles(); ++t) {
        const float* a = &soup.xyz[9 * t];
        const float e1[3] = {a[3] - a[0], a[4] - a[1], a[5] - a[2]}, e2[3] = {a[6] - a[0], a[7] - a[1], a[8] - a[2]};
        const float nrm[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]};
        for (int k = 0; k < 3; ++k) {
            Vertex& x = v[3 * t + k];
            std::copy(a + 3 * k, a + 3 * k + 3, x.p);
            std::copy(nrm, nrm + 3, x.n);
            x.id = soup.facet_id[t];
        }
    }
    glBindVertexArray(impl_->vao);
    glBindBuffer(GL_ARRAY_BUFFER, impl_->vbo);
    glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(v.size() * sizeof(Vertex)), v.data(), GL_STATIC_DRAW);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(Vertex), reinterpret_cast<void*>(offsetof(Vertex, p)));
    glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, sizeof(Vertex), reinterpret_cast<void*>(offsetof(Vertex, n)));
    glVertexAttribIPointer(2, 1, GL_INT, sizeof(Vertex), reinterpret_cast<void*>(offsetof(Vertex, id)));
    for (GLuint k = 0; k < 3; ++k) glEnableVertexAttribArray(k);
    glFinish();
    impl_->vertices = GLsizei(v.size());
    impl_->upload_seconds = since(t0);
}

GlPeer::Frames GlPeer::render(const Camera& cam, int samples, int frames) {
    Impl& g = *impl_;
    const int W = g.width, H = g.height;
    Frames out;
    out.samples = std::max(1, samples);
    if (samples > 1 && samples != g.ms_samples) {  // (re)allocate the multisampled framebuffer
        if (!g.ms_fbo) {
            glGenFramebuffers(1, &g.ms_fbo);
            glGenRenderbuffers(1, &g.ms_color);
            glGenRenderbuffers(1, &g.ms_depth);
        }
        glBindFramebuffer(GL_FRAMEBUFFER, g.ms_fbo);
        glBindRenderbuffer(GL_RENDERBUFFER, g.ms_color);
        glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_RGBA8, W, H);
        glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, g.ms_color);
        glBindRenderbuffer(GL_RENDERBUFFER, g.ms_depth);
        glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_DEPTH_COMPONENT32F, W, H);
        glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, g.ms_depth);
        g.ms_samples = samples;
        GLint got = 0;
        glGetRenderbufferParameteriv(GL_RENDERBUFFER, GL_RENDERBUFFER_SAMPLES, &got);
        out.samples = got;
    } else if (samples > 1) {
        out.samples = g.ms_samples;
    }
    glUseProgram(g.program);
    const glm::mat4 vp(cam.viewproj);
    const glm::vec3 eye(cam.eye);
    glUniformMatrix4fv(glGetUniformLocation(g.program, "viewproj"), 1, GL_FALSE, glm::value_ptr(vp));
    glUniform3fv(glGetUniformLocation(g.program, "eye"), 1, glm::value_ptr(eye));
    glBindVertexArray(g.vao);
    const bool ms = samples > 1;
    auto frame = [&] {
        if (!ms) {
            glBindFramebuffer(GL_FRAMEBUFFER, g.fbo);
            const GLfloat black[] = {0, 0, 0, 0};
            const GLint none[] = {-1, 0, 0, 0};
            glClearBufferfv(GL_COLOR, 0, black);
            glClearBufferiv(GL_COLOR, 1, none);
            glClear(GL_DEPTH_BUFFER_BIT);
            glDrawArrays(GL_TRIANGLES, 0, g.vertices);
        } else {
            glBindFramebuffer(GL_FRAMEBUFFER, g.ms_fbo);
            glClearColor(0, 0, 0, 0);
            glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
            glDrawArrays(GL_TRIANGLES, 0, g.vertices);
            glBindFramebuffer(GL_READ_FRAMEBUFFER, g.ms_fbo);
            glBindFramebuffer(GL_DRAW_FRAMEBUFFER, g.resolve_fbo);
            glBlitFramebuffer(0, 0, W, H, 0, 0, W, H, GL_COLOR_BUFFER_BIT, GL_NEAREST);
        }
        glFinish();
    };
    frame();  // warm-up: shader variants compiled, buffers touched
    std::vector<double> times;
    const double c0 = cpu_now();
    for (int k = 0; k < std::max(1, frames); ++k) {
        const auto t0 = std::chrono::steady_clock::now();
        frame();
        times.push_back(since(t0));
    }
    out.cpu_seconds = (cpu_now() - c0) / double(times.size());
    std::sort(times.begin(), times.end());
    out.best_seconds = times.front();
    out.median_seconds = times[times.size() / 2];

    const auto t0 = std::chrono::steady_clock::now();
    out.image.width = W;
    out.image.height = H;
    out.image.alpha.assign(size_t(W) * H, 0.f);
    std::vector<unsigned char> rgba(size_t(W) * H * 4);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    if (!ms) {
        std::vector<int> id(size_t(W) * H);
        glBindFramebuffer(GL_READ_FRAMEBUFFER, g.fbo);
        glReadBuffer(GL_COLOR_ATTACHMENT1);
        glReadPixels(0, 0, W, H, GL_RED_INTEGER, GL_INT, id.data());
        out.image.id.assign(size_t(W) * H, -1);
        for (int y = 0; y < H; ++y)  // GL's row 0 is the bottom one
            for (int x = 0; x < W; ++x) {
                const int v = id[size_t(H - 1 - y) * W + x];
                out.image.id[size_t(y) * W + x] = v;
                out.image.alpha[size_t(y) * W + x] = v >= 0 ? 1.f : 0.f;
            }
        glReadBuffer(GL_COLOR_ATTACHMENT0);
    } else {
        glBindFramebuffer(GL_READ_FRAMEBUFFER, g.resolve_fbo);
        glReadBuffer(GL_COLOR_ATTACHMENT0);
        glReadPixels(0, 0, W, H, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data());
        for (int y = 0; y < H; ++y)
            for (int x = 0; x < W; ++x) {  // the resolved 8-bit alpha back to a count of covered samples
                const double a = rgba[(size_t(H - 1 - y) * W + x) * 4 + 3] / 255.0;
                out.image.alpha[size_t(y) * W + x] = float(std::round(a * out.samples) / out.samples);
            }
    }
    out.readback_seconds = since(t0);
    return out;
}

}  // namespace avis::peers
