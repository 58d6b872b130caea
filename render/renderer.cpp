#define GL_GLEXT_PROTOTYPES 1
#include <GL/osmesa.h>
#include <GL/glext.h>

#include "render/renderer.h"

#include "planner/convex_hull.h"
#include "planner/file_io.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <condition_variable>
#include <map>
#include <mutex>
#include <new>
#include <thread>
#include <unordered_map>
#if defined(__x86_64__) || defined(__i386__)
#include <cpuid.h>
#endif

namespace graspcheck {

namespace {

const char* kVertexShader = R"(#version 330 core
layout(location = 0) in vec3 a_pos;
layout(location = 1) in vec3 a_normal;
uniform mat4 u_model;
uniform mat3 u_normal_mat;
uniform mat4 u_view_proj;
uniform mat4 u_light_vp;
uniform float u_normal_offset;
out vec3 v_pos_W;
out vec3 v_n_W;
out vec4 v_light;
void main() {
  vec4 p = u_model * vec4(a_pos, 1.0);
  v_pos_W = p.xyz;
  v_n_W = u_normal_mat * a_normal;
  // Normal-offset shadow lookup: keeps surfaces near the terminator from shadowing themselves.
  v_light = u_light_vp * vec4(p.xyz + normalize(v_n_W) * u_normal_offset, 1.0);
  gl_Position = u_view_proj * p;
}
)";

// Per-vertex variant (RenderOptions::per_vertex_lighting): the same Blinn-Phong, hemisphere
// ambient and lights, evaluated at the vertices (llvmpipe's cost is the per-fragment work, ~4x
// less this way) for one side of the surface, u_side: +1 the side the normals point to, -1 the
// other; the fragment shader only passes the colour on (one input, where two, picked by
// gl_FrontFacing, cost the vertex stage a second Shade per vertex). The caller culls the faces of
// the other side (Render draws an open mesh twice, once per side, each time culling the other).
// GROUND: normal +z, the fade evaluated at the vertices of a tessellated disc; no grid.
const char* kVertexLitVertexBody = R"(
layout(location = 0) in vec3 a_pos;
layout(location = 1) in vec3 a_normal;
uniform mat4 u_model;
uniform mat3 u_normal_mat;
uniform mat4 u_view_proj;
uniform vec4 u_rgba;          // LINEAR albedo, straight alpha
uniform float u_specular;
uniform float u_shininess;
uniform vec2 u_ground_center;
uniform float u_ground_radius;
uniform vec3 u_light_dir[4];
uniform vec3 u_light_color[4];
uniform vec3 u_ambient_sky;
uniform vec3 u_ambient_ground;
uniform vec3 u_eye_W;
uniform vec4 u_fade_to;
uniform float u_key_scale;    // 1; 0 draws the surface as the key light's shadow sees it
uniform vec4 u_flat;          // a > 0: every vertex is exactly this colour (the backdrop's shadow)
uniform float u_side;         // +1: shade the side the normals point to; -1: the other side
out vec4 v_color;
vec4 Shade(vec3 pos, vec3 n, float alpha) {
  vec3 albedo = u_rgba.rgb;
  vec3 color = albedo * mix(u_ambient_ground, u_ambient_sky, 0.5 * n.z + 0.5);
  vec3 v = normalize(u_eye_W - pos);
  for (int k = 0; k < NUM_LIGHTS; ++k) {
    vec3 l = u_light_dir[k];
    float ndl = max(dot(n, l), 0.0);
    float spec = u_specular * pow(max(dot(n, normalize(l + v)), 0.0), u_shininess) * step(0.0, ndl);
    float lit = k == 0 ? u_key_scale : 1.0;
    color += (albedo * ndl + vec3(spec)) * u_light_color[k] * lit;
  }
  color = sqrt(clamp(color, 0.0, 1.0));
  if (u_fade_to.a > 0.0) return vec4(mix(u_fade_to.rgb, color, alpha), 1.0);
  return vec4(color * alpha, alpha);
}
void main() {
  vec4 p = u_model * vec4(a_pos, 1.0);
  gl_Position = u_view_proj * p;
  // A uniform switch in the vertex stage costs nothing per fragment, and one program for the
  // whole snapshot means llvmpipe JIT-compiles one vertex, fragment and setup variant, not two.
  if (u_flat.a > 0.0) { v_color = u_flat; return; }
#if GROUND
  float r = length(p.xy - u_ground_center) / u_ground_radius;
  v_color = Shade(p.xyz, vec3(0.0, 0.0, 1.0), u_rgba.a * (1.0 - smoothstep(0.55, 1.0, r)));
#else
  vec3 n = normalize(u_normal_mat * a_normal);
  v_color = Shade(p.xyz, u_side * n, u_rgba.a);
#endif
}
)";

const char* kVertexLitFragmentBody = R"(
in vec4 v_color;
out vec4 o_color;
void main() { o_color = v_color; }
)";

// The fragment shader's body; variants are compiled with UNLIT, GROUND, SHADOWS and SOFT
// defined to 0 or 1. llvmpipe runs both sides of every branch under a mask, so a uniform
// switch would pay for the grid, the fade and the shadow lookups on every fragment.
const char* kFragmentShaderBody = R"(
in vec3 v_pos_W;
in vec3 v_n_W;
in vec4 v_light;
out vec4 o_color;
uniform vec4 u_rgba;          // unlit: sRGB colour; lit: LINEAR albedo (decoded on the CPU)
uniform float u_specular;
uniform float u_shininess;
uniform float u_grid_spacing;
uniform vec2 u_ground_center;
uniform float u_ground_radius;
uniform vec3 u_light_dir[4];
uniform vec3 u_light_color[4];
uniform vec3 u_ambient_sky;
uniform vec3 u_ambient_ground;
uniform vec3 u_eye_W;
uniform vec4 u_fade_to;       // a = 1: fade the ground into this premultiplied colour; a = 0: fade alpha
uniform sampler2DShadow u_shadow_map;
uniform float u_shadow_texel;
#if SHADOWS
float Lit() {
  vec3 c = v_light.xyz / v_light.w * 0.5 + 0.5;
  if (c.x <= 0.0 || c.x >= 1.0 || c.y <= 0.0 || c.y >= 1.0 || c.z >= 1.0) return 1.0;
  // One bilinear comparison is already a 2x2 PCF; four of them soften further (figures).
#if SOFT
  float s = 0.0;
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j)
      s += texture(u_shadow_map, vec3(c.xy + (vec2(i, j) - 0.5) * u_shadow_texel, c.z));
  return s * 0.25;
#else
  return texture(u_shadow_map, c);
#endif
}
#endif
void main() {
#if UNLIT
  o_color = vec4(u_rgba.rgb * u_rgba.a, u_rgba.a);
#else
  vec3 n = normalize(v_n_W);
  if (!gl_FrontFacing) n = -n;
  vec3 albedo = u_rgba.rgb;
  float alpha = u_rgba.a;
#if GROUND
  if (u_grid_spacing > 0.0) {
    vec2 g = v_pos_W.xy / u_grid_spacing;
    vec2 d = abs(fract(g - 0.5) - 0.5) / max(fwidth(g), vec2(1e-6));
    albedo *= 1.0 - 0.18 * (1.0 - min(min(d.x, d.y), 1.0));
  }
  float r = length(v_pos_W.xy - u_ground_center) / u_ground_radius;
  alpha *= 1.0 - smoothstep(0.55, 1.0, r);
#endif
#if SHADOWS
  float key_lit = Lit();  // once, outside the loop (a masked branch inside would run it per light)
#else
  float key_lit = 1.0;
#endif
  vec3 color = albedo * mix(u_ambient_ground, u_ambient_sky, 0.5 * n.z + 0.5);
  vec3 v = normalize(u_eye_W - v_pos_W);
  for (int k = 0; k < NUM_LIGHTS; ++k) {  // a constant: LLVM unrolls it
    vec3 l = u_light_dir[k];
    float ndl = max(dot(n, l), 0.0);
    float spec = u_specular * pow(max(dot(n, normalize(l + v)), 0.0), u_shininess) * step(0.0, ndl);
    float lit = k == 0 ? key_lit : 1.0;
    color += (albedo * ndl + vec3(spec)) * u_light_color[k] * lit;
  }
  // Gamma 2 encoding (sqrt) instead of 2.2: cheaper per fragment on llvmpipe, visually alike.
  color = sqrt(clamp(color, 0.0, 1.0));
#if GROUND
  if (u_fade_to.a > 0.0) { o_color = vec4(mix(u_fade_to.rgb, color, alpha), 1.0); return; }
#endif
  o_color = vec4(color * alpha, alpha);
#endif
}
)";

// Projected shadows need a key light at least this high above the horizon (sin of its elevation):
// lower, the flattened casters would stretch far across the ground.
constexpr double kMinShadowLightZ = 0.2;

