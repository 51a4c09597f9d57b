// OSMesa's header pulls in the legacy <GL/gl.h>, which must not meet <GL/glcorearb.h>; this is the
// only file that includes it.
#include <GL/osmesa.h>

#include <array>
#include <cstddef>
#include <stdexcept>
#include <vector>

#include "graspless/render/gl_platform.hpp"

namespace graspless::render {
namespace {

class OsMesaPlatform final : public GlPlatform {
 public:
  OsMesaPlatform() {
    // clang-format off
    const std::array<int, 13> attributes{
        OSMESA_FORMAT, OSMESA_RGBA,
        OSMESA_DEPTH_BITS, 0,  // drawing goes to our own FBOs; the default buffer is a stub
        OSMESA_PROFILE, OSMESA_CORE_PROFILE,
        OSMESA_CONTEXT_MAJOR_VERSION, 3,
        OSMESA_CONTEXT_MINOR_VERSION, 3,
        0, 0, 0};
    // clang-format on
    context_ = OSMesaCreateContextAttribs(attributes.data(), nullptr);
    if (context_ == nullptr) {
      throw std::runtime_error(
          "OSMesa could not create an OpenGL 3.3 core-profile context (is libosmesa6 from Mesa "
          "installed, and is the binary linked without -lGL?)");
    }
    make_current();
  }

  ~OsMesaPlatform() override {
    // Unbinding first lets Mesa release the framebuffer it made for the stub buffer.
    if (OSMesaGetCurrentContext() == context_) {
      OSMesaMakeCurrent(nullptr, nullptr, GL_UNSIGNED_BYTE, 0, 0);
    }
    OSMesaDestroyContext(context_);
  }

  void make_current() override {
    if (OSMesaMakeCurrent(context_, stub_buffer_.data(), GL_UNSIGNED_BYTE, kStubSize, kStubSize) ==
        GL_FALSE) {
      throw std::runtime_error("OSMesaMakeCurrent failed");
    }
  }

  Proc proc_address(const char* name) const override { return OSMesaGetProcAddress(name); }

  std::string description() const override { return "OSMesa"; }

 private:
  static constexpr int kStubSize = 4;
  OSMesaContext context_ = nullptr;
  std::vector<unsigned char> stub_buffer_ =
      std::vector<unsigned char>(std::size_t{kStubSize} * kStubSize * 4);
};

}  // namespace

std::unique_ptr<GlPlatform> make_osmesa_platform() { return std::make_unique<OsMesaPlatform>(); }

}  // namespace graspless::render

#if defined(__SANITIZE_ADDRESS__)
// Mesa's OSMesa (22.3) leaks a few hundred bytes per context even for a bare create and destroy;
// it is not ours to fix, and sanitizer runs of every program that renders must stay clean.
// LeakSanitizer reads this hook at start-up; it is compiled only into sanitizer builds.
extern "C" const char* __lsan_default_suppressions() {  // NOLINT(bugprone-reserved-identifier)
  return "leak:libOSMesa.so\n";
}
#endif
