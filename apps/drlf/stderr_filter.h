#pragma once
// One error line, even when a decoder prints its own. libpng's default error handler (OpenImageIO
// installs none) prints "libpng error: IDAT: Read error: hit end of file" on stderr before
// OpenImageIO reports the same failure, which drlf's one-line message already quotes.
// FilterLibraryNoise() puts a pipe in front of stderr (file descriptor 2, so every writer is
// covered) and forwards what arrives to the real stderr as it arrives (progress bars keep
// updating), dropping whole lines that start with "libpng error: " or "libpng warning: ".

namespace drlf::cli {

// Installs the filter once; a no-op when stderr is not open. The filter drains at exit (atexit),
// or earlier with StopFilteringLibraryNoise().
void FilterLibraryNoise();
void StopFilteringLibraryNoise();

}  // namespace drlf::cli
