// Test writers for the binary log formats, following the published specifications: ROS 2 .db3
// (rosbag2's SQLite schema, CDR little-endian sensor_msgs/msg/Imu), MCAP (mcap.dev/spec, chunks
// plain, zstd or lz4) and the ROS 1 bag format 2.0 (wiki.ros.org/Bags/Format/2.0, indexed, for the
// benchmark and the broken-file cases; the python3-rosbag fixtures check the reader against
// ROS's own writer). Also the CSV of the same samples and the python fixture runner.
// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <bzlib.h>
#include <hdf5.h>
#include <lz4frame.h>
#include <matio.h>
#include <sqlite3.h>
#include <zlib.h>
#include <zstd.h>

#include <array>
#include <charconv>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

namespace allanite::test {

// IMU samples: stamps in ns and gyro x/y/z (rad/s), accel x/y/z (m/s^2).
struct ImuLog {
  std::vector<std::int64_t> t_ns;
  std::vector<std::array<double, 6>> v;
};

// n samples at rate_hz from t0_ns, white noise around a bias (fixed seed).
inline ImuLog makeImuLog(std::size_t n, double rate_hz = 200.0, std::int64_t t0_ns = 1000000000000LL,
                         std::uint64_t seed = 12) {
  ImuLog log;
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.0, 1e-3), a(0.0, 2e-2);
  const auto step = static_cast<std::int64_t>(std::llround(1e9 / rate_hz));
  for (std::size_t i = 0; i < n; ++i) {
    log.t_ns.push_back(t0_ns + static_cast<std::int64_t>(i) * step);
    log.v.push_back({1e-4 + g(rng), -2e-4 + g(rng), 3e-4 + g(rng), 0.01 + a(rng), -0.02 + a(rng), 9.81 + a(rng)});
  }
  return log;
}

inline void writeCsv(const std::filesystem::path& path, const ImuLog& log) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  std::fprintf(f, "time,gyro_x,gyro_y,gyro_z,accel_x,accel_y,accel_z\n");
  for (std::size_t i = 0; i < log.t_ns.size(); ++i) {
    const std::int64_t t = log.t_ns[i];
    std::fprintf(f, "%lld.%09lld", static_cast<long long>(t / 1000000000), static_cast<long long>(t % 1000000000));
    for (double x : log.v[i]) {
      // Not printf: under QApplication the C locale follows the environment (a decimal comma).
      char buf[32];
      const auto r = std::to_chars(buf, buf + sizeof buf, x);
      std::fprintf(f, ",%.*s", static_cast<int>(r.ptr - buf), buf);
    }
    std::fprintf(f, "\n");
  }
  std::fclose(f);
}

// ---- serialization -----------------------------------------------------------------------

class Bytes {
 public:
  template <class T>
  void put(T v) {
    const std::size_t at = b.size();
    b.resize(at + sizeof(T));
    std::memcpy(b.data() + at, &v, sizeof(T));
  }
  void raw(const void* p, std::size_t n) {
    const auto* q = static_cast<const std::uint8_t*>(p);
    b.insert(b.end(), q, q + n);
  }
  void str32(const std::string& s) {
    put(static_cast<std::uint32_t>(s.size()));
    raw(s.data(), s.size());
  }
  void align(std::size_t a, std::size_t origin) {
    while ((b.size() - origin) % a) b.push_back(0);
  }
  std::vector<std::uint8_t> b;
};

// Imu after its header (both encodings, the doubles already 8-aligned in CDR): orientation,
// covariance, angular velocity, covariance, linear acceleration, covariance.
inline void imuBody(Bytes& o, const std::array<double, 6>& v) {
  const double q[4] = {0, 0, 0, 1};
  const double cov[9] = {};
  o.raw(q, sizeof q);
  o.raw(cov, sizeof cov);
  o.raw(v.data(), 24);
  o.raw(cov, sizeof cov);
  o.raw(v.data() + 3, 24);
  o.raw(cov, sizeof cov);
}

