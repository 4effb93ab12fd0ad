// libhdf5 and libmatio run in a child process (core/src/log_child.cpp): a corrupt file that crashes
// the library inside must end in a clear error naming the file, and the process that asked goes
// on. The reproducer tests/data/corrupt_hdf5_null_read.h5 was found by fuzz_log_files from our own
// seeds: libhdf5 1.10.8 reads through a null pointer in H5Lvisit -> ... -> H5F__accum_read.
// SPDX-License-Identifier: GPL-3.0-or-later
#include <gtest/gtest.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/inotify.h>
#include <sys/mman.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "allanite/import.hpp"
#include "allanite/log_import.hpp"
#include "log_reader.hpp"
#include "log_writers.hpp"

using namespace allanite;
namespace fs = std::filesystem;

namespace {

using Bytes = std::vector<std::uint8_t>;

const std::string kCrashH5 = std::string(ALLANITE_TEST_DATA_DIR) + "/corrupt_hdf5_null_read.h5";

Bytes readAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return Bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

// The samples of the axis named `name` of the first run (empty when there is none).
const std::vector<double>& axis(const ImportResult& r, const std::string& name) {
  static const std::vector<double> none;
  for (const auto& ax : r.runs.at(0).axes)
    if (ax.name == name) return ax.data;
  return none;
}

class LogIsolation : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("allanite-log-isolation-" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override {
    detail::setChildTimeoutMs(0);
    fs::remove_all(dir_);
  }
  std::string write(const std::string& name, const Bytes& b) {
    const fs::path p = dir_ / name;
    std::ofstream(p, std::ios::binary).write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
    return p.string();
  }
  // A good file of each kind still reads exactly after a crash (this process survived it).
  void expectGoodHdf5Imports() {
    const auto log = test::makeImuLog(300);
    const std::string path = (dir_ / "good.h5").string();
    ASSERT_TRUE(test::writeHdf5(path, log));
    auto r = importLog(path, LogFormat::Hdf5, {});
    ASSERT_TRUE(r.ok()) << r.error().toString();
    ASSERT_EQ(r->runs.size(), 1u);
    ASSERT_EQ(r->runs[0].axes.size(), 6u);
    const auto& gx = axis(*r, "gyro_x");
    const auto& az = axis(*r, "accel_z");
    ASSERT_EQ(gx.size(), 300u);
    ASSERT_EQ(az.size(), 300u);
    for (std::size_t i = 0; i < 300; ++i) {
      ASSERT_EQ(gx[i], log.v[i][0]);
      ASSERT_EQ(az[i], log.v[i][5]);
    }
  }
  fs::path dir_;
};

void expectCrashError(const Error& e, const std::string& path, const std::string& library) {
  EXPECT_EQ(e.code, ErrorCode::Format) << e.toString();
  EXPECT_EQ(e.path, path);
  EXPECT_TRUE(contains(e.message, library + " crashed reading the file")) << e.message;
  EXPECT_TRUE(contains(e.message, "the file is corrupt")) << e.message;
}

TEST_F(LogIsolation, CorruptHdf5CrashesTheChildNotUs) {
  ASSERT_EQ(fs::file_size(kCrashH5), 2868u);
  // every entry point: list (info, the picker), import, stream, preview, the generic importer
  auto listing = listLog(kCrashH5);
  ASSERT_FALSE(listing.ok());
  expectCrashError(listing.error(), kCrashH5, "libhdf5");
  EXPECT_EQ(listing.error().toString().rfind(kCrashH5 + ": libhdf5 crashed", 0), 0u) << listing.error().toString();

  auto imported = importLog(kCrashH5, LogFormat::Hdf5, {});
  ASSERT_FALSE(imported.ok());
  expectCrashError(imported.error(), kCrashH5, "libhdf5");

  auto streamed = streamLog(kCrashH5, LogFormat::Hdf5, {}, [](const StreamChunk&) { return true; });
  ASSERT_FALSE(streamed.ok());
  expectCrashError(streamed.error(), kCrashH5, "libhdf5");

  auto preview = previewLog(kCrashH5, {}, 200);
  ASSERT_FALSE(preview.ok());
  expectCrashError(preview.error(), kCrashH5, "libhdf5");

  auto file = importFile(kCrashH5, {});
  ASSERT_FALSE(file.ok());
  expectCrashError(file.error(), kCrashH5, "libhdf5");

  expectGoodHdf5Imports();
}

TEST_F(LogIsolation, CorruptMat73CrashesTheChildNotUs) {
  // MAT v7.3 is HDF5 behind a 512-byte MATLAB header: matio reads it through libhdf5
  Bytes b(512, 0);
  const char text[] = "MATLAB 7.3 MAT-file, Platform: GLNXA64, written by test_log_isolation";
  std::memcpy(b.data(), text, sizeof text - 1);
  for (std::size_t i = sizeof text - 1; i < 116; ++i) b[i] = ' ';
  b[124] = 0x00;
  b[125] = 0x02;
  b[126] = 'I';
  b[127] = 'M';
  const Bytes h5 = readAll(kCrashH5);
  b.insert(b.end(), h5.begin(), h5.end());
  const std::string path = write("corrupt73.mat", b);
  ASSERT_EQ(detectLogFormat(path), LogFormat::Mat);
  auto r = importLog(path, LogFormat::Mat, {});
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().path, path);
  EXPECT_EQ(r.error().code, ErrorCode::Format) << r.error().toString();
  // matio either crashes in libhdf5 (the child's death) or refuses the file itself
  EXPECT_TRUE(contains(r.error().message, "libmatio crashed reading the file") ||
              contains(r.error().message, "not a readable MAT file"))
      << r.error().message;
  auto listing = listLog(path);
  ASSERT_FALSE(listing.ok());
  EXPECT_EQ(listing.error().path, path);
  expectGoodHdf5Imports();
}

