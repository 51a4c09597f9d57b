#pragma once

#include <string>

#include "gl_functions.hpp"

namespace graspless::render {

// A linked GLSL program, deleted with its owner.
class ShaderProgram {
 public:
  struct Sources {
    const char* vertex = nullptr;
    const char* geometry = nullptr;  // optional
    const char* fragment = nullptr;
  };

  // Throws std::runtime_error with the compiler's or linker's log.
  ShaderProgram(const GlFunctions& gl, const std::string& name, const Sources& sources);
  ~ShaderProgram();
  ShaderProgram(const ShaderProgram&) = delete;
  ShaderProgram& operator=(const ShaderProgram&) = delete;

  void use() const { gl_.use_program(program_); }
  // Throws std::runtime_error for a uniform the program does not have (usually a typo or a uniform
  // the compiler optimised away).
  GLint uniform(const char* uniform_name) const;

 private:
  const GlFunctions& gl_;
  std::string name_;
  GLuint program_ = 0;
};

// The programs of the renderer.
extern const ShaderProgram::Sources kSurfaceShader;
extern const ShaderProgram::Sources kWideLineShader;

}  // namespace graspless::render