// Projects W points onto the plane z = h along the direction towards the light (L.z > 0):
// p' = p - L (p.z - h) / L.z.
Eigen::Matrix4d FlattenOntoGround(const Eigen::Vector3d& L, double h) {
  Eigen::Matrix4d S = Eigen::Matrix4d::Identity();
  S(0, 2) = -L.x() / L.z();
  S(0, 3) = L.x() * h / L.z();
  S(1, 2) = -L.y() / L.z();
  S(1, 3) = L.y() * h / L.z();
  S(2, 2) = 0;
  S(2, 3) = h;
  return S;
}

// A mirroring transform (det < 0) turns a mesh's winding over: its outward faces are then the
// clockwise ones, for culling and gl_FrontFacing alike.
void SetWinding(const Eigen::Isometry3d& X_WM) { glFrontFace(X_WM.linear().determinant() > 0 ? GL_CCW : GL_CW); }

// Convex hull of 2-D points, counter-clockwise, without collinear points (Andrew's monotone
// chain); fewer than 3 points when they are all collinear. Reorders *points.
std::vector<Eigen::Vector2d> ConvexPolygon(std::vector<Eigen::Vector2d>* points) {
  std::vector<Eigen::Vector2d>& p = *points;
  std::sort(p.begin(), p.end(), [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  p.erase(std::unique(p.begin(), p.end()), p.end());
  if (p.size() < 3) return {};
  auto cross = [](const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
  };
  std::vector<Eigen::Vector2d> hull(2 * p.size());
  size_t k = 0;
  for (size_t i = 0; i < p.size(); ++i) {  // lower chain
    while (k >= 2 && cross(hull[k - 2], hull[k - 1], p[i]) <= 0) --k;
    hull[k++] = p[i];
  }
  for (size_t i = p.size() - 1, lower = k + 1; i-- > 0;) {  // upper chain
    while (k >= lower && cross(hull[k - 2], hull[k - 1], p[i]) <= 0) --k;
    hull[k++] = p[i];
  }
  hull.resize(k - 1);  // the last point is the first again
  return hull;
}

// Variant bits of the scene shader.
constexpr int kVariantUnlit = 1, kVariantGround = 2, kVariantShadows = 4, kVariantSoft = 8;
constexpr int kVariantLightsShift = 4;  // bits 4..6: the number of lights, 0..4
constexpr int kVariantVertexLit = 1 << 8;

std::string VertexLitHeader(int variant) {
  return std::string("#version 330 core\n#define GROUND ") + ((variant & kVariantGround) ? "1" : "0") +
         "\n#define NUM_LIGHTS " + std::to_string((variant >> kVariantLightsShift) & 7) + "\n";
}

std::string FragmentSource(int variant) {
  std::string src = "#version 330 core\n";
  src += std::string("#define UNLIT ") + ((variant & kVariantUnlit) ? "1" : "0") + "\n";
  src += std::string("#define GROUND ") + ((variant & kVariantGround) ? "1" : "0") + "\n";
  src += std::string("#define SHADOWS ") + ((variant & kVariantShadows) ? "1" : "0") + "\n";
  src += std::string("#define SOFT ") + ((variant & kVariantSoft) ? "1" : "0") + "\n";
  src += "#define NUM_LIGHTS " + std::to_string((variant >> kVariantLightsShift) & 7) + "\n";
  return src + kFragmentShaderBody;
}

const char* kShadowVertexShader = R"(#version 330 core
layout(location = 0) in vec3 a_pos;
uniform mat4 u_mvp;
void main() { gl_Position = u_mvp * vec4(a_pos, 1.0); }
)";

const char* kShadowFragmentShader = R"(#version 330 core
void main() {}
)";

Eigen::Matrix4f ToFloat(const Eigen::Matrix4d& m) { return m.cast<float>(); }

std::string GlString(GLenum name) {
  const GLubyte* s = glGetString(name);
  return s ? reinterpret_cast<const char*>(s) : "";
}

Expected<GLuint> CompileShader(GLenum type, const char* source) {
  GLuint s = glCreateShader(type);
  glShaderSource(s, 1, &source, nullptr);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[2048] = {0};
    glGetShaderInfoLog(s, sizeof(log) - 1, nullptr, log);
    glDeleteShader(s);
    return MakeError(ErrorCode::kRenderFailed, std::string("shader compilation failed: ") + log);
  }
  return s;
}

// Compiles and links; with `retrievable`, asks GL to keep the program's binary for the cache.
Expected<GLuint> LinkProgram(const char* vs, const char* fs, bool retrievable = false) {
  auto v = CompileShader(GL_VERTEX_SHADER, vs);
  if (!v) return v.error();
  auto f = CompileShader(GL_FRAGMENT_SHADER, fs);
  if (!f) {
    glDeleteShader(*v);
    return f.error();
  }
  GLuint p = glCreateProgram();
  if (retrievable) glProgramParameteri(p, GL_PROGRAM_BINARY_RETRIEVABLE_HINT, GL_TRUE);
  glAttachShader(p, *v);
  glAttachShader(p, *f);
  glLinkProgram(p);
  glDetachShader(p, *v);
  glDetachShader(p, *f);
  glDeleteShader(*v);
  glDeleteShader(*f);
  GLint ok = 0;
  glGetProgramiv(p, GL_LINK_STATUS, &ok);
  if (!ok) {
    char log[2048] = {0};
    glGetProgramInfoLog(p, sizeof(log) - 1, nullptr, log);
    glDeleteProgram(p);
    return MakeError(ErrorCode::kRenderFailed, std::string("shader link failed: ") + log);
  }
  return p;
}

// On-disk cache of linked programs (GL_ARB_get_program_binary, core in GL 4.1). Compiling the
// snapshot program from GLSL is most of a validate process's cold start (~25 ms: Mesa builds its
// GLSL built-in library and compiles both stages, touching ~1,700 fresh pages); loading its
// binary takes ~1 ms. One file per program, named by a hash of the GL implementation and the
// sources; a file that does not load (another Mesa build, a torn or foreign file) is ignored and
// rewritten. The folder is GRASPCHECK_GL_CACHE if set ("off" disables the cache), else
// $XDG_CACHE_HOME/graspcheck/gl_programs, else $HOME/.cache/graspcheck/gl_programs.
constexpr char kProgramCacheMagic[8] = {'G', 'C', 'P', 'R', 'O', 'G', '0', '1'};
constexpr size_t kProgramCacheHeader = 8 + 8 + 4 + 4;  // magic, key, binary format, length
constexpr size_t kMaxProgramBinaryBytes = 64u << 20;   // a sanity bound on a cache file's payload

// The CPU features llvmpipe builds for, as CPUID reports them. Mesa refuses a program binary made
// for other features (its driver hash covers them) although GL_RENDERER reads the same, e.g. under
// valgrind, which reports fewer: keying the file by them lets both kinds of process keep theirs
// instead of overwriting each other's.
std::string CpuFeatures() {
  std::string f;
#if defined(__x86_64__) || defined(__i386__)
  __builtin_cpu_init();
  if (__builtin_cpu_supports("sse4.1")) f += "sse4.1 ";
  if (__builtin_cpu_supports("sse4.2")) f += "sse4.2 ";
  if (__builtin_cpu_supports("avx")) f += "avx ";
  if (__builtin_cpu_supports("avx2")) f += "avx2 ";
  if (__builtin_cpu_supports("fma")) f += "fma ";
  // clang 14's __builtin_cpu_supports does not know "f16c": CPUID leaf 1, ECX, as gcc reads it.
  unsigned eax = 0, ebx = 0, ecx = 0, edx = 0;
  if (__get_cpuid(1, &eax, &ebx, &ecx, &edx) && (ecx & bit_F16C)) f += "f16c ";
  if (__builtin_cpu_supports("popcnt")) f += "popcnt ";
  if (__builtin_cpu_supports("avx512f")) f += "avx512f ";
  if (__builtin_cpu_supports("avx512bw")) f += "avx512bw ";
  if (__builtin_cpu_supports("avx512vl")) f += "avx512vl ";
#endif
  return f;
}

std::string ProgramCacheDir() {
  if (const char* d = std::getenv("GRASPCHECK_GL_CACHE"); d && *d) return std::string(d) == "off" ? "" : d;
  if (const char* x = std::getenv("XDG_CACHE_HOME"); x && *x) return std::string(x) + "/graspcheck/gl_programs";
  if (const char* h = std::getenv("HOME"); h && *h) return std::string(h) + "/.cache/graspcheck/gl_programs";
  return "";
}

uint64_t Fnv1a64(const std::string& s, uint64_t h = 1469598103934665603ull) {
  for (unsigned char c : s) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

void PutU64(std::string* out, uint64_t v) {
  for (int i = 0; i < 8; ++i) out->push_back(static_cast<char>((v >> (8 * i)) & 0xff));
}
void PutU32(std::string* out, uint32_t v) {
  for (int i = 0; i < 4; ++i) out->push_back(static_cast<char>((v >> (8 * i)) & 0xff));
}
uint64_t GetLe(const std::string& in, size_t at, int bytes) {
  uint64_t v = 0;
  for (int i = 0; i < bytes; ++i) v |= static_cast<uint64_t>(static_cast<unsigned char>(in[at + i])) << (8 * i);
  return v;
}

// Reads a whole small file without iostreams; empty when absent or unreadable.
std::string ReadSmallFile(const std::string& path) {
  std::string out;
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) return out;
  char buf[16384];
  size_t n = 0;
  while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) {
    out.append(buf, n);
    if (out.size() > kMaxProgramBinaryBytes + kProgramCacheHeader) {
      out.clear();
      break;
    }
  }
  std::fclose(f);
  return out;
}

