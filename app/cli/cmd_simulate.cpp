// allanite-cli simulate: a static-sensor log with known Q, N, B, K, R noise, as CSV.
// SPDX-License-Identifier: GPL-3.0-or-later
#include <charconv>
#include <cmath>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "allanite/simulate.hpp"
#include "cli_common.hpp"
#include "cli_lists.hpp"

namespace allanite::cli {
namespace {

const char* kHelp =
    "usage: allanite-cli simulate --rate HZ --duration S [--axes x,y,z] [--Q V] [--N V] [--B V]\n"
    "                             [--K V] [--R V] [--offset V] [--gm-sigma V --gm-time S]\n"
    "                             [--seed S] [--time-column] -o FILE.csv\n"
    "Simulates a static sensor log (rate data) with the IEEE 952 noise terms, SI units of the\n"
    "output U: Q in U*s, N in U*sqrt(s), B in U, K in U/sqrt(s), R in U/s, offset in U.\n"
    "Each value may be a comma list, one per axis. Flicker noise (B) by Kasdin's fractional\n"
    "integration; R is a deterministic ramp. The same seed gives the same file.\n\n"
    "  --rate HZ          sample rate (required)\n"
    "  --duration S       length of the log in s (required)\n"
    "  --axes LIST        axis names (default x)\n"
    "  --seed S           non-negative integer (default 1)\n"
    "  --time-column      write a first column 'time' in s\n"
    "  -o FILE            output CSV ('-' for stdout)\n";

// A value or a per-axis comma list; false with a message on junk or a wrong count.
bool perAxis(Args& args, const char* name, std::size_t axes, std::vector<double>& out, std::string& error,
             bool allow_negative) {
  out.assign(axes, 0.0);
  auto v = args.value(name);
  if (!v) return true;
  const auto parts = splitCommaList(*v);
  if (parts.size() != 1 && parts.size() != axes) {
    error = std::string(name) + " needs one value or one per axis (" + std::to_string(axes) + ")";
    return false;
  }
  for (std::size_t i = 0; i < axes; ++i) {
    auto d = parseDouble(parts[parts.size() == 1 ? 0 : i]);
    if (!d || (!allow_negative && *d < 0.0)) {
      error = std::string(name) + (allow_negative ? " must be a number" : " must be a non-negative number") +
              " (got '" + *v + "')";
      return false;
    }
    out[i] = *d;
  }
  return true;
}

void appendNumber(std::string& out, double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);  // shortest round trip, locale-free
  out.append(buf, r.ptr);
}

int usage(const std::string& message) {
  printUsageError(message);
  return kExitUsage;
}

int runSimulate(Args& args) {
  if (args.flag("--help") || args.flag("-h")) {
    std::cout << kHelp;
    return kExitOk;
  }
  SimulationSpec spec;
  auto rate = args.value("--rate");
  auto duration = args.value("--duration");
  if (!rate || !duration) return usage("simulate needs --rate HZ and --duration S");
  auto r = parseDouble(*rate);
  auto d = parseDouble(*duration);
  if (!r || *r <= 0.0) return usage("--rate must be a positive number (got '" + *rate + "')");
  if (!d || *d <= 0.0) return usage("--duration must be a positive number (got '" + *duration + "')");
  spec.rate_hz = *r;
  spec.duration_s = *d;
  if (auto v = args.value("--axes")) {
    spec.axes = splitCommaList(*v);
    for (const auto& a : spec.axes)
      if (a.empty()) return usage("--axes must be a comma list of names (got '" + *v + "')");
  }
  if (auto v = args.value("--seed")) {
    std::uint64_t seed = 0;
    const auto res = std::from_chars(v->data(), v->data() + v->size(), seed);
    if (res.ec != std::errc() || res.ptr != v->data() + v->size()) return usage("--seed must be a non-negative integer");
    spec.seed = seed;
  }
  const std::size_t n = spec.axes.size();
  std::vector<double> Q, N, B, K, R, offset, gm_sigma, gm_time;
  std::string error;
  if (!perAxis(args, "--Q", n, Q, error, false) || !perAxis(args, "--N", n, N, error, false) ||
      !perAxis(args, "--B", n, B, error, false) || !perAxis(args, "--K", n, K, error, false) ||
      !perAxis(args, "--R", n, R, error, true) || !perAxis(args, "--offset", n, offset, error, true) ||
      !perAxis(args, "--gm-sigma", n, gm_sigma, error, false) || !perAxis(args, "--gm-time", n, gm_time, error, false))
    return usage(error);
  const bool time_column = args.flag("--time-column");
  std::string output;
  if (auto v = args.value("-o")) output = *v;
  if (auto v = args.value("--output")) output = *v;
  auto rest = args.operands();
  if (!rest) return usage(rest.error().message);
  if (!rest->empty()) return usage("simulate takes no FILE argument (use -o FILE)");
  if (output.empty()) return usage("simulate needs -o FILE (or -o - for stdout)");

  spec.noise.clear();
  for (std::size_t a = 0; a < n; ++a) {
    AxisNoise an;
    an.Q = Q[a];
    an.N = N[a];
    an.B = B[a];
    an.K = K[a];
    // A negative ramp is a ramp downwards; the model's R is its magnitude.
    an.R = std::abs(R[a]);
    an.offset = offset[a];
    if (gm_sigma[a] > 0.0) {
      if (!(gm_time[a] > 0.0)) return usage("--gm-sigma needs --gm-time > 0 for every axis");
      an.gauss_markov = GaussMarkov{gm_sigma[a], gm_time[a]};
    }
    spec.noise.push_back(an);
  }
  auto run = simulateRun(spec);
  if (!run) {
    printError(run.error());
    return exitCodeFor(run.error());
  }
  for (std::size_t a = 0; a < n; ++a)
    if (R[a] < 0.0) {  // flip the ramp's direction: x - 2 R t
      auto& data = run->axes[a].data;
      for (std::size_t k = 0; k < data.size(); ++k) data[k] -= 2.0 * std::abs(R[a]) * static_cast<double>(k) / spec.rate_hz;
    }

  std::string text;
  const std::size_t rows = run->axes.front().data.size();
  text.reserve(rows * (n + (time_column ? 1 : 0)) * 24 + 64);
  if (time_column) text += "time";
  for (std::size_t a = 0; a < n; ++a) {
    if (a > 0 || time_column) text += ',';
    text += spec.axes[a];
  }
  text += '\n';
  for (std::size_t k = 0; k < rows; ++k) {
    if (time_column) appendNumber(text, static_cast<double>(k) / spec.rate_hz);
    for (std::size_t a = 0; a < n; ++a) {
      if (a > 0 || time_column) text += ',';
      appendNumber(text, run->axes[a].data[k]);
    }
    text += '\n';
  }
  if (!writeOutput(output, text)) return kExitInput;
  return kExitOk;
}

const Command kCommand("simulate", "simulate a static sensor log with known noise coefficients (CSV)", runSimulate);

}  // namespace
}  // namespace allanite::cli
