// drlf: the command line of the dynamically reparameterized light field renderer. One dispatcher;
// each subcommand lives in its own file (info.cc, render.cc, sweep.cc, ...); the flag groups they
// share are in cli_parse, flags_view and flags_output.
//
// Exit status: 0 on success, 1 for bad input (a file, a light field, a camera that does not exist)
// and failures, 2 for a command line that could not be understood. Every error is one line on
// stderr, "drlf: error: <message>", and leaves no partial output behind.

#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "cli_common.h"
#include "drlf/lightfield/cache.h"
#include "drlf/render/gl/gl_registry.h"
#include "drlf/util/atomic_file.h"
#include "drlf/util/error.h"
#include "drlf/util/log.h"
#include "drlf/util/parallel.h"
#include "drlf/util/progress.h"
#include "stderr_filter.h"

#ifndef DRLF_VERSION
#define DRLF_VERSION "unknown"
#endif

namespace {

// Prints the one-line error (newlines in library messages folded into spaces).
int Fail(const std::string& message, int status) {
  std::string line = message;
  for (char& c : line)
    if (c == '\n' || c == '\r') c = ' ';
  while (!line.empty() && line.back() == ' ') line.pop_back();
  std::fprintf(stderr, "drlf: error: %s\n", line.c_str());
  return status;
}

constexpr const char* kExamples = R"(Examples:
  drlf synth -o sample                               # write the built-in 16x16 sample light field
  drlf info sample                                   # cameras, calibration, suggested focus range
  drlf render sample -o out.png --focus-depth 40 --aperture disc --aperture-size 12
  drlf sweep sample -o stack --depths 15:120:24      # focal stack, sweep.gif and sweep.mp4
  drlf convert ../shared/data/hci-backgammon -o backgammon
  drlf depth ../shared/data/hci-backgammon -o backgammon.pfm   # depth from focus, with a PNG
  drlf epi sample --row 8 --v 120 -o epi.png --figure fig5-3.png   # a ray-space slice (Ch. 5)
  drlf bench sample                                  # frame times of the fast renderer, as JSON
  drlf integral sample -o print.png --lens hex300 --focus-depth 40   # integral photograph, 300 dpi
  drlf export-web sample -o sample-web                # a WebGL2 page that refocuses in a browser

Run `drlf <command> --help` for a command's flags and examples; docs/cli.md has the full guide.)";

}  // namespace

int main(int argc, char** argv) {
  using namespace drlf::cli;
  FilterLibraryNoise();                  // one error line, even when a decoder prints its own
  drlf::RemoveTemporariesOnInterrupt();  // Ctrl-C leaves no half-written file behind
  drlf::RegisterGlRenderers();           // gl and gl-accum join the renderer registry
  GlobalOptions& g = Globals();
  CLI::App app{
      "drlf renders new views of a light field with a movable focal surface and a variable "
      "synthetic aperture (dynamically reparameterized light fields, Isaksen, McMillan and "
      "Gortler 2000).",
      "drlf"};
  app.set_version_flag("--version", "drlf " DRLF_VERSION);
  app.require_subcommand(1, 1);
  app.fallthrough();
  app.footer(kExamples);
  auto* quiet =
      app.add_flag("-q,--quiet", g.quiet, "Print warnings and errors only; no progress bars");
  auto* verbose = app.add_flag("-v,--verbose", g.verbose, "Print debug output too");
  quiet->excludes(verbose);
  app.add_option("--threads", g.threads, "Worker threads (0: all cores)")
      ->type_name("N")
      ->default_str("0");
  app.add_flag("--force", g.force, "Overwrite existing output files and folders");

  std::vector<Command> commands = {
      // Light fields: describe, render, convert, and the built-in sample.
      AddInfoCommand(app),
      AddRenderCommand(app),
      AddSweepCommand(app),
      AddConvertCommand(app),
      AddSynthCommand(app),
      AddTruthCommand(app),
      AddBenchCommand(app),
      // Focus analysis (Section 4.3, Ch. 10): scores, depth from focus, auto-focus, radiance.
      AddScoresCommand(app),
      AddDepthCommand(app),
      AddEvaluateDepthCommand(app),
      AddAutofocusCommand(app),
      AddRadianceCommand(app),
      AddGhostingCommand(app),
      // Ray space (Ch. 5, 6, App. A).
      AddEpiCommand(app),
      AddFourierCommand(app),
      AddSpectrumCommand(app),
      AddRayDiagramCommand(app),
      // Autostereoscopic output (Ch. 8).
      AddIntegralCommand(app),
      AddIntegralViewCommand(app),
      AddQuiltCommand(app),
      AddLenticularCommand(app),
      // Sharing: a self-contained WebGL2 page.
      AddExportWebCommand(app),
      // Capture (Ch. 9).
      AddRectifyCommand(app),
      AddCaptureCorrectCommand(app),
      // The fields every front end reads (docs/view.md).
      AddSchemaCommand(app),
  };
  for (auto& c : commands) c.app->fallthrough();

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == static_cast<int>(CLI::ExitCodes::Success)) return app.exit(e);
    std::string hint = "drlf --help";
    for (const auto& c : commands)
      if (c.app->parsed()) hint = "drlf " + c.app->get_name() + " --help";
    return Fail(std::string(e.what()) + " (see " + hint + ")", 2);
  }

  try {
    g.num_threads = ParseInt("--threads", g.threads, 0, 4096);
    drlf::SetLogLevel(g.quiet     ? drlf::LogLevel::kQuiet
                      : g.verbose ? drlf::LogLevel::kVerbose
                                  : drlf::LogLevel::kNormal);
    if (g.quiet) drlf::Progress::SetEnabled(false);
    const drlf::ThreadLimit limit(g.num_threads);
    for (auto& c : commands)
      if (c.app->parsed()) c.run();
  } catch (const UsageError& e) {
    return Fail(e.what(), 2);
  } catch (const drlf::OutputExistsError& e) {
    // The library names the output; how to replace it is the command line's business.
    return Fail(std::string(e.what()) + " (pass --force to overwrite)", 1);
  } catch (const drlf::CacheVersionError& e) {
    return Fail(std::string(e.what()) + " (rewrite it with drlf convert --cache)", 1);
  } catch (const drlf::ParameterError& e) {
    // A library parameter, named by the flag that gives it.
    return Fail(InFlagTerms(e), 1);
  } catch (const drlf::InputError& e) {
    return Fail(e.what(), 1);
  } catch (const std::invalid_argument& e) {
    return Fail(e.what(), 1);
  } catch (const std::bad_alloc&) {
    return Fail("out of memory", 1);
  } catch (const std::exception& e) {
    return Fail(e.what(), 1);
  }
  return 0;
}
