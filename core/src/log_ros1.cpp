// ROS 1 bag reader: the documented bag format 2.0 (wiki.ros.org/Bags/Format/2.0) — records of
// header fields and data, chunks stored plain, bz2 (libbz2) or lz4 (the LZ4 frame format, liblz4),
// connection records naming topic and type, message records with the connection id.
// Debian's librosbag-storage-dev cannot be used outside a ROS workspace: its bag.h includes
// pluginlib, which Debian does not package.
// SPDX-License-Identifier: GPL-3.0-or-later

#include <algorithm>
#include <cstring>
#include <map>
#include <optional>

#include "log_reader.hpp"

namespace allanite::detail {
namespace {

constexpr std::string_view kMagic = "#ROSBAG V2.0\n";
// the record ops read here (the bag header 0x03 and chunk info 0x06 records are skipped)
constexpr std::uint8_t kOpMessage = 0x02, kOpIndex = 0x04, kOpChunk = 0x05, kOpConnection = 0x07;
// The standard definitions' MD5 sums (genmsg), so that a changed definition is not misread.
constexpr std::string_view kImuMd5 = "6a62c6daae103f4ff57a132d6f95cec2";
constexpr std::string_view kVector3StampedMd5 = "7b324c7325e683bf02a9b14b01090ec7";

std::uint32_t u32(const std::uint8_t* p) {
  std::uint32_t v;
  std::memcpy(&v, p, 4);
  return v;
}

// One record: its header fields and data, bounds-checked against the buffer.
struct Record {
  std::map<std::string_view, std::string_view> fields;
  std::span<const std::uint8_t> data;
  std::size_t end = 0;  // offset just past the record
  [[nodiscard]] std::optional<std::string_view> field(std::string_view name) const {
    auto it = fields.find(name);
    if (it == fields.end()) return std::nullopt;
    return it->second;
  }
  [[nodiscard]] int op() const {
    auto f = field("op");
    return f && f->size() == 1 ? static_cast<unsigned char>((*f)[0]) : -1;
  }
  template <class T>
  [[nodiscard]] std::optional<T> num(std::string_view name) const {
    auto f = field(name);
    if (!f || f->size() != sizeof(T)) return std::nullopt;
    T v;
    std::memcpy(&v, f->data(), sizeof(T));
    return v;
  }
};

// Parses "len name=value" fields; false when malformed.
bool parseFields(std::span<const std::uint8_t> h, std::map<std::string_view, std::string_view>& out) {
  std::size_t p = 0;
  while (p < h.size()) {
    if (h.size() - p < 4) return false;
    std::uint32_t len = u32(h.data() + p);
    p += 4;
    if (len > h.size() - p) return false;
    std::string_view f(reinterpret_cast<const char*>(h.data() + p), len);
    auto eq = f.find('=');
    if (eq == std::string_view::npos) return false;
    out[f.substr(0, eq)] = f.substr(eq + 1);
    p += len;
  }
  return true;
}

// Reads the record at `pos`; an error text when it does not fit or is malformed.
std::optional<std::string> readRecord(std::span<const std::uint8_t> b, std::size_t pos, Record& r) {
  r.fields.clear();
  if (b.size() - pos < 4) return "cut off inside a record header length";
  std::uint32_t hl = u32(b.data() + pos);
  if (hl > b.size() - pos - 4) return "cut off inside a record header";
  auto header = b.subspan(pos + 4, hl);
  std::size_t dpos = pos + 4 + hl;
  if (b.size() - dpos < 4) return "cut off before a record's data length";
  std::uint32_t dl = u32(b.data() + dpos);
  if (dl > b.size() - dpos - 4) return "cut off inside a record's data";
  if (!parseFields(header, r.fields)) return "a malformed record header";
  r.data = b.subspan(dpos + 4, dl);
  r.end = dpos + 4 + dl;
  return std::nullopt;
}

struct Connection {
  std::string topic, type, md5;
};

struct TopicStats {
  std::int64_t count = 0;
  std::int64_t first = 0, last = 0;  // record times, ns
};

std::int64_t timeNs(std::string_view t) {
  if (t.size() != 8) return 0;
  std::uint32_t s, n;
  std::memcpy(&s, t.data(), 4);
  std::memcpy(&n, t.data() + 4, 4);
  return static_cast<std::int64_t>(s) * 1000000000 + n;
}

class Ros1Reader final : public LogReader {
 public:
  Ros1Reader(std::span<const std::uint8_t> bytes, std::string path) : b_(bytes), path_(std::move(path)) {}

