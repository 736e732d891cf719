#pragma once
// Headless OpenGL for VTK: an OSMesa context (Mesa's software renderer, llvmpipe) made current on
// our own buffer, handed to a vtkGenericOpenGLRenderWindow. No X server and no DISPLAY needed.
//
// Why it works this way: Debian's VTK 9.1 is built for X only (VTK_OPENGL_HAS_OSMESA is off),
// and its GLEW resolves GL entry points with glXGetProcAddressARB. offscreen_context.cpp defines
// glXGetProcAddressARB and glXGetProcAddress to return OSMesaGetProcAddress(name), so GLEW loads
// them from OSMesa; GLEW then logs a harmless "GLEW could not be initialized" (it probes GLX),
// which our VTK output window drops so that it never reaches the user.
#include <memory>
#include <string>

#include <vtkSmartPointer.h>

class vtkGenericOpenGLRenderWindow;
class vtkImageData;

namespace tumble {
class AtomicOutput;

class OffscreenContext {
public:
  OffscreenContext(int width, int height); // throws std::runtime_error when OSMesa fails
  ~OffscreenContext();
  OffscreenContext(const OffscreenContext&) = delete;
  OffscreenContext& operator=(const OffscreenContext&) = delete;

  vtkGenericOpenGLRenderWindow* window() const;
  int width() const;
  int height() const;
  // Renders the window and returns its pixels (RGB).
  vtkSmartPointer<vtkImageData> capture();

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Writes an image as PNG; throws InputError naming the path when it cannot be written.
void write_png(vtkImageData* image, const std::string& path);
// The same, written whole beside `path` but not yet in its place: commit() publishes it, and
// destroyed uncommitted it is removed (a sequence of images is all or nothing).
std::unique_ptr<AtomicOutput> write_png_pending(vtkImageData* image, const std::string& path);

// Installs (once) the VTK output window that drops GLEW's probe message and prints the rest.
void install_vtk_output_filter();

} // namespace tumble
