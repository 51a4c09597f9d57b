#include "shader_program.hpp"

#include <stdexcept>
#include <vector>

namespace graspless::render {
namespace {

std::string shader_log(const GlFunctions& gl, GLuint shader) {
  GLint length = 0;
  gl.get_shaderiv(shader, GL_INFO_LOG_LENGTH, &length);
  std::vector<char> log(static_cast<std::size_t>(std::max(length, 1)));
  gl.get_shader_info_log(shader, length, nullptr, log.data());
  return log.data();
}

std::string program_log(const GlFunctions& gl, GLuint program) {
  GLint length = 0;
  gl.get_programiv(program, GL_INFO_LOG_LENGTH, &length);
  std::vector<char> log(static_cast<std::size_t>(std::max(length, 1)));
  gl.get_program_info_log(program, length, nullptr, log.data());
  return log.data();
}

GLuint compile(const GlFunctions& gl, GLenum stage, const char* source, const std::string& what) {
  const GLuint shader = gl.create_shader(stage);
  gl.shader_source(shader, 1, &source, nullptr);
  gl.compile_shader(shader);
  GLint compiled = GL_FALSE;
  gl.get_shaderiv(shader, GL_COMPILE_STATUS, &compiled);
  if (compiled != GL_TRUE) {
    const std::string log = shader_log(gl, shader);
    gl.delete_shader(shader);
    throw std::runtime_error("compiling the " + what + " shader failed: " + log);
  }
  return shader;
}

}  // namespace

ShaderProgram::ShaderProgram(const GlFunctions& gl, const std::string& name, const Sources& sources)
    : gl_(gl), name_(name) {
  std::vector<GLuint> shaders;
  try {
    shaders.push_back(compile(gl, GL_VERTEX_SHADER, sources.vertex, name + " vertex"));
    if (sources.geometry != nullptr) {
      shaders.push_back(compile(gl, GL_GEOMETRY_SHADER, sources.geometry, name + " geometry"));
    }
    shaders.push_back(compile(gl, GL_FRAGMENT_SHADER, sources.fragment, name + " fragment"));
  } catch (...) {
    for (const GLuint shader : shaders) {
      gl.delete_shader(shader);
    }
    throw;
  }
  program_ = gl.create_program();
  for (const GLuint shader : shaders) {
    gl.attach_shader(program_, shader);
  }
  gl.link_program(program_);
  for (const GLuint shader : shaders) {
    gl.delete_shader(shader);  // flagged only; freed with the program
  }
  GLint linked = GL_FALSE;
  gl.get_programiv(program_, GL_LINK_STATUS, &linked);
  if (linked != GL_TRUE) {
    const std::string log = program_log(gl, program_);
    gl.delete_program(program_);
    throw std::runtime_error("linking the " + name + " shader program failed: " + log);
  }
}

ShaderProgram::~ShaderProgram() { gl_.delete_program(program_); }

GLint ShaderProgram::uniform(const char* uniform_name) const {
  const GLint location = gl_.get_uniform_location(program_, uniform_name);
  if (location < 0) {
    throw std::runtime_error("the " + name_ + " shader program has no uniform " + uniform_name);
  }
  return location;
}

const ShaderProgram::Sources kSurfaceShader{.vertex = R"(#version 330 core
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
uniform mat4 u_model;
uniform mat3 u_normal_matrix;
uniform mat4 u_view_projection;
out vec3 v_normal;
void main() {
  v_normal = u_normal_matrix * a_normal;
  gl_Position = u_view_projection * (u_model * vec4(a_position, 1.0));
}
)",
                                            .fragment = R"(#version 330 core
in vec3 v_normal;
uniform vec4 u_color;
uniform vec3 u_key_direction;   // unit vector towards the key light
uniform vec3 u_fill_direction;  // unit vector towards the fill light
uniform vec3 u_light_weights;   // ambient, key, fill
out vec4 out_color;
void main() {
  vec3 normal = normalize(v_normal);
  float light = u_light_weights.x
      + u_light_weights.y * max(dot(normal, u_key_direction), 0.0)
      + u_light_weights.z * max(dot(normal, u_fill_direction), 0.0);
  out_color = vec4(min(u_color.rgb * light, vec3(1.0)), u_color.a);
}
)"};

// Lines of constant pixel width: the geometry shader turns each segment into a screen-aligned quad,
// extended by half the width at both ends so consecutive segments of a polyline leave no gaps.
// (Core profile has no wide GL lines.)
const ShaderProgram::Sources kWideLineShader{.vertex = R"(#version 330 core
layout(location = 0) in vec3 a_position;
uniform mat4 u_view_projection;
void main() {
  gl_Position = u_view_projection * vec4(a_position, 1.0);
}
)",
                                             .geometry = R"(#version 330 core
layout(lines) in;
layout(triangle_strip, max_vertices = 4) out;
uniform vec2 u_viewport_size;
uniform float u_half_width_px;
const float kMinW = 1e-5;
void emit(vec4 clip, vec2 offset_px, vec2 ndc_per_px) {
  gl_Position = vec4(clip.xy + offset_px * ndc_per_px * clip.w, clip.zw);
  EmitVertex();
}
void main() {
  vec4 a = gl_in[0].gl_Position;
  vec4 b = gl_in[1].gl_Position;
  if (a.w < kMinW && b.w < kMinW) return;
  // Cut the segment where it passes behind the eye; projecting such points would flip them.
  if (a.w < kMinW) a = mix(a, b, (kMinW - a.w) / (b.w - a.w));
  if (b.w < kMinW) b = mix(b, a, (kMinW - b.w) / (a.w - b.w));
  vec2 px_per_ndc = 0.5 * u_viewport_size;
  vec2 ndc_per_px = 1.0 / px_per_ndc;
  vec2 along = b.xy / b.w * px_per_ndc - a.xy / a.w * px_per_ndc;
  float len = length(along);
  along = len > 1e-6 ? along / len : vec2(1.0, 0.0);
  vec2 across = vec2(-along.y, along.x) * u_half_width_px;
  along *= u_half_width_px;
  emit(a, -along - across, ndc_per_px);
  emit(a, -along + across, ndc_per_px);
  emit(b, along - across, ndc_per_px);
  emit(b, along + across, ndc_per_px);
  EndPrimitive();
}
)",
                                             .fragment = R"(#version 330 core
uniform vec4 u_color;
out vec4 out_color;
void main() {
  out_color = u_color;
}
)"};

}  // namespace graspless::render
