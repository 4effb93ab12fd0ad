// Message decoders shared by the bag readers (sensor_msgs/Imu, geometry_msgs/Vector3Stamped in the
// ROS 1 serialization and in CDR), the topic choice, and a read-only file mapping.
// SPDX-License-Identifier: GPL-3.0-or-later
#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <bzlib.h>
#include <lz4frame.h>
#include <zstd.h>
#include <unistd.h>

#include <bit>
#include <cerrno>
#include <charconv>
#include <cstring>

#include "log_reader.hpp"

namespace allanite::detail {

MsgKind msgKindOf(std::string_view type) {
  // ROS 1 names ("sensor_msgs/Imu"), ROS 2 names ("sensor_msgs/msg/Imu") and IDL-style "::" names.
  if (type == "sensor_msgs/Imu" || type == "sensor_msgs/msg/Imu" || type == "sensor_msgs::msg::Imu" ||
      type == "sensor_msgs::msg::dds_::Imu_")
    return MsgKind::Imu;
  if (type == "geometry_msgs/Vector3Stamped" || type == "geometry_msgs/msg/Vector3Stamped" ||
      type == "geometry_msgs::msg::Vector3Stamped" || type == "geometry_msgs::msg::dds_::Vector3Stamped_")
    return MsgKind::Vector3Stamped;
  return MsgKind::None;
}

int msgValueCount(MsgKind kind) { return kind == MsgKind::Imu ? 6 : kind == MsgKind::Vector3Stamped ? 3 : 0; }

void msgAxes(MsgKind kind, std::string_view topic, std::vector<std::string>& names, std::vector<std::string>& units) {
  names.clear();
  units.clear();
  if (kind == MsgKind::Imu) {
    names = {"gyro_x", "gyro_y", "gyro_z", "accel_x", "accel_y", "accel_z"};
    units = {"rad/s", "rad/s", "rad/s", "m/s^2", "m/s^2", "m/s^2"};
  } else if (kind == MsgKind::Vector3Stamped) {
    std::string base(topic.substr(topic.rfind('/') == std::string_view::npos ? 0 : topic.rfind('/') + 1));
    if (base.empty()) base = "vector";
    names = {base + "_x", base + "_y", base + "_z"};
    units = {"", "", ""};
  }
}

namespace {

// A cursor over a message's bytes; every read is bounds-checked.
class Cursor {
 public:
  Cursor(const std::uint8_t* p, std::size_t n, std::size_t origin, bool swap) : p_(p), n_(n), o_(origin), swap_(swap) {}
  bool align(std::size_t a) {
    std::size_t rel = pos_ - o_;
    std::size_t pad = (a - rel % a) % a;
    if (pad > n_ - pos_) return false;
    pos_ += pad;
    return true;
  }
  template <class T>
  bool get(T& v) {
    if (sizeof(T) > n_ - pos_) return false;
    std::memcpy(&v, p_ + pos_, sizeof(T));
    if (swap_) v = byteswap(v);
    pos_ += sizeof(T);
    return true;
  }
  bool skip(std::size_t k) {
    if (k > n_ - pos_) return false;
    pos_ += k;
    return true;
  }
  void seek(std::size_t pos) { pos_ = pos; }

