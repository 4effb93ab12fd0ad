// allanite-cli info: what the importer sees in each file.
// SPDX-License-Identifier: GPL-3.0-or-later
#include <cmath>
#include <iostream>
#include <sstream>

#include "allanite/log_import.hpp"
#include "cli_common.hpp"
#include "cli_import.hpp"

namespace allanite::cli {
namespace {

std::string errorCodeName(ErrorCode c) {
  switch (c) {
    case ErrorCode::Io: return "io";
    case ErrorCode::Encoding: return "encoding";
    case ErrorCode::Layout: return "layout";
    case ErrorCode::Number: return "number";
    case ErrorCode::Time: return "time";
    case ErrorCode::Usage: return "usage";
    case ErrorCode::TooShort: return "too-short";
    case ErrorCode::Computation: return "computation";
    case ErrorCode::Cancelled: return "cancelled";
    case ErrorCode::Format: return "format";
  }
  return "io";
}

std::string num(double v) { return formatNumber(v, 12); }

std::string joinLines(const std::vector<std::int64_t>& lines) {
  std::string s;
  for (auto l : lines) s += (s.empty() ? "" : ", ") + std::to_string(l);
  return s;
}

// A binary log's topics or arrays, one per line ("*" marks the default choice).
std::string logContentsText(const LogContents& c) {
  std::ostringstream o;
  const bool bag = c.format == LogFormat::Ros1Bag || c.format == LogFormat::Ros2Sqlite || c.format == LogFormat::Mcap;
  o << "  " << (bag ? "topics:" : c.format == LogFormat::Mat ? "variables:" : "datasets:") << '\n';
  for (const auto& x : c.candidates) {
    o << "    " << (x.selected ? "* " : "  ") << x.name << "  " << x.type << ", " << x.count
      << (bag ? " messages" : " samples");
    if (x.rate_hz > 0) o << ", " << num(x.rate_hz) << " Hz";
    if (x.is_time) o << " (time)";
    o << '\n';
  }
  return o.str();
}

std::string logContentsJson(const LogContents& c) {
  std::string s = "[";
  for (std::size_t i = 0; i < c.candidates.size(); ++i) {
    const auto& x = c.candidates[i];
    if (i) s += ',';
    s += "{\"name\":";
    s += jsonString(x.name);
    s += ",\"type\":";
    s += jsonString(x.type);
    s += ",\"count\":" + std::to_string(x.count);
    s += ",\"columns\":" + std::to_string(x.columns);
    s += ",\"rate_hz\":" + formatNumber(x.rate_hz, 17);
    s += x.is_time ? ",\"time\":true" : ",\"time\":false";
    s += x.selected ? ",\"selected\":true}" : ",\"selected\":false}";
  }
  return s + "]";
}

std::string textReport(const ImportSummary& s) {
  std::ostringstream o;
  o << s.path << '\n';
  const bool log = s.format != "text";
  if (log) {
    o << "  format:      " << s.format << '\n';
    o << "  read:        " << s.selection << '\n';
  } else {
    o << "  encoding:    " << s.encoding << (s.gzip ? " (gzip)" : "") << '\n';
    o << "  delimiter:   " << s.delimiter_name << (s.decimal_comma ? ", decimal comma" : "") << '\n';
    o << "  header:      " << (s.has_header ? "yes (line " + std::to_string(s.header_line) + ")" : "no") << '\n';
    o << "  columns:     ";
    for (std::size_t i = 0; i < s.column_names.size(); ++i) o << (i ? ", " : "") << s.column_names[i];
    o << '\n';
  }
  if (s.time.has_time_column)
    o << "  time column: " << s.time.column << " (" << timeUnitName(s.time.unit) << ")\n";
  else
    o << "  time column: none\n";
  o << "  axes:        ";
  for (std::size_t i = 0; i < s.axis_names.size(); ++i) {
    o << (i ? ", " : "") << s.axis_names[i];
    if (!s.axis_units[i].empty()) o << " [" << s.axis_units[i] << "]";
    if (s.axis_factors[i] != 1.0) o << " x" << num(s.axis_factors[i]);
  }
  o << '\n';
  o << "  data kind:   " << dataKindName(s.kind) << '\n';
  if (log)
    o << "  rows:        " << s.rows_read << " (messages or samples)\n";
  else
    o << "  rows:        " << s.rows_read << " (first data line " << s.first_data_line << ", " << s.lines
      << " lines)\n";
  if (!s.skipped.empty()) {
    o << "  skipped:     ";
    for (std::size_t i = 0; i < s.skipped.size(); ++i)
      o << (i ? ", " : "") << s.skipped[i].reason << ' ' << s.skipped[i].count << " (from line "
        << s.skipped[i].first_line << ')';
    o << '\n';
  }
  o << "  tau0:        " << num(s.tau0) << " s (rate " << num(s.rate_hz) << " Hz, "
    << (s.rate_from_option ? "from --rate" : "median time step") << ")\n";
  o << "  duration:    " << num(s.duration) << " s\n";
  if (s.time.has_time_column) {
    const auto& t = s.time;
    o << "  time QA:     median dt " << num(t.median_dt) << " s, jitter SD " << num(t.jitter_sd)
      << " s, max |dt - median| " << num(t.jitter_max) << " s\n";
    const std::string where = log ? " (messages " : " (lines ";
    o << "               gaps " << t.gaps << (t.gap_lines.empty() ? "" : where + joinLines(t.gap_lines) + ")")
      << ", steps back " << t.non_monotonic
      << (t.non_monotonic_lines.empty() ? "" : where + joinLines(t.non_monotonic_lines) + ")")
      << ", duplicates " << t.duplicates
      << (t.duplicate_lines.empty() ? "" : where + joinLines(t.duplicate_lines) + ")")
      << ", counter wraps " << t.wraps << '\n';
  }
  for (const auto& a : s.signal_shape) {
    o << "  signal QA:   " << a.axis << ": robust SD " << num(a.robust_sd) << ", spikes " << a.spikes
      << (a.spike_lines.empty() ? "" : " (lines " + joinLines(a.spike_lines) + (a.spikes > 20 ? ", ..." : "") + ")")
      << ", excess kurtosis " << formatNumber(a.excess_kurtosis, 3) << (a.non_gaussian ? " (non-Gaussian)" : "")
      << ", " << formatNumber(100.0 * a.tail_fraction, 3) << " % beyond 5 robust SD\n";
  }
  if (!s.spike_changes.empty()) {
    o << "  spike changes (" << s.spike_changes.size() << "):\n";
    for (const auto& c : s.spike_changes)
      o << "    line " << c.line << ": " << c.axis << ' ' << num(c.old_value) << " -> "
        << (std::isnan(c.new_value) ? std::string("dropped") : num(c.new_value)) << '\n';
  }
  o << "  runs:        " << s.runs << '\n';
  if (s.warnings.empty()) {
    o << "  warnings:    none\n";
  } else {
    o << "  warnings:\n";
    for (const auto& w : s.warnings) {
      o << "    ";
      if (w.line > 0) o << "line " << w.line << ": ";
      o << '[' << warningCodeName(w.code) << "] " << w.message << '\n';
    }
    if (s.warnings_dropped > 0) o << "    (" << s.warnings_dropped << " more)\n";
  }
  return o.str();
}

std::string jsonLines(const std::vector<std::int64_t>& v) {
  std::string s = "[";
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (i) s += ',';
    s += std::to_string(v[i]);
  }
  s += ']';
  return s;
}

std::string jsonNum(double v) {
  std::string s = formatNumber(v, 17);
  if (s == "nan" || s == "inf" || s == "-inf") return "null";
  return s;
}

std::string jsonReport(const ImportSummary& s) {
  std::ostringstream o;
  o << "{\"path\":" << jsonString(s.path) << ",\"ok\":true,\"format\":" << jsonString(s.format)
    << ",\"selection\":" << jsonString(s.selection) << ",\"encoding\":" << jsonString(s.encoding)
    << ",\"gzip\":" << (s.gzip ? "true" : "false") << ",\"bytes\":" << s.bytes
    << ",\"delimiter\":" << jsonString(s.delimiter_name) << ",\"decimal_comma\":" << (s.decimal_comma ? "true" : "false")
    << ",\"header\":" << (s.has_header ? "true" : "false") << ",\"header_line\":" << s.header_line
    << ",\"first_data_line\":" << s.first_data_line << ",\"columns\":[";
  for (std::size_t i = 0; i < s.column_names.size(); ++i) o << (i ? "," : "") << jsonString(s.column_names[i]);
  o << "],\"axes\":[";
  for (std::size_t i = 0; i < s.axis_names.size(); ++i)
    o << (i ? "," : "") << "{\"name\":" << jsonString(s.axis_names[i]) << ",\"unit\":" << jsonString(s.axis_units[i])
      << ",\"factor\":" << jsonNum(s.axis_factors[i]) << '}';
  o << "],\"kind\":" << jsonString(dataKindName(s.kind)) << ",\"lines\":" << s.lines << ",\"rows\":" << s.rows_read
    << ",\"skipped\":[";
  for (std::size_t i = 0; i < s.skipped.size(); ++i)
    o << (i ? "," : "") << "{\"reason\":" << jsonString(s.skipped[i].reason) << ",\"count\":" << s.skipped[i].count
      << ",\"first_line\":" << s.skipped[i].first_line << '}';
  o << "],\"tau0\":" << jsonNum(s.tau0) << ",\"rate_hz\":" << jsonNum(s.rate_hz)
    << ",\"rate_from_option\":" << (s.rate_from_option ? "true" : "false") << ",\"duration\":" << jsonNum(s.duration)
    << ",\"runs\":" << s.runs << ",\"time\":";
  if (s.time.has_time_column) {
    const auto& t = s.time;
    o << "{\"column\":" << jsonString(t.column) << ",\"unit\":" << jsonString(timeUnitName(t.unit))
      << ",\"start\":" << jsonNum(t.start_time) << ",\"median_dt\":" << jsonNum(t.median_dt)
      << ",\"mean_dt\":" << jsonNum(t.mean_dt) << ",\"min_dt\":" << jsonNum(t.min_dt) << ",\"max_dt\":" << jsonNum(t.max_dt)
      << ",\"jitter_sd\":" << jsonNum(t.jitter_sd) << ",\"jitter_max\":" << jsonNum(t.jitter_max)
      << ",\"gaps\":" << t.gaps << ",\"gap_lines\":" << jsonLines(t.gap_lines) << ",\"non_monotonic\":" << t.non_monotonic
      << ",\"non_monotonic_lines\":" << jsonLines(t.non_monotonic_lines) << ",\"duplicates\":" << t.duplicates
      << ",\"duplicate_lines\":" << jsonLines(t.duplicate_lines) << ",\"wraps\":" << t.wraps << '}';
  } else {
    o << "null";
  }
  o << ",\"warnings\":[";
  for (std::size_t i = 0; i < s.warnings.size(); ++i) {
    const auto& w = s.warnings[i];
    o << (i ? "," : "") << "{\"code\":" << jsonString(warningCodeName(w.code)) << ",\"message\":" << jsonString(w.message)
      << ",\"line\":" << w.line << ",\"column\":" << w.column << '}';
  }
  o << "],\"warnings_dropped\":" << s.warnings_dropped << ",\"signal_shape\":[";
  for (std::size_t i = 0; i < s.signal_shape.size(); ++i) {
    const auto& a = s.signal_shape[i];
    o << (i ? "," : "") << "{\"axis\":" << jsonString(a.axis) << ",\"robust_sd\":" << jsonNum(a.robust_sd)
      << ",\"spikes\":" << a.spikes << ",\"spike_lines\":" << jsonLines(a.spike_lines)
      << ",\"excess_kurtosis\":" << jsonNum(a.excess_kurtosis) << ",\"tail_fraction\":" << jsonNum(a.tail_fraction)
      << ",\"non_gaussian\":" << (a.non_gaussian ? "true" : "false") << '}';
  }
  o << "],\"spike_changes\":[";
  for (std::size_t i = 0; i < s.spike_changes.size(); ++i) {
    const auto& c = s.spike_changes[i];
    o << (i ? "," : "") << "{\"axis\":" << jsonString(c.axis) << ",\"line\":" << c.line
      << ",\"old\":" << jsonNum(c.old_value) << ",\"new\":" << jsonNum(c.new_value) << '}';
  }
  o << "]}";
  return o.str();
}

std::string jsonError(const std::string& path, const Error& e) {
  return "{\"path\":" + jsonString(path) + ",\"ok\":false,\"error\":{\"code\":" + jsonString(errorCodeName(e.code)) +
         ",\"message\":" + jsonString(e.message) + ",\"line\":" + std::to_string(e.line) +
         ",\"column\":" + std::to_string(e.column) + "}}";
}

int runInfo(Args& args) {
  if (args.flag("--help") || args.flag("-h")) {
    std::cout << "usage: allanite-cli info [import options] [--json] FILE...\n"
                 "Prints what the importer sees in each file: delimiter, header, columns, rows, tau0/rate,\n"
                 "duration, data kind, time-stamp QA and warnings.\n\n"
              << importOptionsHelp() << "  --json                  JSON on stdout\n";
    return kExitOk;
  }
  const bool json = args.flag("--json");
  auto options = takeImportOptions(args);
  if (!options) {
    printUsageError(options.error().message);
    return kExitUsage;
  }
  auto files = args.operands();
  if (!files) {
    printUsageError(files.error().message);
    return kExitUsage;
  }
  if (files->empty()) {
    printUsageError("info needs at least one FILE");
    return kExitUsage;
  }
  int code = kExitOk;
  std::string out = json ? "{\"files\":[" : "";
  bool first = true;
  for (const auto& path : *files) {
    // a binary log: its topics / arrays first, listed even when the import needs a choice
    std::optional<LogContents> contents;
    if (detectLogFormat(path) != LogFormat::Text) {
      auto l = listLog(path, options.value());
      if (l) contents = std::move(l.value());
    }
    auto r = importFile(path, options.value());
    if (json) out += first ? "" : ",";
    first = false;
    if (!r) {
      printError(r.error());
      int c = exitCodeFor(r.error());
      if (code == kExitOk || c == kExitCancelled) code = c;
      if (json) {
        std::string e = jsonError(path, r.error());
        if (contents) e.insert(e.size() - 1, ",\"candidates\":" + logContentsJson(*contents));
        out += e;
      } else if (contents) {
        if (!out.empty()) out += '\n';
        out += path + '\n' + logContentsText(*contents);
      }
      continue;
    }
    if (json) {
      std::string rep = jsonReport(r->summary);
      if (contents) rep.insert(rep.size() - 1, ",\"candidates\":" + logContentsJson(*contents));
      out += rep;
    } else {
      if (!out.empty()) out += '\n';
      out += textReport(r->summary);
      if (contents) out += logContentsText(*contents);
    }
  }
  if (json) out += "]}\n";
  if (!writeOutput("", out)) return kExitInput;
  return code;
}

const Command kInfo("info", "what the importer sees in each file (delimiter, columns, rate, QA)", runInfo);

}  // namespace
}  // namespace allanite::cli