// sensor_msgs/msg/Imu in CDR little endian (encapsulation 0x0001), as rosbag2 stores it.
inline std::vector<std::uint8_t> imuCdr(std::int64_t t_ns, const std::array<double, 6>& v) {
  Bytes o;
  o.raw("\x00\x01\x00\x00", 4);
  o.put(static_cast<std::int32_t>(t_ns / 1000000000));
  o.put(static_cast<std::uint32_t>(t_ns % 1000000000));
  const std::string frame = "imu_link";
  o.put(static_cast<std::uint32_t>(frame.size() + 1));
  o.raw(frame.c_str(), frame.size() + 1);
  o.align(8, 4);
  imuBody(o, v);
  return o.b;
}

// sensor_msgs/Imu in the ROS 1 serialization.
inline std::vector<std::uint8_t> imuRos1(std::int64_t t_ns, const std::array<double, 6>& v, std::uint32_t seq) {
  Bytes o;
  o.put(seq);
  o.put(static_cast<std::uint32_t>(t_ns / 1000000000));
  o.put(static_cast<std::uint32_t>(t_ns % 1000000000));
  o.str32("imu_link");
  imuBody(o, v);
  return o.b;
}

// ---- ROS 2 .db3 ---------------------------------------------------------------------------

struct Db3Topic {
  std::string name, type;
  const ImuLog* log = nullptr;  // nullptr: no messages
};

inline void writeDb3(const std::filesystem::path& path, const std::vector<Db3Topic>& topics) {
  std::filesystem::remove(path);
  sqlite3* db = nullptr;
  sqlite3_open(path.c_str(), &db);
  sqlite3_exec(db,
               "CREATE TABLE schema(schema_version INTEGER PRIMARY KEY, ros_distro TEXT NOT NULL);"
               "INSERT INTO schema VALUES(3, 'humble');"
               "CREATE TABLE topics(id INTEGER PRIMARY KEY, name TEXT NOT NULL, type TEXT NOT NULL,"
               " serialization_format TEXT NOT NULL, offered_qos_profiles TEXT NOT NULL);"
               "CREATE TABLE messages(id INTEGER PRIMARY KEY, topic_id INTEGER NOT NULL, timestamp INTEGER NOT NULL,"
               " data BLOB NOT NULL);"
               "CREATE INDEX timestamp_idx ON messages (timestamp ASC);"
               "BEGIN;",
               nullptr, nullptr, nullptr);
  sqlite3_stmt* ti = nullptr;
  sqlite3_stmt* mi = nullptr;
  sqlite3_prepare_v2(db, "INSERT INTO topics(id, name, type, serialization_format, offered_qos_profiles) "
                         "VALUES(?, ?, ?, 'cdr', '')", -1, &ti, nullptr);
  sqlite3_prepare_v2(db, "INSERT INTO messages(topic_id, timestamp, data) VALUES(?, ?, ?)", -1, &mi, nullptr);
  for (std::size_t k = 0; k < topics.size(); ++k) {
    sqlite3_bind_int64(ti, 1, static_cast<sqlite3_int64>(k + 1));
    sqlite3_bind_text(ti, 2, topics[k].name.c_str(), -1, SQLITE_TRANSIENT);
    sqlite3_bind_text(ti, 3, topics[k].type.c_str(), -1, SQLITE_TRANSIENT);
    sqlite3_step(ti);
    sqlite3_reset(ti);
  }
  for (std::size_t k = 0; k < topics.size(); ++k) {
    if (!topics[k].log) continue;
    const ImuLog& log = *topics[k].log;
    for (std::size_t i = 0; i < log.t_ns.size(); ++i) {
      auto data = imuCdr(log.t_ns[i], log.v[i]);
      sqlite3_bind_int64(mi, 1, static_cast<sqlite3_int64>(k + 1));
      sqlite3_bind_int64(mi, 2, log.t_ns[i] + 1000000);  // receive time 1 ms after the stamp
      sqlite3_bind_blob(mi, 3, data.data(), static_cast<int>(data.size()), SQLITE_TRANSIENT);
      sqlite3_step(mi);
      sqlite3_reset(mi);
    }
  }
  sqlite3_finalize(ti);
  sqlite3_finalize(mi);
  sqlite3_exec(db, "COMMIT;", nullptr, nullptr, nullptr);
  sqlite3_close(db);
}

// ---- MCAP ---------------------------------------------------------------------------------

inline std::vector<std::uint8_t> lz4Frame(const std::vector<std::uint8_t>& in) {
  std::vector<std::uint8_t> out(LZ4F_compressFrameBound(in.size(), nullptr));
  out.resize(LZ4F_compressFrame(out.data(), out.size(), in.data(), in.size(), nullptr));
  return out;
}

