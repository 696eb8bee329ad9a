// gl_agreement SCENE.json [--save DIR]: the renderer against Mesa's llvmpipe (issue 19).
// gl_agreement SCENE.json --render OUT.png: llvmpipe's 1x frame only, written as a PNG with
//   the library's writer; bench_render times this whole process against `wrinkle render`.
//
// Draws the scene (a torus with a waves bump, first-order normals, Blinn-Phong with point
// lights: what bench/scenes/torus_bump.json holds) with OpenGL 3.3 core on llvmpipe through a
// surfaceless EGL context, with the same triangles (the library's tessellation, clip
// coordinates from the same matrices) and the same shading written in GLSL (the surface, the
// bump and the lighting evaluated per fragment at the interpolated (u, v), in float), into
//   1. RGBA8, one sample;             2. RGBA8, 4x MSAA (glBlitFramebuffer resolve);
//   3. SRGB8_ALPHA8 with GL_FRAMEBUFFER_SRGB, one sample;
// and compares each with wrinkle's render of the same settings by PSNR (RGB, 8 bits), over the
// image and, for MSAA, over the pixels that 4x changes in llvmpipe's own renders. Exit status 0
// when the goals hold: 4x >= 45 dB over both, sRGB >= 55 dB; 1 otherwise, or when no EGL
// display, GL 3.3 context or 4x MSAA can be had (scripts/setup installs Mesa's llvmpipe).
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#define GL_GLEXT_PROTOTYPES 1
#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <GL/gl.h>
#include <GL/glext.h>
#include <nlohmann/json.hpp>

#include "wrinkle/wrinkle.hpp"

using namespace wrinkle;

namespace {

const char* kVertex = R"(#version 330 core
layout(location = 0) in vec4 clip;
layout(location = 1) in vec2 uv;
out vec2 vuv;
void main() { vuv = uv; gl_Position = clip; }
)";

const char* kFragment = R"(#version 330 core
in vec2 vuv;
uniform mat4 mv;
uniform mat3 nmat;
uniform float R, r, a, fu, fv, ks, shininess, ambient;
uniform vec3 kd;
uniform int lights;
uniform vec3 light_pos[4], light_color[4];
out vec4 color;
void main() {
  const float TWO_PI = 6.28318530717958647692;
  float u = vuv.x, v = vuv.y;
  float cphi = cos(TWO_PI * u), sphi = sin(TWO_PI * u);
  float cpsi = cos(TWO_PI * v), spsi = sin(TWO_PI * v);
  float ring = R + r * cpsi;
  vec3 p = vec3(ring * cphi, ring * sphi, r * spsi);
  vec3 pu = TWO_PI * vec3(-ring * sphi, ring * cphi, 0.0);
  vec3 pv = TWO_PI * vec3(-r * spsi * cphi, -r * spsi * sphi, r * cpsi);
  vec3 N = cross(pu, pv);
  float J = length(N);
  vec3 n = N / J;
  float wu = TWO_PI * fu, wv = TWO_PI * fv;
  float du = a * wu * cos(wu * u) * sin(wv * v), dv = a * wv * sin(wu * u) * cos(wv * v);
  vec3 nb = normalize(n + (du * cross(n, pv) - dv * cross(n, pu)) / J);
  vec3 P = (mv * vec4(p, 1.0)).xyz;
  vec3 ne = normalize(nmat * nb);
  vec3 V = normalize(-P);
  vec3 c = ambient * kd;
  for (int i = 0; i < lights; ++i) {
    vec3 L = normalize(light_pos[i] - P);
    float nl = dot(ne, L);
    if (nl > 0.0) {
      vec3 H = normalize(L + V);
      c += light_color[i] * (nl * kd + ks * pow(max(dot(ne, H), 0.0), shininess));
    }
  }
  color = vec4(clamp(c, 0.0, 1.0), 1.0);
}
)";

[[noreturn]] void unavailable(const std::string& why) {
  std::fprintf(stderr,
               "gl_agreement: %s (scripts/setup installs libegl-mesa0 and libgl1-mesa-dri)\n",
               why.c_str());
  std::exit(1);
}