  Result<LogContents> list() override {
    if (auto st = scan(); !st) return st.error();
    TopicTable table;
    for (const auto& [id, conn] : conns_) {
      auto it = stats_.find(id);
      if (it == stats_.end()) table.add(conn.topic, conn.type, 0, 0, 0);
      else table.add(conn.topic, conn.type, it->second.count, it->second.first, it->second.last);
    }
    LogContents c;
    c.candidates = table.candidates();
    return c;
  }

  Status select(const ImportOptions& options, SampleSpec& spec) override {
    auto pick = chooseTopic(list(), options, path_, spec);
    if (!pick) return pick.error();
    topic_ = pick->name;
    kind_ = msgKindOf(pick->type);
    for (auto id : topics_[topic_]) {
      const auto& c = conns_.at(id);
      std::string_view want = kind_ == MsgKind::Imu ? kImuMd5 : kVector3StampedMd5;
      if (c.md5 != want && c.md5 != "*")
        return Error::format("topic " + topic_ + ": " + c.type + " with MD5 sum " + c.md5 +
                                 " is not the standard definition (" + std::string(want) + ")", path_);
      wanted_.push_back(id);
    }
    source_ = spec.source;
    return Ok{};
  }

  Status read(const SampleFn& fn, const ProgressFn& progress) override {
    std::int64_t index = 0;
    std::vector<double> v(static_cast<std::size_t>(msgValueCount(kind_)));
    std::optional<Error> stop;
    auto onRecord = [&](const Record& r) -> bool {
      if (r.op() != kOpMessage) return true;
      auto conn = r.num<std::uint32_t>("conn");
      if (!conn || std::find(wanted_.begin(), wanted_.end(), *conn) == wanted_.end()) return true;
      ++index;
      std::int64_t t = 0;
      std::string why;
      if (!decodeMessage(kind_, MsgEncoding::Ros1, r.data.data(), r.data.size(), &t, v.data(), &why)) {
        stop = Error::format(source_ + ", message " + std::to_string(index) + ": " + why, path_);
        return false;
      }
      if (!fn(t, v.data())) {
        stop = Error::cancelled(path_);
        return false;
      }
      return true;
    };
    auto st = walk(true, onRecord, progress, &index);
    if (stop) return *stop;
    return st;
  }

 private:
  // Walks the top-level records (and, with `descend`, the records inside chunks). An error names
  // the byte offset and, through *index, the last complete message of the selection.
  template <class OnRecord>
  Status walk(bool descend, OnRecord&& on_record, const ProgressFn& progress, const std::int64_t* index) {
    auto where = [&](std::size_t pos) {
      std::string s = source_.empty() ? "" : source_ + ": ";
      s += "at byte " + std::to_string(pos);
      if (index) s += " (after message " + std::to_string(*index) + ")";
      return s + ": ";
    };
    if (b_.size() < kMagic.size() ||
        std::memcmp(b_.data(), kMagic.data(), kMagic.size()) != 0)
      return Error::format("not a ROS bag of format 2.0 (the file does not start with #ROSBAG V2.0)", path_);
    std::size_t pos = kMagic.size();
    Record r, inner;
    std::size_t chunks = 0;
    while (pos < b_.size()) {
      if (auto e = readRecord(b_, pos, r))
        return Error::format(where(pos) + "the bag is " + *e + " (truncated?)", path_);
      const int op = r.op();
      if (op == kOpChunk && descend) {
        ++chunks;
        auto raw = chunkData(r, pos, where);
        if (!raw) return raw.error();
        auto data = *raw;
        std::size_t ip = 0;
        while (ip < data.size()) {
          if (auto e = readRecord(data, ip, inner))
            return Error::format(where(pos) + "chunk " + std::to_string(chunks) + " is corrupt (" + *e + ")", path_);
          if (inner.op() == kOpConnection) addConnection(inner);
          if (!on_record(inner)) return Ok{};
          ip = inner.end;
        }
      } else {
        if (op == kOpConnection) addConnection(r);
        if (!on_record(r)) return Ok{};
      }
      pos = r.end;
      if (progress && !progress(static_cast<double>(pos) / static_cast<double>(b_.size())))
        return Error::cancelled(path_);
    }
    return Ok{};
  }

