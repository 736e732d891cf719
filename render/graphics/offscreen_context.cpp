#include "graphics/offscreen_context.h"

#include "common/output_path.h"

#include <GL/osmesa.h>

#include <cstdio>
#include <filesystem>
#include <mutex>
#include <stdexcept>
#include <vector>

#include <vtkCommand.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkImageData.h>
#include <vtkObjectFactory.h>
#include <vtkOutputWindow.h>
#include <vtkPNGWriter.h>
#include <vtkUnsignedCharArray.h>
#include <vtkWindowToImageFilter.h>

#include "common/error.h"

// GLEW (inside VTK) asks GLX for GL entry points; answer from OSMesa instead (see the header).
extern "C" {
void* glXGetProcAddressARB(const unsigned char* name) {
  return reinterpret_cast<void*>(OSMesaGetProcAddress(reinterpret_cast<const char*>(name)));
}
void* glXGetProcAddress(const unsigned char* name) { return glXGetProcAddressARB(name); }
}

namespace tumble {
namespace {

class FilteredOutputWindow : public vtkOutputWindow {
public:
  static FilteredOutputWindow* New();
  vtkTypeMacro(FilteredOutputWindow, vtkOutputWindow)
  void DisplayErrorText(const char* text) override { DisplayText(text); }
  void DisplayWarningText(const char* text) override { DisplayText(text); }
  void DisplayGenericWarningText(const char* text) override { DisplayText(text); }
  void DisplayDebugText(const char*) override {}
  void DisplayText(const char* text) override {
    if (!text) return;
    const std::string s(text);
    if (s.find("GLEW could not be initialized") != std::string::npos) return;
    std::fprintf(stderr, "%s", s.c_str());
    if (s.empty() || s.back() != '\n') std::fprintf(stderr, "\n");
  }
};
vtkStandardNewMacro(FilteredOutputWindow)

// VTK logs an object's errors unless the object observes ErrorEvent itself: the render window
// does, through this command, which drops GLEW's probe message and prints anything else.
class WindowErrorFilter : public vtkCommand {
public:
  static WindowErrorFilter* New() { return new WindowErrorFilter; }
  void Execute(vtkObject*, unsigned long, void* data) override {
    const char* text = static_cast<const char*>(data);
    if (!text || std::string(text).find("GLEW could not be initialized") != std::string::npos) return;
    std::fprintf(stderr, "tumble: VTK: %s\n", text);
  }
};

} // namespace

void install_vtk_output_filter() {
  static std::once_flag once;
  std::call_once(once, [] {
    vtkSmartPointer<FilteredOutputWindow> w = vtkSmartPointer<FilteredOutputWindow>::New();
    vtkOutputWindow::SetInstance(w);
  });
}

struct OffscreenContext::Impl {
  OSMesaContext context = nullptr;
  std::vector<unsigned char> buffer;
  int width = 0, height = 0;
  vtkSmartPointer<vtkGenericOpenGLRenderWindow> window;
};

OffscreenContext::OffscreenContext(int width, int height) : impl_(std::make_unique<Impl>()) {
  install_vtk_output_filter();
  impl_->width = width;
  impl_->height = height;
  const int attributes[] = {OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 24, OSMESA_STENCIL_BITS, 8,
                            OSMESA_PROFILE, OSMESA_CORE_PROFILE, OSMESA_CONTEXT_MAJOR_VERSION, 3,
                            OSMESA_CONTEXT_MINOR_VERSION, 2, 0};
  impl_->context = OSMesaCreateContextAttribs(attributes, nullptr);
  if (!impl_->context) throw std::runtime_error("cannot create an OSMesa OpenGL 3.2 context");
  impl_->buffer.assign(static_cast<std::size_t>(width) * height * 4, 0);
  if (!OSMesaMakeCurrent(impl_->context, impl_->buffer.data(), GL_UNSIGNED_BYTE, width, height))
    throw std::runtime_error("cannot make the OSMesa context current");
  impl_->window = vtkSmartPointer<vtkGenericOpenGLRenderWindow>::New();
  vtkGenericOpenGLRenderWindow* w = impl_->window;
  w->AddObserver(vtkCommand::ErrorEvent, vtkSmartPointer<WindowErrorFilter>::New());
  w->SetSize(width, height);
  w->SetOffScreenRendering(1);
  w->SetIsCurrent(true);
  w->SetReadyForRendering(true);
  w->SetForceMaximumHardwareLineWidth(1);
  w->SetMultiSamples(0);
  w->SetOwnContext(0);
}

OffscreenContext::~OffscreenContext() {
  if (impl_->window) {
    impl_->window->Finalize();
    impl_->window = nullptr;
  }
  if (impl_->context) OSMesaDestroyContext(impl_->context);
}

vtkGenericOpenGLRenderWindow* OffscreenContext::window() const { return impl_->window; }
int OffscreenContext::width() const { return impl_->width; }
int OffscreenContext::height() const { return impl_->height; }

vtkSmartPointer<vtkImageData> OffscreenContext::capture() {
  impl_->window->Render();
  auto grab = vtkSmartPointer<vtkWindowToImageFilter>::New();
  grab->SetInput(impl_->window);
  grab->SetInputBufferTypeToRGB();
  grab->ReadFrontBufferOff();
  grab->ShouldRerenderOff();
  grab->Update();
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->DeepCopy(grab->GetOutput());
  return image;
}

void write_png(vtkImageData* image, const std::string& path) { write_png_pending(image, path)->commit(); }

std::unique_ptr<AtomicOutput> write_png_pending(vtkImageData* image, const std::string& path) {
  const std::filesystem::path p(path);
  std::error_code ec;
  if (p.has_parent_path() && !std::filesystem::is_directory(p.parent_path(), ec))
    throw InputError(path + ": cannot write image (no such directory)");
  // Encoded in memory, then written whole through a temporary of our own (AtomicOutput): VTK
  // never opens a file by name, so no fixed name or planted link is written through.
  auto writer = vtkSmartPointer<vtkPNGWriter>::New();
  writer->WriteToMemoryOn();
  writer->SetInputData(image);
  writer->Write();
  vtkUnsignedCharArray* bytes = writer->GetResult();
  if (writer->GetErrorCode() != 0 || !bytes || bytes->GetNumberOfValues() == 0)
    throw InputError(path + ": cannot encode the image");
  auto file = std::make_unique<AtomicOutput>(path, replace_existing_outputs(), "", ".png");
  file->write(reinterpret_cast<const char*>(bytes->GetPointer(0)), static_cast<std::size_t>(bytes->GetNumberOfValues()), "image");
  file->close_file();
  return file;
}

} // namespace tumble
