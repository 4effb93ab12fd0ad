// The libraries that read HDF5 and MAT files (libhdf5, libmatio) can crash or hang on a corrupt
// file, and no check of ours can prevent it. Every call into them therefore runs in a forked child
// process: the child opens the file, lists or reads one array, writes its answer to a pipe (an
// array's values straight into a shared mapping the parent keeps, so no copy is made) and leaves
// with _exit. A child that dies, stops abnormally or stays silent past the timeout becomes an Error
// naming the file; Cancel kills the child.
//
// Fork safety: the parent never calls libhdf5 or libmatio itself, so a child never inherits a lock
// held by one of their other callers; the child calls only the library, malloc (fork-safe in glibc)
// and write(2), and never returns into the parent's code (no atexit handlers, no stdio flush).
// SPDX-License-Identifier: GPL-3.0-or-later
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/mman.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <optional>
#include <type_traits>

#include "log_reader.hpp"

namespace allanite::detail {
namespace {

// Records on the pipe: a type byte, a 4-byte length, the payload.
constexpr char kProgress = 'P', kReply = 'R', kError = 'X';

std::atomic<int> g_timeout_ms{kChildTimeoutMs};

bool writeAll(int fd, const void* data, std::size_t size) {
  const char* p = static_cast<const char*>(data);
  while (size > 0) {
    const ssize_t n = ::write(fd, p, size);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    p += n;
    size -= static_cast<std::size_t>(n);
  }
  return true;
}

bool sendRecord(int fd, char type, std::string_view payload) {
  char head[5];
  head[0] = type;
  const auto len = static_cast<std::uint32_t>(payload.size());
  std::memcpy(head + 1, &len, 4);
  return writeAll(fd, head, 5) && writeAll(fd, payload.data(), payload.size());
}

// Byte packing for the replies (both ends are the same build on the same machine).
void putU64(std::string& s, std::uint64_t v) { s.append(reinterpret_cast<const char*>(&v), 8); }
void putStr(std::string& s, std::string_view v) {
  putU64(s, v.size());
  s.append(v);
}
struct Unpack {
  std::string_view in;
  bool ok = true;
  std::uint64_t u64() {
    std::uint64_t v = 0;
    if (in.size() < 8) {
      ok = false;
      return 0;
    }
    std::memcpy(&v, in.data(), 8);
    in.remove_prefix(8);
    return v;
  }
  std::string str() {
    const std::uint64_t n = u64();
    if (!ok || n > in.size()) {
      ok = false;
      return {};
    }
    std::string s(in.substr(0, n));
    in.remove_prefix(n);
    return s;
  }
};

std::string packError(const Error& e) {
  std::string s;
  putU64(s, static_cast<std::uint64_t>(e.code));
  putStr(s, e.message);
  putU64(s, static_cast<std::uint64_t>(e.line));
  putU64(s, static_cast<std::uint64_t>(e.column));
  return s;
}

Error unpackError(std::string_view payload, const std::string& library, const std::string& path) {
  Unpack u{payload};
  Error e;
  e.code = static_cast<ErrorCode>(u.u64());
  e.message = u.str();
  e.line = static_cast<std::int64_t>(u.u64());
  e.column = static_cast<std::int64_t>(u.u64());
  e.path = path;
  if (!u.ok) return Error::format("the process reading the file with " + library + " sent a garbled answer", path);
  return e;
}

std::string signalName(int sig) {
  switch (sig) {
    case SIGSEGV: return "SIGSEGV";
    case SIGBUS: return "SIGBUS";
    case SIGFPE: return "SIGFPE";
    case SIGILL: return "SIGILL";
    case SIGABRT: return "SIGABRT";
    case SIGKILL: return "SIGKILL";
    default: return "signal " + std::to_string(sig);
  }
}

// Closes every descriptor this process inherited except stdin/out/err and `keep` (the pipe to
// the parent; the shared mapping of an array has no descriptor): a child must not hold another
// thread's pipe (whose reader would then never see its end of file) or the display socket.
void closeInheritedFds(int keep) {
  if (keep > 3 && ::close_range(3, static_cast<unsigned>(keep - 1), 0) != 0 && errno == ENOSYS) {
    for (int fd = 3; fd < keep; ++fd) ::close(fd);
  }
  if (::close_range(static_cast<unsigned>(keep + 1), ~0U, 0) != 0 && errno == ENOSYS) {  // kernel < 5.9
    rlimit rl{};
    const rlim_t top = ::getrlimit(RLIMIT_NOFILE, &rl) == 0 && rl.rlim_cur != RLIM_INFINITY ? rl.rlim_cur : 65536;
    for (rlim_t fd = static_cast<rlim_t>(keep) + 1; fd < std::min<rlim_t>(top, 1 << 20); ++fd)
      ::close(static_cast<int>(fd));
  }
}

[[noreturn]] void childMain(int fd, pid_t parent, const std::function<Result<std::string>(const ChildProgress&)>& work) {
  // Dies with the parent (PR_SET_PDEATHSIG: with the thread that forked it, which waits for this
  // process in runInChild); if the parent died before that was set, leaves at once.
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (::getppid() != parent) ::_exit(5);
  closeInheritedFds(fd);
  // A crash is to end this process with its signal, not to run the parent's handlers
  // (sanitizers, crash reporters) in a copy of it.
  for (int sig : {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT}) ::signal(sig, SIG_DFL);
  sigset_t none;
  sigemptyset(&none);
  ::sigprocmask(SIG_SETMASK, &none, nullptr);
  int status = 0;
  try {
    double last = -1.0;
    ChildProgress progress = [fd, &last](double f) {
      if (f - last < 0.01 && f < 1.0) return;
      last = f;
      sendRecord(fd, kProgress, std::string_view(reinterpret_cast<const char*>(&f), sizeof f));
    };
    auto r = work(progress);
    const bool sent = r ? sendRecord(fd, kReply, r.value()) : sendRecord(fd, kError, packError(r.error()));
    if (!sent) status = 3;
  } catch (const std::bad_alloc&) {
    sendRecord(fd, kError, packError(Error::io("out of memory while reading the file")));
  } catch (...) {
    status = 4;
  }
  ::_exit(status);
}

}  // namespace

void setChildTimeoutMs(int ms) { g_timeout_ms = ms > 0 ? ms : kChildTimeoutMs; }

namespace {

// The parent's end of a child: however runInChild is left (an answer, an error, an exception
// from the progress callback), the child is killed unless reaped, reaped, and the pipe closed.
struct ChildGuard {
  int fd = -1;
  pid_t pid = -1;  // -1 once reaped
  ChildGuard(int f, pid_t p) : fd(f), pid(p) {}
  ChildGuard(const ChildGuard&) = delete;
  ChildGuard& operator=(const ChildGuard&) = delete;
  // Waits for the child (kills it first when `kill`); its wait status.
  int reap(bool kill) {
    int status = 0;
    if (pid <= 0) return status;
    if (kill) ::kill(pid, SIGKILL);
    while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
    pid = -1;
    return status;
  }
  ~ChildGuard() {
    if (fd >= 0) ::close(fd);
    reap(true);
  }
};

// Signs of life of a child besides its records: more bytes read (rchar of /proc/PID/io counts
// read and pread alike), so that a library that reports no progress while it reads a big file
// is not stopped. Only up to a few times the file's size: a library that loops over the same
// blocks of a corrupt file is not getting anywhere.
class ReadWatch {
 public:
  ReadWatch(pid_t pid, const std::string& path) {
    std::snprintf(proc_, sizeof proc_, "/proc/%d/io", static_cast<int>(pid));
    struct stat sb {};
    const std::int64_t size = ::stat(path.c_str(), &sb) == 0 && sb.st_size > 0 ? sb.st_size : 0;
    cap_ = 4 * size + (std::int64_t{64} << 20);
    last_ = bytesRead();
  }
  // Whether the counter can be read (else the timeout alone decides).
  [[nodiscard]] bool available() const { return last_ >= 0; }
  // Whether the child has read more since the last call, within the cap.
  bool advanced() {
    const std::int64_t now = bytesRead();
    if (now <= last_ || last_ < 0) return false;
    last_ = now;
    return now <= cap_;
  }

