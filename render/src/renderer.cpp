#include "graspless/render/renderer.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <span>
#include <stdexcept>
#include <utility>
#include <vector>

#include "gl_functions.hpp"
#include "graspless/render/offscreen_context.hpp"
#include "meshes.hpp"
#include "shader_program.hpp"

namespace graspless::render {
namespace {

enum class Pass { kOpaque, kTranslucent };

bool belongs_to(const Color& color, Pass pass) {
  return color.translucent() == (pass == Pass::kTranslucent);
}

struct LineVertex {
  float position[3];
};

LineVertex line_vertex(const Eigen::Vector3d& point) {
  return {{static_cast<float>(point.x()), static_cast<float>(point.y()),
           static_cast<float>(point.z())}};
}

// A vertex array object with one vertex buffer, laid out for SurfaceVertex or LineVertex.
class VertexBuffer {
 public:
  VertexBuffer(const GlFunctions& gl, bool with_normals) : gl_(gl) {
    gl.gen_vertex_arrays(1, &vertex_array_);
    gl.gen_buffers(1, &buffer_);
    gl.bind_vertex_array(vertex_array_);
    gl.bind_buffer(GL_ARRAY_BUFFER, buffer_);
    const GLsizei stride = with_normals ? sizeof(SurfaceVertex) : sizeof(LineVertex);
    gl.enable_vertex_attrib_array(0);
    gl.vertex_attrib_pointer(0, 3, GL_FLOAT, GL_FALSE, stride, nullptr);
    if (with_normals) {
      gl.enable_vertex_attrib_array(1);
      // GL takes the attribute's byte offset in the buffer disguised as a pointer.
      gl.vertex_attrib_pointer(1, 3, GL_FLOAT, GL_FALSE, stride,
                               reinterpret_cast<const void*>(  // NOLINT(performance-no-int-to-ptr)
                                   offsetof(SurfaceVertex, normal)));
    }
    gl.bind_vertex_array(0);
  }
  ~VertexBuffer() {
    gl_.delete_buffers(1, &buffer_);
    gl_.delete_vertex_arrays(1, &vertex_array_);
  }
  VertexBuffer(const VertexBuffer&) = delete;
  VertexBuffer& operator=(const VertexBuffer&) = delete;

  template <typename Vertex>
  void upload(const std::vector<Vertex>& vertices, GLenum usage) {
    gl_.bind_buffer(GL_ARRAY_BUFFER, buffer_);
    // Re-specifying the whole store lets the driver orphan the old one instead of waiting for it.
    gl_.buffer_data(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(vertices.size() * sizeof(Vertex)),
                    vertices.empty() ? nullptr : vertices.data(), usage);
  }
  void bind() const { gl_.bind_vertex_array(vertex_array_); }

 private:
  const GlFunctions& gl_;
  GLuint vertex_array_ = 0;
  GLuint buffer_ = 0;
};

struct SurfaceUniforms {
  GLint model, normal_matrix, view_projection, color, key_direction, fill_direction, light_weights;
};

struct LineUniforms {
  GLint view_projection, viewport_size, half_width_px, color;
};

// Where this frame's prisms, floor and lines landed in the streamed buffers.
struct FrameGeometry {
  VertexRange floor_fill;
  std::vector<VertexRange> floor_border;
  VertexRange grid;
  std::vector<std::vector<VertexRange>> prism_faces;  // per prism, per face
  std::vector<std::vector<VertexRange>> solid_faces;  // per convex solid, per face
  std::vector<VertexRange> polylines;
};

// Grid lines strictly inside (0, extent). Throws std::invalid_argument for a spacing so fine the
// grid would be a solid fill (and take seconds to build).
int interior_grid_lines(double extent, double spacing) {
  constexpr int kMaxLines = 2000;
  const double lines = std::ceil(extent / spacing * (1.0 - 1e-9)) - 1.0;
  if (!(lines <= kMaxLines)) {
    throw std::invalid_argument("floor grid spacing " + std::to_string(spacing) + " over " +
                                std::to_string(extent) + " units gives more than " +
                                std::to_string(kMaxLines) + " grid lines");
  }
  return std::max(0, static_cast<int>(lines));
}

Eigen::Matrix4f to_float(const Eigen::Matrix4d& matrix) { return matrix.cast<float>(); }

}  // namespace

class Renderer::Impl {
 public:
  Impl(RenderSettings settings, std::unique_ptr<GlPlatform> platform)
      : settings_(std::move(settings)),
        context_(std::move(platform), settings_.samples),
        gl_(context_.gl()),
        surface_program_(gl_, "surface", kSurfaceShader),
        line_program_(gl_, "wide line", kWideLineShader),
        surface_uniforms_{surface_program_.uniform("u_model"),
                          surface_program_.uniform("u_normal_matrix"),
                          surface_program_.uniform("u_view_projection"),
                          surface_program_.uniform("u_color"),
                          surface_program_.uniform("u_key_direction"),
                          surface_program_.uniform("u_fill_direction"),
                          surface_program_.uniform("u_light_weights")},
        line_uniforms_{line_program_.uniform("u_view_projection"),
                       line_program_.uniform("u_viewport_size"),
                       line_program_.uniform("u_half_width_px"), line_program_.uniform("u_color")},
        static_meshes_(gl_, true),
        streamed_surfaces_(gl_, true),
        streamed_lines_(gl_, false) {
    resize(settings_.width, settings_.height);
    std::vector<SurfaceVertex> vertices;
    cube_faces_ = append_unit_cube(vertices);
    sphere_ = append_unit_sphere(vertices, 32, 16);
    static_meshes_.upload(vertices, GL_STATIC_DRAW);
    throw_on_gl_error(gl_, "renderer set-up");
  }