TEST_F(LogIsolation, MatWithoutMatlabHeaderIsRefusedBeforeMatio) {
  // found by fuzz_log_files: 93 bytes read as MAT (no "MATLAB" header), which matio takes for a MAT
  // v4 file and spends seconds on its garbage sizes; and a real MAT v4 file (not supported)
  const Bytes junk = {
      0x00, 0x00, 0x00, 0x00, 0x4d, 0x49, 0x54, 0x4c, 0x41, 0x42, 0x20, 0x35, 0x2e, 0x30, 0x20, 0x4d,
      0x30, 0x20, 0x32, 0x30, 0x3a, 0x33, 0x37, 0x3a, 0x35, 0x32, 0x20, 0x32, 0x30, 0x32, 0x36, 0x0a,
      0x00, 0x20, 0x20, 0x20, 0x20, 0x20, 0x20, 0x20, 0x20, 0x20, 0x20, 0x20, 0x91, 0xfb, 0x56, 0xef,
      0x67, 0x4c, 0xe0, 0xb9, 0x20, 0xa2, 0x30, 0xc9, 0x3e, 0x23, 0x40, 0x08, 0xc7, 0xdb, 0xc8, 0xd9,
      0xef, 0x7b, 0xae, 0x32, 0xab, 0xfc, 0x93, 0xd1, 0xfe, 0xb2, 0x73, 0x93, 0xb0, 0xbc, 0x9d, 0x23,
      0x40, 0x29, 0xec, 0x06, 0x76, 0x32, 0xff, 0x31, 0x8b, 0x8a, 0x23, 0x2a, 0x40};
  Bytes v4;
  for (std::uint32_t word : {0u, 3u, 1u, 0u, 5u}) {  // type double, 3x1, real, name length 5
    for (int i = 0; i < 4; ++i) v4.push_back(static_cast<std::uint8_t>(word >> (8 * i)));
  }
  for (char c : std::string("time", 5)) v4.push_back(static_cast<std::uint8_t>(c));
  for (double x : {0.0, 0.01, 0.02}) {
    std::uint8_t b[8];
    std::memcpy(b, &x, 8);
    v4.insert(v4.end(), b, b + 8);
  }
  for (const auto& [name, bytes] : {std::pair{"junk.mat", junk}, std::pair{"v4.mat", v4}}) {
    const std::string path = write(name, bytes);
    auto r = importLog(path, LogFormat::Mat, {});
    ASSERT_FALSE(r.ok()) << name;
    EXPECT_EQ(r.error().toString(), path + ": not a MAT v5, v7 or v7.3 file (no MATLAB header of 128 bytes)");
    auto l = listLog(path);  // not recognised as a log at all
    ASSERT_FALSE(l.ok());
  }
}