GLuint compile(GLenum type, const char* src) {
  const GLuint s = glCreateShader(type);
  glShaderSource(s, 1, &src, nullptr);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[4096];
    glGetShaderInfoLog(s, sizeof log, nullptr, log);
    throw std::runtime_error(std::string("shader: ") + log);
  }
  return s;
}

struct Gl {
  EGLDisplay display = EGL_NO_DISPLAY;
  EGLContext context = EGL_NO_CONTEXT;
  std::string renderer;
  Gl() {
    setenv("LIBGL_ALWAYS_SOFTWARE", "1", 1);
    setenv("GALLIUM_DRIVER", "llvmpipe", 1);
    const auto get_platform_display = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
        eglGetProcAddress("eglGetPlatformDisplayEXT"));
    if (get_platform_display)
      display = get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    if (display == EGL_NO_DISPLAY) display = eglGetDisplay(EGL_DEFAULT_DISPLAY);
    if (display == EGL_NO_DISPLAY || !eglInitialize(display, nullptr, nullptr))
      unavailable("no EGL display (are libegl-mesa0 and libgl1-mesa-dri installed?)");
    if (!eglBindAPI(EGL_OPENGL_API)) unavailable("EGL cannot bind desktop OpenGL");
    const EGLint config_attribs[] = {EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_RENDERABLE_TYPE,
                                     EGL_OPENGL_BIT, EGL_NONE};
    EGLConfig config;
    EGLint n = 0;
    if (!eglChooseConfig(display, config_attribs, &config, 1, &n) || n < 1)
      unavailable("no EGL config for desktop OpenGL");
    const EGLint ctx_attribs[] = {EGL_CONTEXT_MAJOR_VERSION,
                                  3,
                                  EGL_CONTEXT_MINOR_VERSION,
                                  3,
                                  EGL_CONTEXT_OPENGL_PROFILE_MASK,
                                  EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                                  EGL_NONE};
    context = eglCreateContext(display, config, EGL_NO_CONTEXT, ctx_attribs);
    if (context == EGL_NO_CONTEXT) unavailable("no OpenGL 3.3 core context");
    if (!eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context))
      unavailable("cannot make a surfaceless context current");
    renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  }
  ~Gl() {
    eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    eglDestroyContext(display, context);
    eglTerminate(display);
  }
};