// compression: "", "zstd" or "lz4"; `per_chunk` messages per chunk.
inline void writeMcap(const std::filesystem::path& path, const ImuLog& log, const std::string& compression,
                      std::size_t per_chunk = 1000) {
  Bytes f;
  f.raw("\x89MCAP0\r\n", 8);
  auto record = [](Bytes& out, std::uint8_t op, const Bytes& content) {
    out.put(op);
    out.put(static_cast<std::uint64_t>(content.b.size()));
    out.raw(content.b.data(), content.b.size());
  };
  Bytes h;
  h.str32("ros2");
  h.str32("allanite-test");
  record(f, 0x01, h);
  Bytes schema;
  schema.put(std::uint16_t{1});
  schema.str32("sensor_msgs/msg/Imu");
  schema.str32("ros2msg");
  schema.str32("");
  record(f, 0x03, schema);
  Bytes channel;
  channel.put(std::uint16_t{1});
  channel.put(std::uint16_t{1});
  channel.str32("/imu");
  channel.str32("cdr");
  channel.put(std::uint32_t{0});
  record(f, 0x04, channel);
  for (std::size_t a = 0; a < log.t_ns.size(); a += per_chunk) {
    const std::size_t b = std::min(log.t_ns.size(), a + per_chunk);
    Bytes recs;
    for (std::size_t i = a; i < b; ++i) {
      Bytes m;
      m.put(std::uint16_t{1});
      m.put(static_cast<std::uint32_t>(i));
      m.put(static_cast<std::uint64_t>(log.t_ns[i] + 1000000));
      m.put(static_cast<std::uint64_t>(log.t_ns[i]));
      auto data = imuCdr(log.t_ns[i], log.v[i]);
      m.raw(data.data(), data.size());
      record(recs, 0x05, m);
    }
    std::vector<std::uint8_t> packed = recs.b;
    if (compression == "zstd") {
      packed.resize(ZSTD_compressBound(recs.b.size()));
      packed.resize(ZSTD_compress(packed.data(), packed.size(), recs.b.data(), recs.b.size(), 3));
    } else if (compression == "lz4") {
      packed = lz4Frame(recs.b);
    }
    Bytes chunk;
    chunk.put(static_cast<std::uint64_t>(log.t_ns[a]));
    chunk.put(static_cast<std::uint64_t>(log.t_ns[b - 1]));
    chunk.put(static_cast<std::uint64_t>(recs.b.size()));
    chunk.put(static_cast<std::uint32_t>(crc32(0L, recs.b.data(), static_cast<uInt>(recs.b.size()))));
    chunk.str32(compression);
    chunk.put(static_cast<std::uint64_t>(packed.size()));
    chunk.raw(packed.data(), packed.size());
    record(f, 0x06, chunk);
  }
  Bytes data_end;
  data_end.put(std::uint32_t{0});
  record(f, 0x0F, data_end);
  Bytes footer;
  footer.put(std::uint64_t{0});
  footer.put(std::uint64_t{0});
  footer.put(std::uint32_t{0});
  record(f, 0x02, footer);
  f.raw("\x89MCAP0\r\n", 8);
  std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(f.b.data()),
                                              static_cast<std::streamsize>(f.b.size()));
}

// ---- ROS 1 bag 2.0 ------------------------------------------------------------------------

class Ros1Header {
 public:
  Ros1Header& field(const std::string& name, const void* p, std::size_t n) {
    h.put(static_cast<std::uint32_t>(name.size() + 1 + n));
    h.raw(name.data(), name.size());
    h.raw("=", 1);
    h.raw(p, n);
    return *this;
  }
  template <class T>
  Ros1Header& num(const std::string& name, T v) {
    return field(name, &v, sizeof v);
  }
  Ros1Header& str(const std::string& name, const std::string& v) { return field(name, v.data(), v.size()); }
  Ros1Header& op(std::uint8_t o) { return num("op", o); }
  Ros1Header& time(const std::string& name, std::int64_t t_ns) {
    std::uint32_t tv[2] = {static_cast<std::uint32_t>(t_ns / 1000000000), static_cast<std::uint32_t>(t_ns % 1000000000)};
    return field(name, tv, 8);
  }
  Bytes h;
};