TEST_F(LogIsolation, ChildDeathAndExitBecomeErrorsNamingTheLibraryAndFile) {
  auto crashed = detail::runInChild("libfoo", "x.h5", [](const detail::ChildProgress&) -> Result<std::string> {
    ::raise(SIGSEGV);
    return std::string("unreachable");
  }, {});
  ASSERT_FALSE(crashed.ok());
  EXPECT_EQ(crashed.error().toString(), "x.h5: libfoo crashed reading the file (SIGSEGV): the file is corrupt");

  auto aborted = detail::runInChild("libfoo", "x.h5", [](const detail::ChildProgress&) -> Result<std::string> {
    ::abort();
  }, {});
  ASSERT_FALSE(aborted.ok());
  EXPECT_TRUE(contains(aborted.error().message, "crashed reading the file (SIGABRT)")) << aborted.error().message;

  auto exited = detail::runInChild("libfoo", "x.h5", [](const detail::ChildProgress&) -> Result<std::string> {
    ::_exit(7);
  }, {});
  ASSERT_FALSE(exited.ok());
  EXPECT_EQ(exited.error().toString(), "x.h5: libfoo stopped abnormally reading the file (exit status 7): the file is corrupt");
}

TEST_F(LogIsolation, ChildAnswersErrorsAndProgressPassThrough) {
  std::vector<double> seen;
  auto ok = detail::runInChild("libfoo", "x.h5", [](const detail::ChildProgress& p) -> Result<std::string> {
    for (int i = 1; i <= 4; ++i) p(0.25 * i);
    return std::string("a\0b", 3) + std::string(200000, 'z');  // more than a pipe holds
  }, [&](double f) {
    seen.push_back(f);
    return true;
  });
  ASSERT_TRUE(ok.ok()) << ok.error().toString();
  EXPECT_EQ(ok->size(), 200003u);
  EXPECT_EQ(ok->substr(0, 3), std::string("a\0b", 3));
  ASSERT_GE(seen.size(), 4u);
  EXPECT_EQ(seen[0], 0.25);
  EXPECT_EQ(seen[3], 1.0);

  auto err = detail::runInChild("libfoo", "x.h5", [](const detail::ChildProgress&) -> Result<std::string> {
    return Error::number("dataset /t, sample 3: not finite", "ignored", 3, 2);
  }, {});
  ASSERT_FALSE(err.ok());
  EXPECT_EQ(err.error().code, ErrorCode::Number);
  EXPECT_EQ(err.error().toString(), "x.h5:3:2: dataset /t, sample 3: not finite");
}

TEST_F(LogIsolation, SilentChildIsStoppedAtTheTimeout) {
  detail::setChildTimeoutMs(1000);
  const auto t0 = std::chrono::steady_clock::now();
  auto r = detail::runInChild("libfoo", "x.h5", [](const detail::ChildProgress&) -> Result<std::string> {
    for (;;) ::pause();
  }, {});
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::Format);
  EXPECT_EQ(r.error().toString(), "x.h5: libfoo gave no sign of progress for 1 s and was stopped: the file is "
                                  "probably corrupt (or its disk does not answer)");
  EXPECT_LT(s, 30.0);
}

TEST_F(LogIsolation, ChildThatReportsProgressMayTakeLongerThanTheTimeout) {
  // 2.4 s of work with a 1 s timeout: each progress record restarts the watchdog
  detail::setChildTimeoutMs(1000);
  auto r = detail::runInChild("libfoo", "x.h5", [](const detail::ChildProgress& p) -> Result<std::string> {
    for (int i = 1; i <= 8; ++i) {
      ::usleep(300000);
      p(0.1 * i);
    }
    return std::string("done");
  }, {});
  ASSERT_TRUE(r.ok()) << r.error().toString();
  EXPECT_EQ(*r, "done");
}

TEST_F(LogIsolation, ChildThatKeepsReadingTheFileMayTakeLongerThanTheTimeout) {
  // a library that reports no progress but reads on (a big file, a slow disk): 2.4 s with a 1 s
  // timeout, not stopped
  detail::setChildTimeoutMs(1000);
  const std::string path = write("slow.mat", Bytes(1 << 20, 1));
  auto r = detail::runInChild("libfoo", path, [&](const detail::ChildProgress&) -> Result<std::string> {
    const int fd = ::open(path.c_str(), O_RDONLY);
    std::vector<char> block(1 << 16);
    for (int i = 0; i < 16; ++i) {
      ::usleep(150000);
      if (::pread(fd, block.data(), block.size(), static_cast<off_t>(i) << 16) != static_cast<ssize_t>(block.size()))
        return Error::io("short read", path);
    }
    return std::string("read");
  }, {});
  ASSERT_TRUE(r.ok()) << r.error().toString();
  EXPECT_EQ(*r, "read");
}

