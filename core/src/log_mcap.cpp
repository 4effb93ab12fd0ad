// MCAP reader (the MCAP format specification, mcap.dev/spec): records of opcode, u64 length and
// content; Schema and Channel records name each topic's type and encoding; Message records carry
// CDR (ROS 2) or ROS 1 serialized messages; Chunks hold records plain, zstd- or lz4-compressed.
// The data section is read in file order; the summary section is not needed.
// SPDX-License-Identifier: GPL-3.0-or-later
#include <zlib.h>

#include <cstring>
#include <map>
#include <optional>

#include "log_reader.hpp"

namespace allanite::detail {
namespace {

constexpr std::uint8_t kMagic[8] = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};
constexpr std::uint8_t kOpHeader = 0x01, kOpFooter = 0x02, kOpSchema = 0x03, kOpChannel = 0x04, kOpMessage = 0x05,
                       kOpChunk = 0x06, kOpDataEnd = 0x0F;

// Bounds-checked little-endian reads over one record's content.
class In {
 public:
  explicit In(std::span<const std::uint8_t> b) : b_(b) {}
  template <class T>
  bool get(T& v) {
    if (sizeof(T) > b_.size() - p_) return false;
    std::memcpy(&v, b_.data() + p_, sizeof(T));
    p_ += sizeof(T);
    return true;
  }
  bool str(std::string_view& s) {
    std::uint32_t n = 0;
    if (!get(n) || n > b_.size() - p_) return false;
    s = std::string_view(reinterpret_cast<const char*>(b_.data() + p_), n);
    p_ += n;
    return true;
  }
  template <class Len>
  bool bytes(std::span<const std::uint8_t>& s) {
    Len n = 0;
    if (!get(n) || n > b_.size() - p_) return false;
    s = b_.subspan(p_, static_cast<std::size_t>(n));
    p_ += static_cast<std::size_t>(n);
    return true;
  }
  std::span<const std::uint8_t> rest() const { return b_.subspan(p_); }

 private:
  std::span<const std::uint8_t> b_;
  std::size_t p_ = 0;
};

struct Channel {
  std::string topic, type, encoding;
  std::uint16_t schema = 0;
};

struct Stats {
  std::int64_t count = 0, first = 0, last = 0;
};

class McapReader final : public LogReader {
 public:
  McapReader(std::span<const std::uint8_t> bytes, std::string path) : b_(bytes), path_(std::move(path)) {}

  Result<LogContents> list() override {
    if (!listed_) {
      auto st = walk([&](std::uint16_t ch, std::uint64_t log_time, std::span<const std::uint8_t>) {
        auto& s = stats_[ch];
        const auto t = static_cast<std::int64_t>(log_time);
        if (s.count == 0 || t < s.first) s.first = t;
        s.last = std::max(s.last, t);
        ++s.count;
        return true;
      }, {});
      if (!st && channels_.empty()) return st.error();
      if (!st) walk_error_ = st.error();  // the channels are listed; why their counts may be short
      listed_ = true;
      TopicTable table;
      for (const auto& [id, c] : channels_) {
        auto it = stats_.find(id);
        if (it == stats_.end()) table.add(c.topic, typeOf(c), 0, 0, 0);
        else table.add(c.topic, typeOf(c), it->second.count, it->second.first, it->second.last);
      }
      contents_.candidates = table.candidates();
    }
    return contents_;
  }

  Status select(const ImportOptions& options, SampleSpec& spec) override {
    auto pick = chooseTopic(list(), options, path_, spec);
    if (!pick) return walk_error_ ? *walk_error_ : pick.error();  // a corrupt chunk says more
    topic_ = pick->name;
    kind_ = msgKindOf(pick->type);
    source_ = spec.source;
    wanted_.clear();
    for (const auto& [id, c] : channels_) {
      if (c.topic != topic_) continue;
      if (c.encoding != "cdr" && c.encoding != "ros1")
        return Error::format("topic " + topic_ + " has message encoding '" + c.encoding +
                                 "' (cdr or ros1 are read)", path_);
      wanted_[id] = c.encoding == "cdr" ? MsgEncoding::Cdr : MsgEncoding::Ros1;
    }
    return Ok{};
  }

