#include "compare/benchmark_file.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <tuple>

#include <fmt/format.h>

#include "tcbench/error.hpp"
#include "tcbench/io/file_text.hpp"
#include "tcbench/spelling.hpp"

namespace tcbench {
namespace {

double unit_in_seconds(const std::string& unit, const std::string& where) {
  if (unit == "ns") return 1e-9;
  if (unit == "us") return 1e-6;
  if (unit == "ms") return 1e-3;
  if (unit == "s") return 1.0;
  throw Error(fmt::format("{}: unknown time_unit '{}' (expected ns, us, ms or s)", where, unit));
}

std::string string_field(const nlohmann::json& entry, const char* key) {
  const auto it = entry.find(key);
  return it != entry.end() && it->is_string() ? it->get<std::string>() : std::string();
}

}  // namespace

std::string to_string(TimeMetric metric) {
  return metric == TimeMetric::kRealTime ? "real_time" : "cpu_time";
}

TimeMetric parse_time_metric(const std::string& text) {
  if (text == "real_time") return TimeMetric::kRealTime;
  if (text == "cpu_time") return TimeMetric::kCpuTime;
  const auto best = closest_name(text, {"real_time", "cpu_time"});
  throw Error(
      fmt::format("unknown time metric '{}' ({})", text,
                  best ? fmt::format("did you mean '{}'?", *best) : "expected real_time or cpu_time"));
}

namespace {

// The document of a Google Benchmark JSON file: an object with a 'benchmarks' array.
nlohmann::json parse_document(const std::string& text, const std::string& source_name) {
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw Error(fmt::format("{}: not valid JSON (byte {}): {}", source_name, e.byte, e.what()));
  }
  if (!doc.is_object())
    throw Error(fmt::format("{}: not a Google Benchmark JSON file (no top-level object)", source_name));
  const auto benchmarks = doc.find("benchmarks");
  if (benchmarks == doc.end() || !benchmarks->is_array()) {
    throw Error(fmt::format("{}: not a Google Benchmark JSON file (no 'benchmarks' array)", source_name));
  }
  return doc;
}

// The samples of one benchmark name, in the order of first appearance; entries of a name gather there.
class BenchmarkSlots {
 public:
  explicit BenchmarkSlots(std::vector<BenchmarkSamples>& benchmarks) : benchmarks_(benchmarks) {}

  BenchmarkSamples& operator()(const std::string& name) {
    const auto [it, inserted] = index_.emplace(name, benchmarks_.size());
    if (inserted) benchmarks_.push_back(BenchmarkSamples{name, {}, {}, false});
    return benchmarks_[it->second];
  }

 private:
  std::vector<BenchmarkSamples>& benchmarks_;
  std::map<std::string, std::size_t> index_;
};

// One entry of the 'benchmarks' array into its benchmark's samples: an iteration's time, an error, or
// an aggregate (which only marks a benchmark that has no iterations).
void add_entry(const nlohmann::json& entry, const std::string& where, const char* time_key,
               BenchmarkSlots& slot) {
  if (!entry.is_object()) throw Error(where + ": not an object");
  std::string name = string_field(entry, "run_name");
  if (name.empty()) name = string_field(entry, "name");
  if (name.empty()) throw Error(where + ": no 'name'");
  {
    BenchmarkSamples& s = slot(name);
    const auto family = entry.find("family_index"), instance = entry.find("per_family_instance_index");
    if (family != entry.end() && family->is_number_integer()) s.family_index = family->get<long>();
    if (instance != entry.end() && instance->is_number_integer()) s.instance_index = instance->get<long>();
  }
  const std::string run_type = string_field(entry, "run_type");
  if (!run_type.empty() && run_type != "iteration") {
    BenchmarkSamples& s = slot(name);
    s.aggregates_only = s.seconds.empty();
    return;
  }
  BenchmarkSamples& s = slot(name);
  const auto error = entry.find("error_occurred");
  if (error != entry.end() && error->is_boolean() && error->get<bool>()) {
    s.error = string_field(entry, "error_message");
    if (s.error.empty()) s.error = "error_occurred";
    return;
  }
  const auto time = entry.find(time_key);
  if (time == entry.end() || !time->is_number() || !std::isfinite(time->get<double>()) ||
      time->get<double>() < 0.0) {
    throw Error(
        fmt::format("{} ('{}'): '{}' is missing or not a finite non-negative number", where, name, time_key));
  }
  const std::string unit = string_field(entry, "time_unit");
  s.seconds.push_back(time->get<double>() * unit_in_seconds(unit.empty() ? "ns" : unit, where));
  s.aggregates_only = false;
}

}  // namespace