struct ProgramCache {
  std::string dir;        // empty: disabled
  std::string gl_id;      // GL_VENDOR, GL_RENDERER, GL_VERSION and GLSL version
  GLint formats = 0;      // GL_NUM_PROGRAM_BINARY_FORMATS (0: no binaries; the cache is off)
  mutable int loaded = 0, compiled = 0, stored = 0;

  std::string PathFor(uint64_t key) const {
    char name[32];
    std::snprintf(name, sizeof name, "%016llx.bin", static_cast<unsigned long long>(key));
    return dir + "/" + name;
  }

  // A program from the cache, or 0.
  GLuint Load(uint64_t key) const {
    if (dir.empty() || formats <= 0) return 0;
    const std::string bytes = ReadSmallFile(PathFor(key));
    if (bytes.size() < kProgramCacheHeader || std::memcmp(bytes.data(), kProgramCacheMagic, 8) != 0) return 0;
    if (GetLe(bytes, 8, 8) != key) return 0;
    const auto format = static_cast<GLenum>(GetLe(bytes, 16, 4));
    const auto length = static_cast<size_t>(GetLe(bytes, 20, 4));
    if (length == 0 || length != bytes.size() - kProgramCacheHeader) return 0;
    GLuint p = glCreateProgram();
    glProgramBinary(p, format, bytes.data() + kProgramCacheHeader, static_cast<GLsizei>(length));
    GLint ok = 0;
    glGetProgramiv(p, GL_LINK_STATUS, &ok);
    // A refused binary raises GL_INVALID_ENUM (unknown format) or leaves the link status false.
    while (glGetError() != GL_NO_ERROR) ok = 0;
    if (!ok) {
      glDeleteProgram(p);
      return 0;
    }
    return p;
  }

  // Stores a linked program's binary; failures only cost the next process a compile.
  void Store(uint64_t key, GLuint p) const {
    if (dir.empty() || formats <= 0) return;
    GLint length = 0;
    glGetProgramiv(p, GL_PROGRAM_BINARY_LENGTH, &length);
    if (length <= 0 || static_cast<size_t>(length) > kMaxProgramBinaryBytes) return;
    std::string binary(static_cast<size_t>(length), '\0');
    GLenum format = 0;
    GLsizei written = 0;
    glGetProgramBinary(p, length, &written, &format, binary.data());
    if (glGetError() != GL_NO_ERROR || written <= 0) return;
    binary.resize(static_cast<size_t>(written));
    std::string file(kProgramCacheMagic, 8);
    PutU64(&file, key);
    PutU32(&file, format);
    PutU32(&file, static_cast<uint32_t>(binary.size()));
    file += binary;
    if (!MakeDirectories(dir)) return;
    if (WriteFileAtomic(PathFor(key), file)) ++stored;
  }

  // Compiles and links (vs, fs), or loads them from the cache.
  Expected<GLuint> Link(const std::string& vs, const std::string& fs) const {
    const uint64_t key = Fnv1a64(fs, Fnv1a64(vs, Fnv1a64(gl_id + '\0')));
    if (GLuint p = Load(key)) {
      ++loaded;
      return p;
    }
    auto p = LinkProgram(vs.c_str(), fs.c_str(), /*retrievable=*/!dir.empty() && formats > 0);
    if (!p) return p;
    ++compiled;
    Store(key, *p);
    return p;
  }
};

// Indexed vertices [pos3 normal3] with normals smoothed across edges flatter than the crease:
// corners of one vertex with the same smoothed normal share a GL vertex, so llvmpipe's vertex
// cache shades each once (the geometry stage dominates its cost for many small triangles).
void BuildVertexBuffers(const TriangleMesh& mesh, double crease_angle, std::vector<float>* vertices,
                        std::vector<uint32_t>* indices) {
  const size_t nt = mesh.num_triangles();
  std::vector<Eigen::Vector3d> area_n(nt), unit_n(nt);
  for (size_t t = 0; t < nt; ++t) {
    const auto& tri = mesh.triangles[t];
    const Eigen::Vector3d c = (mesh.vertices[tri[1]] - mesh.vertices[tri[0]]).cross(mesh.vertices[tri[2]] - mesh.vertices[tri[0]]);
    area_n[t] = c;
    const double len = c.norm();
    unit_n[t] = len > 0 ? Eigen::Vector3d(c / len) : Eigen::Vector3d::UnitZ();
  }
  std::vector<int> start(mesh.num_vertices() + 1, 0), incident;
  for (const auto& tri : mesh.triangles)
    for (int k = 0; k < 3; ++k) ++start[tri[k] + 1];
  for (size_t v = 0; v < mesh.num_vertices(); ++v) start[v + 1] += start[v];
  incident.resize(start.back());
  {
    std::vector<int> fill(start.begin(), start.end() - 1);
    for (size_t t = 0; t < nt; ++t)
      for (int k = 0; k < 3; ++k) incident[fill[mesh.triangles[t][k]]++] = static_cast<int>(t);
  }
  const double cos_crease = std::cos(crease_angle);
  // Per mesh vertex: the GL vertices made for it so far (normal, index).
  std::vector<std::vector<std::pair<Eigen::Vector3f, uint32_t>>> made(mesh.num_vertices());
  vertices->clear();
  indices->clear();
  indices->reserve(nt * 3);
  for (size_t t = 0; t < nt; ++t) {
    for (int k = 0; k < 3; ++k) {
      const int v = mesh.triangles[t][k];
      Eigen::Vector3d n = unit_n[t];
      if (crease_angle > 0) {
        Eigen::Vector3d sum = Eigen::Vector3d::Zero();
        for (int i = start[v]; i < start[v + 1]; ++i) {
          const int u = incident[i];
          if (unit_n[u].dot(unit_n[t]) >= cos_crease) sum += area_n[u];
        }
        if (sum.norm() > 0) n = sum.normalized();
      }
      const Eigen::Vector3f nf = n.cast<float>();
      uint32_t index = UINT32_MAX;
      for (const auto& [m, i] : made[v])
        if (m == nf) { index = i; break; }
      if (index == UINT32_MAX) {
        index = static_cast<uint32_t>(vertices->size() / 6);
        const Eigen::Vector3d& p = mesh.vertices[v];
        vertices->insert(vertices->end(), {static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z()),
                                           nf.x(), nf.y(), nf.z()});
        made[v].emplace_back(nf, index);
      }
      indices->push_back(index);
    }
  }
}

// Reverses the order of the rows (GL reads bottom to top; Image rows run top to bottom).
void FlipRows(Image* img) {
  const size_t stride = static_cast<size_t>(img->width) * 4;
  std::vector<uint8_t> row(stride);
  for (int top = 0, bottom = img->height - 1; top < bottom; ++top, --bottom) {
    uint8_t* a = img->pixel(0, top);
    uint8_t* b = img->pixel(0, bottom);
    std::memcpy(row.data(), a, stride);
    std::memcpy(a, b, stride);
    std::memcpy(b, row.data(), stride);
  }
}

static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "the pixel loops below read RGBA8 as little-endian words");

// Premultiplied (GL blending) to straight alpha. Opaque pixels, all of them over an opaque
// background, are skipped two at a time.
void UnpremultiplyAlpha(Image* img) {
  uint8_t* p = img->rgba.data();
  const size_t n = img->rgba.size();
  constexpr uint64_t kAlphas = 0xFF000000FF000000ull;  // little-endian RGBA: bytes 3 and 7
  for (size_t i = 0; i < n; i += 8) {
    if (i + 8 <= n) {
      uint64_t two;
      std::memcpy(&two, p + i, 8);
      if ((two & kAlphas) == kAlphas) continue;
    }
    for (size_t j = i; j < std::min(n, i + 8); j += 4) {
      const int a = p[j + 3];
      if (a == 255) continue;
      for (int k = 0; k < 3; ++k)
        p[j + k] = a == 0 ? 0 : static_cast<uint8_t>(std::min(255, (p[j + k] * 255 + a / 2) / a));
    }
  }
}

struct GpuMesh {
  std::weak_ptr<const TriangleMesh> owner;
  double crease_angle = 0;
  GLuint vao = 0, vbo = 0, ibo = 0;
  GLsizei index_count = 0;
  Aabb bounds_M;
  bool closed = false;  // back faces of a closed mesh are never visible: cull them
  // Projected-shadow caster: the vertices of the mesh's convex hull (M), found on first use;
  // when the hull fails (a flat mesh), all of the mesh's vertices.
  bool caster_ready = false;
  std::vector<Eigen::Vector3d> caster_points_M;
};