// Draws the triangles (clip coordinates, (u, v) per vertex) into a W x H target of `format` with
// `samples` samples, resolves and reads it back (RGBA8, row 0 at the bottom).
std::vector<std::uint8_t> draw(const std::vector<float>& vertices,
                               const std::vector<unsigned>& indices, GLuint program, int W, int H,
                               int samples, bool srgb, const Vec4& clear) {
  const GLenum format = srgb ? GL_SRGB8_ALPHA8 : GL_RGBA8;
  GLuint fbo[2], color[2], depth;
  glGenFramebuffers(2, fbo);
  glGenRenderbuffers(2, color);
  glGenRenderbuffers(1, &depth);
  glBindRenderbuffer(GL_RENDERBUFFER, color[0]);
  glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples > 1 ? samples : 0, format, W, H);
  glBindRenderbuffer(GL_RENDERBUFFER, depth);
  glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples > 1 ? samples : 0,
                                   GL_DEPTH_COMPONENT32F, W, H);
  glBindFramebuffer(GL_FRAMEBUFFER, fbo[0]);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, color[0]);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth);
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
    throw std::runtime_error("framebuffer incomplete");
  if (samples > 1) {
    GLint got = 0;
    glBindRenderbuffer(GL_RENDERBUFFER, color[0]);
    glGetRenderbufferParameteriv(GL_RENDERBUFFER, GL_RENDERBUFFER_SAMPLES, &got);
    if (got != samples)
      throw std::runtime_error("asked for " + std::to_string(samples) + " samples, got " +
                               std::to_string(got));
  }
  glViewport(0, 0, W, H);
  if (srgb)
    glEnable(GL_FRAMEBUFFER_SRGB);
  else
    glDisable(GL_FRAMEBUFFER_SRGB);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glEnable(GL_CULL_FACE);
  glCullFace(GL_BACK);
  glFrontFace(GL_CCW);
  if (samples > 1) glEnable(GL_MULTISAMPLE);
  glClearColor(static_cast<float>(clear[0]), static_cast<float>(clear[1]),
               static_cast<float>(clear[2]), static_cast<float>(clear[3]));
  glClearDepth(1.0);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  GLuint vao, vbo, ibo;
  glGenVertexArrays(1, &vao);
  glBindVertexArray(vao);
  glGenBuffers(1, &vbo);
  glBindBuffer(GL_ARRAY_BUFFER, vbo);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(vertices.size() * sizeof(float)),
               vertices.data(), GL_STATIC_DRAW);
  glGenBuffers(1, &ibo);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, ibo);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(indices.size() * sizeof(unsigned)),
               indices.data(), GL_STATIC_DRAW);
  glVertexAttribPointer(0, 4, GL_FLOAT, GL_FALSE, 6 * sizeof(float), nullptr);
  glVertexAttribPointer(1, 2, GL_FLOAT, GL_FALSE, 6 * sizeof(float),
                        reinterpret_cast<void*>(4 * sizeof(float)));
  glEnableVertexAttribArray(0);
  glEnableVertexAttribArray(1);
  glUseProgram(program);
  glDrawElements(GL_TRIANGLES, static_cast<GLsizei>(indices.size()), GL_UNSIGNED_INT, nullptr);
  GLuint read = fbo[0];
  if (samples > 1) {  // the resolve
    glBindRenderbuffer(GL_RENDERBUFFER, color[1]);
    glRenderbufferStorage(GL_RENDERBUFFER, format, W, H);
    glBindFramebuffer(GL_FRAMEBUFFER, fbo[1]);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, color[1]);
    glBindFramebuffer(GL_READ_FRAMEBUFFER, fbo[0]);
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, fbo[1]);
    glBlitFramebuffer(0, 0, W, H, 0, 0, W, H, GL_COLOR_BUFFER_BIT, GL_NEAREST);
    read = fbo[1];
  }
  std::vector<std::uint8_t> out(static_cast<std::size_t>(W) * static_cast<std::size_t>(H) * 4);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, read);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, W, H, GL_RGBA, GL_UNSIGNED_BYTE, out.data());
  if (glGetError() != GL_NO_ERROR) throw std::runtime_error("GL error");
  glDeleteBuffers(1, &vbo);
  glDeleteBuffers(1, &ibo);
  glDeleteVertexArrays(1, &vao);
  glDeleteFramebuffers(2, fbo);
  glDeleteRenderbuffers(2, color);
  glDeleteRenderbuffers(1, &depth);
  return out;
}

// PSNR (dB) over the RGB of the pixels where `where` holds (all when empty); inf if equal.
double psnr(const std::vector<std::uint8_t>& a, const std::vector<std::uint8_t>& b,
            const std::vector<bool>& where = {}) {
  double se = 0;
  long long n = 0;
  for (std::size_t p = 0; p < a.size() / 4; ++p) {
    if (!where.empty() && !where[p]) continue;
    for (std::size_t c = 0; c < 3; ++c) {
      const double d = static_cast<double>(a[4 * p + c]) - b[4 * p + c];
      se += d * d;
    }
    n += 3;
  }
  if (n == 0) throw std::runtime_error("no pixels to compare");
  return se == 0 ? INFINITY : 10 * std::log10(255.0 * 255.0 / (se / static_cast<double>(n)));
}