  // The members' GL objects can only be deleted with this context current (another renderer's
  // may be). A failure cannot be reported from here; the context frees them with itself anyway.
  ~Impl() {
    try {
      context_.make_current();
    } catch (...) {  // NOLINT(bugprone-empty-catch)
    }
  }
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;

  void resize(int width, int height) {
    if (width < 1 || height < 1) {
      throw std::invalid_argument("render size must be at least 1x1, got " + std::to_string(width) +
                                  "x" + std::to_string(height));
    }
    settings_.width = width;
    settings_.height = height;
  }
  int width() const { return settings_.width; }
  int height() const { return settings_.height; }

  void render(const DrawList& scene, const Camera& camera, Image& image) {
    context_.begin_frame(settings_.width, settings_.height);
    const double aspect = static_cast<double>(settings_.width) / settings_.height;
    view_projection_ = to_float(camera.view_projection(aspect));
    const FrameGeometry geometry = stream_geometry(scene);

    const Color& background = scene.background;
    gl_.clear_color(background.r, background.g, background.b, 1.0F);
    gl_.clear_depth(1.0);
    gl_.clear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    gl_.enable(GL_DEPTH_TEST);
    gl_.depth_func(GL_LEQUAL);
    gl_.enable(GL_CULL_FACE);
    gl_.cull_face(GL_BACK);
    gl_.disable(GL_BLEND);
    gl_.depth_mask(GL_TRUE);
    set_frame_uniforms();

    if (scene.floor) {
      draw_floor(*scene.floor, geometry);
    }
    draw_objects(scene, geometry, Pass::kOpaque);
    // Translucent things blend over everything opaque and do not hide each other.
    gl_.enable(GL_BLEND);
    gl_.blend_func_separate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
    gl_.depth_mask(GL_FALSE);
    draw_objects(scene, geometry, Pass::kTranslucent);
    gl_.depth_mask(GL_TRUE);
    gl_.disable(GL_BLEND);
    throw_on_gl_error(gl_, "drawing");
    context_.finish_frame(image);
  }

 private:
  FrameGeometry stream_geometry(const DrawList& scene) {
    FrameGeometry geometry;
    surface_scratch_.clear();
    line_scratch_.clear();
    if (scene.floor) {
      append_floor(*scene.floor, geometry);
    }
    for (const Prism& prism : scene.prisms) {
      if (!prism.face_colors.empty() && prism.face_colors.size() != prism.footprint.size() + 2) {
        throw std::invalid_argument(
            "a prism with " + std::to_string(prism.footprint.size()) +
            " footprint vertices needs " + std::to_string(prism.footprint.size() + 2) +
            " face colours, got " + std::to_string(prism.face_colors.size()));
      }
      geometry.prism_faces.push_back(append_prism(surface_scratch_, prism.footprint, prism.height));
    }
    for (const ConvexSolid& solid : scene.solids) {
      geometry.solid_faces.push_back(append_convex_faces(surface_scratch_, solid.faces));
    }
    for (const Polyline& polyline : scene.polylines) {
      const int first = static_cast<int>(line_scratch_.size());
      for (const Eigen::Vector3d& point : polyline.points) {
        line_scratch_.push_back(line_vertex(point));
      }
      geometry.polylines.push_back({first, static_cast<int>(line_scratch_.size()) - first});
    }
    streamed_surfaces_.upload(surface_scratch_, GL_STREAM_DRAW);
    streamed_lines_.upload(line_scratch_, GL_STREAM_DRAW);
    return geometry;
  }