struct Framebuffers {
  int width = 0, height = 0, samples = 0;
  GLuint msaa_fbo = 0, msaa_color = 0, msaa_depth = 0;
  GLuint resolve_fbo = 0, resolve_color = 0;
};

// Nice grid spacing (1, 2 or 5 times a power of ten) about a quarter of the scene radius.
double AutoGridSpacing(double radius) {
  const double target = std::max(radius, 1e-6) / 4;
  const double p = std::pow(10.0, std::floor(std::log10(target)));
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * p >= target) return m * p;
  return 10 * p;
}

Eigen::Matrix4d OrthoLightMatrix(const Eigen::Vector3d& towards_light_W, const BoundingSphere& s) {
  const Eigen::Vector3d z = towards_light_W.normalized();
  const Eigen::Vector3d helper = std::abs(z.z()) < 0.9 ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d::UnitX();
  const Eigen::Vector3d x = helper.cross(z).normalized();
  const Eigen::Vector3d y = z.cross(x);
  const double r = std::max(s.radius, 1e-6) * 1.05;
  Eigen::Isometry3d X_WL = Eigen::Isometry3d::Identity();
  X_WL.linear() << x, y, z;
  X_WL.translation() = s.center_W + 2 * r * z;
  Camera light;
  light.X_WC = X_WL;
  light.orthographic = true;
  light.ortho_height = 2 * r;
  light.near_clip = r * 0.5;
  light.far_clip = 3.5 * r;
  return ProjectionMatrix(light, 1.0) * ViewMatrix(light);
}

}  // namespace

std::vector<DirectionalLight> DefaultLights() {
  std::vector<DirectionalLight> lights(3);
  lights[0].towards_light = Eigen::Vector3d(-0.45, 0.75, 0.55).normalized();  // key: upper left, in front
  lights[0].color = Eigen::Vector3d::Constant(0.85);
  lights[1].towards_light = Eigen::Vector3d(0.8, 0.05, 0.55).normalized();    // fill: right
  lights[1].color = Eigen::Vector3d::Constant(0.32);
  lights[2].towards_light = Eigen::Vector3d(0.1, 0.6, -0.8).normalized();     // rim: behind
  lights[2].color = Eigen::Vector3d::Constant(0.28);
  return lights;
}

BoundingSphere SceneBoundingSphere(const RenderScene& scene) {
  std::vector<Eigen::Vector3d> pts;
  for (const auto& item : scene.items) {
    if (!item.mesh) continue;
    for (const auto& v : item.mesh->vertices) pts.push_back(item.X_WM * v);
  }
  return ComputeBoundingSphere(pts);
}

struct Renderer::Impl {
  OSMesaContext ctx = nullptr;
  std::vector<uint8_t> dummy_buffer = std::vector<uint8_t>(8 * 8 * 4);
  struct Program {
    GLuint id = 0;
    std::map<std::string, GLint> uniforms;
    long long stamp = -1;  // the tile whose uniforms it holds
  };
  std::map<int, Program> programs;  // scene shader variants, compiled on first use
  Program* current = nullptr;
  long long tile_counter = 0;
  GLuint shadow_program = 0;
  ProgramCache program_cache;
  GLuint ground_vao = 0, ground_vbo = 0;
  GLuint disc_vao = 0, disc_vbo = 0;  // unit disc in rings (per-vertex fade), for per-vertex lighting
  GLsizei disc_vertices = 0;
  GLuint shadow_fbo = 0, shadow_tex = 0;
  GLuint flat_shadow_vao = 0, flat_shadow_vbo = 0;  // projected shadows, rebuilt per frame (W)
  std::vector<float> flat_shadow_vertices;
  std::vector<Eigen::Vector2d> flat_points;
  int shadow_size = 0;
  int max_samples = 1;
  int max_renderbuffer = 2048;
  Framebuffers fb;
  std::unordered_map<const TriangleMesh*, GpuMesh> meshes;
  std::map<std::string, GLint> uniforms;

  ~Impl() {
    if (!ctx) return;
    MakeCurrent();
    for (auto& [ptr, m] : meshes) Release(&m);
    ReleaseFramebuffers();
    if (shadow_tex) glDeleteTextures(1, &shadow_tex);
    if (shadow_fbo) glDeleteFramebuffers(1, &shadow_fbo);
    if (ground_vbo) glDeleteBuffers(1, &ground_vbo);
    if (ground_vao) glDeleteVertexArrays(1, &ground_vao);
    if (disc_vbo) glDeleteBuffers(1, &disc_vbo);
    if (disc_vao) glDeleteVertexArrays(1, &disc_vao);
    if (flat_shadow_vbo) glDeleteBuffers(1, &flat_shadow_vbo);
    if (flat_shadow_vao) glDeleteVertexArrays(1, &flat_shadow_vao);
    for (auto& [bits, p] : programs) glDeleteProgram(p.id);
    if (shadow_program) glDeleteProgram(shadow_program);
    OSMesaDestroyContext(ctx);
  }

  bool MakeCurrent() { return OSMesaMakeCurrent(ctx, dummy_buffer.data(), GL_UNSIGNED_BYTE, 8, 8); }

  GLint U(const char* name) {
    auto it = current->uniforms.find(name);
    if (it != current->uniforms.end()) return it->second;
    const GLint loc = glGetUniformLocation(current->id, name);
    current->uniforms[name] = loc;
    return loc;
  }

  // Compiles (once) and binds a scene shader variant; it becomes `current`.
  Expected<Program*> UseVariant(int variant) {
    auto it = programs.find(variant);
    if (it == programs.end()) {
      const bool vertex_lit = (variant & kVariantVertexLit) && !(variant & kVariantUnlit);
      const std::string vs = vertex_lit ? VertexLitHeader(variant) + kVertexLitVertexBody : std::string(kVertexShader);
      const std::string fs = vertex_lit ? VertexLitHeader(variant) + kVertexLitFragmentBody : FragmentSource(variant);
      auto p = program_cache.Link(vs, fs);
      if (!p) return p.error();
      Program prog;
      prog.id = *p;
      it = programs.emplace(variant, std::move(prog)).first;
    }
    current = &it->second;
    glUseProgram(current->id);
    return current;
  }

  static void Release(GpuMesh* m) {
    if (m->vbo) glDeleteBuffers(1, &m->vbo);
    if (m->ibo) glDeleteBuffers(1, &m->ibo);
    if (m->vao) glDeleteVertexArrays(1, &m->vao);
    m->vbo = m->ibo = m->vao = 0;
    m->caster_ready = false;
    m->caster_points_M.clear();
  }

  // The points whose flattened 2-D hull is g's projected shadow: its convex hull's vertices
  // (tens to hundreds where the display mesh may have tens of thousands), found on first use.
  const std::vector<Eigen::Vector3d>& CasterPoints(GpuMesh* g, const TriangleMesh& mesh) {
    if (!g->caster_ready) {
      g->caster_ready = true;
      auto hull = ComputeConvexHull(mesh.vertices);
      g->caster_points_M = hull ? hull->vertices : mesh.vertices;
    }
    return g->caster_points_M;
  }

  void ReleaseFramebuffers() {
    if (fb.msaa_fbo) glDeleteFramebuffers(1, &fb.msaa_fbo);
    if (fb.msaa_color) glDeleteRenderbuffers(1, &fb.msaa_color);
    if (fb.msaa_depth) glDeleteRenderbuffers(1, &fb.msaa_depth);
    if (fb.resolve_fbo) glDeleteFramebuffers(1, &fb.resolve_fbo);
    if (fb.resolve_color) glDeleteRenderbuffers(1, &fb.resolve_color);
    fb = Framebuffers{};
  }