TEST_F(LogIsolation, ChildThatReadsTheSameBlocksOverAndOverIsStopped) {
  // reading on counts as progress only up to a few times the file's size (then a loop over a
  // corrupt file's blocks): stopped at the timeout after that
  detail::setChildTimeoutMs(1000);
  const std::string path = write("loops.mat", Bytes(1 << 16, 1));
  const auto t0 = std::chrono::steady_clock::now();
  auto r = detail::runInChild("libfoo", path, [&](const detail::ChildProgress&) -> Result<std::string> {
    const int fd = ::open(path.c_str(), O_RDONLY);
    std::vector<char> block(1 << 16);
    for (;;) {
      if (::pread(fd, block.data(), block.size(), 0) <= 0) return Error::io("read failed", path);
      ::usleep(100);
    }
  }, {});
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_FALSE(r.ok());
  EXPECT_TRUE(contains(r.error().message, "libfoo gave no sign of progress for 1 s")) << r.error().message;
  EXPECT_LT(s, 30.0);
}

TEST_F(LogIsolation, FileShortenedWhileMappedIsSaidSo) {
  // The library maps the file and another program truncates it: the read past the new end
  // kills the child with SIGBUS, which the error explains.
  const std::string path = write("shrinks.mat", Bytes(1 << 16, 7));
  auto r = detail::runInChild("libfoo", path, [&](const detail::ChildProgress&) -> Result<std::string> {
    const int fd = ::open(path.c_str(), O_RDWR);
    if (fd < 0) return Error::io("open failed", path);
    const auto* p = static_cast<const volatile char*>(::mmap(nullptr, 1 << 16, PROT_READ, MAP_SHARED, fd, 0));
    if (p == MAP_FAILED || ::ftruncate(fd, 0) != 0) return Error::io("mmap or ftruncate failed", path);
    return std::string(1, p[40000]);
  }, {});
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().toString(), path + ": libfoo crashed reading the file (SIGBUS): the file was shortened while "
                                         "it was being read (is another program writing it?), or it is corrupt");
}

TEST_F(LogIsolation, CancelKillsTheChild) {
  const auto t0 = std::chrono::steady_clock::now();
  int calls = 0;
  auto r = detail::runInChild("libfoo", "x.h5", [](const detail::ChildProgress& p) -> Result<std::string> {
    p(0.1);
    for (;;) ::pause();
  }, [&](double) { return ++calls < 3; });
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::Cancelled);
  EXPECT_EQ(r.error().path, "x.h5");
  EXPECT_LT(s, 30.0);
}

// A pid the child (or its child) leaves for the test in a shared page.
struct SharedPid {
  pid_t* p = static_cast<pid_t*>(::mmap(nullptr, 4096, PROT_READ | PROT_WRITE, MAP_SHARED | MAP_ANONYMOUS, -1, 0));
  SharedPid() { *p = 0; }
  ~SharedPid() { ::munmap(p, 4096); }
};

TEST_F(LogIsolation, AnswerIsReadWhenAnotherProcessStillHoldsThePipe) {
  // The child answers and ends, but a process it started keeps the pipe's write end open: the
  // answer arrives at once (no blocking read until that process ends).
  SharedPid grandchild;
  const auto t0 = std::chrono::steady_clock::now();
  auto r = detail::runInChild("libfoo", "x.h5", [&](const detail::ChildProgress&) -> Result<std::string> {
    const pid_t g = ::fork();
    if (g == 0) {
      ::sleep(20);
      ::_exit(0);
    }
    *grandchild.p = g;
    return std::string("answer");
  }, {});
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (*grandchild.p > 0) ::kill(*grandchild.p, SIGKILL);
  ASSERT_TRUE(r.ok()) << r.error().toString();
  EXPECT_EQ(*r, "answer");
  EXPECT_LT(s, 10.0);
}

