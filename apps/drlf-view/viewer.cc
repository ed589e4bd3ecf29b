// drlf-view's entry point; the window and its parts are App's (app.h).

#include "viewer.h"

#include "app.h"

namespace drlf::viewer {

int RunViewer(const ViewerOptions& options) {
  App app(options);
  return app.Run();
}

}  // namespace drlf::viewer
