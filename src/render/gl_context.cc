#include "src/render/gl_context.h"

#include <dlfcn.h>

#include <stdexcept>
#include <string>
#include <type_traits>

namespace tacsim::render {
namespace {

// libOSMesa is opened on first use, not linked: it pulls in libLLVM, whose load-time relocations
// cost every `tacsim` process (runs that draw nothing included) tens of milliseconds. RTLD_GLOBAL
// so that MuJoCo's own GL loader (which looks the loaded GL library up among the process's
// libraries) finds OSMesaGetProcAddress, as it would if the library were linked.
struct OsMesaApi {
  decltype(&OSMesaCreateContextExt) create = nullptr;
  decltype(&OSMesaDestroyContext) destroy = nullptr;
  decltype(&OSMesaGetCurrentContext) current = nullptr;
  decltype(&OSMesaMakeCurrent) make_current = nullptr;
  std::string error;  // why it cannot be used; empty when it can
};

const OsMesaApi& Api() {
  static const OsMesaApi api = [] {
    OsMesaApi a;
    void* lib = nullptr;
    for (const char* name : {"libOSMesa.so.8", "libOSMesa.so"}) {
      lib = dlopen(name, RTLD_NOW | RTLD_GLOBAL);
      if (lib != nullptr) break;
    }
    if (lib == nullptr) {
      const char* why = dlerror();
      a.error = std::string("cannot load libOSMesa.so.8 (Debian package libosmesa6): ") + (why ? why : "not found");
      return a;
    }
    auto get = [&](auto* fn, const char* symbol) {
      *fn = reinterpret_cast<std::remove_pointer_t<decltype(fn)>>(dlsym(lib, symbol));
      if (*fn == nullptr && a.error.empty()) a.error = std::string("libOSMesa has no ") + symbol;
    };
    get(&a.create, "OSMesaCreateContextExt");
    get(&a.destroy, "OSMesaDestroyContext");
    get(&a.current, "OSMesaGetCurrentContext");
    get(&a.make_current, "OSMesaMakeCurrent");
    return a;  // the library stays loaded for the process's lifetime
  }();
  return api;
}

}  // namespace

OsMesaContext::OsMesaContext(int width_px, int height_px)
    : buffer_(static_cast<size_t>(width_px) * height_px * 4),
      width_px_(width_px), height_px_(height_px) {
  const OsMesaApi& gl = Api();
  if (!gl.error.empty()) throw std::runtime_error(gl.error);
  // OSMesaCreateContextExt(format, depthBits, stencilBits, accumBits, sharelist) (osmesa.h).
  context_ = gl.create(OSMESA_RGBA, 24, 8, 0, nullptr);
  if (context_ == nullptr) throw std::runtime_error("OSMesaCreateContextExt failed");
  MakeCurrent();
}

OsMesaContext::~OsMesaContext() {
  if (context_ != nullptr) Api().destroy(context_);
}

void OsMesaContext::MakeCurrent() {
  const OsMesaApi& gl = Api();
  if (gl.current() == context_) return;
  if (!gl.make_current(context_, buffer_.data(), GL_UNSIGNED_BYTE, width_px_, height_px_)) {
    throw std::runtime_error("OSMesaMakeCurrent failed");
  }
}

}  // namespace tacsim::render
