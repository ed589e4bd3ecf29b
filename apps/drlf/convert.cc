// drlf convert LF -o DIR: rewrite any supported light field as drlf's own folder format.

#include <memory>

#include "cli_common.h"
#include "drlf/lightfield/cache.h"
#include "drlf/util/atomic_file.h"
#include "drlf/util/log.h"

namespace drlf::cli {
namespace {

struct ConvertOptions {
  std::string input, output;
  bool cache = false;
  LoaderFlags loader;
};

bool EndsWithCacheExtension(const std::string& path) {
  return fs::path(path).extension() == kCacheExtension;
}

void RunConvert(ConvertOptions& opt) {
  if (EndsWithCacheExtension(opt.output)) {
    // Only the decoded cache.
    const fs::path out(opt.output);
    CheckWritable(out, Globals().force);
    const LightField lf = LoadInput(opt.input, opt.loader);
    WriteLightFieldCache(lf, out, Globals().force);
    DRLF_LOG_INFO("wrote {} decoded views ({}x{}, {:.1f} MB) to {}", lf.size(), lf.width(),
                  lf.height(), lf.MemoryBytes() / 1e6, opt.output);
    return;
  }
  CheckOutputFolder(opt.output, OutputFolderPolicy());
  const LightField lf = LoadInput(opt.input, opt.loader);
  // The library writer is atomic itself; staging beside the target also makes --force replace an
  // old folder only once the new one is complete.
  StagedFolder staged(opt.output, OutputFolderPolicy());
  WriteManifestFolder(lf, staged.path(), /*overwrite=*/false);
  if (opt.cache) WriteLightFieldCache(lf, staged.path() / kCacheFileName);
  staged.Commit();
  DRLF_LOG_INFO("wrote {} views ({}x{}) and lightfield.json to {}", lf.size(), lf.width(),
                lf.height(), opt.output);
}

}  // namespace

Command AddConvertCommand(CLI::App& parent) {
  auto [app, opt] = NewLightFieldSubcommand<ConvertOptions>(
      parent, "convert",
      "Rewrite a light field as a drlf folder (lightfield.json + views/view_RR_CC.png)");
  AddOutputOption(app, &opt->output, "Output folder (must not exist, unless --force)", "DIR");
  app->add_flag("--cache", opt->cache,
                "Also write DIR/lightfield.drlfcache, the decoded views memory-mapped on the next "
                "open (many times faster than decoding; drlf opens it instead of the images)");
  opt->loader.Add(app);
  app->footer(
      R"(The drlf folder stores every camera's 3x4 projection, so a converted set loads without guessing.
With --cache, or an -o ending in .drlfcache (the cache alone), the decoded 8-bit views are stored
as one memory-mapped file: reopening takes a fraction of decoding, and views are paged in only
as the renderer reads them, so sets larger than RAM still render.

Examples:
  drlf convert ../shared/data/stanford-lego-knights-17x17 -o knights
  drlf convert views/ --format grid --grid 16x16 --pattern 'lowtoys*.png' -o toys
  drlf convert ../shared/data/hci-backgammon -o backgammon --cache
  drlf convert ../shared/data/stanford-lego-knights-17x17 -o knights.drlfcache
  drlf render knights.drlfcache -o knights.png --focus-disparity 1 --aperture disc --aperture-size 8
  drlf info toys)");
  return {app, [opt = opt] { RunConvert(*opt); }};
}

}  // namespace drlf::cli