inline void ros1Record(Bytes& out, const Ros1Header& header, const std::vector<std::uint8_t>& data) {
  out.put(static_cast<std::uint32_t>(header.h.b.size()));
  out.raw(header.h.b.data(), header.h.b.size());
  out.put(static_cast<std::uint32_t>(data.size()));
  out.raw(data.data(), data.size());
}

// An indexed bag with one sensor_msgs/Imu topic; compression "none", "bz2" or "lz4".
inline void writeRos1Bag(const std::filesystem::path& path, const ImuLog& log, const std::string& compression,
                         const std::string& topic = "/imu", std::size_t per_chunk = 500) {
  Bytes f;
  f.raw("#ROSBAG V2.0\n", 13);
  const std::size_t header_pos = f.b.size();
  auto bagHeader = [&](std::uint64_t index_pos, std::uint32_t chunks) {
    Ros1Header h;
    h.op(0x03).num("index_pos", index_pos).num("conn_count", std::uint32_t{1}).num("chunk_count", chunks);
    Bytes rec;
    std::vector<std::uint8_t> pad(4096 - 4 - h.h.b.size() - 4, ' ');
    ros1Record(rec, h, pad);
    return rec.b;
  };
  auto hb = bagHeader(0, 0);
  f.raw(hb.data(), hb.size());
  Ros1Header ch;
  ch.op(0x07).num("conn", std::uint32_t{0}).str("topic", topic);
  Ros1Header cd;
  cd.str("topic", topic).str("type", "sensor_msgs/Imu").str("md5sum", "6a62c6daae103f4ff57a132d6f95cec2")
      .str("message_definition", "# sensor_msgs/Imu\n");
  struct ChunkInfo {
    std::uint64_t pos;
    std::int64_t start, end;
    std::uint32_t count;
  };
  std::vector<ChunkInfo> infos;
  for (std::size_t a = 0; a < log.t_ns.size(); a += per_chunk) {
    const std::size_t b = std::min(log.t_ns.size(), a + per_chunk);
    Bytes inner;
    ros1Record(inner, ch, cd.h.b);
    std::vector<std::pair<std::int64_t, std::uint32_t>> index;
    for (std::size_t i = a; i < b; ++i) {
      index.emplace_back(log.t_ns[i], static_cast<std::uint32_t>(inner.b.size()));
      Ros1Header mh;
      mh.op(0x02).num("conn", std::uint32_t{0}).time("time", log.t_ns[i]);
      ros1Record(inner, mh, imuRos1(log.t_ns[i], log.v[i], static_cast<std::uint32_t>(i)));
    }
    std::vector<std::uint8_t> packed = inner.b;
    if (compression == "bz2") {
      unsigned int n = static_cast<unsigned int>(inner.b.size() * 1.02 + 600);
      packed.resize(n);
      BZ2_bzBuffToBuffCompress(reinterpret_cast<char*>(packed.data()), &n, reinterpret_cast<char*>(inner.b.data()),
                               static_cast<unsigned int>(inner.b.size()), 9, 0, 30);
      packed.resize(n);
    } else if (compression == "lz4") {
      packed = lz4Frame(inner.b);
    }
    infos.push_back({f.b.size(), log.t_ns[a], log.t_ns[b - 1], static_cast<std::uint32_t>(b - a)});
    Ros1Header chunk;
    chunk.op(0x05).str("compression", compression).num("size", static_cast<std::uint32_t>(inner.b.size()));
    ros1Record(f, chunk, packed);
    Ros1Header ih;
    ih.op(0x04).num("ver", std::uint32_t{1}).num("conn", std::uint32_t{0}).num("count", static_cast<std::uint32_t>(b - a));
    Bytes idx;
    for (auto& [t, off] : index) {
      std::uint32_t tv[2] = {static_cast<std::uint32_t>(t / 1000000000), static_cast<std::uint32_t>(t % 1000000000)};
      idx.raw(tv, 8);
      idx.put(off);
    }
    ros1Record(f, ih, idx.b);
  }
  const std::uint64_t index_pos = f.b.size();
  ros1Record(f, ch, cd.h.b);
  for (const auto& ci : infos) {
    Ros1Header h;
    h.op(0x06).num("ver", std::uint32_t{1}).num("chunk_pos", ci.pos).time("start_time", ci.start)
        .time("end_time", ci.end).num("count", std::uint32_t{1});
    Bytes d;
    d.put(std::uint32_t{0});
    d.put(ci.count);
    ros1Record(f, h, d.b);
  }
  hb = bagHeader(index_pos, static_cast<std::uint32_t>(infos.size()));
  std::memcpy(f.b.data() + header_pos, hb.data(), hb.size());
  std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(f.b.data()),
                                              static_cast<std::streamsize>(f.b.size()));
}