TEST_F(LogIsolation, ChildInheritsNoDescriptorButItsPipe) {
  int other[2];
  ASSERT_EQ(::pipe(other), 0);
  const int file = ::open(kCrashH5.c_str(), O_RDONLY);
  ASSERT_GE(file, 0);
  auto r = detail::runInChild("libfoo", "x.h5", [&](const detail::ChildProgress&) -> Result<std::string> {
    std::string open;
    for (int fd : {other[0], other[1], file})
      if (::fcntl(fd, F_GETFD) != -1) open += std::to_string(fd) + " ";
    return open;
  }, {});
  ::close(other[0]);
  ::close(other[1]);
  ::close(file);
  ASSERT_TRUE(r.ok()) << r.error().toString();
  EXPECT_EQ(*r, "");
}

TEST_F(LogIsolation, ChildIsKilledAndReapedWhenTheProgressCallbackThrows) {
  SharedPid child;
  EXPECT_THROW(detail::runInChild("libfoo", "x.h5", [&](const detail::ChildProgress& p) -> Result<std::string> {
    *child.p = ::getpid();
    p(0.5);
    for (;;) ::pause();
  }, [](double f) -> bool {
    if (f > 0) throw std::runtime_error("callback failed");
    return true;
  }), std::runtime_error);
  ASSERT_GT(*child.p, 0);
  const bool gone = ::kill(*child.p, 0) != 0 && errno == ESRCH;  // killed and reaped already
  if (!gone) {
    ::kill(*child.p, SIGKILL);
    ::waitpid(*child.p, nullptr, 0);
  }
  EXPECT_TRUE(gone);
}

TEST_F(LogIsolation, ChildDiesWithTheProcessThatStartedIt) {
  // A subreaper process S starts P, which runs a child C and dies while waiting for it: C,
  // reparented to S, must be killed (SIGKILL) rather than left running.
  SharedPid c;
  const pid_t s = ::fork();
  ASSERT_GE(s, 0);
  if (s == 0) {
    ::prctl(PR_SET_CHILD_SUBREAPER, 1);
    const pid_t p = ::fork();
    if (p == 0) {
      (void)detail::runInChild("libfoo", "x.h5", [&](const detail::ChildProgress& prog) -> Result<std::string> {
        *c.p = ::getpid();
        prog(0.5);
        for (;;) ::pause();
      }, [](double f) -> bool {
        if (f > 0) ::_exit(0);  // P dies while C runs
        return true;
      });
      ::_exit(1);
    }
    ::waitpid(p, nullptr, 0);
    int st = 0;
    for (int i = 0; i < 250; ++i) {  // 5 s
      if (*c.p > 0 && ::waitpid(*c.p, &st, WNOHANG) == *c.p)
        ::_exit(WIFSIGNALED(st) && WTERMSIG(st) == SIGKILL ? 0 : 2);
      ::usleep(20000);
    }
    if (*c.p > 0) ::kill(*c.p, SIGKILL);
    ::_exit(3);
  }
  int st = 0;
  ASSERT_EQ(::waitpid(s, &st, 0), s);
  ASSERT_TRUE(WIFEXITED(st));
  EXPECT_EQ(WEXITSTATUS(st), 0) << "2: C ended otherwise, 3: C still ran 5 s after P died";
}

TEST_F(LogIsolation, BigHdf5DatasetReadsExactlyInSlabsWithProgressAndCancel) {
  // 400 000 samples x 3: the 1.2 M values of /gyro take two slabs; progress rises to 1
  const auto log = test::makeImuLog(400000);
  const std::string path = (dir_ / "big.h5").string();
  ASSERT_TRUE(test::writeHdf5(path, log));
  std::vector<double> seen;
  auto r = importLog(path, LogFormat::Hdf5, {}, [&](double f) {
    seen.push_back(f);
    return true;
  });
  ASSERT_TRUE(r.ok()) << r.error().toString();
  const auto& gz = axis(*r, "gyro_z");
  ASSERT_EQ(gz.size(), 400000u);
  for (std::size_t i = 0; i < 400000; i += 997) ASSERT_EQ(gz[i], log.v[i][2]);
  EXPECT_EQ(gz.back(), log.v.back()[2]);
  ASSERT_GT(seen.size(), 4u);
  for (std::size_t i = 1; i < seen.size(); ++i) EXPECT_GE(seen[i], seen[i - 1]);
  EXPECT_EQ(seen.back(), 1.0);

  int calls = 0;
  auto cancelled = importLog(path, LogFormat::Hdf5, {}, [&](double) { return ++calls < 2; });
  ASSERT_FALSE(cancelled.ok());
  EXPECT_EQ(cancelled.error().code, ErrorCode::Cancelled);
}