  // The uncompressed records of a chunk (a view into the file when stored plain).
  template <class Where>
  Result<std::span<const std::uint8_t>> chunkData(const Record& r, std::size_t pos, Where&& where) {
    auto comp = r.field("compression");
    auto size = r.num<std::uint32_t>("size");
    if (!comp || !size) return Error::format(where(pos) + "a chunk without compression or size", path_);
    if (*comp == "none") return r.data;
    if (*comp != "bz2" && *comp != "lz4")  // bag 2.0 chunks: none, bz2 or lz4
      return Error::format(where(pos) + "unknown chunk compression '" + std::string(*comp) + "'", path_);
    std::string why;
    if (!decompressChunk(*comp, r.data, *size, buf_, &why)) return Error::format(where(pos) + why, path_);
    return std::span<const std::uint8_t>(buf_.data(), buf_.size());
  }

  void addConnection(const Record& r) {
    auto id = r.num<std::uint32_t>("conn");
    if (!id || conns_.count(*id)) return;
    std::map<std::string_view, std::string_view> f;
    if (!parseFields(r.data, f)) return;
    Connection c;
    auto topic = r.field("topic");
    c.topic = std::string(topic ? *topic : f["topic"]);
    c.type = std::string(f["type"]);
    c.md5 = std::string(f["md5sum"]);
    topics_[c.topic].push_back(*id);
    conns_[*id] = std::move(c);
  }

  // Finds connections and per-connection counts: from the index records when the bag has them,
  // else by reading every chunk.
  Status scan() {
    if (scanned_) return Ok{};
    scanned_ = true;
    bool indexed = false;
    auto top = walk(false, [&](const Record& r) {
      if (r.op() == kOpIndex) {
        auto conn = r.num<std::uint32_t>("conn");
        auto count = r.num<std::uint32_t>("count");
        if (!conn || !count || r.data.size() < std::size_t{12} * *count) return true;
        indexed = true;
        auto& s = stats_[*conn];
        for (std::uint32_t i = 0; i < *count; ++i) {
          std::int64_t t = timeNs(std::string_view(reinterpret_cast<const char*>(r.data.data()) + 12 * i, 8));
          if (s.count == 0 || t < s.first) s.first = t;
          s.last = std::max(s.last, t);
          ++s.count;
        }
      }
      return true;
    }, {}, nullptr);
    if (top && indexed && !conns_.empty()) return Ok{};
    if (!top && top.error().message.find("not a ROS bag") != std::string::npos) return top.error();
    // unindexed or cut off: count inside the chunks, up to the first problem
    stats_.clear();
    auto deep = walk(true, [&](const Record& r) {
      if (r.op() == kOpMessage) {
        auto conn = r.num<std::uint32_t>("conn");
        auto time = r.field("time");
        if (!conn || !time) return true;
        auto& s = stats_[*conn];
        std::int64_t t = timeNs(*time);
        if (s.count == 0 || t < s.first) s.first = t;
        s.last = std::max(s.last, t);
        ++s.count;
      }
      return true;
    }, {}, nullptr);
    if (conns_.empty()) {
      if (!deep) return deep.error();
      return Error::layout("the bag has no connections (no topics)", path_);
    }
    return Ok{};
  }

  std::span<const std::uint8_t> b_;
  std::string path_;
  std::string source_;
  bool scanned_ = false;
  std::map<std::uint32_t, Connection> conns_;
  std::map<std::string, std::vector<std::uint32_t>> topics_;
  std::map<std::uint32_t, TopicStats> stats_;
  std::string topic_;
  MsgKind kind_ = MsgKind::None;
  std::vector<std::uint32_t> wanted_;
  std::vector<std::uint8_t> buf_;
};

}  // namespace

std::unique_ptr<LogReader> ros1ReaderFromBytes(std::span<const std::uint8_t> bytes, const std::string& path) {
  return std::make_unique<Ros1Reader>(bytes, path);
}

}  // namespace allanite::detail
