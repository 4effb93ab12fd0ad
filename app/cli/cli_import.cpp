// SPDX-License-Identifier: GPL-3.0-or-later
#include "cli_import.hpp"

#include <cmath>

namespace allanite::cli {
namespace {

Error usage(std::string message) { return Error::usage(std::move(message)); }

std::vector<std::string> splitList(const std::string& text) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : text) {
    if (c == ',') {
      out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  out.push_back(cur);
  for (auto& s : out) {
    while (!s.empty() && s.front() == ' ') s.erase(0, 1);
    while (!s.empty() && s.back() == ' ') s.pop_back();
  }
  return out;
}

}  // namespace

const char* importOptionsHelp() {
  return "import options:\n"
         "  --rate HZ               nominal sample rate (needed without a time column)\n"
         "  --time-column NAME|N    the time column (default: a column named time, t, timestamp...)\n"
         "  --no-time-column        do not look for a time column (use --rate)\n"
         "  --time-unit s|ms|us|ns  unit of the time column (default: from its name, else s)\n"
         "  --columns LIST          axis columns, names or 1-based indices (default: every numeric column)\n"
         "  --delimiter D           comma, semicolon, tab, space|whitespace, or one character (default: auto)\n"
         "  --decimal-comma         numbers use a decimal comma (1,5)\n"
         "  --input rate|increment|phase   what the samples are (default: rate)\n"
         "  --scale LIST            raw value multipliers (e.g. LSB), one or one per axis\n"
         "  --unit LIST             input units (g, mg, m/s^2, deg/s, deg/h, rad/s; m/s, deg, rad; counts)\n"
         "  --gaps stop|split|ignore   time-stamp problems: fail (default), split into runs, or ignore\n"
         "  --static-only           cut each run to its longest static stretch when the motion check finds\n"
         "                          motion or level changes (said in a warning)\n"
         "  --raw TYPE[:COLUMNS]    raw little-endian binary: f32, f64, i16 or i32, COLUMNS per row (default 1);\n"
         "                          NumPy .npy files are recognised without it\n"
         "  --spikes keep|remove|split  samples beyond --spike-k robust SD of the running median: keep with a\n"
         "                          warning (default), replace by the running median, or drop and start a new run\n"
         "  --spike-k K             spike threshold in robust SD (1.4826 MAD; default 8, at least 3)\n"
         "  --topic NAME            ROS 1/2 bag or MCAP topic (default: the one sensor_msgs/Imu topic)\n"
         "  --dataset PATH          HDF5 dataset or MAT variable, repeatable or a comma list\n"
         "                          (default: those sharing the length of the time vector)\n";
}

Result<ImportOptions> takeImportOptions(Args& args) {
  ImportOptions o;
  if (auto v = args.value("--rate")) {
    std::optional<double> r = parseDouble(*v);
    if (!r || !std::isfinite(*r) || *r <= 0.0 || *r > 1e9)
      return usage("--rate must be a sample rate in Hz, greater than 0 and at most 1e9 (got '" + *v + "')");
    o.rate_hz = *r;
  }
  if (auto v = args.value("--time-column")) {
    if (v->empty()) return usage("--time-column needs a column name or a 1-based index");
    if (*v == "0") return usage("--time-column indices start at 1");
    o.time_column = *v;
  }
  o.no_time_column = args.flag("--no-time-column");
  if (o.no_time_column && o.time_column) return usage("--no-time-column and --time-column exclude each other");
  if (auto v = args.value("--time-unit")) {
    auto u = parseTimeUnit(*v);
    if (!u) return usage("--time-unit must be s, ms, us or ns (got '" + *v + "')");
    o.time_unit = *u;
  }
  if (auto v = args.value("--columns")) {
    o.columns = splitList(*v);
    for (const auto& c : o.columns) {
      if (c.empty()) return usage("--columns has an empty entry ('" + *v + "')");
      if (c == "0") return usage("--columns indices start at 1");
    }
  }
  if (auto v = args.value("--delimiter")) {
    const std::string& d = *v;
    if (d == "comma" || d == ",") o.delimiter = ',';
    else if (d == "semicolon" || d == ";") o.delimiter = ';';
    else if (d == "tab" || d == "\\t" || d == "\t") o.delimiter = '\t';
    else if (d == "space" || d == "whitespace" || d == " ") o.delimiter = ' ';
    else if (d.size() == 1 && d[0] != '"' && d[0] != '.' && d[0] != '\n' && d[0] != '\r' &&
             !(d[0] >= '0' && d[0] <= '9') && d[0] != '-' && d[0] != '+' && d[0] != 'e' && d[0] != 'E')
      o.delimiter = d[0];
    else
      return usage("--delimiter must be comma, semicolon, tab, space/whitespace or one character that cannot "
                   "appear in a number (got '" + d + "')");
  }
  o.decimal_comma = args.flag("--decimal-comma");
  o.static_only = args.flag("--static-only");
  if (o.decimal_comma && o.delimiter && *o.delimiter == ',')
    return usage("--decimal-comma cannot be used with --delimiter comma");
  if (auto v = args.value("--input")) {
    auto k = parseDataKind(*v);
    if (!k) return usage("--input must be rate, increment or phase (got '" + *v + "')");
    o.kind = *k;
  }
  if (auto v = args.value("--scale")) {
    for (const auto& item : splitList(*v)) {
      auto x = parseDouble(item);
      if (!x || !std::isfinite(*x) || *x == 0.0)
        return usage("--scale takes finite non-zero numbers (got '" + item + "')");
      o.scales.push_back(*x);
    }
  }
  if (auto v = args.value("--unit")) {
    o.units = splitList(*v);
    for (const auto& u : o.units)
      if (!lookupInputUnit(u, o.kind))
        return usage("--unit '" + u + "' is not a known " + std::string(dataKindName(o.kind)) +
                     " unit (rate: g, mg, ug, m/s^2, deg/s, deg/h, rad/s, mrad/s; increment/phase: m/s, deg, rad, "
                     "mrad; counts)");
  }
  if (auto v = args.value("--gaps")) {
    auto g = parseGapPolicy(*v);
    if (!g) return usage("--gaps must be stop, split or ignore (got '" + *v + "')");
    o.gaps = *g;
  }
  if (auto v = args.value("--raw")) {
    o.raw = parseRawFormat(*v);
    if (!o.raw) return usage("--raw must be f32, f64, i16 or i32, optionally with :COLUMNS (1..1024), e.g. f32:6 (got '" + *v + "')");
  }
  if (auto v = args.value("--spikes")) {
    auto p = parseSpikePolicy(*v);
    if (!p) return usage("--spikes must be keep, remove or split (got '" + *v + "')");
    o.spikes.policy = *p;
  }
  if (auto v = args.value("--spike-k")) {
    std::optional<double> k = parseDouble(*v);
    if (!k) return usage("--spike-k must be a number (got '" + *v + "')");
    o.spikes.k = *k;
    if (auto bad = o.spikes.validate(); !bad.empty()) return usage("--spike-k: " + bad + " (got '" + *v + "')");
  }
  if (auto v = args.value("--topic")) {
    if (v->empty()) return usage("--topic needs a topic name");
    o.topic = *v;
  }
  for (const auto& v : args.values("--dataset"))
    for (const auto& d : splitList(v)) {
      if (d.empty()) return usage("--dataset has an empty entry ('" + v + "')");
      o.datasets.push_back(d);
    }
  if (args.missingValue()) return usage("option " + args.missingValueName() + " needs a value");
  return o;
}

int loadSessionOrReport(const std::vector<std::string>& files, const ImportOptions& options, Session& out,
                        std::vector<ImportSummary>* summaries) {
  if (files.empty()) {
    printUsageError("no input file given");
    return kExitUsage;
  }
  auto r = importFiles(files, options, summaries);
  if (!r) {
    printError(r.error());
    return exitCodeFor(r.error());
  }
  out = std::move(r.value());
  return kExitOk;
}

}  // namespace allanite::cli
