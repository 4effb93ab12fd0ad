// allanite-cli export-kalibr: a Kalibr imu.yaml from the fitted white noise (N) and rate random walk (K).
// SPDX-License-Identifier: GPL-3.0-or-later
#include <cmath>
#include <iostream>

#include "allanite/kalibr.hpp"
#include "allanite/record_builder.hpp"
#include "allanite/log_import.hpp"
#include "cli_common.hpp"
#include "cli_import.hpp"
#include "cli_analyze_options.hpp"
#include "cli_pipeline.hpp"

namespace allanite::cli {
namespace {

std::vector<std::string> splitList(const std::string& text) {
  std::vector<std::string> out(1);
  for (char c : text) {
    if (c == ',') out.emplace_back();
    else if (c != ' ') out.back() += c;
  }
  return out;
}

void help() {
  std::cout << "usage: allanite-cli export-kalibr [import options] [analysis options] --gyro-columns LIST\n"
               "         --accel-columns LIST [--reduce max|mean|AXIS] [--inflate F] [--rostopic T]\n"
               "         [--update-rate HZ] -o imu.yaml FILE...|--demo\n\n"
               "Writes Kalibr's imu.yaml (continuous-time noise densities and random walks, SI units) from\n"
               "the fitted N and K of each axis. Both sensors are needed; the data must be in SI units\n"
               "(rad/s, m/s^2: import with --unit). A term the fit did not determine is refused.\n\n"
               "  --gyro-columns LIST     gyroscope axes (names as imported; from a bag's sensor_msgs/Imu\n"
               "                          topic both default to its gyro_x/y/z and accel_x/y/z)\n"
               "  --accel-columns LIST    accelerometer axes\n"
               "  --reduce max|mean|AXIS  combine the axes (default max); AXIS: a name, x|y|z or 1-3\n"
               "  --inflate F             multiply every value by F > 0 (default 1)\n"
               "  --rostopic T            default /imu0 (from a bag: its sensor_msgs/Imu topic)\n"
               "  --update-rate HZ        default: the data's sample rate\n"
               "  -o, --output FILE       the YAML file ('-': stdout)\n"
               "  --demo                  use the built-in demo session\n\n"
            << importOptionsHelp() << analyzeOptionsHelp(true);
}

// The sensor_msgs/Imu topic an import of a bag reads (--topic or the default), nullopt otherwise.
std::optional<std::string> imuTopicOf(const std::string& path, const ImportOptions& import) {
  const LogFormat f = detectLogFormat(path);
  if (f != LogFormat::Ros1Bag && f != LogFormat::Ros2Sqlite && f != LogFormat::Mcap) return std::nullopt;
  auto l = listLog(path, import);
  if (!l) return std::nullopt;
  for (const auto& c : l->candidates)
    if ((import.topic ? c.name == *import.topic : c.selected) && c.columns == 6) return c.name;
  return std::nullopt;
}

int run(Args& args) {
  if (args.flag("--help") || args.flag("-h")) {
    help();
    return kExitOk;
  }
  ImportOptions import;
  AnalysisSettings settings;
  if (!takeAnalysisOptions(args, import, settings)) return kExitUsage;
  auto gyro_list = args.value("--gyro-columns");
  auto accel_list = args.value("--accel-columns");
  KalibrOptions ko;
  if (auto v = args.value("--reduce")) {
    if (*v == "max") ko.reduce = KalibrReduce::Max;
    else if (*v == "mean") ko.reduce = KalibrReduce::Mean;
    else if (!v->empty()) ko.reduce = KalibrReduce::Axis, ko.axis = *v;
    else {
      printUsageError("--reduce must be max, mean or an axis");
      return kExitUsage;
    }
  }
  if (auto v = args.value("--inflate")) {
    auto f = parseDouble(*v);
    if (!f || !(*f > 0.0)) {
      printUsageError("--inflate must be a positive factor (got '" + *v + "')");
      return kExitUsage;
    }
    ko.inflate = *f;
  }
  const auto args_rostopic = args.value("--rostopic");
  if (args_rostopic) ko.rostopic = *args_rostopic;
  std::optional<double> update_rate;
  if (auto v = args.value("--update-rate")) {
    update_rate = parseDouble(*v);
    if (!update_rate || !(*update_rate > 0.0)) {
      printUsageError("--update-rate must be a positive rate in Hz (got '" + *v + "')");
      return kExitUsage;
    }
  }
  auto output = args.value("--output");
  if (auto o = args.value("-o")) output = o;
  const bool demo = args.flag("--demo");
  auto files = takeInputFiles(args, demo);
  if (!files) return kExitUsage;
  // a bag's sensor_msgs/Imu topic says which axes are which, and names the Kalibr topic
  std::optional<std::string> bag_topic;
  if (!demo && !files->empty()) bag_topic = imuTopicOf(files->front(), import);
  if (bag_topic && !gyro_list && !accel_list) {
    gyro_list = "gyro_x,gyro_y,gyro_z";
    accel_list = "accel_x,accel_y,accel_z";
  }
  if (bag_topic && !args_rostopic) ko.rostopic = *bag_topic;
  if (!gyro_list || !accel_list) {
    printUsageError("export-kalibr needs --gyro-columns and --accel-columns (Kalibr wants both sensors)");
    return kExitUsage;
  }
  if (!output) {
    printUsageError("export-kalibr needs -o FILE");
    return kExitUsage;
  }
  if (!settings.do_fit) {
    printUsageError("export-kalibr needs the noise fit (--no-fit is not allowed)");
    return kExitUsage;
  }
  // N and K are what Kalibr needs; make sure both are fitted.
  settings.fit.terms[termIndex(Term::N)] = true;
  settings.fit.terms[termIndex(Term::K)] = true;
  // Only the listed axes are imported when columns were not given explicitly.
  auto gyro_axes = splitList(*gyro_list);
  auto accel_axes = splitList(*accel_list);
  if (import.columns.empty() && !demo) {
    import.columns = gyro_axes;
    import.columns.insert(import.columns.end(), accel_axes.begin(), accel_axes.end());
  }

  AnalysisRecord rec;
  if (int rc = analyzeInputs(*files, demo, import, settings, rec); rc != kExitOk) return rc;
  auto gyro = kalibrNoise(rec, gyro_axes);
  if (!gyro) {
    printError(gyro.error());
    return kExitUsage;
  }
  auto accel = kalibrNoise(rec, accel_axes);
  if (!accel) {
    printError(accel.error());
    return kExitUsage;
  }
  double rate = 0.0;
  for (const auto& a : rec.axes) rate = a.tau0 > 0.0 ? 1.0 / a.tau0 : rate;
  ko.update_rate = update_rate.value_or(rate);
  ko.comments.push_back("created " + rec.created_utc);
  for (const auto& s : rec.sources)
    ko.comments.push_back("data: " + s.path + " (sha256 " + s.sha256 + ", " + std::to_string(s.rows) + " rows, " +
                          formatNumber(s.rate_hz, 8) + " Hz, " + formatNumber(s.duration_s, 8) + " s)");
  if (demo) ko.comments.push_back("data: built-in demo session (simulated)");
  ko.comments.push_back("analysis: " + std::string(statisticName(rec.settings.curves.stat)) + ", tau grid " +
                        formatTauGrid(rec.settings.curves.grid) + ", fit " + std::string(fitMethodName(rec.settings.fit.method)));
  auto yaml = writeKalibrYaml(*gyro, *accel, ko);
  if (!yaml) {
    printError(yaml.error());
    return exitCodeFor(yaml.error());
  }
  return writeOutput(*output, *yaml) ? kExitOk : kExitInput;
}

const Command kCommand("export-kalibr", "Kalibr imu.yaml from the fitted noise (N, K) of gyro and accel axes", run);

}  // namespace
}  // namespace allanite::cli