 private:
  std::int64_t bytesRead() const {
    const int fd = ::open(proc_, O_RDONLY | O_CLOEXEC);
    if (fd < 0) return -1;
    char buf[512];
    const ssize_t n = ::read(fd, buf, sizeof buf - 1);
    ::close(fd);
    if (n <= 0) return -1;
    buf[n] = 0;
    const char* p = std::strstr(buf, "rchar:");
    return p ? std::strtoll(p + 6, nullptr, 10) : -1;
  }
  char proc_[32];
  std::int64_t cap_ = 0, last_ = -1;
};

// How long the child may stay silent: the set timeout; where its reads cannot be watched, plus a
// second per 10 MB of the file (a library that reports no progress reads a big file for a while).
int childTimeoutMs(const std::string& path, const ReadWatch& watch) {
  std::int64_t ms = g_timeout_ms.load();
  struct stat sb {};
  if (!watch.available() && ::stat(path.c_str(), &sb) == 0 && sb.st_size > 0)
    ms += static_cast<std::int64_t>(sb.st_size) / 10000;
  return static_cast<int>(std::min<std::int64_t>(ms, std::int64_t{24} * 3600 * 1000));
}

}  // namespace

Result<std::string> runInChild(const std::string& library, const std::string& path,
                               const std::function<Result<std::string>(const ChildProgress&)>& work,
                               const ProgressFn& progress) {
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0)
    return Error::io(std::string("cannot open a pipe to read the file: ") + std::strerror(errno), path);
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) {
    const int err = errno;
    ::close(fds[0]);
    ::close(fds[1]);
    return Error::io(std::string("cannot start a process to read the file: ") + std::strerror(err), path);
  }
  if (pid == 0) {
    ::close(fds[0]);
    childMain(fds[1], parent, work);
  }
  ::close(fds[1]);
  ChildGuard child(fds[0], pid);
  const int fd = fds[0];
  ReadWatch watch(pid, path);
  const int timeout_ms = childTimeoutMs(path, watch);
  // Non-blocking: the pipe is drained once the child has ended even when a copy of its write end
  // lives on elsewhere (a process forked meanwhile by another thread, before it closed it).
  if (const int fl = ::fcntl(fd, F_GETFL); fl < 0 || ::fcntl(fd, F_SETFL, fl | O_NONBLOCK) != 0)
    return Error::io(std::string("cannot set up the pipe to read the file: ") + std::strerror(errno), path);
  using Clock = std::chrono::steady_clock;
  auto last_heard = Clock::now();
  std::string buf, reply;
  std::optional<Error> error, pipe_error;
  bool got_answer = false, cancelled = false, timed_out = false, eof = false;
  double fraction = 0.0;  // the child's last progress, repeated while waiting so Cancel is seen
  int status = 0;
  // Handles the records the child sent as they complete.
  auto handle = [&]() {
    while (buf.size() >= 5) {
      std::uint32_t len = 0;
      std::memcpy(&len, buf.data() + 1, 4);
      if (buf.size() < 5 + std::size_t{len}) return;
      const char type = buf[0];
      std::string_view payload(buf.data() + 5, len);
      if (type == kProgress && len == sizeof(double)) {
        double f = 0;
        std::memcpy(&f, payload.data(), sizeof f);
        if (f >= 0.0 && f <= 1.0) fraction = f;
        if (!reportProgress(progress, fraction)) cancelled = true;
      } else if (type == kReply) {
        reply.assign(payload);
        got_answer = true;
      } else if (type == kError) {
        error = unpackError(payload, library, path);
        got_answer = true;
      }
      buf.erase(0, 5 + std::size_t{len});
    }
  };
  char chunk[65536];
  // Reads what is there: false at the end of file or on an error (pipe_error).
  auto drain = [&]() {
    for (;;) {
      const ssize_t n = ::read(fd, chunk, sizeof chunk);
      if (n > 0) {
        buf.append(chunk, static_cast<std::size_t>(n));
        last_heard = Clock::now();
        continue;
      }
      if (n == 0) {
        eof = true;
        return false;
      }
      if (errno == EINTR) continue;
      if (errno == EAGAIN || errno == EWOULDBLOCK) return true;
      pipe_error = Error::io(std::string("cannot read the answer of the process reading the file: ") +
                                 std::strerror(errno), path);
      return false;
    }
  };
  bool exited = false;
  for (;;) {
    if (cancelled) break;
    pollfd p{fd, POLLIN, 0};
    const int ready = ::poll(&p, 1, 100);
    if (ready < 0 && errno != EINTR) {
      pipe_error = Error::io(std::string("cannot wait for the process reading the file: ") + std::strerror(errno), path);
      break;
    }
    if (ready > 0) {
      const bool more = drain();
      handle();
      if (!more) break;
      continue;
    }
    if (ready == 0 && progress && !progress(fraction)) {
      cancelled = true;
      break;
    }
    // nothing to read: has the child ended (a copy of the write end may live on in another
    // thread's child) or gone silent for too long?
    if (::waitpid(pid, &status, WNOHANG) == pid) {
      child.pid = -1;
      exited = true;
      drain();
      handle();
      break;
    }
    if (watch.advanced()) last_heard = Clock::now();
    if (Clock::now() - last_heard > std::chrono::milliseconds(timeout_ms)) {
      timed_out = true;
      break;
    }
  }
  if (!exited) status = child.reap(/*kill=*/cancelled || timed_out || pipe_error || (!got_answer && !eof));
  if (cancelled) return Error::cancelled(path);
  if (pipe_error) return *pipe_error;
  if (timed_out)
    return Error::format(library + " gave no sign of progress for " + std::to_string((timeout_ms + 999) / 1000) +
                             " s and was stopped: the file is probably corrupt (or its disk does not answer)",
                         path);
  if (WIFSIGNALED(status)) {
    const int sig = WTERMSIG(status);
    // SIGBUS is what a read of a mapped page past the end of a file gives: the file shrank under
    // the library (another program rewriting it); rarely, a page of ours the system could not provide.
    return Error::format(library + " crashed reading the file (" + signalName(sig) + "): " +
                             (sig == SIGBUS ? "the file was shortened while it was being read (is another "
                                              "program writing it?), or it is corrupt"
                                            : "the file is corrupt"),
                         path);
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0 || !got_answer)
    return Error::format(library + " stopped abnormally reading the file (exit status " +
                             std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) + "): the file is corrupt",
                         path);
  if (error) return *error;
  return reply;
}