  Status read(const SampleFn& fn, const ProgressFn& progress) override {
    std::int64_t index = 0;
    std::vector<double> v(static_cast<std::size_t>(msgValueCount(kind_)));
    std::optional<Error> stop;
    auto st = walk([&](std::uint16_t ch, std::uint64_t, std::span<const std::uint8_t> data) {
      auto it = wanted_.find(ch);
      if (it == wanted_.end()) return true;
      ++index;
      std::int64_t t = 0;
      std::string why;
      if (!decodeMessage(kind_, it->second, data.data(), data.size(), &t, v.data(), &why)) {
        stop = Error::format(source_ + ", message " + std::to_string(index) + ": " + why, path_);
        return false;
      }
      if (!fn(t, v.data())) {
        stop = Error::cancelled(path_);
        return false;
      }
      return true;
    }, progress, &index);
    if (stop) return *stop;
    return st;
  }

 private:
  std::string typeOf(const Channel& c) const {
    auto it = schemas_.find(c.schema);
    return it == schemas_.end() ? std::string("(no schema)") : it->second;
  }

  // Walks the data section; on_message(channel, log_time, data) false = stop.
  template <class OnMessage>
  Status walk(OnMessage&& on_message, const ProgressFn& progress, const std::int64_t* index = nullptr) {
    auto where = [&](std::size_t pos) {
      std::string s = source_.empty() ? "" : source_ + ": ";
      s += "at byte " + std::to_string(pos);
      if (index) s += " (after message " + std::to_string(*index) + ")";
      return s + ": ";
    };
    if (b_.size() < 8 || std::memcmp(b_.data(), kMagic, 8) != 0)
      return Error::format("not an MCAP file (no MCAP magic)", path_);
    std::size_t pos = 8;
    std::size_t chunks = 0;
    while (pos < b_.size()) {
      if (b_.size() - pos < 9)
        return Error::format(where(pos) + "the file is cut off inside a record header (truncated?)", path_);
      const std::uint8_t op = b_[pos];
      std::uint64_t len;
      std::memcpy(&len, b_.data() + pos + 1, 8);
      if (len > b_.size() - pos - 9)
        return Error::format(where(pos) + "the file is cut off inside a record (truncated?)", path_);
      auto content = b_.subspan(pos + 9, static_cast<std::size_t>(len));
      if (op == kOpDataEnd || op == kOpFooter) return Ok{};
      if (op == kOpChunk) {
        ++chunks;
        auto recs = chunkRecords(content, pos, where);
        if (!recs) return recs.error();
        std::size_t ip = 0;
        auto data = *recs;
        while (ip < data.size()) {
          std::uint64_t ilen = 0;
          if (data.size() - ip < 9 || (std::memcpy(&ilen, data.data() + ip + 1, 8), ilen > data.size() - ip - 9))
            return Error::format(where(pos) + "chunk " + std::to_string(chunks) +
                                     " is corrupt (a record runs past its end)", path_);
          auto r = record(data[ip], data.subspan(ip + 9, static_cast<std::size_t>(ilen)), on_message);
          if (!r) return Error::format(where(pos) + "chunk " + std::to_string(chunks) + " holds a malformed record", path_);
          if (*r == 0) return Ok{};
          ip += 9 + static_cast<std::size_t>(ilen);
        }
      } else {
        auto r = record(op, content, on_message);
        if (!r) return Error::format(where(pos) + "a malformed record (opcode " + std::to_string(op) + ")", path_);
        if (*r == 0) return Ok{};
      }
      pos += 9 + static_cast<std::size_t>(len);
      if (progress && !progress(static_cast<double>(pos) / static_cast<double>(b_.size())))
        return Error::cancelled(path_);
    }
    return Error::format(where(pos) + "the file ends without a data-end record or footer (truncated?)", path_);
  }

