// libFuzzer harness over the bag parsers: the ROS 1 bag and MCAP readers (listing, topic choice
// and a full read) and the message decoders. The first byte picks the parser.
// SPDX-License-Identifier: GPL-3.0-or-later
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

#include "log_reader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace allanite;
  using namespace allanite::detail;
  if (size < 1) return 0;
  const std::uint8_t sel = data[0];
  std::span<const std::uint8_t> bytes(data + 1, size - 1);
  if ((sel & 3) == 2) {  // the message decoders on their own
    std::int64_t t = 0;
    double v[6];
    std::string why;
    const MsgKind kind = (sel & 4) ? MsgKind::Imu : MsgKind::Vector3Stamped;
    (void)decodeMessage(kind, (sel & 8) ? MsgEncoding::Cdr : MsgEncoding::Ros1, bytes.data(), bytes.size(), &t, v, &why);
    return 0;
  }
  // readers: a bag needs its magic; the fuzzer gets it for free so that it explores the records
  std::basic_string<std::uint8_t> buf;
  const bool mcap = (sel & 1) != 0;
  if (sel & 4) {
    static const std::uint8_t kRos1[] = {'#', 'R', 'O', 'S', 'B', 'A', 'G', ' ', 'V', '2', '.', '0', '\n'};
    static const std::uint8_t kMcap[] = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};
    if (mcap) buf.assign(kMcap, kMcap + sizeof kMcap);
    else buf.assign(kRos1, kRos1 + sizeof kRos1);
  }
  buf.append(bytes.data(), bytes.size());
  std::span<const std::uint8_t> in(buf.data(), buf.size());
  auto reader = mcap ? mcapReaderFromBytes(in, "fuzz.mcap") : ros1ReaderFromBytes(in, "fuzz.bag");
  auto l = reader->list();
  if (!l) return 0;
  ImportOptions o;
  if ((sel & 16) && !l->candidates.empty()) o.topic = l->candidates[sel % l->candidates.size()].name;
  SampleSpec spec;
  if (!reader->select(o, spec)) return 0;
  double sum = 0;
  std::size_t n = spec.names.size();
  auto st = reader->read([&](std::int64_t t, const double* v) {
    for (std::size_t k = 0; k < n; ++k) sum += v[k];
    sum += static_cast<double>(t);
    return true;
  }, {});
  (void)st;
  (void)sum;
  return 0;
}