// MATLAB through matio's own writer: time (N x 1, s), gyro and accel (N x 3); v7.3 (HDF5-based) by
// default, or MAT_FT_MAT5 (zlib-compressed, i.e. v7, when `compression` says so).
inline bool writeMat(const std::filesystem::path& path, const ImuLog& log, mat_ft version = MAT_FT_MAT73,
                     matio_compression compression = MAT_COMPRESSION_NONE) {
  std::filesystem::remove(path);
  mat_t* m = Mat_CreateVer(path.c_str(), nullptr, version);
  if (!m) return false;
  const std::size_t n = log.t_ns.size();
  std::vector<double> t(n), gyro(3 * n), accel(3 * n);
  for (std::size_t i = 0; i < n; ++i) {
    t[i] = static_cast<double>(log.t_ns[i] / 1000000000) + static_cast<double>(log.t_ns[i] % 1000000000) * 1e-9;
    for (std::size_t k = 0; k < 3; ++k) {  // column-major
      gyro[i + k * n] = log.v[i][k];
      accel[i + k * n] = log.v[i][k + 3];
    }
  }
  bool ok = true;
  auto put = [&](const char* name, std::vector<double>& d, std::size_t cols) {
    std::size_t dims[2] = {n, cols};
    matvar_t* v = Mat_VarCreate(name, MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims, d.data(), MAT_F_DONT_COPY_DATA);
    ok = ok && v && Mat_VarWrite(m, v, compression) == 0;
    if (v) Mat_VarFree(v);
  };
  put("time", t, 1);
  put("gyro", gyro, 3);
  put("accel", accel, 3);
  Mat_Close(m);
  return ok;
}

inline bool writeMat73(const std::filesystem::path& path, const ImuLog& log) { return writeMat(path, log); }

// HDF5 through libhdf5's own API: /time_ns (int64, N) and /gyro, /accel (N x 3 doubles).
inline bool writeHdf5(const std::filesystem::path& path, const ImuLog& log) {
  const hid_t f = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (f < 0) return false;
  const auto n = static_cast<hsize_t>(log.t_ns.size());
  bool ok = true;
  auto put = [&](const char* name, hid_t type, const void* data, int rank, const hsize_t* dims) {
    const hid_t space = H5Screate_simple(rank, dims, nullptr);
    const hid_t d = H5Dcreate2(f, name, type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    ok = ok && d >= 0 && H5Dwrite(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) >= 0;
    if (d >= 0) H5Dclose(d);
    H5Sclose(space);
  };
  put("time_ns", H5T_NATIVE_INT64, log.t_ns.data(), 1, &n);
  std::vector<double> gyro, accel;
  for (const auto& v : log.v) {
    gyro.insert(gyro.end(), v.begin(), v.begin() + 3);
    accel.insert(accel.end(), v.begin() + 3, v.end());
  }
  const hsize_t dims[2] = {n, 3};
  put("gyro", H5T_NATIVE_DOUBLE, gyro.data(), 2, dims);
  put("accel", H5T_NATIVE_DOUBLE, accel.data(), 2, dims);
  H5Fclose(f);
  return ok;
}

// Runs tests/data/make_log_fixtures.py (python3-rosbag, h5py, scipy) on a CSV; true on success.
inline bool makePythonFixtures(const std::filesystem::path& csv, const std::filesystem::path& out_dir) {
  const std::string cmd = std::string("/usr/bin/python3 '") + ALLANITE_TEST_DATA_DIR + "/make_log_fixtures.py' '" +
                          csv.string() + "' '" + out_dir.string() + "'";
  return std::system(cmd.c_str()) == 0;
}

}  // namespace allanite::test