void save(const std::string& path, const std::vector<std::uint8_t>& px, int W, int H) {
  Image img(W, H, 4);
  for (std::size_t i = 0; i < px.size(); ++i) img.data()[i] = px[i] / 255.0f;
  write_image(path, img);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: gl_agreement SCENE.json [--save DIR | --render OUT.png]\n");
    return 2;
  }
  const std::string scene_path = argv[1];
  const std::string save_dir = argc >= 4 && std::string(argv[2]) == "--save" ? argv[3] : "";
  const std::string render_to = argc >= 4 && std::string(argv[2]) == "--render" ? argv[3] : "";
  try {
    std::ifstream in(scene_path);
    if (!in) throw std::runtime_error("cannot read " + scene_path);
    const nlohmann::json j = nlohmann::json::parse(in);
    const Scene scene = make_scene(read_spec_argument("@" + scene_path));
    if (scene.world.objects.size() != 1) throw std::runtime_error("one object expected");
    const nlohmann::json& ob = j.at("objects").at(0);
    if (ob.at("surface").at("type") != "torus" || ob.at("bump").at("type") != "waves" ||
        ob.at("material").value("bump", "exact") != "first-order")
      throw std::runtime_error(
          "the GLSL shader knows a torus with a waves bump and first-order normals only");
    const RenderObject& o = scene.world.objects[0];
    const RenderSettings& st = scene.settings;
    const int W = st.width, H = st.height;
    Gl gl;
    std::fprintf(stderr, "gl_agreement: %s, %d x %d\n", gl.renderer.c_str(), W, H);
    GLint max_samples = 0;
    glGetIntegerv(GL_MAX_SAMPLES, &max_samples);
    if (max_samples < 4) unavailable("GL_MAX_SAMPLES is " + std::to_string(max_samples));
    // The renderer's triangles: the grid tessellation, vertices at p(u, v), clip coordinates
    // projection * (view * model) * p in double, as the renderer computes them.
    TessellateOptions to;
    to.resolution = o.resolution;
    to.resolution_v = o.resolution_v;
    const Tessellation t = tessellate_grid(o.surface, to);
    const Mat4 mv = scene.view * o.model, mvp = scene.projection() * mv;
    std::vector<float> vertices;
    for (std::size_t i = 0; i < t.parameter.size(); ++i) {
      const Vec2 q = t.parameter[i];
      const Vec3 p = o.surface.face(t.face[i]).eval(q.x(), q.y()).p;
      const Vec4 c = mvp * p.homogeneous();
      for (int k = 0; k < 4; ++k) vertices.push_back(static_cast<float>(c[k]));
      vertices.push_back(static_cast<float>(q.x()));
      vertices.push_back(static_cast<float>(q.y()));
    }
    std::vector<unsigned> indices;
    for (const auto& tri : t.mesh.triangles)
      for (int k = 0; k < 3; ++k)
        indices.push_back(static_cast<unsigned>(tri[static_cast<std::size_t>(k)]));
    const GLuint program = glCreateProgram();
    glAttachShader(program, compile(GL_VERTEX_SHADER, kVertex));
    glAttachShader(program, compile(GL_FRAGMENT_SHADER, kFragment));
    glLinkProgram(program);
    glUseProgram(program);
    const auto uniform = [&](const char* name) { return glGetUniformLocation(program, name); };
    float m4[16], m3[9];
    const Eigen::Matrix3d nm = mv.block<3, 3>(0, 0).inverse().transpose();
    for (int c = 0; c < 4; ++c)
      for (int r = 0; r < 4; ++r) m4[4 * c + r] = static_cast<float>(mv(r, c));
    for (int c = 0; c < 3; ++c)
      for (int r = 0; r < 3; ++r) m3[3 * c + r] = static_cast<float>(nm(r, c));
    glUniformMatrix4fv(uniform("mv"), 1, GL_FALSE, m4);
    glUniformMatrix3fv(uniform("nmat"), 1, GL_FALSE, m3);
    const nlohmann::json& sf = ob.at("surface");
    const nlohmann::json& bp = ob.at("bump");
    glUniform1f(uniform("R"), sf.value("major_radius", 1.0f));
    glUniform1f(uniform("r"), sf.value("minor_radius", 0.4f));
    glUniform1f(uniform("a"), bp.value("amplitude", 0.05f));
    glUniform1f(uniform("fu"), bp.value("fu", 1.0f));
    glUniform1f(uniform("fv"), bp.value("fv", 1.0f));
    const Material& m = o.material;
    glUniform1f(uniform("ks"), static_cast<float>(m.specular));
    glUniform1f(uniform("shininess"), static_cast<float>(m.shininess));
    glUniform1f(uniform("ambient"), static_cast<float>(st.ambient));
    glUniform3f(uniform("kd"), static_cast<float>(m.albedo.x()), static_cast<float>(m.albedo.y()),
                static_cast<float>(m.albedo.z()));
    const int nl = static_cast<int>(std::min<std::size_t>(scene.world.lights.size(), 4));
    glUniform1i(uniform("lights"), nl);
    for (int i = 0; i < nl; ++i) {
      const Light& l = scene.world.lights[static_cast<std::size_t>(i)];
      if (l.directional) throw std::runtime_error("the GLSL shader knows point lights only");
      const std::string k = "[" + std::to_string(i) + "]";
      glUniform3f(uniform(("light_pos" + k).c_str()), static_cast<float>(l.position.x()),
                  static_cast<float>(l.position.y()), static_cast<float>(l.position.z()));
      glUniform3f(uniform(("light_color" + k).c_str()), static_cast<float>(l.color.x()),
                  static_cast<float>(l.color.y()), static_cast<float>(l.color.z()));
    }
    if (!render_to.empty()) {
      save(render_to, draw(vertices, indices, program, W, H, 1, false, st.clear), W, H);
      return 0;
    }
    const auto ours = [&](int samples, bool srgb) {
      RenderSettings s = st;
      s.samples = samples;
      s.framebuffer_srgb = srgb;
      return render_rgba8(scene.world, scene.view, scene.projection(), s).data;
    };
    const std::vector<std::uint8_t> gl1 =
                                        draw(vertices, indices, program, W, H, 1, false, st.clear),
                                    gl4 =
                                        draw(vertices, indices, program, W, H, 4, false, st.clear),
                                    gls = draw(vertices, indices, program, W, H, 1, true, st.clear);
    const std::vector<std::uint8_t> w1 = ours(1, false), w4 = ours(4, false), ws = ours(1, true);
    std::vector<bool> changed(gl1.size() / 4);
    long long n_changed = 0;
    for (std::size_t p = 0; p < changed.size(); ++p) {
      for (std::size_t c = 0; c < 3; ++c)
        changed[p] = changed[p] || gl1[4 * p + c] != gl4[4 * p + c];
      n_changed += changed[p];
    }
    if (!save_dir.empty()) {
      save(save_dir + "/llvmpipe_1x.png", gl1, W, H);
      save(save_dir + "/llvmpipe_4x.png", gl4, W, H);
      save(save_dir + "/llvmpipe_srgb.png", gls, W, H);
      save(save_dir + "/wrinkle_4x.png", w4, W, H);
      save(save_dir + "/wrinkle_srgb.png", ws, W, H);
    }
    const double p1 = psnr(w1, gl1), p4 = psnr(w4, gl4), p4c = psnr(w4, gl4, changed),
                 ignore = psnr(w1, gl4, changed), ps = psnr(ws, gls);
    std::printf("1x against llvmpipe 1x:           %.1f dB\n", p1);
    std::printf("4x against llvmpipe 4x:           %.1f dB over the image\n", p4);
    std::printf("                                  %.1f dB over the %lld pixels 4x changes\n", p4c,
                n_changed);
    std::printf("1x against llvmpipe 4x there:     %.1f dB (what ignoring the samples gives)\n",
                ignore);
    std::printf("sRGB against llvmpipe sRGB:       %.1f dB\n", ps);
    const bool ok = p4 >= 45 && p4c >= 45 && ps >= 55;
    std::printf("%s (goals: 4x >= 45 dB over both, sRGB >= 55 dB)\n", ok ? "pass" : "FAIL");
    return ok ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "gl_agreement: %s\n", e.what());
    return 1;
  }
}
