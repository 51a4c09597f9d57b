#pragma once

// Core-profile types, enums and PFN typedefs only; the functions themselves are loaded at run time
// from the platform, so nothing links against libGL.
#include <GL/glcorearb.h>

#include "graspless/render/gl_platform.hpp"

namespace graspless::render {

// X(pointer type, member name, GL entry point)
#define GRASPLESS_GL_FUNCTIONS(X)                                                              \
  X(PFNGLGETERRORPROC, get_error, "glGetError")                                                \
  X(PFNGLGETINTEGERVPROC, get_integerv, "glGetIntegerv")                                       \
  X(PFNGLVIEWPORTPROC, viewport, "glViewport")                                                 \
  X(PFNGLCLEARCOLORPROC, clear_color, "glClearColor")                                          \
  X(PFNGLCLEARDEPTHPROC, clear_depth, "glClearDepth")                                          \
  X(PFNGLCLEARPROC, clear, "glClear")                                                          \
  X(PFNGLENABLEPROC, enable, "glEnable")                                                       \
  X(PFNGLDISABLEPROC, disable, "glDisable")                                                    \
  X(PFNGLDEPTHFUNCPROC, depth_func, "glDepthFunc")                                             \
  X(PFNGLDEPTHMASKPROC, depth_mask, "glDepthMask")                                             \
  X(PFNGLBLENDFUNCSEPARATEPROC, blend_func_separate, "glBlendFuncSeparate")                    \
  X(PFNGLCULLFACEPROC, cull_face, "glCullFace")                                                \
  X(PFNGLPOLYGONOFFSETPROC, polygon_offset, "glPolygonOffset")                                 \
  X(PFNGLPIXELSTOREIPROC, pixel_storei, "glPixelStorei")                                       \
  X(PFNGLREADPIXELSPROC, read_pixels, "glReadPixels")                                          \
  X(PFNGLREADBUFFERPROC, read_buffer, "glReadBuffer")                                          \
  X(PFNGLDRAWARRAYSPROC, draw_arrays, "glDrawArrays")                                          \
  X(PFNGLGENFRAMEBUFFERSPROC, gen_framebuffers, "glGenFramebuffers")                           \
  X(PFNGLDELETEFRAMEBUFFERSPROC, delete_framebuffers, "glDeleteFramebuffers")                  \
  X(PFNGLBINDFRAMEBUFFERPROC, bind_framebuffer, "glBindFramebuffer")                           \
  X(PFNGLFRAMEBUFFERRENDERBUFFERPROC, framebuffer_renderbuffer, "glFramebufferRenderbuffer")   \
  X(PFNGLCHECKFRAMEBUFFERSTATUSPROC, check_framebuffer_status, "glCheckFramebufferStatus")     \
  X(PFNGLBLITFRAMEBUFFERPROC, blit_framebuffer, "glBlitFramebuffer")                           \
  X(PFNGLGENRENDERBUFFERSPROC, gen_renderbuffers, "glGenRenderbuffers")                        \
  X(PFNGLDELETERENDERBUFFERSPROC, delete_renderbuffers, "glDeleteRenderbuffers")               \
  X(PFNGLBINDRENDERBUFFERPROC, bind_renderbuffer, "glBindRenderbuffer")                        \
  X(PFNGLRENDERBUFFERSTORAGEMULTISAMPLEPROC, renderbuffer_storage_multisample,                 \
    "glRenderbufferStorageMultisample")                                                        \
  X(PFNGLGENBUFFERSPROC, gen_buffers, "glGenBuffers")                                          \
  X(PFNGLDELETEBUFFERSPROC, delete_buffers, "glDeleteBuffers")                                 \
  X(PFNGLBINDBUFFERPROC, bind_buffer, "glBindBuffer")                                          \
  X(PFNGLBUFFERDATAPROC, buffer_data, "glBufferData")                                          \
  X(PFNGLGENVERTEXARRAYSPROC, gen_vertex_arrays, "glGenVertexArrays")                          \
  X(PFNGLDELETEVERTEXARRAYSPROC, delete_vertex_arrays, "glDeleteVertexArrays")                 \
  X(PFNGLBINDVERTEXARRAYPROC, bind_vertex_array, "glBindVertexArray")                          \
  X(PFNGLENABLEVERTEXATTRIBARRAYPROC, enable_vertex_attrib_array, "glEnableVertexAttribArray") \
  X(PFNGLVERTEXATTRIBPOINTERPROC, vertex_attrib_pointer, "glVertexAttribPointer")              \
  X(PFNGLCREATESHADERPROC, create_shader, "glCreateShader")                                    \
  X(PFNGLSHADERSOURCEPROC, shader_source, "glShaderSource")                                    \
  X(PFNGLCOMPILESHADERPROC, compile_shader, "glCompileShader")                                 \
  X(PFNGLGETSHADERIVPROC, get_shaderiv, "glGetShaderiv")                                       \
  X(PFNGLGETSHADERINFOLOGPROC, get_shader_info_log, "glGetShaderInfoLog")                      \
  X(PFNGLDELETESHADERPROC, delete_shader, "glDeleteShader")                                    \
  X(PFNGLCREATEPROGRAMPROC, create_program, "glCreateProgram")                                 \
  X(PFNGLATTACHSHADERPROC, attach_shader, "glAttachShader")                                    \
  X(PFNGLBINDATTRIBLOCATIONPROC, bind_attrib_location, "glBindAttribLocation")                 \
  X(PFNGLLINKPROGRAMPROC, link_program, "glLinkProgram")                                       \
  X(PFNGLGETPROGRAMIVPROC, get_programiv, "glGetProgramiv")                                    \
  X(PFNGLGETPROGRAMINFOLOGPROC, get_program_info_log, "glGetProgramInfoLog")                   \
  X(PFNGLDELETEPROGRAMPROC, delete_program, "glDeleteProgram")                                 \
  X(PFNGLUSEPROGRAMPROC, use_program, "glUseProgram")                                          \
  X(PFNGLGETUNIFORMLOCATIONPROC, get_uniform_location, "glGetUniformLocation")                 \
  X(PFNGLUNIFORM1FPROC, uniform1f, "glUniform1f")                                              \
  X(PFNGLUNIFORM2FPROC, uniform2f, "glUniform2f")                                              \
  X(PFNGLUNIFORM3FPROC, uniform3f, "glUniform3f")                                              \
  X(PFNGLUNIFORM4FPROC, uniform4f, "glUniform4f")                                              \
  X(PFNGLUNIFORMMATRIX3FVPROC, uniform_matrix3fv, "glUniformMatrix3fv")                        \
  X(PFNGLUNIFORMMATRIX4FVPROC, uniform_matrix4fv, "glUniformMatrix4fv")

// The GL entry points this module uses, resolved once per context. Lives in the context object, so
// there is no process-wide function table.
struct GlFunctions {
#define GRASPLESS_GL_DECLARE_MEMBER(type, member, name) type member = nullptr;
  GRASPLESS_GL_FUNCTIONS(GRASPLESS_GL_DECLARE_MEMBER)
#undef GRASPLESS_GL_DECLARE_MEMBER

  // Throws std::runtime_error naming every entry point the platform cannot provide.
  static GlFunctions load(const GlPlatform& platform);
};

// Throws std::runtime_error naming `what` if the GL error flag is set.
void throw_on_gl_error(const GlFunctions& gl, const char* what);

}  // namespace graspless::render