 private:
  template <class T>
  static T byteswap(T v) {
    unsigned char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(b[i], b[sizeof(T) - 1 - i]);
    std::memcpy(&v, b, sizeof(T));
    return v;
  }
  const std::uint8_t* p_;
  std::size_t n_, o_, pos_ = 0;
  bool swap_;
};

}  // namespace

bool decodeMessage(MsgKind kind, MsgEncoding enc, const std::uint8_t* data, std::size_t size, std::int64_t* t_ns,
                   double* values, std::string* why) {
  if (kind == MsgKind::None) {
    *why = "not a message type the importer reads";
    return false;
  }
  bool cdr = enc == MsgEncoding::Cdr;
  bool swap = false;
  std::size_t origin = 0;
  if (cdr) {
    if (size < 4) {
      *why = "shorter than the CDR header";
      return false;
    }
    // encapsulation: 0x00 0x00 = CDR big endian, 0x00 0x01 = CDR little endian (XCDR1)
    if (data[0] != 0 || (data[1] != 0 && data[1] != 1)) {
      *why = "not plain CDR (encapsulation " + std::to_string(data[0]) + "," + std::to_string(data[1]) + ")";
      return false;
    }
    swap = (data[1] == 0) == (std::endian::native == std::endian::little);
    origin = 4;
  }
  Cursor c(data, size, origin, swap);
  c.seek(origin);
  std::int64_t sec = 0;
  std::uint32_t nsec = 0;
  std::uint32_t len = 0;
  if (cdr) {
    std::int32_t s = 0;
    if (!c.get(s) || !c.get(nsec) || !c.get(len) || !c.skip(len) || !c.align(8)) {
      *why = "the header is cut off";
      return false;
    }
    sec = s;
  } else {
    std::uint32_t seq = 0, s = 0;
    if (!c.get(seq) || !c.get(s) || !c.get(nsec) || !c.get(len) || !c.skip(len)) {
      *why = "the header is cut off";
      return false;
    }
    sec = s;
  }
  if (nsec >= 1000000000u) {
    *why = "the header stamp has " + std::to_string(nsec) + " nanoseconds (>= 1e9)";
    return false;
  }
  *t_ns = sec * 1000000000 + static_cast<std::int64_t>(nsec);
  auto vec3 = [&](double* v) { return c.get(v[0]) && c.get(v[1]) && c.get(v[2]); };
  if (kind == MsgKind::Vector3Stamped) {
    if (!vec3(values)) {
      *why = "the vector is cut off";
      return false;
    }
    return true;
  }
  // Imu: orientation (4), its covariance (9), angular_velocity (3), covariance (9), linear_acceleration (3)
  if (!c.skip(8 * (4 + 9)) || !vec3(values) || !c.skip(8 * 9) || !vec3(values + 3)) {
    *why = "the Imu message is cut off";
    return false;
  }
  return true;
}

std::string formatRate(double hz) {
  char buf[32];
  auto r = std::to_chars(buf, buf + sizeof buf, hz, std::chars_format::general, 6);
  return std::string(buf, r.ptr);
}

void markDefaultTopic(std::vector<LogCandidate>& candidates) {
  int imu = 0, vec = 0;
  for (const auto& c : candidates) {
    MsgKind k = msgKindOf(c.type);
    imu += k == MsgKind::Imu && c.count > 0;
    vec += k == MsgKind::Vector3Stamped && c.count > 0;
  }
  for (auto& c : candidates) {
    MsgKind k = msgKindOf(c.type);
    c.columns = msgValueCount(k);
    c.selected = c.count > 0 && ((imu == 1 && k == MsgKind::Imu) || (imu == 0 && vec == 1 && k == MsgKind::Vector3Stamped));
  }
}

void TopicTable::add(const std::string& topic, const std::string& type, std::int64_t count, std::int64_t first_ns,
                     std::int64_t last_ns) {
  Entry& e = by_topic_[topic];
  if (e.type.empty()) e.type = type;
  if (count <= 0) return;
  if (e.count == 0 || first_ns < e.first) e.first = first_ns;
  if (e.count == 0 || last_ns > e.last) e.last = last_ns;
  e.count += count;
}

std::vector<LogCandidate> TopicTable::candidates() const {
  std::vector<LogCandidate> out;
  for (const auto& [name, e] : by_topic_) {
    LogCandidate c;
    c.name = name;
    c.type = e.type;
    c.count = e.count;
    if (e.count > 1 && e.last > e.first)
      c.rate_hz = static_cast<double>(e.count - 1) * 1e9 / static_cast<double>(e.last - e.first);
    out.push_back(std::move(c));
  }
  markDefaultTopic(out);
  return out;
}

Result<LogCandidate> chooseTopic(const Result<LogContents>& listing, const ImportOptions& options,
                                 const std::string& path, SampleSpec& spec) {
  if (!listing) return listing.error();
  const std::vector<LogCandidate>& candidates = listing->candidates;
  std::string all;
  for (const auto& c : candidates) all += (all.empty() ? "" : ", ") + c.name + " (" + c.type + ")";
  if (all.empty()) all = "none";
  std::optional<std::size_t> pick;
  if (options.topic) {
    for (std::size_t i = 0; i < candidates.size(); ++i)
      if (candidates[i].name == *options.topic) pick = i;
    if (!pick)
      return Error::layout("no topic " + *options.topic + " in the bag (topics: " + all + ")", path);
    const auto& c = candidates[*pick];
    if (msgKindOf(c.type) == MsgKind::None)
      return Error::layout("topic " + c.name + " is " + c.type +
                               ", not sensor_msgs/Imu or geometry_msgs/Vector3Stamped", path);
  } else {
    std::vector<LogCandidate> marked = candidates;
    markDefaultTopic(marked);
    std::string imus;
    for (std::size_t i = 0; i < marked.size(); ++i) {
      if (marked[i].selected) pick = i;
      if (msgKindOf(marked[i].type) != MsgKind::None) imus += (imus.empty() ? "" : ", ") + marked[i].name;
    }
    if (!pick) {
      if (imus.empty())
        return Error::layout("no sensor_msgs/Imu or geometry_msgs/Vector3Stamped topic with messages "
                             "(topics: " + all + ")", path);
      return Error::layout("several IMU topics (" + imus + "): choose one with --topic", path);
    }
  }
  const auto& c = candidates[*pick];
  if (c.count == 0) return Error::layout("topic " + c.name + " has no messages", path);
  spec.source = "topic " + c.name;
  spec.index_word = "message";
  spec.time_name = "header.stamp";
  msgAxes(msgKindOf(c.type), c.name, spec.names, spec.units);
  return c;
}

namespace {

// Output that grows as data arrive, up to the size the chunk claims: a corrupt size field costs no
// more memory than the chunk really decompresses to (a few times its compressed size at first).
class GrowingOutput {
 public:
  GrowingOutput(std::vector<std::uint8_t>& out, std::size_t claimed, std::size_t compressed)
      : out_(out), claimed_(claimed) {
    out_.resize(std::min<std::size_t>(claimed, 4 * compressed + 65536));
  }
  // Room after `used` bytes: grows (doubling, at most to the claimed size) when none is left.
  std::size_t room(std::size_t used) {
    if (used == out_.size() && out_.size() < claimed_)
      out_.resize(std::min<std::size_t>(claimed_, std::max<std::size_t>(2 * out_.size(), 65536)));
    return out_.size() - used;
  }
  [[nodiscard]] std::uint8_t* at(std::size_t used) { return out_.data() + used; }
  [[nodiscard]] std::size_t claimed() const { return claimed_; }