  Status Init() {
    // Mesa 22.3's OSMesa dereferences a null screen when GALLIUM_DRIVER names a driver it does
    // not have (a crash inside OSMesaCreateContextAttribs): refuse such names up front.
    if (const char* driver = std::getenv("GALLIUM_DRIVER"); driver && *driver) {
      const std::string d = driver;
      if (d != "llvmpipe" && d != "softpipe" && d != "swr" && d != "zink" && d != "d3d12")
        return MakeError(ErrorCode::kRenderFailed, "cannot create an OSMesa context: GALLIUM_DRIVER=" + d +
                                                       " is not a software driver OSMesa has (unset it, or use llvmpipe or softpipe)");
    }
    const int attribs[] = {OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 0, OSMESA_STENCIL_BITS, 0,
                           OSMESA_ACCUM_BITS, 0, OSMESA_PROFILE, OSMESA_CORE_PROFILE,
                           OSMESA_CONTEXT_MAJOR_VERSION, 4, OSMESA_CONTEXT_MINOR_VERSION, 5, 0};
    ctx = OSMesaCreateContextAttribs(attribs, nullptr);
    if (!ctx) {
      const int attribs33[] = {OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 0, OSMESA_PROFILE, OSMESA_CORE_PROFILE,
                               OSMESA_CONTEXT_MAJOR_VERSION, 3, OSMESA_CONTEXT_MINOR_VERSION, 3, 0};
      ctx = OSMesaCreateContextAttribs(attribs33, nullptr);
    }
    if (!ctx)
      return MakeError(ErrorCode::kRenderFailed,
                       "cannot create an OSMesa core-profile context (OpenGL 3.3 or newer); is Debian's "
                       "libosmesa6 installed and is GALLIUM_DRIVER unset or llvmpipe/softpipe?");
    if (!MakeCurrent()) return MakeError(ErrorCode::kRenderFailed, "OSMesaMakeCurrent failed");
    OSMesaPixelStore(OSMESA_Y_UP, 1);
    glGetIntegerv(GL_MAX_SAMPLES, &max_samples);
    glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &max_renderbuffer);
    program_cache.dir = ProgramCacheDir();
    glGetIntegerv(GL_NUM_PROGRAM_BINARY_FORMATS, &program_cache.formats);
    program_cache.gl_id = GlString(GL_VENDOR) + '\n' + GlString(GL_RENDERER) + '\n' + GlString(GL_VERSION) + '\n' +
                          GlString(GL_SHADING_LANGUAGE_VERSION) + '\n' + CpuFeatures();
    // No program is compiled here: each one is built on first use, so a process that only draws
    // snapshots never pays for the figure path's programs (GLSL compile and link, per process).
    // Ground: one quad, scaled and placed per frame through the model matrix (unit square).
    const float quad[] = {-1, -1, 0, 0, 0, 1, 1, -1, 0, 0, 0, 1, 1, 1, 0, 0, 0, 1,
                          -1, -1, 0, 0, 0, 1, 1, 1, 0, 0, 0, 1, -1, 1, 0, 0, 0, 1};
    glGenVertexArrays(1, &ground_vao);
    glBindVertexArray(ground_vao);
    glGenBuffers(1, &ground_vbo);
    glBindBuffer(GL_ARRAY_BUFFER, ground_vbo);
    glBufferData(GL_ARRAY_BUFFER, sizeof(quad), quad, GL_STATIC_DRAW);
    SetAttribs();
    // Disc: rings where the fade's smoothstep(0.55, 1, r) bends, so linear interpolation follows it.
    const float rings[] = {0.0f, 0.3f, 0.55f, 0.65f, 0.75f, 0.85f, 0.93f, 1.0f};
    constexpr int kSegments = 48;
    std::vector<float> disc;
    auto push = [&disc](float r, int k) {
      const double a = 2 * 3.14159265358979323846 * k / kSegments;
      disc.insert(disc.end(), {static_cast<float>(r * std::cos(a)), static_cast<float>(r * std::sin(a)), 0, 0, 0, 1});
    };
    for (size_t i = 0; i + 1 < sizeof(rings) / sizeof(rings[0]); ++i)
      for (int k = 0; k < kSegments; ++k) {
        push(rings[i], k); push(rings[i + 1], k); push(rings[i + 1], k + 1);
        if (rings[i] > 0) { push(rings[i], k); push(rings[i + 1], k + 1); push(rings[i], k + 1); }
      }
    disc_vertices = static_cast<GLsizei>(disc.size() / 6);
    glGenVertexArrays(1, &disc_vao);
    glBindVertexArray(disc_vao);
    glGenBuffers(1, &disc_vbo);
    glBindBuffer(GL_ARRAY_BUFFER, disc_vbo);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(disc.size() * sizeof(float)), disc.data(), GL_STATIC_DRAW);
    SetAttribs();
    glBindVertexArray(0);
    const GLenum e = glGetError();
    if (e != GL_NO_ERROR) return MakeError(ErrorCode::kRenderFailed, "GL error during set-up: " + std::to_string(e));
    return Ok{};
  }

  static void SetAttribs() {
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), nullptr);
    glEnableVertexAttribArray(1);
    glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), reinterpret_cast<void*>(3 * sizeof(float)));
  }

  const GpuMesh& Upload(const std::shared_ptr<const TriangleMesh>& mesh, double crease) {
    auto it = meshes.find(mesh.get());
    if (it != meshes.end()) {
      auto owner = it->second.owner.lock();
      if (owner == mesh && it->second.crease_angle == crease) return it->second;
      Release(&it->second);
      meshes.erase(it);
    }
    GpuMesh g;
    g.owner = mesh;
    g.crease_angle = crease;
    g.bounds_M = ComputeAabb(*mesh);
    const MeshTopology topo = AnalyzeTopology(*mesh);
    g.closed = topo.closed() && topo.consistently_oriented;
    std::vector<float> vertices;
    std::vector<uint32_t> indices;
    BuildVertexBuffers(*mesh, crease, &vertices, &indices);
    g.index_count = static_cast<GLsizei>(indices.size());
    glGenVertexArrays(1, &g.vao);
    glBindVertexArray(g.vao);
    glGenBuffers(1, &g.vbo);
    glBindBuffer(GL_ARRAY_BUFFER, g.vbo);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(vertices.size() * sizeof(float)), vertices.data(), GL_STATIC_DRAW);
    glGenBuffers(1, &g.ibo);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, g.ibo);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(indices.size() * sizeof(uint32_t)), indices.data(), GL_STATIC_DRAW);
    SetAttribs();
    glBindVertexArray(0);
    return meshes.emplace(mesh.get(), g).first->second;
  }

  void EvictExpired() {
    for (auto it = meshes.begin(); it != meshes.end();) {
      if (it->second.owner.expired()) {
        Release(&it->second);
        it = meshes.erase(it);
      } else {
        ++it;
      }
    }
  }

  Status EnsureFramebuffers(int w, int h, int samples) {
    if (fb.width == w && fb.height == h && fb.samples == samples && fb.resolve_fbo) return Ok{};
    ReleaseFramebuffers();
    fb.width = w; fb.height = h; fb.samples = samples;
    glGenRenderbuffers(1, &fb.msaa_color);
    glBindRenderbuffer(GL_RENDERBUFFER, fb.msaa_color);
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples > 1 ? samples : 0, GL_RGBA8, w, h);
    glGenRenderbuffers(1, &fb.msaa_depth);
    glBindRenderbuffer(GL_RENDERBUFFER, fb.msaa_depth);
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples > 1 ? samples : 0, GL_DEPTH_COMPONENT24, w, h);
    glGenFramebuffers(1, &fb.msaa_fbo);
    glBindFramebuffer(GL_FRAMEBUFFER, fb.msaa_fbo);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, fb.msaa_color);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, fb.msaa_depth);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
      ReleaseFramebuffers();
      return MakeError(ErrorCode::kRenderFailed, "the multisample framebuffer is incomplete (" + std::to_string(w) + "x" +
                                                     std::to_string(h) + ", " + std::to_string(samples) + " samples)");
    }
    glGenRenderbuffers(1, &fb.resolve_color);
    glBindRenderbuffer(GL_RENDERBUFFER, fb.resolve_color);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, w, h);
    glGenFramebuffers(1, &fb.resolve_fbo);
    glBindFramebuffer(GL_FRAMEBUFFER, fb.resolve_fbo);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, fb.resolve_color);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
      ReleaseFramebuffers();
      return MakeError(ErrorCode::kRenderFailed, "the resolve framebuffer is incomplete");
    }
    return Ok{};
  }

  Status EnsureShadowMap(int size) {
    if (shadow_fbo && shadow_size == size) return Ok{};
    if (shadow_tex) glDeleteTextures(1, &shadow_tex);
    if (shadow_fbo) glDeleteFramebuffers(1, &shadow_fbo);
    shadow_size = size;
    glGenTextures(1, &shadow_tex);
    glBindTexture(GL_TEXTURE_2D, shadow_tex);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_DEPTH_COMPONENT24, size, size, 0, GL_DEPTH_COMPONENT, GL_UNSIGNED_INT, nullptr);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_COMPARE_MODE, GL_COMPARE_REF_TO_TEXTURE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_COMPARE_FUNC, GL_LEQUAL);
    glGenFramebuffers(1, &shadow_fbo);
    glBindFramebuffer(GL_FRAMEBUFFER, shadow_fbo);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_TEXTURE_2D, shadow_tex, 0);
    glDrawBuffer(GL_NONE);
    glReadBuffer(GL_NONE);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
      return MakeError(ErrorCode::kRenderFailed, "the shadow-map framebuffer is incomplete");
    return Ok{};
  }

  void SetMatrix4(const char* name, const Eigen::Matrix4d& m) {
    const Eigen::Matrix4f f = ToFloat(m);
    glUniformMatrix4fv(U(name), 1, GL_FALSE, f.data());
  }

  void SetMaterial(const Material& m) {
    if (m.unlit) glUniform4f(U("u_rgba"), m.rgba[0], m.rgba[1], m.rgba[2], m.rgba[3]);
    else glUniform4f(U("u_rgba"), m.rgba[0] * m.rgba[0], m.rgba[1] * m.rgba[1], m.rgba[2] * m.rgba[2], m.rgba[3]);
    glUniform1f(U("u_specular"), m.specular);
    glUniform1f(U("u_shininess"), std::max(1.0, m.shininess));
  }

  void DrawMesh(const GpuMesh& g, const Eigen::Isometry3d& X_WM) {
    SetMatrix4("u_model", X_WM.matrix());
    const Eigen::Matrix3f nm = X_WM.linear().inverse().transpose().cast<float>();
    glUniformMatrix3fv(U("u_normal_mat"), 1, GL_FALSE, nm.data());
    glBindVertexArray(g.vao);
    glDrawElements(GL_TRIANGLES, g.index_count, GL_UNSIGNED_INT, nullptr);
  }
};