// ---- arrays read in a child ----

namespace {

std::string packArrays(const std::vector<NamedArray>& arrays) {
  std::string s;
  putU64(s, arrays.size());
  for (const auto& a : arrays) {
    putStr(s, a.name);
    putStr(s, a.type);
    putU64(s, static_cast<std::uint64_t>(a.d0));
    putU64(s, static_cast<std::uint64_t>(a.d1));
    putU64(s, a.integer ? 1 : 0);
  }
  return s;
}

std::optional<std::vector<NamedArray>> unpackArrays(std::string_view payload) {
  Unpack u{payload};
  const std::uint64_t n = u.u64();
  std::vector<NamedArray> out;
  for (std::uint64_t i = 0; u.ok && i < n; ++i) {
    NamedArray a;
    a.name = u.str();
    a.type = u.str();
    a.d0 = static_cast<std::int64_t>(u.u64());
    a.d1 = static_cast<std::int64_t>(u.u64());
    a.integer = u.u64() != 0;
    if (a.d0 < 0 || a.d1 < 0) u.ok = false;
    out.push_back(std::move(a));
  }
  if (!u.ok || !u.in.empty()) return std::nullopt;
  return out;
}

// An anonymous shared mapping: what the child writes into it, the parent sees.
struct SharedMapping {
  void* p = MAP_FAILED;
  std::size_t bytes = 0;
  ~SharedMapping() {
    if (p != MAP_FAILED) ::munmap(p, bytes);
  }
};

template <class T>
Status loadInChild(const std::shared_ptr<const ArrayLibrary>& lib, const std::string& path, const std::string& what,
                   const NamedArray& a, ArrayValues<T>& out, const ProgressFn& progress) {
  std::size_t n = 0, bytes = 0;
  if (__builtin_mul_overflow(static_cast<std::size_t>(a.d0), static_cast<std::size_t>(a.d1), &n) ||
      __builtin_mul_overflow(n, sizeof(T), &bytes))
    return Error::format(what + " " + a.name + " claims " + std::to_string(a.d0) + "x" + std::to_string(a.d1) +
                             " values: more than any file holds (corrupt?)", path);
  auto map = std::make_shared<SharedMapping>();
  T* dst = nullptr;
  if (bytes > 0) {
    // Pages made present before the fork are written by the child and read here without a page
    // fault on either side; a size far beyond what the file could hold (a corrupt claim) is left
    // to be touched only as far as the child gets.
    struct stat sb {};
    const bool plausible = ::stat(path.c_str(), &sb) == 0 && bytes / 64 <= static_cast<std::size_t>(sb.st_size);
    // (a plausible size is also reserved, so that no page the child writes can fail with SIGBUS)
    map->p = ::mmap(nullptr, bytes, PROT_READ | PROT_WRITE,
                    MAP_SHARED | MAP_ANONYMOUS | (plausible ? MAP_POPULATE : MAP_NORESERVE), -1, 0);
    if (map->p == MAP_FAILED)
      return Error::io("no memory for the " + std::to_string(bytes) + " bytes of " + what + " " + a.name, path);
    map->bytes = bytes;
    dst = static_cast<T*>(map->p);
  }
  auto reply = runInChild(lib->name, path, [&](const ChildProgress& cp) -> Result<std::string> {
    Status st = Ok{};
    if constexpr (std::is_same_v<T, double>) st = lib->read(path, a, dst, cp);
    else st = lib->read_int(path, a, dst, cp);
    if (!st) return st.error();
    return std::string();
  }, progress);
  if (!reply) return reply.error();
  out.values = std::span<const T>(dst, n);
  out.owner = map;
  return Ok{};
}

}  // namespace