  void append_floor(const Floor& floor, FrameGeometry& geometry) {
    const double width = floor.size.x();
    const double depth = floor.size.y();
    geometry.floor_fill = append_floor_rectangle(surface_scratch_, 0.0, 0.0, width, depth);
    if (floor.border_width > 0.0) {
      const double b = floor.border_width;
      geometry.floor_border = {
          append_floor_rectangle(surface_scratch_, -b, -b, width + b, 0.0),
          append_floor_rectangle(surface_scratch_, -b, depth, width + b, depth + b),
          append_floor_rectangle(surface_scratch_, -b, 0.0, 0.0, depth),
          append_floor_rectangle(surface_scratch_, width, 0.0, width + b, depth)};
    }
    const int first = static_cast<int>(line_scratch_.size());
    if (floor.grid_spacing > 0.0) {
      // Interior lines only: the field's edges are the border's.
      const int columns = interior_grid_lines(width, floor.grid_spacing);
      const int rows = interior_grid_lines(depth, floor.grid_spacing);
      for (int i = 1; i <= columns; ++i) {
        const double x = i * floor.grid_spacing;
        line_scratch_.push_back(line_vertex({x, 0.0, 0.0}));
        line_scratch_.push_back(line_vertex({x, depth, 0.0}));
      }
      for (int i = 1; i <= rows; ++i) {
        const double y = i * floor.grid_spacing;
        line_scratch_.push_back(line_vertex({0.0, y, 0.0}));
        line_scratch_.push_back(line_vertex({width, y, 0.0}));
      }
    }
    geometry.grid = {first, static_cast<int>(line_scratch_.size()) - first};
  }

  void set_frame_uniforms() {
    const Lighting& lighting = settings_.lighting;
    const Eigen::Vector3f key = lighting.key_direction.normalized().cast<float>();
    const Eigen::Vector3f fill = lighting.fill_direction.normalized().cast<float>();
    surface_program_.use();
    gl_.uniform_matrix4fv(surface_uniforms_.view_projection, 1, GL_FALSE, view_projection_.data());
    gl_.uniform3f(surface_uniforms_.key_direction, key.x(), key.y(), key.z());
    gl_.uniform3f(surface_uniforms_.fill_direction, fill.x(), fill.y(), fill.z());
    gl_.uniform3f(surface_uniforms_.light_weights, lighting.ambient, lighting.key, lighting.fill);
    line_program_.use();
    gl_.uniform_matrix4fv(line_uniforms_.view_projection, 1, GL_FALSE, view_projection_.data());
    gl_.uniform2f(line_uniforms_.viewport_size, static_cast<float>(settings_.width),
                  static_cast<float>(settings_.height));
  }

  void draw_floor(const Floor& floor, const FrameGeometry& geometry) {
    surface_program_.use();
    streamed_surfaces_.bind();
    set_model(Eigen::Matrix4f::Identity(), Eigen::Matrix3f::Identity());
    // Pushed back in depth so the grid lines drawn on the same plane win.
    gl_.enable(GL_POLYGON_OFFSET_FILL);
    gl_.polygon_offset(1.0F, 2.0F);
    draw_surface_range(floor.fill, geometry.floor_fill);
    gl_.disable(GL_POLYGON_OFFSET_FILL);
    for (const VertexRange& strip : geometry.floor_border) {
      draw_surface_range(floor.border, strip);
    }
    line_program_.use();
    streamed_lines_.bind();
    draw_lines(floor.grid, floor.grid_width_px, geometry.grid, GL_LINES);
  }

  void draw_objects(const DrawList& scene, const FrameGeometry& geometry, Pass pass) {
    surface_program_.use();
    static_meshes_.bind();
    for (const Box& box : scene.boxes) {
      draw_box(box, pass);
    }
    for (const Sphere& sphere : scene.spheres) {
      if (!belongs_to(sphere.color, pass)) {
        continue;
      }
      Eigen::Affine3d model = Eigen::Translation3d(sphere.center) * Eigen::Scaling(sphere.radius);
      set_model(to_float(model.matrix()), Eigen::Matrix3f::Identity());
      draw_surface_range(sphere.color, sphere_);
    }
    streamed_surfaces_.bind();
    for (std::size_t i = 0; i < scene.prisms.size(); ++i) {
      const Prism& prism = scene.prisms[i];
      draw_faces(prism.pose, prism.color, prism.face_colors, geometry.prism_faces[i], pass);
    }
    for (std::size_t i = 0; i < scene.solids.size(); ++i) {
      const ConvexSolid& solid = scene.solids[i];
      draw_faces(solid.pose, solid.color, {}, geometry.solid_faces[i], pass);
    }
    line_program_.use();
    streamed_lines_.bind();
    for (std::size_t i = 0; i < scene.polylines.size(); ++i) {
      const Polyline& polyline = scene.polylines[i];
      if (belongs_to(polyline.color, pass)) {
        draw_lines(polyline.color, polyline.width_px, geometry.polylines[i], GL_LINE_STRIP);
      }
    }
  }