Renderer::Renderer() : impl_(new Impl) {}
Renderer::~Renderer() = default;

Expected<std::unique_ptr<Renderer>> Renderer::Create() {
  std::unique_ptr<Renderer> r(new Renderer());
  auto s = r->impl_->Init();
  if (!s) return s.error();
  return r;
}

std::string Renderer::gl_renderer() const { impl_->MakeCurrent(); return GlString(GL_RENDERER); }
std::string Renderer::gl_version() const { impl_->MakeCurrent(); return GlString(GL_VERSION); }
int Renderer::max_samples() const { return impl_->max_samples; }
size_t Renderer::cached_meshes() const { return impl_->meshes.size(); }
Renderer::ProgramStats Renderer::program_stats() const {
  const ProgramCache& c = impl_->program_cache;
  return ProgramStats{c.formats, c.loaded, c.compiled, c.stored};
}

Expected<Image> Renderer::Render(const RenderScene& scene, const Camera& camera, const RenderOptions& options) {
  Impl& I = *impl_;
  const int W = options.width, H = options.height, ss = std::max(1, options.supersample);
  if (W <= 0 || H <= 0)
    return MakeError(ErrorCode::kInvalidArgument, "image size must be positive, got " + std::to_string(W) + "x" + std::to_string(H));
  if (ss > 8) return MakeError(ErrorCode::kInvalidArgument, "supersample factor must be at most 8");
  // The pixels shaded, not only those kept: supersampling renders ss^2 times as many.
  if (W > kMaxImageSide || H > kMaxImageSide || static_cast<long long>(W) * H * ss * ss > kMaxImagePixels)
    return MakeError(ErrorCode::kInvalidArgument,
                     "image " + std::to_string(W) + "x" + std::to_string(H) + " at supersample " + std::to_string(ss) +
                         " is too large: at most " + std::to_string(kMaxImageSide) +
                         " pixels per side and width x height x supersample^2 at most " + std::to_string(kMaxImagePixels));
  if (!(camera.near_clip > 0 && camera.far_clip > camera.near_clip))
    return MakeError(ErrorCode::kInvalidArgument, "camera clip planes must satisfy 0 < near < far");
  for (const auto& item : scene.items)
    if (!item.mesh) return MakeError(ErrorCode::kInvalidArgument, "a draw item has no mesh");
  if (!I.MakeCurrent()) return MakeError(ErrorCode::kRenderFailed, "OSMesaMakeCurrent failed");

  Image out;
  try {
    // Every pixel is written by the readback below: zeroed storage, no fill.
    out.width = W;
    out.height = H;
    out.rgba.resize(static_cast<size_t>(W) * H * 4);
  } catch (const std::bad_alloc&) {
    return MakeError(ErrorCode::kRenderFailed, "out of memory for a " + std::to_string(W) + "x" + std::to_string(H) + " image");
  }
  I.EvictExpired();
  const int samples = std::clamp(options.msaa_samples, 1, std::max(1, I.max_samples));
  // Tiles of the output image; each is rendered at ss x its size.
  const int max_internal = std::min(I.max_renderbuffer, 2048);
  const int tile = std::max(1, max_internal / ss);
  const int tw = std::min(W, tile), th = std::min(H, tile);
  if (auto s = I.EnsureFramebuffers(tw * ss, th * ss, samples); !s) return s.error();

  // Gather geometry.
  struct Prepared { const GpuMesh* gpu; const DrawItem* item; double depth; };
  std::vector<Prepared> opaque, translucent;
  const Eigen::Vector3d eye_W = camera.X_WC.translation();
  const Eigen::Vector3d fwd_W = -camera.X_WC.linear().col(2);
  for (const auto& item : scene.items) {
    if (item.mesh->empty() || item.material.rgba[3] <= 0) continue;
    const GpuMesh& g = I.Upload(item.mesh, item.crease_angle);
    const Eigen::Vector3d c_W = item.X_WM * g.bounds_M.center();
    Prepared p{&g, &item, (c_W - eye_W).dot(fwd_W)};
    (item.material.rgba[3] < 1.0 ? translucent : opaque).push_back(p);
  }
  // Back to front; ties keep the caller's order (stable sort).
  std::stable_sort(translucent.begin(), translucent.end(),
                   [](const Prepared& a, const Prepared& b) { return a.depth > b.depth; });
  const std::vector<DirectionalLight> lights = scene.lights.empty() ? DefaultLights() : scene.lights;
  std::vector<Eigen::Vector3d> light_dirs_W;
  for (const auto& l : lights)
    light_dirs_W.push_back((l.camera_frame ? Eigen::Vector3d(camera.X_WC.linear() * l.towards_light) : l.towards_light).normalized());

  // Nearest first: llvmpipe tests depth before shading, so hidden fragments cost little.
  std::stable_sort(opaque.begin(), opaque.end(), [](const Prepared& a, const Prepared& b) { return a.depth < b.depth; });
  const bool vertex_lit = options.per_vertex_lighting;
  const bool opaque_bg = !options.transparent_background && scene.background[3] >= 1;
  // Per-vertex mode: flattened casters instead of a shadow map (opaque, so overlaps do not darken twice).
  const bool projected_shadows = vertex_lit && options.shadows && !lights.empty() && !opaque.empty() &&
                                 scene.ground.enabled && opaque_bg && light_dirs_W[0].z() > kMinShadowLightZ;
  const bool backdrop = vertex_lit && scene.ground.enabled && scene.ground.backdrop && opaque_bg;
  // Backdrop colours: the ground's diffuse shading with and without the key light (as the
  // shaders compute it, specular left out), gamma 2 encoded.
  Eigen::Vector3d backdrop_lit = Eigen::Vector3d::Zero(), backdrop_shadow = Eigen::Vector3d::Zero();
  if (backdrop) {
    const Eigen::Vector4d& g = scene.ground.rgba;
    const Eigen::Vector3d albedo(g[0] * g[0], g[1] * g[1], g[2] * g[2]);
    Eigen::Vector3d key = Eigen::Vector3d::Zero(), rest = scene.ambient_sky;
    for (size_t k = 0; k < std::min<size_t>(lights.size(), 4); ++k)
      (k == 0 ? key : rest) += std::max(light_dirs_W[k].z(), 0.0) * lights[k].color;
    auto encode = [](const Eigen::Vector3d& c) { return c.cwiseMax(0.0).cwiseMin(1.0).cwiseSqrt().eval(); };
    backdrop_lit = encode(albedo.cwiseProduct(key + rest));
    backdrop_shadow = encode(albedo.cwiseProduct(rest));
  }
  // Shadow pass (tile-independent).
  const bool shadows = !vertex_lit && options.shadows && !lights.empty() && !opaque.empty();
  // The scene's sphere places the shadow map and the ground; a snapshot's backdrop needs neither.
  const bool need_sphere = shadows || (scene.ground.enabled && !backdrop);
  const BoundingSphere sphere = need_sphere ? SceneBoundingSphere(scene) : BoundingSphere{};
  Eigen::Matrix4d light_vp = Eigen::Matrix4d::Identity();
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  if (shadows) {
    if (auto s = I.EnsureShadowMap(std::clamp(options.shadow_map_size, 64, 8192)); !s) return s.error();
    if (!I.shadow_program) {
      auto sp = I.program_cache.Link(kShadowVertexShader, kShadowFragmentShader);
      if (!sp) return sp.error();
      I.shadow_program = *sp;
    }
    light_vp = OrthoLightMatrix(light_dirs_W[0], sphere);
    glBindFramebuffer(GL_FRAMEBUFFER, I.shadow_fbo);
    glViewport(0, 0, I.shadow_size, I.shadow_size);
    glClear(GL_DEPTH_BUFFER_BIT);
    glDisable(GL_BLEND);
    glDisable(GL_CULL_FACE);
    glEnable(GL_POLYGON_OFFSET_FILL);
    glPolygonOffset(2.0f, 4.0f);
    glUseProgram(I.shadow_program);
    const GLint mvp = glGetUniformLocation(I.shadow_program, "u_mvp");
    for (const auto& p : opaque) {
      if (!p.item->material.cast_shadow) continue;
      // Closed meshes cast the same shadow from their back faces alone: half the triangles.
      SetWinding(p.item->X_WM);
      if (p.gpu->closed) glEnable(GL_CULL_FACE);
      else glDisable(GL_CULL_FACE);
      glCullFace(GL_FRONT);
      const Eigen::Matrix4f m = ToFloat(light_vp * p.item->X_WM.matrix());
      glUniformMatrix4fv(mvp, 1, GL_FALSE, m.data());
      glBindVertexArray(p.gpu->vao);
      glDrawElements(GL_TRIANGLES, p.gpu->index_count, GL_UNSIGNED_INT, nullptr);
    }
    glDisable(GL_POLYGON_OFFSET_FILL);
    glDisable(GL_CULL_FACE);
    glCullFace(GL_BACK);
    glFrontFace(GL_CCW);
  }

  // Ground placement.
  const double ground_r = scene.ground.radius > 0 ? scene.ground.radius : std::max(4.0 * sphere.radius, 1e-3);
  const double grid = scene.ground.grid_spacing == 0 ? AutoGridSpacing(sphere.radius) : scene.ground.grid_spacing;
  Eigen::Isometry3d X_W_ground = Eigen::Isometry3d::Identity();
  X_W_ground.translation() = Eigen::Vector3d(sphere.center_W.x(), sphere.center_W.y(), scene.ground.z);
  X_W_ground.linear() = Eigen::Vector3d(ground_r, ground_r, 1).asDiagonal();

  const Eigen::Matrix4d P = ProjectionMatrix(camera, static_cast<double>(W) / H);
  const Eigen::Matrix4d V = ViewMatrix(camera);
  const Eigen::Vector4d bg = scene.background;

  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_2D, shadows ? I.shadow_tex : 0);
  // Every variant used in a tile gets the frame's and the tile's uniforms once.
  const int frame_bits = (vertex_lit ? kVariantVertexLit : 0) | (shadows ? kVariantShadows : 0) | (shadows && options.soft_shadows ? kVariantSoft : 0) |
                         (static_cast<int>(std::min<size_t>(lights.size(), 4)) << kVariantLightsShift);
  Eigen::Matrix4d view_proj = P * V;
  long long tile_stamp = 0;
  auto set_uniforms = [&]() {
    glUniform3f(I.U("u_eye_W"), eye_W.x(), eye_W.y(), eye_W.z());
    for (size_t k = 0; k < std::min<size_t>(lights.size(), 4); ++k) {
      const std::string i = "[" + std::to_string(k) + "]";
      glUniform3f(I.U(("u_light_dir" + i).c_str()), light_dirs_W[k].x(), light_dirs_W[k].y(), light_dirs_W[k].z());
      glUniform3f(I.U(("u_light_color" + i).c_str()), lights[k].color.x(), lights[k].color.y(), lights[k].color.z());
    }
    glUniform3f(I.U("u_ambient_sky"), scene.ambient_sky.x(), scene.ambient_sky.y(), scene.ambient_sky.z());
    glUniform3f(I.U("u_ambient_ground"), scene.ambient_ground.x(), scene.ambient_ground.y(), scene.ambient_ground.z());
    I.SetMatrix4("u_light_vp", light_vp);
    glUniform1i(I.U("u_shadow_map"), 0);
    glUniform1f(I.U("u_shadow_texel"), shadows ? 1.0f / I.shadow_size : 0.0f);
    // Two shadow texels of world size: the light's ortho box spans 2.1 scene radii.
    glUniform1f(I.U("u_normal_offset"), shadows ? static_cast<float>(2.0 * 2.1 * sphere.radius / I.shadow_size) : 0.0f);
    glUniform2f(I.U("u_ground_center"), sphere.center_W.x(), sphere.center_W.y());
    glUniform1f(I.U("u_ground_radius"), ground_r);
    glUniform1f(I.U("u_grid_spacing"), grid);
    if (options.transparent_background || bg[3] < 1) glUniform4f(I.U("u_fade_to"), 0, 0, 0, 0);
    else glUniform4f(I.U("u_fade_to"), bg[0], bg[1], bg[2], 1);
    I.SetMatrix4("u_view_proj", view_proj);
    glUniform1f(I.U("u_key_scale"), 1.0f);
    glUniform4f(I.U("u_flat"), 0, 0, 0, 0);
    glUniform1f(I.U("u_side"), 1.0f);
  };
  auto use_variant = [&](int bits) -> Status {
    auto prog = I.UseVariant(bits);
    if (!prog) return prog.error();
    if ((*prog)->stamp != tile_stamp) {
      (*prog)->stamp = tile_stamp;
      set_uniforms();
    }
    return Ok{};
  };
  auto use_material = [&](const Material& m, bool ground) -> Status {
    const int bits = m.unlit ? kVariantUnlit : (frame_bits | (ground ? kVariantGround : 0));
    if (auto st = use_variant(bits); !st) return st;
    I.SetMaterial(m);
    return Ok{};
  };

  // Per-vertex lighting shades one side of a surface per draw (u_side), culling the other: the
  // front faces with the normals as they are and, when asked, the back faces with the normals
  // turned over, in the order asked. A mirroring transform turns the winding over, so that the
  // front faces are then the clockwise ones.
  auto draw_vertex_lit = [&](const Prepared& p, bool back_first, bool both_sides) {
    SetWinding(p.item->X_WM);
    glEnable(GL_CULL_FACE);
    for (int pass = 0; pass < (both_sides ? 2 : 1); ++pass) {
      const bool back = back_first == (pass == 0);
      glCullFace(back ? GL_FRONT : GL_BACK);
      glUniform1f(I.U("u_side"), back ? -1.0f : 1.0f);
      I.DrawMesh(*p.gpu, p.item->X_WM);
    }
    glUniform1f(I.U("u_side"), 1.0f);
    glFrontFace(GL_CCW);
  };

  // Projected shadows: every caster's convex hull flattened onto the ground along the key light
  // (FlattenOntoGround), at the price of filling holes such as a mug handle's in the shadow. The
  // flattened hull covers a convex polygon, the 2-D hull of its flattened vertices, so each
  // caster's shadow is drawn as that polygon's triangle fan: a few dozen triangles where the
  // flattened hull had hundreds, all casters in one draw with the current program and material.
  // They lie in one plane, so GL_LESS lets the first layer at a pixel through and rejects the
  // rest before shading: overlapping shadows do not darken twice.
  auto draw_flattened_casters = [&]() {
    const Eigen::Matrix4d S = FlattenOntoGround(light_dirs_W[0], scene.ground.z);
    const float z = static_cast<float>(scene.ground.z);
    std::vector<float>& v = I.flat_shadow_vertices;
    v.clear();
    for (const auto& p : opaque) {
      if (!p.item->material.cast_shadow) continue;
      const std::vector<Eigen::Vector3d>& points_M = I.CasterPoints(const_cast<GpuMesh*>(p.gpu), *p.item->mesh);
      const Eigen::Matrix4d SX = S * p.item->X_WM.matrix();
      I.flat_points.clear();
      for (const auto& q_M : points_M) I.flat_points.push_back((SX * q_M.homogeneous()).head<2>());
      const std::vector<Eigen::Vector2d> polygon = ConvexPolygon(&I.flat_points);
      for (size_t i = 1; i + 1 < polygon.size(); ++i)
        for (const Eigen::Vector2d* c : {&polygon[0], &polygon[i], &polygon[i + 1]})
          v.insert(v.end(), {static_cast<float>(c->x()), static_cast<float>(c->y()), z, 0, 0, 1});
    }
    if (v.empty()) return;
    if (!I.flat_shadow_vao) {
      glGenVertexArrays(1, &I.flat_shadow_vao);
      glBindVertexArray(I.flat_shadow_vao);
      glGenBuffers(1, &I.flat_shadow_vbo);
      glBindBuffer(GL_ARRAY_BUFFER, I.flat_shadow_vbo);
      I.SetAttribs();
    }
    glBindVertexArray(I.flat_shadow_vao);
    glBindBuffer(GL_ARRAY_BUFFER, I.flat_shadow_vbo);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(v.size() * sizeof(float)), v.data(), GL_STREAM_DRAW);
    I.SetMatrix4("u_model", Eigen::Matrix4d::Identity());
    glDisable(GL_CULL_FACE);
    glDepthFunc(GL_LESS);
    glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(v.size() / 6));
  };

  for (int ty = 0; ty < H; ty += th) {
    for (int tx = 0; tx < W; tx += tw) {
      const int cw = std::min(tw, W - tx), ch = std::min(th, H - ty);
      // Crop the full image's clip space to this tile (rows counted from the top).
      const double xl = 2.0 * tx / W - 1, xr = 2.0 * (tx + cw) / W - 1;
      const double yt = 1 - 2.0 * ty / H, yb = 1 - 2.0 * (ty + ch) / H;
      Eigen::Matrix4d crop = Eigen::Matrix4d::Identity();
      crop(0, 0) = 2 / (xr - xl);
      crop(0, 3) = -(xr + xl) / (xr - xl);
      crop(1, 1) = 2 / (yt - yb);
      crop(1, 3) = -(yt + yb) / (yt - yb);
      glBindFramebuffer(GL_FRAMEBUFFER, I.fb.msaa_fbo);
      glViewport(0, 0, cw * ss, ch * ss);
      if (options.transparent_background) glClearColor(0, 0, 0, 0);
      else if (backdrop) glClearColor(backdrop_lit.x(), backdrop_lit.y(), backdrop_lit.z(), 1);
      else glClearColor(bg[0] * bg[3], bg[1] * bg[3], bg[2] * bg[3], bg[3]);
      glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
      view_proj = crop * P * V;
      tile_stamp = ++I.tile_counter;
      glEnable(GL_BLEND);
      glBlendFunc(GL_ONE, GL_ONE_MINUS_SRC_ALPHA);  // premultiplied colour
      glDepthMask(GL_TRUE);
      glDisable(GL_CULL_FACE);
      // Opaque items need no blending (it would cost a read-modify-write per sample).
      glDisable(GL_BLEND);
      for (const auto& p : opaque) {
        if (auto st = use_material(p.item->material, false); !st) return st.error();
        if (vertex_lit) {
          draw_vertex_lit(p, /*back_first=*/false, /*both_sides=*/!p.gpu->closed);
          continue;
        }
        SetWinding(p.item->X_WM);
        if (p.gpu->closed) glEnable(GL_CULL_FACE);
        else glDisable(GL_CULL_FACE);
        glCullFace(GL_BACK);
        I.DrawMesh(*p.gpu, p.item->X_WM);
      }
      glDisable(GL_CULL_FACE);
      glFrontFace(GL_CCW);
      if (backdrop && projected_shadows) {
        // Flattened casters in the backdrop's shadow colour (flat: the backdrop has no shading),
        // drawn with the items' own program (u_flat) so no second program is JIT-compiled.
        if (auto st = use_variant(frame_bits); !st) return st.error();
        glUniform4f(I.U("u_flat"), backdrop_shadow.x(), backdrop_shadow.y(), backdrop_shadow.z(), 1.0f);
        draw_flattened_casters();
        glUniform4f(I.U("u_flat"), 0, 0, 0, 0);
      }
      // The ground after the opaque items, so the depth test skips the pixels they cover.
      if (scene.ground.enabled && !backdrop) {
        // Over an opaque background the fade is computed in the shader: no blending needed.
        if (options.transparent_background || bg[3] < 1) glEnable(GL_BLEND);
        Material gm;
        gm.rgba = scene.ground.rgba;
        gm.specular = 0.05;
        gm.shininess = 8;
        if (auto st = use_material(gm, true); !st) return st.error();
        I.SetMatrix4("u_model", X_W_ground.matrix());
        const Eigen::Matrix3f nm = Eigen::Matrix3f::Identity();
        glUniformMatrix3fv(I.U("u_normal_mat"), 1, GL_FALSE, nm.data());
        glBindVertexArray(vertex_lit ? I.disc_vao : I.ground_vao);
        glDrawArrays(GL_TRIANGLES, 0, vertex_lit ? I.disc_vertices : 6);
        if (projected_shadows) {
          // The casters flattened onto z = ground along the key light, shaded as the ground
          // without the key light; pulled towards the camera so they win over the ground.
          glUniform1f(I.U("u_key_scale"), 0.0f);
          glEnable(GL_POLYGON_OFFSET_FILL);
          glPolygonOffset(-1.0f, -4.0f);
          draw_flattened_casters();
          glDisable(GL_POLYGON_OFFSET_FILL);
          glUniform1f(I.U("u_key_scale"), 1.0f);
        }
      }
      glEnable(GL_BLEND);
      // Translucent shells: without depth writes, inner (back) faces first, then outer faces.
      glDepthMask(GL_FALSE);
      glEnable(GL_CULL_FACE);
      for (const auto& p : translucent) {
        if (auto st = use_material(p.item->material, false); !st) return st.error();
        if (vertex_lit) {
          draw_vertex_lit(p, /*back_first=*/true, /*both_sides=*/true);
          continue;
        }
        SetWinding(p.item->X_WM);
        glCullFace(GL_FRONT);
        I.DrawMesh(*p.gpu, p.item->X_WM);
        glCullFace(GL_BACK);
        I.DrawMesh(*p.gpu, p.item->X_WM);
      }
      glDisable(GL_CULL_FACE);
      glFrontFace(GL_CCW);
      glDepthMask(GL_TRUE);
      // Resolve MSAA and read back.
      // A single-sampled target is read as it is: the blit costs llvmpipe a JIT-compiled
      // shader variant per process, and a copy per picture.
      if (samples > 1) {
        glBindFramebuffer(GL_READ_FRAMEBUFFER, I.fb.msaa_fbo);
        glBindFramebuffer(GL_DRAW_FRAMEBUFFER, I.fb.resolve_fbo);
        glBlitFramebuffer(0, 0, cw * ss, ch * ss, 0, 0, cw * ss, ch * ss, GL_COLOR_BUFFER_BIT, GL_NEAREST);
        glBindFramebuffer(GL_READ_FRAMEBUFFER, I.fb.resolve_fbo);
      } else {
        glBindFramebuffer(GL_READ_FRAMEBUFFER, I.fb.msaa_fbo);
      }
      // One tile without supersampling (every snapshot) is read straight into the output image.
      const bool whole = ss == 1 && cw == W && ch == H;
      Image tile_img;
      if (!whole) tile_img = Image(cw * ss, ch * ss);
      Image& dst = whole ? out : tile_img;
      glPixelStorei(GL_PACK_ALIGNMENT, 1);
      glReadPixels(0, 0, cw * ss, ch * ss, GL_RGBA, GL_UNSIGNED_BYTE, dst.rgba.data());
      const GLenum e = glGetError();
      if (e != GL_NO_ERROR) return MakeError(ErrorCode::kRenderFailed, "GL error " + std::to_string(e) + " while rendering");
      // GL rows run bottom to top: flip in place. Un-premultiply translucent pixels.
      FlipRows(&dst);
      UnpremultiplyAlpha(&dst);
      if (!whole) Blit(ss > 1 ? Downsample(tile_img, ss) : tile_img, tx, ty, &out);
    }
  }
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  glBindVertexArray(0);
  return out;
}

