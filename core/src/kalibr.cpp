// SPDX-License-Identifier: GPL-3.0-or-later
// The Kalibr IMU noise model (github.com/ethz-asl/kalibr/wiki/IMU-Noise-Model): the white-noise
// density is the Allan-deviation coefficient N (sigma(tau) = N / sqrt(tau)) and the bias random
// walk is K (sigma(tau) = K sqrt(tau / 3)), both continuous-time, so they are written unchanged.
#include "allanite/kalibr.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>

#include "allanite/text_format.hpp"

namespace allanite {
namespace {

Error usage(std::string message) { return Error::usage(std::move(message)); }

// YAML 1.1 float (what PyYAML resolves): [-+]?[0-9]*\.[0-9]+([eE][-+][0-9]+)? — to_chars'
// scientific form has the signed exponent; make sure the mantissa has a '.'.
std::string yamlFloat(double v) {
  char buf[64];
  auto res = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::scientific);
  std::string s(buf, res.ptr);
  const auto e = s.find('e');
  if (s.find('.') == std::string::npos) s.insert(e == std::string::npos ? s.size() : e, ".0");
  return s;
}

std::string yamlFixed(double v) {
  std::string s = formatExact(v);
  if (s.find_first_of(".e") == std::string::npos) s += ".0";
  if (s.find('e') != std::string::npos) s = yamlFloat(v);
  return s;
}

bool validTopic(const std::string& t) {
  if (t.empty()) return false;
  return std::all_of(t.begin(), t.end(), [](unsigned char c) {
    return std::isalnum(c) || c == '_' || c == '/' || c == '~';
  });
}

std::string oneLine(std::string s) {
  for (char& c : s)
    if (c == '\n' || c == '\r') c = ' ';
  return s;
}

struct Reduced {
  double value = 0.0;
  std::string source;
};

// An axis name of either list selects that list position in both (so "--reduce gy" also picks
// the accelerometer's second axis).
Result<std::size_t> pickAxis(const std::vector<KalibrAxisNoise>& list, const std::vector<KalibrAxisNoise>& other,
                             const std::string& which, const char* sensor) {
  for (std::size_t i = 0; i < list.size(); ++i)
    if (list[i].axis == which) return i;
  for (std::size_t i = 0; i < other.size(); ++i)
    if (other[i].axis == which && i < list.size()) return i;
  std::size_t pos = list.size();
  if (which.size() == 1 && std::tolower(static_cast<unsigned char>(which[0])) >= 'x' &&
      std::tolower(static_cast<unsigned char>(which[0])) <= 'z') {
    pos = static_cast<std::size_t>(std::tolower(static_cast<unsigned char>(which[0])) - 'x');
  } else {
    int n = 0;
    auto res = std::from_chars(which.data(), which.data() + which.size(), n);
    if (res.ec == std::errc() && res.ptr == which.data() + which.size() && n >= 1) pos = static_cast<std::size_t>(n - 1);
  }
  if (pos >= list.size()) {
    std::string names;
    for (const auto& a : list) names += (names.empty() ? "" : ", ") + a.axis;
    return usage("--reduce '" + which + "' names no " + sensor + " axis (have: " + names + ")");
  }
  return pos;
}

// term: 0 = noise density, 1 = random walk.
Result<Reduced> reduceTerm(const std::vector<KalibrAxisNoise>& list, const std::vector<KalibrAxisNoise>& other,
                           int term, const KalibrOptions& o, const char* sensor, const char* term_name) {
  std::vector<std::size_t> use;
  if (o.reduce == KalibrReduce::Axis) {
    auto pick = pickAxis(list, other, o.axis, sensor);
    if (!pick) return pick.error();
    use.push_back(*pick);
  } else {
    for (std::size_t i = 0; i < list.size(); ++i) use.push_back(i);
  }
  Reduced r;
  double sum = 0.0;
  std::string names;
  for (std::size_t i : use) {
    const auto& a = list[i];
    const double v = term == 0 ? a.noise_density : a.random_walk;
    if (!std::isfinite(v) || v <= 0.0) {
      return Error::computation(std::string(sensor) + " axis '" + a.axis + "': the " + term_name +
                       " is undetermined (the noise fit found no such term" +
                       (std::isfinite(v) ? ", value " + formatNumber(v, 6) : std::string()) +
                       "); Kalibr rejects values <= 0. Record longer data, refit with the term, or choose "
                       "another axis with --reduce");
    }
    r.value = std::max(r.value, v);
    sum += v;
    names += (names.empty() ? "" : ", ") + a.axis;
  }
  if (o.reduce == KalibrReduce::Mean) r.value = sum / static_cast<double>(use.size());
  r.value *= o.inflate;
  r.source = (o.reduce == KalibrReduce::Axis ? "axis " : o.reduce == KalibrReduce::Max ? "max over " : "mean over ") + names;
  return r;
}

Status checkUnits(const std::vector<KalibrAxisNoise>& list, bool gyro) {
  for (const auto& a : list) {
    if (a.unit.empty()) continue;
    const bool ok = gyro ? a.unit == "rad/s" : (a.unit == "m/s^2" || a.unit == "m/s²" || a.unit == "m/s2");
    if (!ok)
      return usage(std::string(gyro ? "gyroscope" : "accelerometer") + " axis '" + a.axis + "' is in " + a.unit +
                   ", not " + (gyro ? "rad/s" : "m/s^2") + ": Kalibr needs SI units (import with --unit)");
  }
  return Ok{};
}

}  // namespace

