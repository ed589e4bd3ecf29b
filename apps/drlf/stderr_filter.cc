#include "stderr_filter.h"

#include <fcntl.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <string>
#include <string_view>
#include <thread>

namespace drlf::cli {
namespace {

constexpr std::array<std::string_view, 2> kDropped = {"libpng error: ", "libpng warning: "};

int real_stderr = -1;
std::thread forwarder;
std::once_flag stopped;

void WriteAll(int fd, const char* p, size_t n) {
  while (n > 0) {
    const ssize_t w = ::write(fd, p, n);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) return;
    p += w;
    n -= static_cast<size_t>(w);
  }
}

// Forwards bytes from `in` to real_stderr, line by line decisions made on each line's start.
void Forward(int in) {
  enum class Mode { kLineStart, kPass, kDrop } mode = Mode::kLineStart;
  std::string pending;  // the start of a line that may still become a dropped prefix
  char buf[4096];
  for (;;) {
    const ssize_t n = ::read(in, buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    std::string out;
    for (ssize_t i = 0; i < n; ++i) {
      const char c = buf[i];
      switch (mode) {
        case Mode::kLineStart: {
          pending.push_back(c);
          bool may_drop = false;
          for (std::string_view d : kDropped) {
            if (pending.size() <= d.size() && d.substr(0, pending.size()) == pending) {
              may_drop = true;
              if (pending.size() == d.size()) {
                mode = Mode::kDrop;
                pending.clear();
              }
            }
          }
          if (!may_drop) {
            out += pending;
            pending.clear();
            mode = c == '\n' ? Mode::kLineStart : Mode::kPass;
          }
          break;
        }
        case Mode::kPass:
          out.push_back(c);
          if (c == '\n') mode = Mode::kLineStart;
          break;
        case Mode::kDrop:
          if (c == '\n') mode = Mode::kLineStart;
          break;
      }
    }
    WriteAll(real_stderr, out.data(), out.size());
  }
  WriteAll(real_stderr, pending.data(), pending.size());
  ::close(in);
}

}  // namespace

void FilterLibraryNoise() {
  if (real_stderr >= 0 || ::fcntl(STDERR_FILENO, F_GETFD) < 0) return;
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) return;
  real_stderr = ::fcntl(STDERR_FILENO, F_DUPFD_CLOEXEC, 3);
  if (real_stderr < 0 || ::dup2(fds[1], STDERR_FILENO) < 0) {
    ::close(fds[0]);
    ::close(fds[1]);
    real_stderr = -1;
    return;
  }
  ::close(fds[1]);
  forwarder = std::thread(Forward, fds[0]);
  std::atexit(StopFilteringLibraryNoise);
}

void StopFilteringLibraryNoise() {
  if (real_stderr < 0) return;
  std::call_once(stopped, [] {
    std::fflush(stderr);
    // Put the real stderr back: the pipe's last write end closes, the forwarder drains and ends.
    ::dup2(real_stderr, STDERR_FILENO);
    if (forwarder.joinable()) forwarder.join();
  });
}

}  // namespace drlf::cli