namespace {

// The renderer PrewarmThreadRenderer is making, until a thread adopts it.
struct Prewarmed {
  std::mutex mutex;
  std::condition_variable done;
  std::thread thread;
  std::unique_ptr<Renderer> renderer;  // set by the thread when it ends (null if Create failed)
  bool running = false;                // the warm-up thread has not ended
  bool pending = false;                // a warm-up was started and nobody has adopted it

  // Waits for the warm-up thread to end, and joins it.
  void Wait() {
    std::unique_lock<std::mutex> lock(mutex);
    done.wait(lock, [this] { return !running; });
    std::thread ended = std::move(thread);
    lock.unlock();
    if (ended.joinable()) ended.join();
  }
  // Waits for the warm-up to end and hands its renderer over (null: none, or Create failed).
  std::unique_ptr<Renderer> Adopt() {
    std::unique_lock<std::mutex> lock(mutex);
    if (!pending) return nullptr;
    done.wait(lock, [this] { return !running; });
    pending = false;
    return std::move(renderer);
  }
  ~Prewarmed() {
    Wait();
    (void)renderer.release();  // Mesa's own statics may already be gone: leave it to the exit
  }
};

Prewarmed& ThePrewarmed() {
  static Prewarmed p;
  return p;
}

}  // namespace