std::unique_ptr<LogReader> isolatedArrayReader(std::string path, std::string what, ArrayLibrary library) {
  auto lib = std::make_shared<const ArrayLibrary>(std::move(library));
  return lazyReader([path, what, lib]() -> Result<std::unique_ptr<LogReader>> {
    auto reply = runInChild(lib->name, path, [&](const ChildProgress&) -> Result<std::string> {
      auto arrays = lib->list(path);
      if (!arrays) return arrays.error();
      return packArrays(*arrays);
    }, {});
    if (!reply) return reply.error();
    auto arrays = unpackArrays(*reply);
    if (!arrays) return Error::format("the process reading the file with " + lib->name + " sent a garbled answer", path);
    for (auto& a : *arrays) {
      NamedArray meta = a;  // no loaders: what the child needs to find and check the array
      a.load = [lib, path, what, meta](ArrayValues<double>& out, const ProgressFn& p) {
        return loadInChild<double>(lib, path, what, meta, out, p);
      };
      if (a.integer)
        a.load_int = [lib, path, what, meta](ArrayValues<std::int64_t>& out, const ProgressFn& p) {
          return loadInChild<std::int64_t>(lib, path, what, meta, out, p);
        };
    }
    return arrayReader(std::move(*arrays), path, what);
  });
}

}  // namespace allanite::detail
