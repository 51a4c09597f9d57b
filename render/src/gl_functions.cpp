#include "gl_functions.hpp"

#include <array>
#include <cstdio>
#include <stdexcept>
#include <string>

namespace graspless::render {

namespace {

// The pointer types differ only in signature; the platform hands back a generic function pointer.
template <typename Pointer>
void resolve(Pointer& slot, const GlPlatform& platform, const char* name, std::string& missing) {
  slot = reinterpret_cast<Pointer>(platform.proc_address(name));
  if (slot == nullptr) {
    missing += std::string(missing.empty() ? "" : ", ") + name;
  }
}

}  // namespace

GlFunctions GlFunctions::load(const GlPlatform& platform) {
  GlFunctions functions;
  std::string missing;
#define GRASPLESS_GL_LOAD_MEMBER(type, member, name) \
  resolve(functions.member, platform, name, missing);
  GRASPLESS_GL_FUNCTIONS(GRASPLESS_GL_LOAD_MEMBER)
#undef GRASPLESS_GL_LOAD_MEMBER
  if (!missing.empty()) {
    throw std::runtime_error(platform.description() +
                             " does not provide these OpenGL functions: " + missing);
  }
  return functions;
}

void throw_on_gl_error(const GlFunctions& gl, const char* what) {
  const GLenum error = gl.get_error();
  if (error != GL_NO_ERROR) {
    std::array<char, 16> hex{};
    std::snprintf(hex.data(), hex.size(), "0x%04x", error);
    throw std::runtime_error(std::string("OpenGL error ") + hex.data() + " during " + what);
  }
}

}  // namespace graspless::render
