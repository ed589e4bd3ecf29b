#include "drlf/util/atomic_file.h"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>

#include <algorithm>
#include <fstream>
#include <stdexcept>
#include <vector>

#include <fmt/format.h>

#include "drlf/testing/testing.h"
#include "drlf/util/error.h"

namespace drlf {
namespace {
namespace fs = std::filesystem;

// The names in a folder, sorted: what a failure must leave untouched.
std::vector<std::string> Listing(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

void Write(const fs::path& p, const std::string& text) {
  std::ofstream(p, std::ios::binary) << text;
}

// Expects out to read `text` and to be all there is in its folder.
void ExpectAlone(const fs::path& out, const std::string& text) {
  EXPECT_EQ(testing::ReadTextFile(out), text);
  EXPECT_EQ(Listing(out.parent_path()), std::vector<std::string>{out.filename().string()});
}

TEST(AtomicFile, TargetAppearsOnlyOnCommit) {
  testing::TempDir dir;
  const fs::path out = dir.path() / "out.png";
  {
    AtomicFile file(out, /*overwrite=*/false);
    // A hidden sibling in the same folder, keeping the extension (writers pick the format by it).
    const fs::path& tmp = file.temp_path();
    EXPECT_EQ(tmp.parent_path(), out.parent_path());
    EXPECT_EQ(tmp.extension(), ".png");
    EXPECT_EQ(tmp.filename().string().rfind(".out.drlf-tmp-", 0), 0u) << tmp;
    Write(tmp, "new");
    EXPECT_FALSE(fs::exists(out));
    file.Commit();
    EXPECT_EQ(testing::ReadTextFile(out), "new");
  }
  EXPECT_EQ(Listing(dir.path()), std::vector<std::string>{"out.png"});
}

TEST(AtomicFile, TemporaryNamesAreUnique) {
  testing::TempDir dir;
  const AtomicFile a(dir.path() / "x.txt", false), b(dir.path() / "x.txt", false);
  EXPECT_NE(a.temp_path(), b.temp_path());
  EXPECT_NE(TemporarySibling(dir.path() / "x.txt"), TemporarySibling(dir.path() / "x.txt"));
}

TEST(AtomicFile, ExceptionBeforeCommitLeavesNothing) {
  testing::TempDir dir;
  try {
    AtomicFile file(dir.path() / "out.txt", false);
    Write(file.temp_path(), "half of it");
    ASSERT_TRUE(fs::exists(file.temp_path()));
    throw std::runtime_error("failure half way");
  } catch (const std::runtime_error&) {
  }
  EXPECT_TRUE(Listing(dir.path()).empty());
  // The same for a return before Commit.
  {
    AtomicFile file(dir.path() / "out.txt", false);
    Write(file.temp_path(), "abandoned");
  }
  EXPECT_TRUE(Listing(dir.path()).empty());
}

TEST(AtomicFile, RefusesAnExistingTargetAndLeavesItIntact) {
  testing::TempDir dir;
  const fs::path out = dir.path() / "out.txt";
  Write(out, "precious");
  try {
    AtomicFile file(out, false);
    FAIL() << "expected OutputExistsError";
  } catch (const OutputExistsError& e) {
    EXPECT_EQ(e.path(), out);
    EXPECT_EQ(std::string(e.what()), out.string() + ": already exists");  // no CLI flag in it
  }
  EXPECT_THROW(CheckWritable(out, false), OutputExistsError);
  EXPECT_THROW(WriteFileAtomically(out, "new", false), OutputExistsError);
  ExpectAlone(out, "precious");
  // With overwrite it is replaced.
  CheckWritable(out, true);
  WriteFileAtomically(out, "new", true);
  ExpectAlone(out, "new");
}

TEST(AtomicFile, ATargetThatAppearsMeanwhileIsNotClobbered) {
  testing::TempDir dir;
  const fs::path out = dir.path() / "out.txt";
  {
    AtomicFile file(out, false);
    Write(file.temp_path(), "mine");
    Write(out, "someone else's");  // appears after the constructor's check
    EXPECT_THROW(file.Commit(), OutputExistsError);
  }
  ExpectAlone(out, "someone else's");
  // With overwrite the commit replaces it.
  {
    AtomicFile file(out, true);
    Write(file.temp_path(), "mine");
    file.Commit();
  }
  ExpectAlone(out, "mine");
}

TEST(AtomicFile, CommitWithoutWritingIsAnInputError) {
  testing::TempDir dir;
  AtomicFile file(dir.path() / "out.txt", false);
  EXPECT_THROW(file.Commit(), InputError);
  EXPECT_TRUE(Listing(dir.path()).empty());
}

TEST(AtomicFile, AFolderThatIsNotADirectoryLeavesNothing) {
  testing::TempDir dir;
  const fs::path plain = dir.path() / "plain";
  Write(plain, "a file, not a folder");
  try {
    WriteFileAtomically(plain / "out.txt", "x", true);
    FAIL() << "expected InputError";
  } catch (const OutputExistsError&) {
    FAIL() << "not an existing output";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind((plain / "out.txt").string() + ": ", 0), 0u) << e.what();
  }
  EXPECT_THROW(WriteFileAtomically(dir.path() / "missing" / "out.txt", "x", true), InputError);
  // A folder where the file should go is refused too, even with overwrite.
  fs::create_directory(dir.path() / "sub");
  EXPECT_THROW(WriteFileAtomically(dir.path() / "sub", "x", true), InputError);
  EXPECT_TRUE(fs::is_empty(dir.path() / "sub"));
  EXPECT_EQ(Listing(dir.path()), (std::vector<std::string>{"plain", "sub"}));
}

TEST(AtomicFile, AFailingWriteIntoAReadOnlyFolderLeavesNothing) {
  if (::geteuid() == 0) GTEST_SKIP() << "root ignores folder permissions";
  testing::TempDir dir;
  const fs::path ro = dir.path() / "ro";
  fs::create_directory(ro);
  fs::permissions(ro, fs::perms::owner_read | fs::perms::owner_exec);
  EXPECT_THROW(WriteFileAtomically(ro / "out.txt", "x", false), InputError);
  fs::permissions(ro, fs::perms::owner_all);
  EXPECT_TRUE(Listing(ro).empty());
}

TEST(AtomicFile, CommitAllIsAllOrNothingForExistingTargets) {
  testing::TempDir dir;
  const fs::path a = dir.path() / "a.txt", b = dir.path() / "b.txt";
  {
    std::vector<AtomicFile> files;
    files.emplace_back(a, false);
    files.emplace_back(b, false);  // moves the first: its temporary stays its own
    for (const AtomicFile& f : files) Write(f.temp_path(), f.target().filename().string());
    Write(b, "already there");
    EXPECT_THROW(CommitAll(files), OutputExistsError);
    EXPECT_FALSE(fs::exists(a));  // not even the first was placed
  }
  EXPECT_EQ(testing::ReadTextFile(b), "already there");
  EXPECT_EQ(Listing(dir.path()), std::vector<std::string>{"b.txt"});
  {
    std::vector<AtomicFile> files;
    files.emplace_back(a, false);
    files.emplace_back(b, true);
    for (const AtomicFile& f : files) Write(f.temp_path(), f.target().filename().string());
    CommitAll(files);
  }
  EXPECT_EQ(testing::ReadTextFile(a), "a.txt");
  EXPECT_EQ(testing::ReadTextFile(b), "b.txt");
  EXPECT_EQ(Listing(dir.path()), (std::vector<std::string>{"a.txt", "b.txt"}));
}

TEST(AtomicFile, MessagesNameTheTargetNotTheTemporary) {
  testing::TempDir dir;
  const AtomicFile file(dir.path() / "out.png", false);
  const std::string msg = "could not open \"" + file.temp_path().string() + "\" (" +
                          file.temp_path().filename().string() + ")";
  EXPECT_EQ(file.InTargetTerms(msg),
            "could not open \"" + (dir.path() / "out.png").string() + "\" (out.png)");
}

}  // namespace
}  // namespace drlf