  // One record outside or inside a chunk: 1 = go on, 0 = stop, nullopt = malformed.
  template <class OnMessage>
  std::optional<int> record(std::uint8_t op, std::span<const std::uint8_t> content, OnMessage&& on_message) {
    In in(content);
    if (op == kOpSchema) {
      std::uint16_t id = 0;
      std::string_view name, encoding;
      if (!in.get(id) || !in.str(name) || !in.str(encoding)) return std::nullopt;
      schemas_[id] = std::string(name);
    } else if (op == kOpChannel) {
      Channel c;
      std::uint16_t id = 0;
      std::string_view topic, enc;
      if (!in.get(id) || !in.get(c.schema) || !in.str(topic) || !in.str(enc)) return std::nullopt;
      c.topic = std::string(topic);
      c.encoding = std::string(enc);
      if (!channels_.count(id)) channels_[id] = std::move(c);
    } else if (op == kOpMessage) {
      std::uint16_t ch = 0;
      std::uint32_t seq = 0;
      std::uint64_t log_time = 0, pub_time = 0;
      if (!in.get(ch) || !in.get(seq) || !in.get(log_time) || !in.get(pub_time)) return std::nullopt;
      return on_message(ch, log_time, in.rest()) ? 1 : 0;
    } else if (op == kOpHeader && content.size() < 8) {
      return std::nullopt;
    }
    return 1;
  }

  template <class Where>
  Result<std::span<const std::uint8_t>> chunkRecords(std::span<const std::uint8_t> content, std::size_t pos,
                                                     Where&& where) {
    In in(content);
    std::uint64_t start = 0, end = 0, usize = 0;
    std::uint32_t crc = 0;
    std::string_view comp;
    std::span<const std::uint8_t> recs;
    if (!in.get(start) || !in.get(end) || !in.get(usize) || !in.get(crc) || !in.str(comp) ||
        !in.bytes<std::uint64_t>(recs))
      return Error::format(where(pos) + "a malformed chunk record", path_);
    // the uncompressed records' CRC-32 (0 = not computed); zstd and lz4 frames may carry none
    auto checked = [&](std::span<const std::uint8_t> d) -> Result<std::span<const std::uint8_t>> {
      if (crc != 0 && static_cast<std::uint32_t>(crc32(0L, d.data(), static_cast<uInt>(d.size()))) != crc)
        return Error::format(where(pos) + "a chunk fails its CRC check (corrupt chunk)", path_);
      return d;
    };
    if (comp.empty()) return checked(recs);
    if (usize > (std::uint64_t{1} << 32))
      return Error::format(where(pos) + "a chunk claims " + std::to_string(usize) + " bytes", path_);
    if (comp != "zstd" && comp != "lz4")  // MCAP's well-known chunk compressions
      return Error::format(where(pos) + "unknown chunk compression '" + std::string(comp) + "'", path_);
    std::string why;
    if (!decompressChunk(comp, recs, static_cast<std::size_t>(usize), buf_, &why))
      return Error::format(where(pos) + why, path_);
    return checked(std::span<const std::uint8_t>(buf_.data(), buf_.size()));
  }

  std::span<const std::uint8_t> b_;
  std::string path_;
  bool listed_ = false;
  std::optional<Error> walk_error_;
  LogContents contents_;
  std::map<std::uint16_t, std::string> schemas_;
  std::map<std::uint16_t, Channel> channels_;
  std::map<std::uint16_t, Stats> stats_;
  std::string topic_, source_;
  MsgKind kind_ = MsgKind::None;
  std::map<std::uint16_t, MsgEncoding> wanted_;
  std::vector<std::uint8_t> buf_;
};

}  // namespace

std::unique_ptr<LogReader> mcapReaderFromBytes(std::span<const std::uint8_t> bytes, const std::string& path) {
  return std::make_unique<McapReader>(bytes, path);
}

}  // namespace allanite::detail