TEST_F(LogIsolation, Mat73AndMat5StillReadExactly) {
  const auto log = test::makeImuLog(500);
  for (mat_ft version : {MAT_FT_MAT73, MAT_FT_MAT5}) {
    const std::string path = (dir_ / (version == MAT_FT_MAT73 ? "v73.mat" : "v5.mat")).string();
    ASSERT_TRUE(test::writeMat(path, log, version));
    auto r = importLog(path, LogFormat::Mat, {});
    ASSERT_TRUE(r.ok()) << r.error().toString();
    ASSERT_EQ(r->runs[0].axes.size(), 6u);
    const auto& ay = axis(*r, "accel_y");
    ASSERT_EQ(ay.size(), 500u);
    for (std::size_t i = 0; i < 500; ++i) ASSERT_EQ(ay[i], log.v[i][4]);
  }
}

TEST_F(LogIsolation, MatVariableReadReportsProgress) {
  // matio reads a variable in one call; the reader reports progress around it, so that the
  // reader's progress moves inside each variable's share (time, gyro, accel: a sixth each of
  // [0, 0.5]), not only from one variable to the next
  const auto log = test::makeImuLog(2000);
  const std::string path = (dir_ / "v5.mat").string();
  ASSERT_TRUE(test::writeMat(path, log, MAT_FT_MAT5));
  auto reader = detail::openLogReader(path, LogFormat::Mat);
  ASSERT_TRUE(reader.ok()) << reader.error().toString();
  detail::SampleSpec spec;
  ASSERT_TRUE((*reader)->select({}, spec).ok());
  std::vector<double> seen;
  std::int64_t samples = 0;
  auto st = (*reader)->read([&](std::int64_t, const double*) { return ++samples > 0; }, [&](double f) {
    seen.push_back(f);
    return true;
  });
  ASSERT_TRUE(st.ok()) << st.error().toString();
  EXPECT_EQ(samples, 2000);
  int inside = 0;
  for (double f : seen)
    if (f < 0.5 && std::abs(6.0 * f - std::round(6.0 * f)) > 1e-9) ++inside;
  EXPECT_GE(inside, 6) << seen.size() << " progress calls";
}

TEST_F(LogIsolation, MatFileIsOpenedOncePerCallBesidesMatio) {
  // the listing and each variable's read open the file once for the header check and the held
  // check, and matio once (it used to be three times per variable): IN_OPEN events of inotify,
  // which see the children's opens too
  const auto log = test::makeImuLog(500);
  const std::string path = (dir_ / "opens.mat").string();
  ASSERT_TRUE(test::writeMat(path, log, MAT_FT_MAT5));
  const int in = ::inotify_init1(IN_NONBLOCK | IN_CLOEXEC);
  ASSERT_GE(in, 0);
  // (with its reads and closes watched too: inotify merges an event with an identical one before it)
  ASSERT_GE(::inotify_add_watch(in, path.c_str(), IN_OPEN | IN_ACCESS | IN_CLOSE_NOWRITE), 0);
  auto reader = detail::openLogReader(path, LogFormat::Mat);
  ASSERT_TRUE(reader.ok()) << reader.error().toString();
  detail::SampleSpec spec;
  ASSERT_TRUE((*reader)->select({}, spec).ok());
  auto st = (*reader)->read([](std::int64_t, const double*) { return true; }, {});
  ASSERT_TRUE(st.ok()) << st.error().toString();
  int opens = 0;
  alignas(inotify_event) char buf[4096];
  for (ssize_t n; (n = ::read(in, buf, sizeof buf)) > 0;)
    for (ssize_t i = 0; i < n; i += static_cast<ssize_t>(sizeof(inotify_event) + reinterpret_cast<inotify_event*>(buf + i)->len))
      if (reinterpret_cast<inotify_event*>(buf + i)->mask & IN_OPEN) ++opens;
  ::close(in);
  EXPECT_EQ(opens, 2 + 3 * 2) << "the listing and time, gyro, accel";
}

}  // namespace
