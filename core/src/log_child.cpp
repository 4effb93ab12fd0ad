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
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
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

[[noreturn]] void childMain(int fd, const std::function<Result<std::string>(const ChildProgress&)>& work) {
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

Result<std::string> runInChild(const std::string& library, const std::string& path,
                               const std::function<Result<std::string>(const ChildProgress&)>& work,
                               const ProgressFn& progress) {
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0)
    return Error::io(std::string("cannot open a pipe to read the file: ") + std::strerror(errno), path);
  const pid_t pid = ::fork();
  if (pid < 0) {
    const int err = errno;
    ::close(fds[0]);
    ::close(fds[1]);
    return Error::io(std::string("cannot start a process to read the file: ") + std::strerror(err), path);
  }
  if (pid == 0) {
    ::close(fds[0]);
    childMain(fds[1], work);
  }
  ::close(fds[1]);
  const int fd = fds[0];
  const int timeout_ms = g_timeout_ms.load();
  using Clock = std::chrono::steady_clock;
  auto last_heard = Clock::now();
  std::string buf, reply;
  std::optional<Error> error;
  bool got_answer = false, cancelled = false, timed_out = false, exited = false, eof = false;
  double fraction = 0.0;  // the child's last progress, repeated while waiting so Cancel is seen
  int status = 0;
  // Reads what the child sent; records are handled as they complete.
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
  for (;;) {
    if (cancelled) break;
    pollfd p{fd, POLLIN, 0};
    const int ready = ::poll(&p, 1, 100);
    if (ready < 0 && errno != EINTR) break;
    if (ready > 0) {
      const ssize_t n = ::read(fd, chunk, sizeof chunk);
      if (n < 0 && (errno == EINTR || errno == EAGAIN)) continue;
      if (n <= 0) {  // end of file: the child is gone
        eof = n == 0;
        break;
      }
      buf.append(chunk, static_cast<std::size_t>(n));
      last_heard = Clock::now();
      handle();
      continue;
    }
    if (ready == 0 && progress && !progress(fraction)) {
      cancelled = true;
      break;
    }
    // nothing to read: has the child ended (a copy of the write end may live on in another
    // thread's child) or gone silent for too long?
    if (::waitpid(pid, &status, WNOHANG) == pid) {
      exited = true;
      for (ssize_t n; (n = ::read(fd, chunk, sizeof chunk)) > 0;) buf.append(chunk, static_cast<std::size_t>(n));
      handle();
      break;
    }
    if (Clock::now() - last_heard > std::chrono::milliseconds(timeout_ms)) {
      timed_out = true;
      break;
    }
  }
  ::close(fd);
  if (!exited) {
    if (!got_answer && !eof) ::kill(pid, SIGKILL);  // cancelled, timed out or the pipe failed
    while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
  }
  if (cancelled) return Error::cancelled(path);
  if (timed_out)
    return Error::format(library + " did not finish reading the file within " + std::to_string(timeout_ms / 1000) +
                             " s and was stopped: the file is corrupt (or its disk does not answer)",
                         path);
  if (WIFSIGNALED(status))
    return Error::format(library + " crashed reading the file (" + signalName(WTERMSIG(status)) +
                             "): the file is corrupt",
                         path);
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
    map->p = ::mmap(nullptr, bytes, PROT_READ | PROT_WRITE,
                    MAP_SHARED | MAP_ANONYMOUS | MAP_NORESERVE | (plausible ? MAP_POPULATE : 0), -1, 0);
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