void PrewarmThreadRenderer(std::function<void(Renderer&)> warm_up) {
  Prewarmed& p = ThePrewarmed();
  std::unique_lock<std::mutex> lock(p.mutex);
  if (p.pending || p.running) return;
  if (p.thread.joinable()) p.thread.join();  // an earlier warm-up, ended and adopted
  p.running = p.pending = true;
  p.thread = std::thread([&p, warm_up = std::move(warm_up)] {
    auto r = Renderer::Create();
    if (r) {
      if (warm_up) warm_up(**r);
      OSMesaMakeCurrent(nullptr, nullptr, 0, 0, 0);  // unbound here; Render makes it current where it runs
    }
    std::lock_guard<std::mutex> lock(p.mutex);
    if (r) p.renderer = std::move(r).value();
    p.running = false;
    p.done.notify_all();
  });
}

void WaitForPrewarm() { ThePrewarmed().Wait(); }

Expected<Renderer*> ThreadRenderer() {
  thread_local std::unique_ptr<Renderer> renderer;
  thread_local std::string failure;
  if (renderer) return renderer.get();
  if (!failure.empty()) return MakeError(ErrorCode::kRenderFailed, failure);
  if (auto adopted = ThePrewarmed().Adopt()) {
    renderer = std::move(adopted);
    return renderer.get();
  }
  auto r = Renderer::Create();
  if (!r) {
    failure = r.error().message;
    return r.error();
  }
  renderer = std::move(r).value();
  return renderer.get();
}

}  // namespace graspcheck