BenchmarkFile parse_benchmark_json(const std::string& text, const std::string& source_name,
                                   TimeMetric metric) {
  const nlohmann::json doc = parse_document(text, source_name);
  const nlohmann::json& benchmarks = doc.at("benchmarks");
  BenchmarkFile file;
  file.path = source_name;
  const auto context = doc.find("context");
  file.context = context != doc.end() && context->is_object() ? *context : nlohmann::json::object();

  BenchmarkSlots slot(file.benchmarks);
  const char* time_key = metric == TimeMetric::kRealTime ? "real_time" : "cpu_time";
  for (std::size_t i = 0; i < benchmarks.size(); ++i)
    add_entry(benchmarks[i], fmt::format("{}: benchmarks[{}]", source_name, i), time_key, slot);
  const bool ordered = std::all_of(file.benchmarks.begin(), file.benchmarks.end(),
                                   [](const BenchmarkSamples& b) { return b.family_index >= 0; });
  if (ordered) {
    std::stable_sort(file.benchmarks.begin(), file.benchmarks.end(), [](const auto& a, const auto& b) {
      return std::tie(a.family_index, a.instance_index) < std::tie(b.family_index, b.instance_index);
    });
  }
  return file;
}

BenchmarkFile read_benchmark_file(const std::string& path, TimeMetric metric) {
  const auto text = read_file_text(path);
  if (!text) throw Error(fmt::format("{}: cannot read file", path));
  return parse_benchmark_json(*text, path, metric);
}

BenchmarkFile merge_benchmark_files(const std::vector<BenchmarkFile>& files, const std::string& name) {
  if (files.empty()) throw Error(fmt::format("{}: no benchmark files to merge", name));
  BenchmarkFile out;
  out.path = name;
  out.context = files.front().context;
  std::map<std::string, std::size_t> index;
  for (const BenchmarkFile& f : files) {
    for (const BenchmarkSamples& s : f.benchmarks) {
      const auto [it, inserted] = index.emplace(s.name, out.benchmarks.size());
      if (inserted) {
        out.benchmarks.push_back(s);
        continue;
      }
      BenchmarkSamples& m = out.benchmarks[it->second];
      m.seconds.insert(m.seconds.end(), s.seconds.begin(), s.seconds.end());
      if (m.error.empty()) m.error = s.error;
      m.aggregates_only = m.seconds.empty() && (m.aggregates_only || s.aggregates_only);
    }
  }
  return out;
}

BenchmarkFile read_benchmark_files(const std::string& path, TimeMetric metric) {
  std::error_code ec;
  if (!std::filesystem::is_directory(path, ec)) return read_benchmark_file(path, metric);
  std::vector<std::string> names;
  for (const auto& entry : std::filesystem::directory_iterator(path, ec)) {
    if (entry.is_regular_file() && entry.path().extension() == ".json")
      names.push_back(entry.path().string());
  }
  if (ec) throw Error(fmt::format("{}: cannot list directory ({})", path, ec.message()));
  if (names.empty()) throw Error(fmt::format("{}: directory holds no .json files", path));
  std::sort(names.begin(), names.end());
  std::vector<BenchmarkFile> files;
  for (const auto& n : names) files.push_back(read_benchmark_file(n, metric));
  return merge_benchmark_files(files, path);
}

}  // namespace tcbench
