// zsweep::Renderer: owns the preprocessed mesh, the transfer function, the
// camera and the framebuffer, and runs the sweep of sweep.cpp.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <new>
#include <stdexcept>
#include <string>

#include "integrate/integrate.h"
#include "mesh/mesh.h"
#include "sweep/sweep.h"
#include "sweep/view.h"
#include "zsweep/limits.h"
#include "zsweep/zsweep.h"

namespace zsweep {

struct Renderer::Impl {
  Mesh mesh;
  bool has_mesh = false;
  TFTable tf;
  bool has_tf = false;
  Camera camera;
  bool has_camera = false;
  RenderOptions options;
  Sweep sweep;
  RenderStats stats;
  LoadReport report;
};

namespace {

// An orthographic pixel must stay resolvable against the mesh's coordinates:
// one of 1e-12 of the mesh size (or finer) is not. view.eye is the near eye
// here (nearOrthographicEye), so a far eye is no reason to refuse.
Status checkResolvable(const Mesh& m, const Camera& cam, const View& view) {
  if (view.perspective) return Status::success();
  double ext = 0;
  for (int k = 0; k < 3; ++k) ext = std::max(ext, m.bounds[2 * k + 1] - m.bounds[2 * k]);
  double far = 0;
  for (int k = 0; k < 3; ++k)
    far = std::max({far, std::fabs(m.bounds[2 * k]), std::fabs(m.bounds[2 * k + 1]), std::fabs(view.eye[k])});
  if (1.0 / view.scale < limits::minOrthoPixel * std::max(ext, 1e-15 * far))
    return Status::error(StatusCode::InvalidCamera, "orthographic height " + fmtG(cam.height) +
                                                        " makes a pixel smaller than " + fmtG(limits::minOrthoPixel) +
                                                        " of the mesh size " + fmtG(ext) + "; make the height larger");
  return Status::success();
}

}  // namespace

Renderer::Renderer() : impl_(new Impl) {}
Renderer::~Renderer() = default;

Status Renderer::setMesh(const MeshInput& in, LoadReport* report) {
  Mesh m;
  LoadReport rep;
  Status st = buildMesh(in, &m, &rep);
  if (!st.ok()) return st;
  impl_->mesh = std::move(m);
  impl_->report = rep;
  impl_->has_mesh = true;
  impl_->sweep.meshChanged();
  impl_->stats.preprocess_ms = rep.preprocess_ms;
  if (report) *report = rep;
  return Status::success();
}

Status Renderer::setTransferFunction(const TransferFunction& tf) {
  TFTable t;
  Status st = TFTable::build(tf, &t);
  if (!st.ok()) return st;
  impl_->tf = std::move(t);
  impl_->has_tf = true;
  impl_->sweep.transferFunctionChanged();
  return Status::success();
}

Status Renderer::setCamera(const Camera& camera) {
  View v;
  Status st = makeView(camera, impl_->options.width, impl_->options.height, &v);
  if (!st.ok()) return st;
  impl_->camera = camera;
  impl_->has_camera = true;
  return Status::success();
}

Status Renderer::setOptions(const RenderOptions& o) {
  auto bad = [](std::string m) { return Status::error(StatusCode::InvalidArgument, std::move(m)); };
  if (o.width < 1 || o.height < 1 || o.width > kMaxImageSize || o.height > kMaxImageSize)
    return bad("image size must be between 1 and " + std::to_string(kMaxImageSize) + " pixels per side");
  if (o.integrator != Integrator::Exact && o.integrator != Integrator::Paper && int(o.integrator) != 2)
    return bad("unknown integrator " + std::to_string(int(o.integrator)));
  for (double b : o.background)
    if (!(b >= 0 && b <= 1)) return bad("background components must be in [0, 1]");
  if (o.initial_k < 1 || o.initial_k > limits::maxInitialK)
    return bad("initial K must be between 1 and " + fmtG(limits::maxInitialK));
  if (o.threads < 1 || o.threads > limits::maxThreads)
    return bad("threads must be between 1 and " + fmtG(limits::maxThreads));
  if (!(o.memory_budget_bytes >= 0)) return bad("memory budget must be a non-negative number of bytes");
  impl_->options = o;
  return Status::success();
}

Status Renderer::render() {
  Impl& I = *impl_;
  if (!I.has_mesh) return Status::error(StatusCode::NoMesh, "no mesh has been set");
  if (!I.has_tf) return Status::error(StatusCode::InvalidTransferFunction, "no transfer function has been set");
  if (!I.has_camera) return Status::error(StatusCode::InvalidCamera, "no camera has been set");
  View view;
  Status st = makeView(I.camera, I.options.width, I.options.height, &view);
  if (!st.ok()) return st;
  nearOrthographicEye(I.mesh.bounds, &view);
  st = checkResolvable(I.mesh, I.camera, view);
  if (!st.ok()) return st;
  if (I.options.memory_budget_bytes > 0) {
    const double need = Sweep::estimateFrameBytes(I.mesh, I.options) + double(I.mesh.memoryBytes());
    const double b = I.options.memory_budget_bytes;
    const std::string budget =
        b >= 1048576 ? std::to_string(int64_t(b / 1048576)) + " MiB" : std::to_string(int64_t(b)) + " bytes";
    if (need > b)
      return Status::error(StatusCode::OutOfMemory,
                           "a " + std::to_string(I.options.width) + "x" + std::to_string(I.options.height) +
                               " render of this mesh needs about " + std::to_string(int64_t(need / 1048576)) +
                               " MiB, more than the memory budget of " + budget +
                               "; use a smaller image or a larger budget");
  }
  {
    // A framebuffer beyond the address space (32-bit WASM) fails before any
    // allocation, so a refused size leaves no half-grown buffer behind.
    const double floats = 4.0 * double(I.options.width) * double(I.options.height);
    if (floats > double(std::vector<float>().max_size()))
      return Status::error(StatusCode::OutOfMemory,
                           "a " + std::to_string(I.options.width) + "x" + std::to_string(I.options.height) +
                               " image needs more memory for its framebuffers than this build can address; "
                               "use a smaller image");
  }
  RenderStats s;
  s.preprocess_ms = I.report.preprocess_ms;
  auto t0 = std::chrono::steady_clock::now();
#if defined(__cpp_exceptions)
  const auto outOfMemory = [&] {
    I.sweep.releaseFrame();
    return Status::error(StatusCode::OutOfMemory, "not enough memory to render a " + std::to_string(I.options.width) +
                                                      "x" + std::to_string(I.options.height) + " image of this mesh");
  };
  try {
    I.sweep.render(I.mesh, I.tf, view, I.options, &s);
  } catch (const std::bad_alloc&) {
    return outOfMemory();
  } catch (const std::length_error&) {  // a vector beyond the address space
    return outOfMemory();
  }
#else
  I.sweep.render(I.mesh, I.tf, view, I.options, &s);
#endif
  s.render_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  s.cells_total = I.mesh.numCells();
  s.cells_kept = I.mesh.kept.size();
  s.peak_memory_bytes += I.mesh.memoryBytes();
  I.stats = s;
  return Status::success();
}

double Renderer::estimateRenderMemory() const {
  if (!impl_->has_mesh) return 0;
  return Sweep::estimateFrameBytes(impl_->mesh, impl_->options) + double(impl_->mesh.memoryBytes());
}

const uint8_t* Renderer::rgba8() const { return impl_->sweep.rgba8(); }
const float* Renderer::rgbaFloat() const { return impl_->sweep.rgbaFloat(); }
int Renderer::width() const { return impl_->sweep.width(); }
int Renderer::height() const { return impl_->sweep.height(); }
const RenderStats& Renderer::stats() const { return impl_->stats; }

}  // namespace zsweep