 private:
  std::vector<std::uint8_t>& out_;
  std::size_t claimed_;
};

// The decoders, each filling `out` to exactly `claimed` bytes; false with *why.
bool lz4Frame(std::span<const std::uint8_t> in, GrowingOutput& out, std::string* why) {
  LZ4F_dctx* ctx = nullptr;
  if (LZ4F_isError(LZ4F_createDecompressionContext(&ctx, LZ4F_VERSION))) {
    *why = "no lz4 context";
    return false;
  }
  std::size_t in_pos = 0, out_pos = 0, rc = 1;
  while (rc != 0 && in_pos < in.size()) {
    std::size_t in_n = in.size() - in_pos, out_n = out.room(out_pos);  // may grow: before out.at()
    rc = LZ4F_decompress(ctx, out.at(out_pos), &out_n, in.data() + in_pos, &in_n, nullptr);
    if (LZ4F_isError(rc)) break;
    in_pos += in_n;
    out_pos += out_n;
    if (in_n == 0 && out_n == 0) break;
  }
  LZ4F_freeDecompressionContext(ctx);
  if (LZ4F_isError(rc)) {
    *why = LZ4F_getErrorName(rc);
    return false;
  }
  if (rc != 0 || out_pos != out.claimed()) {
    *why = std::to_string(out_pos) + " bytes instead of " + std::to_string(out.claimed());
    return false;
  }
  return true;
}

bool bz2Stream(std::span<const std::uint8_t> in, GrowingOutput& out, std::string* why) {
  bz_stream s{};
  if (BZ2_bzDecompressInit(&s, 0, 0) != BZ_OK) {
    *why = "no bzip2 context";
    return false;
  }
  s.next_in = const_cast<char*>(reinterpret_cast<const char*>(in.data()));
  s.avail_in = static_cast<unsigned int>(in.size());
  std::size_t used = 0;
  int rc = BZ_OK;
  while (rc == BZ_OK) {
    const std::size_t room = out.room(used);
    if (room == 0) {
      rc = BZ_OUTBUFF_FULL;  // more data than the chunk claims
      break;
    }
    const std::size_t step = std::min<std::size_t>(room, 1u << 30);
    s.next_out = reinterpret_cast<char*>(out.at(used));
    s.avail_out = static_cast<unsigned int>(step);
    rc = BZ2_bzDecompress(&s);
    used += step - s.avail_out;
    if (rc == BZ_OK && s.avail_in == 0 && s.avail_out > 0) rc = BZ_UNEXPECTED_EOF;  // cut off
  }
  BZ2_bzDecompressEnd(&s);
  if (rc == BZ_STREAM_END && used == out.claimed()) return true;
  if (rc == BZ_STREAM_END) rc = BZ_OK;  // fewer bytes than claimed (code 0, as before)
  *why = "corrupt chunk, bzip2 code " + std::to_string(rc);
  return false;
}

bool zstdStream(std::span<const std::uint8_t> in, GrowingOutput& out, std::string* why) {
  ZSTD_DStream* z = ZSTD_createDStream();
  if (!z) {
    *why = "no zstd context";
    return false;
  }
  ZSTD_inBuffer src{in.data(), in.size(), 0};
  std::size_t used = 0, rc = 1;
  for (;;) {
    const std::size_t before = src.pos;
    const std::size_t room = out.room(used);  // may grow the buffer: before taking its address
    ZSTD_outBuffer dst{out.at(used), room, 0};
    rc = ZSTD_decompressStream(z, &dst, &src);
    used += dst.pos;
    if (ZSTD_isError(rc) || (rc == 0 && src.pos == src.size)) break;  // an error, or every frame done
    if (dst.pos == 0 && src.pos == before) break;                      // more than claimed, or cut off
  }
  ZSTD_freeDStream(z);
  if (!ZSTD_isError(rc) && rc == 0 && used == out.claimed()) return true;
  *why = "corrupt chunk" + std::string(ZSTD_isError(rc) ? ": " + std::string(ZSTD_getErrorName(rc)) : "");
  return false;
}

}  // namespace

bool decompressChunk(std::string_view compression, std::span<const std::uint8_t> in, std::size_t size,
                     std::vector<std::uint8_t>& out, std::string* why) {
  GrowingOutput o(out, size, in.size());
  std::string detail;
  if (compression == "bz2") {
    if (bz2Stream(in, o, &detail)) return true;
    *why = "a bz2 chunk does not decompress (" + detail + ")";
    return false;
  }
  if (compression == "zstd") {
    if (zstdStream(in, o, &detail)) return true;
    *why = "a zstd chunk does not decompress (" + detail + ")";
    return false;
  }
  if (compression == "lz4") {
    if (lz4Frame(in, o, &detail)) return true;
    *why = "an lz4 chunk does not decompress (corrupt chunk: " + detail + ")";
    return false;
  }
  *why = "unknown chunk compression '" + std::string(compression) + "'";
  return false;
}

MappedFile::~MappedFile() {
  if (data_ && size_ > 0) ::munmap(const_cast<std::uint8_t*>(data_), size_);
}

Status MappedFile::open(const std::string& path) {
  int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return Error::io(std::string("cannot open the file: ") + std::strerror(errno), path);
  struct stat sb {};
  if (::fstat(fd, &sb) != 0) {
    ::close(fd);
    return Error::io("cannot access the file", path);
  }
  size_ = static_cast<std::size_t>(sb.st_size);
  if (size_ > 0) {
    void* p = ::mmap(nullptr, size_, PROT_READ, MAP_PRIVATE, fd, 0);
    if (p == MAP_FAILED) {
      ::close(fd);
      size_ = 0;
      return Error::io(std::string("cannot map the file: ") + std::strerror(errno), path);
    }
    ::madvise(p, size_, MADV_SEQUENTIAL);
    data_ = static_cast<const std::uint8_t*>(p);
  }
  ::close(fd);
  return Ok{};
}

}  // namespace allanite::detail
