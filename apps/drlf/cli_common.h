#pragma once
// Shared pieces of the drlf command line: global flags, the subcommand registry, output folders,
// interrupts and the loader flags every subcommand that reads a light field takes. The flag groups
// live beside it: cli_parse.h (strict parsing of values), cli_errors.h (how errors are reported),
// flags_view.h (camera, focus, aperture, excluded views, renderer, view files) and flags_output.h
// (output images and their encoding). Each subcommand lives in its own file and registers itself
// with the dispatcher (main.cc) through an Add*Command function.

#include <CLI/CLI.hpp>

#include <array>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "cli_errors.h"
#include "cli_parse.h"
#include "drlf/aperture/aperture.h"
#include "drlf/focal/focal_surface.h"
#include "drlf/image/image_io.h"
#include "drlf/lightfield/focus_range.h"
#include "drlf/lightfield/lightfield.h"
#include "drlf/lightfield/loaders.h"
#include "drlf/math/format.h"
#include "drlf/render/desired_camera.h"
#include "drlf/render/render.h"
#include "drlf/util/error.h"
#include "drlf/util/staged_folder.h"

namespace drlf::cli {

namespace fs = std::filesystem;

// Flags of the top-level command, valid before or after the subcommand name.
struct GlobalOptions {
  bool quiet = false;
  bool verbose = false;
  bool force = false;         // allow replacing existing outputs
  std::string threads = "0";  // 0: all cores
  int num_threads = 0;        // parsed threads
};
GlobalOptions& Globals();

// A subcommand: its CLI11 node and what to run once the command line is parsed.
struct Command {
  CLI::App* app = nullptr;
  std::function<void()> run;
};

Command AddInfoCommand(CLI::App& parent);
Command AddRenderCommand(CLI::App& parent);
Command AddTruthCommand(CLI::App& parent);
Command AddSweepCommand(CLI::App& parent);
Command AddConvertCommand(CLI::App& parent);
Command AddSynthCommand(CLI::App& parent);
Command AddScoresCommand(CLI::App& parent);
Command AddDepthCommand(CLI::App& parent);
Command AddEvaluateDepthCommand(CLI::App& parent);
Command AddAutofocusCommand(CLI::App& parent);
Command AddRadianceCommand(CLI::App& parent);
Command AddGhostingCommand(CLI::App& parent);
Command AddEpiCommand(CLI::App& parent);
Command AddFourierCommand(CLI::App& parent);
Command AddSpectrumCommand(CLI::App& parent);
Command AddRayDiagramCommand(CLI::App& parent);
Command AddRectifyCommand(CLI::App& parent);
Command AddCaptureCorrectCommand(CLI::App& parent);
Command AddBenchCommand(CLI::App& parent);
Command AddIntegralCommand(CLI::App& parent);
Command AddIntegralViewCommand(CLI::App& parent);
Command AddQuiltCommand(CLI::App& parent);
Command AddLenticularCommand(CLI::App& parent);
Command AddExportWebCommand(CLI::App& parent);
Command AddSchemaCommand(CLI::App& parent);

// ---- Paths and outputs.

// The light field argument must exist (InputError naming it otherwise).
void RequireExists(const fs::path& path, const std::string& what);
// Output folders are written through drlf::StagedFolder (util/staged_folder.h); with --force an
// existing folder is replaced. Check early (before long work) with
// CheckOutputFolder(dir, OutputFolderPolicy()).
FolderPolicy OutputFolderPolicy();
// Options for writing an output file: an existing one is replaced only with --force.
WriteOptions OutputImageOptions();

// From now on SIGINT and SIGTERM only set a flag that long loops poll with Interrupted(), so they
// can stop cleanly and remove what they staged. Used by `sweep`.
void CatchInterrupts();
bool Interrupted();

// ---- Registering flags: the patterns every subcommand repeats.

// The positional light field argument LF (required), into *input.
inline constexpr const char* kLightFieldHelp = "Light field folder or lightfield.json";
CLI::Option* AddLightFieldArgument(CLI::App* app, std::string* input,
                                   const std::string& help = kLightFieldHelp);
// -o,--output (required), shown in the help as type_name.
CLI::Option* AddOutputOption(CLI::App* app, std::string* output, const std::string& help,
                             const std::string& type_name);
// An option with a value, shown in the help as type_name with its default: what *value holds now.
CLI::Option* AddValueOption(CLI::App* app, const std::string& name, std::string* value,
                            const std::string& help, const std::string& type_name);

// A new subcommand of parent and the options its flags write into, shared with its run function.
// Every Add*Command opens with it:
//   auto [app, opt] = NewSubcommand<XOptions>(parent, "x", "What x does");
//   ... flags into opt ...
//   return {app, [opt] { RunX(*opt); }};
template <typename Options>
struct NewCommand {
  CLI::App* app;
  std::shared_ptr<Options> opt;
};
template <typename Options>
NewCommand<Options> NewSubcommand(CLI::App& parent, const std::string& name,
                                  const std::string& description) {
  return {parent.add_subcommand(name, description), std::make_shared<Options>()};
}
// The same for a subcommand that reads a light field: its first argument is LF, into opt->input.
template <typename Options>
NewCommand<Options> NewLightFieldSubcommand(CLI::App& parent, const std::string& name,
                                            const std::string& description,
                                            const std::string& lf_help = kLightFieldHelp) {
  NewCommand<Options> c = NewSubcommand<Options>(parent, name, description);
  AddLightFieldArgument(c.app, &c.opt->input, lf_help);
  return c;
}

// ---- Loading.

struct LoaderFlags {
  std::string format = "auto";
  std::string grid;       // "ROWSxCOLS"
  std::string pattern;    // glob for plain grids
  std::string data_fov;   // pose lists: the data cameras' field of view, degrees
  std::string downscale;  // LLFF: images_K
  void Add(CLI::App* app);
  LoadOptions Resolve() const;  // UsageError for bad values
};
// Loads the light field at path with the loader flags (InputError naming it when absent).
LightField LoadInput(const std::string& path, const LoaderFlags& flags);

}  // namespace drlf::cli
