// SPDX-License-Identifier: GPL-3.0-or-later
#include "allanite/export.hpp"

#include <cmath>

#include "allanite/text_format.hpp"

namespace allanite {
namespace {

std::string csvNumber(double v) { return std::isfinite(v) ? formatExact(v) : std::string(); }


}  // namespace

std::string curvesCsv(std::span<const CurveExport> curves) {
  std::string s = "run,axis,statistic,unit,tau_s,m,n,dev,dev_lo,dev_hi,alpha,edf,ci_level\n";
  for (const auto& c : curves) {
    const std::string prefix = csvField(c.run) + ',' + csvField(c.axis) + ',' + std::string(statisticName(c.stat)) +
                               ',' + csvField(c.unit) + ',';
    const std::string level = csvNumber(c.ci_level);
    for (const auto& p : c.points) {
      s += prefix;
      s += csvNumber(p.tau) + ',' + std::to_string(p.m) + ',' + std::to_string(p.n) + ',' + csvNumber(p.dev) + ',' +
           csvNumber(p.dev_lo) + ',' + csvNumber(p.dev_hi) + ',' + csvNumber(p.alpha) + ',' + csvNumber(p.edf) + ',' +
           level + '\n';
    }
  }
  return s;
}

std::string curvesJson(std::span<const CurveExport> curves) {
  std::string s = "{\"format\":\"allanite-curves\",\"version\":1,\"software\":\"Allanite " ALLANITE_VERSION
                  "\",\"curves\":[";
  bool first_curve = true;
  for (const auto& c : curves) {
    s += first_curve ? "\n" : ",\n";
    first_curve = false;
    s += "{\"run\":" + jsonString(c.run) + ",\"axis\":" + jsonString(c.axis) + ",\"unit\":" + jsonString(c.unit) +
         ",\"statistic\":" + jsonString(std::string(statisticName(c.stat))) + ",\"ci_level\":" + jsonNumber(c.ci_level) +
         ",\"points\":[";
    bool first = true;
    for (const auto& p : c.points) {
      s += first ? "\n " : ",\n ";
      first = false;
      s += "{\"tau\":" + jsonNumber(p.tau) + ",\"m\":" + std::to_string(p.m) + ",\"n\":" + std::to_string(p.n) +
           ",\"dev\":" + jsonNumber(p.dev) + ",\"dev_lo\":" + jsonNumber(p.dev_lo) + ",\"dev_hi\":" +
           jsonNumber(p.dev_hi) + ",\"alpha\":" + jsonNumber(p.alpha) + ",\"edf\":" + jsonNumber(p.edf) + "}";
    }
    s += "]}";
  }
  s += "\n]}\n";
  return s;
}

std::string coefficientsCsv(std::span<const CoefficientExport> rows) {
  std::string s = "run,axis,term,value,lo,hi,unit,determined\n";
  for (const auto& r : rows) {
    s += csvField(r.run) + ',' + csvField(r.axis) + ',' + csvField(r.term) + ',' + csvNumber(r.value) + ',' +
         csvNumber(r.lo) + ',' + csvNumber(r.hi) + ',' + csvField(r.unit) + ',' + (r.determined ? "true" : "false") +
         '\n';
  }
  return s;
}

std::string coefficientsJson(std::span<const CoefficientExport> rows) {
  std::string s = "{\"format\":\"allanite-coefficients\",\"version\":1,\"software\":\"Allanite " ALLANITE_VERSION
                  "\",\"coefficients\":[";
  bool first = true;
  for (const auto& r : rows) {
    s += first ? "\n" : ",\n";
    first = false;
    s += "{\"run\":" + jsonString(r.run) + ",\"axis\":" + jsonString(r.axis) + ",\"term\":" + jsonString(r.term) +
         ",\"value\":" + jsonNumber(r.value) + ",\"lo\":" + jsonNumber(r.lo) + ",\"hi\":" + jsonNumber(r.hi) +
         ",\"unit\":" + jsonString(r.unit) + ",\"determined\":" + (r.determined ? "true" : "false") + "}";
  }
  s += "\n]}\n";
  return s;
}

}  // namespace allanite