Result<KalibrValues> reduceKalibr(const std::vector<KalibrAxisNoise>& gyro, const std::vector<KalibrAxisNoise>& accel,
                                  const KalibrOptions& o) {
  if (gyro.empty()) return usage("no gyroscope axes given (Kalibr needs both gyroscope and accelerometer)");
  if (accel.empty()) return usage("no accelerometer axes given (Kalibr needs both gyroscope and accelerometer)");
  if (!(std::isfinite(o.update_rate) && o.update_rate > 0.0)) return usage("update_rate must be a positive rate in Hz");
  if (!(std::isfinite(o.inflate) && o.inflate > 0.0)) return usage("the inflation factor must be a positive number");
  if (!validTopic(o.rostopic)) return usage("rostopic '" + o.rostopic + "' is not a ROS name (letters, digits, _ / ~)");
  if (o.reduce == KalibrReduce::Axis && o.axis.empty()) return usage("--reduce: name the axis to use");
  if (auto s = checkUnits(gyro, true); !s) return s.error();
  if (auto s = checkUnits(accel, false); !s) return s.error();

  KalibrValues v;
  auto an = reduceTerm(accel, gyro, 0, o, "accelerometer", "noise density (white noise N)");
  if (!an) return an.error();
  auto ak = reduceTerm(accel, gyro, 1, o, "accelerometer", "random walk (rate random walk K)");
  if (!ak) return ak.error();
  auto gn = reduceTerm(gyro, accel, 0, o, "gyroscope", "noise density (white noise N)");
  if (!gn) return gn.error();
  auto gk = reduceTerm(gyro, accel, 1, o, "gyroscope", "random walk (rate random walk K)");
  if (!gk) return gk.error();
  v.accelerometer_noise_density = an->value;
  v.accelerometer_random_walk = ak->value;
  v.gyroscope_noise_density = gn->value;
  v.gyroscope_random_walk = gk->value;
  v.accel_source = an->source;
  v.gyro_source = gn->source;
  return v;
}

Result<std::string> writeKalibrYaml(const std::vector<KalibrAxisNoise>& gyro,
                                    const std::vector<KalibrAxisNoise>& accel, const KalibrOptions& o) {
  auto r = reduceKalibr(gyro, accel, o);
  if (!r) return r.error();
  const KalibrValues& v = *r;
  std::string y;
  y += "# IMU noise parameters for Kalibr (continuous-time, SI units), written by Allanite " ALLANITE_VERSION "\n";
  for (const auto& c : o.comments) y += "# " + oneLine(c) + "\n";
  y += "# reduction: accelerometer " + v.accel_source + "; gyroscope " + v.gyro_source + "\n";
  if (o.inflate != 1.0) y += "# every value is inflated by a factor " + formatExact(o.inflate) + "\n";
  y += "# per-axis Allan-deviation coefficients (N white noise, K rate random walk):\n";
  auto axisLine = [&](const KalibrAxisNoise& a, const char* nu, const char* ku) {
    y += "#   " + oneLine(a.axis) + ": N = " + formatNumber(a.noise_density, 6) + " " + nu +
         ", K = " + formatNumber(a.random_walk, 6) + " " + ku + "\n";
  };
  for (const auto& a : accel) axisLine(a, "m/s^2/sqrt(Hz)", "m/s^3/sqrt(Hz)");
  for (const auto& a : gyro) axisLine(a, "rad/s/sqrt(Hz)", "rad/s^2/sqrt(Hz)");
  y += "\n# Accelerometers\n";
  y += "accelerometer_noise_density: " + yamlFloat(v.accelerometer_noise_density) + "  # [m/s^2/sqrt(Hz)] white noise N\n";
  y += "accelerometer_random_walk: " + yamlFloat(v.accelerometer_random_walk) + "  # [m/s^3/sqrt(Hz)] bias random walk K\n";
  y += "\n# Gyroscopes\n";
  y += "gyroscope_noise_density: " + yamlFloat(v.gyroscope_noise_density) + "  # [rad/s/sqrt(Hz)] white noise N\n";
  y += "gyroscope_random_walk: " + yamlFloat(v.gyroscope_random_walk) + "  # [rad/s^2/sqrt(Hz)] bias random walk K\n";
  y += "\n";
  y += "rostopic: " + o.rostopic + "  # the IMU ROS topic\n";
  y += "update_rate: " + yamlFixed(o.update_rate) + "  # [Hz] IMU rate (Kalibr discretises the densities with it)\n";
  return y;
}

}  // namespace allanite