  void draw_box(const Box& box, Pass pass) {
    if (!box.face_colors.empty() && box.face_colors.size() != 6) {
      throw std::invalid_argument("a box needs 0 or 6 face colours, got " +
                                  std::to_string(box.face_colors.size()));
    }
    const Eigen::Affine3d model = box.pose * Eigen::Scaling(box.half_extents);
    // Normals transform with the inverse transpose; for rotation times scale that is R * S^-1.
    const Eigen::Matrix3d normal_matrix =
        box.pose.linear() * box.half_extents.cwiseInverse().asDiagonal();
    set_model(to_float(model.matrix()), normal_matrix.cast<float>());
    for (std::size_t face = 0; face < cube_faces_.size(); ++face) {
      const Color& color = box.face_colors.empty() ? box.color : box.face_colors[face];
      if (belongs_to(color, pass)) {
        draw_surface_range(color, cube_faces_[face]);
      }
    }
  }

  // A prism or convex solid: its faces in one colour, or each in its own.
  void draw_faces(const Eigen::Isometry3d& pose, const Color& solid_color,
                  std::span<const Color> face_colors, const std::vector<VertexRange>& faces,
                  Pass pass) {
    set_model(to_float(pose.matrix()), pose.linear().cast<float>());
    for (std::size_t face = 0; face < faces.size(); ++face) {
      const Color& color = face_colors.empty() ? solid_color : face_colors[face];
      if (belongs_to(color, pass)) {
        draw_surface_range(color, faces[face]);
      }
    }
  }

  void set_model(const Eigen::Matrix4f& model, const Eigen::Matrix3f& normal_matrix) {
    gl_.uniform_matrix4fv(surface_uniforms_.model, 1, GL_FALSE, model.data());
    gl_.uniform_matrix3fv(surface_uniforms_.normal_matrix, 1, GL_FALSE, normal_matrix.data());
  }

  void draw_surface_range(const Color& color, VertexRange range) {
    if (range.count == 0) {
      return;
    }
    gl_.uniform4f(surface_uniforms_.color, color.r, color.g, color.b, color.a);
    gl_.draw_arrays(GL_TRIANGLES, range.first, range.count);
  }

  void draw_lines(const Color& color, float width_px, VertexRange range, GLenum mode) {
    if (range.count < 2) {
      return;
    }
    gl_.uniform4f(line_uniforms_.color, color.r, color.g, color.b, color.a);
    gl_.uniform1f(line_uniforms_.half_width_px, width_px / 2.0F);
    // The quads' winding depends on the segment's screen direction.
    gl_.disable(GL_CULL_FACE);
    gl_.draw_arrays(mode, range.first, range.count);
    gl_.enable(GL_CULL_FACE);
  }

  RenderSettings settings_;
  OffscreenContext context_;
  const GlFunctions& gl_;
  ShaderProgram surface_program_;
  ShaderProgram line_program_;
  SurfaceUniforms surface_uniforms_;
  LineUniforms line_uniforms_;
  VertexBuffer static_meshes_;
  VertexBuffer streamed_surfaces_;
  VertexBuffer streamed_lines_;
  std::vector<VertexRange> cube_faces_;
  VertexRange sphere_;
  Eigen::Matrix4f view_projection_ = Eigen::Matrix4f::Identity();
  // Reused every frame to avoid reallocating.
  std::vector<SurfaceVertex> surface_scratch_;
  std::vector<LineVertex> line_scratch_;
};

Renderer::Renderer(RenderSettings settings, std::unique_ptr<GlPlatform> platform)
    : impl_(std::make_unique<Impl>(std::move(settings), std::move(platform))) {}
Renderer::~Renderer() = default;
Renderer::Renderer(Renderer&&) noexcept = default;
Renderer& Renderer::operator=(Renderer&&) noexcept = default;

void Renderer::resize(int width, int height) { impl_->resize(width, height); }
int Renderer::width() const { return impl_->width(); }
int Renderer::height() const { return impl_->height(); }

Image Renderer::render(const DrawList& scene, const Camera& camera) {
  Image image;
  impl_->render(scene, camera, image);
  return image;
}

void Renderer::render(const DrawList& scene, const Camera& camera, Image& image) {
  impl_->render(scene, camera, image);
}

}  // namespace graspless::render