namespace drlf {

// A process killed mid-write (SIGKILL: no handler runs) leaves its temporary; the next writer in
// that folder removes it, because its pid names no running process. A live process's temporary
// is never touched.
TEST(AtomicFile, TheNextWriterSweepsTemporariesOfDeadProcesses) {
  testing::TempDir dir;
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  ASSERT_GT(child, 0);
  ASSERT_EQ(::waitpid(child, nullptr, 0), child);  // the child's pid is now free
  const auto stale = dir.path() / fmt::format(".view.drlf-tmp-{}-3.png", child);
  const auto stale_folder = dir.path() / fmt::format(".out.drlf-tmp-{}-0", child);
  const auto live = dir.path() / fmt::format(".view.drlf-tmp-{}-0.png", ::getppid());
  const auto other = dir.path() / ".view.drlf-tmp-x-0.png";  // not a drlf name: kept
  std::ofstream(stale) << "half";
  fs::create_directories(stale_folder / "views");
  std::ofstream(live) << "still writing";
  std::ofstream(other) << "?";
  WriteFileAtomically(dir.path() / "new.txt", "x", false);
  EXPECT_FALSE(fs::exists(stale));
  EXPECT_FALSE(fs::exists(stale_folder));
  EXPECT_TRUE(fs::exists(live));
  EXPECT_TRUE(fs::exists(other));
  EXPECT_TRUE(fs::exists(dir.path() / "new.txt"));
}

// Ctrl-C or a kill (SIGINT, SIGTERM, SIGHUP) while a file is being written: the handler removes
// the temporary and the process still dies of the signal.
TEST(AtomicFile, AnInterruptedWriterLeavesNoTemporary) {
  testing::TempDir dir;
  const pid_t child = ::fork();
  if (child == 0) {
    RemoveTemporariesOnInterrupt();
    AtomicFile f(dir.path() / "big.png", false);
    std::ofstream(f.temp_path()) << "partial";
    ::raise(SIGTERM);
    ::_exit(3);  // not reached
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  EXPECT_TRUE(WIFSIGNALED(status));
  if (WIFSIGNALED(status)) {
    EXPECT_EQ(WTERMSIG(status), SIGTERM);
  }
  int files = 0;
  for (const auto& e : fs::directory_iterator(dir.path())) {
    ++files;
    ADD_FAILURE() << "left behind: " << e.path();
  }
  EXPECT_EQ(files, 0);
}

}  // namespace drlf
