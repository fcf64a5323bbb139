#include "tcbench/io/terminal_file.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <optional>
#include <set>
#include <utility>

#include "io/certificate_json.hpp"
#include "io/json_number.hpp"
#include "plural.hpp"
#include "tcbench/io/file_text.hpp"
#include "tcbench/spelling.hpp"
#include "tcbench/suite/scenario.hpp"
#include "tcbench/terminal/cost_codec.hpp"
#include "tcbench/version.hpp"

namespace tcbench {
namespace {

using Json = nlohmann::json;
using OrderedJson = nlohmann::ordered_json;

constexpr int kMaxDimension = std::numeric_limits<int>::max();

// ---------------------------------------------------------------------------------------------
// Writing

// A certificate value, which the file must give back as it was (io/json_number.hpp, lossless).
OrderedJson certificate_number(double v) { return json_number_lossless<OrderedJson>(v); }

OrderedJson certificate_json(const Certificate& c) {
  OrderedJson constants = OrderedJson::array();
  for (const auto& k : c.constants)
    constants.push_back({{"name", k.name}, {"value", certificate_number(k.value)}, {"how", k.how}});
  OrderedJson auto_options = OrderedJson::array();
  for (const auto& a : c.auto_options)
    auto_options.push_back({{"name", a.name}, {"value", certificate_number(a.value)}});
  return {{"horizon", c.horizon ? OrderedJson(*c.horizon) : OrderedJson(nullptr)},
          {"horizon_source", c.horizon_source},
          {"bound", c.bound},
          {"bound_set", c.bound_set},
          {"auto_options", auto_options},
          {"constants", constants},
          {"checks", self_checks_json<OrderedJson>(c.checks, certificate_number)},
          {"audits", self_checks_json<OrderedJson>(c.audits, certificate_number)}};
}

// The path of the first number in `j` that is not finite, or nothing.
std::optional<std::string> non_finite_at(const Json& j, const std::string& path) {
  if (j.is_number_float() && !std::isfinite(j.get<double>())) return path;
  if (j.is_object()) {
    for (const auto& [key, value] : j.items()) {
      if (auto p = non_finite_at(value, path + "." + key)) return p;
    }
  }
  if (j.is_array()) {
    for (std::size_t i = 0; i < j.size(); ++i) {
      if (auto p = non_finite_at(j[i], fmt::format("{}[{}]", path, i))) return p;
    }
  }
  return std::nullopt;
}

// ---------------------------------------------------------------------------------------------
// Reading

// Runs `read`, turning a field error into the file's error.
template <class Read>
auto in_file(const std::string& path, Read read) {
  try {
    return read();
  } catch (const CostFieldError& e) {
    throw TerminalFileError(path, e.field(), e.message());
  }
}

void read_header(const CostFields& root) {
  if (root.text("format") != kTerminalFileFormat) {
    root.fail("format", fmt::format("must be \"{}\", got \"{}\"", kTerminalFileFormat, root.text("format")));
  }
  const int version = root.integer("format_version");
  if (version != kTerminalFileFormatVersion) {
    root.fail("format_version", fmt::format("unknown format version {} (this tcbench reads version {})",
                                            version, kTerminalFileFormatVersion));
  }
}

void read_system(const CostFields& root, TerminalFile& f) {
  const CostFields system = root.object("system");
  f.system = system.text("name");
  f.nx = system.integer("nx", 1, kMaxDimension);
  f.nu = system.integer("nu", 1, kMaxDimension);
  const CostFields parameters = system.object("parameters");
  for (const auto& [name, value] : parameters.json().items()) f.parameters[name] = parameters.number(name);
}

// The strategy: registered, with a codec, and exactly its declared options, which it accepts.
void read_strategy(const CostFields& root, TerminalFile& f) {
  const CostFields strategy = root.object("strategy");
  f.strategy = strategy.text("name");
  std::optional<StrategyInfo> info;
  for (auto& i : strategy_catalog()) {
    if (i.name == f.strategy) info = std::move(i);
  }
  if (!info) {
    strategy.fail("name", fmt::format("unknown terminal strategy '{}'{}", f.strategy,
                                      name_hint(f.strategy, strategy_names())));
  }
  if (!cost_codec(f.strategy))
    strategy.fail("name", fmt::format("strategy '{}' registers no cost codec, so its costs cannot be loaded",
                                      f.strategy));
  const CostFields options = strategy.object("options");
  std::set<std::string> declared;
  for (const auto& o : info->options) {
    declared.insert(o.name);
    f.options[o.name] = options.text(o.name);
  }
  for (const auto& [name, value] : options.json().items()) {
    if (!declared.contains(name))
      options.fail(name, fmt::format("strategy '{}' has no option '{}'", f.strategy, name));
  }
  try {
    (void)make_strategy(f.strategy, f.options);
  } catch (const Error& e) {
    strategy.fail("options", e.what());
  }
}

// A certificate value: a finite number or "nan" / "inf" / "-inf" (io/json_number.hpp).
double certificate_value(const CostFields& f, const std::string& name) {
  const Json& j = f.at(name);
  if (j.is_string()) {
    if (const auto v = json_number_lossless_value(j)) return *v;
    f.fail(name,
           fmt::format("must be a number, \"nan\", \"inf\" or \"-inf\", got \"{}\"", j.get<std::string>()));
  }
  return f.number(name);
}

Certificate read_certificate(const CostFields& root, const std::string& strategy) {
  const CostFields c = root.object("certificate");
  Certificate out;
  out.strategy = strategy;
  if (!c.at("horizon").is_null()) out.horizon = c.integer("horizon", 0, kMaxDimension);
  out.horizon_source = c.text("horizon_source");
  // Files written before these fields existed have none of them.
  if (c.has("bound")) out.bound = c.text("bound");
  if (c.has("bound_set")) out.bound_set = c.text("bound_set");
  if (c.has("auto_options")) {
    for (const CostFields& a : c.objects("auto_options"))
      out.auto_options.push_back({a.text("name"), certificate_value(a, "value")});
  }
  for (const CostFields& k : c.objects("constants"))
    out.constants.push_back({k.text("name"), certificate_value(k, "value"), k.text("how")});
  const auto read_checks = [&](const char* key, std::vector<SelfCheck>& list) {
    for (const CostFields& s : c.objects(key))
      list.push_back(
          {s.text("name"), s.flag("passed"), certificate_value(s, "worst_margin"), s.text("detail")});
  };
  read_checks("checks", out.checks);
  if (c.has("audits")) read_checks("audits", out.audits);
  return out;
}

double offline_time(const CostFields& root, const std::string& name) {
  const double v = root.number(name);
  if (v < 0.0) root.fail(name, fmt::format("must be >= 0, got {}", v));
  return v;
}

TerminalFile read_content(const Json& json, std::string path) {
  TerminalFile f;
  f.path = std::move(path);
  const CostFields root(json, "");
  read_header(root);
  f.tcbench_version = root.text("tcbench_version");
  read_system(root, f);
  read_strategy(root, f);
  f.cost = root.object("cost").json();
  f.certificate = read_certificate(root, f.strategy);
  f.offline_time_s = offline_time(root, "offline_time_s");
  f.offline_cpu_s = offline_time(root, "offline_cpu_s");
  f.cost_digest = fmt::format("{:016x}", fnv1a64(f.cost.dump()));
  return f;
}

}  // namespace

TerminalFileError::TerminalFileError(const std::string& file, const std::string& field,
                                     const std::string& message)
    : Error(field.empty() ? fmt::format("{}: {}", file, message)
                          : fmt::format("{}: field '{}': {}", file, field, message)) {}

std::string terminal_file_text(const TrainedTerminal& trained, const std::string& system,
                               const ResolvedParameters& parameters, const Problem& problem,
                               const StrategyOptions& options) {
  const TerminalCostCodec codec = cost_codec(trained.strategy);
  if (!codec) {
    throw Error(fmt::format("strategy '{}' registers no cost codec, so its trained costs cannot be saved",
                            trained.strategy));
  }
  const Json cost = codec.save(*trained.cost);
  if (const auto at = non_finite_at(cost, "cost")) {
    throw Error(
        fmt::format("strategy '{}': the trained cost has a number that is not finite at '{}', so it "
                    "cannot be saved",
                    trained.strategy, *at));
  }
  OrderedJson j;
  j["format"] = kTerminalFileFormat;
  j["format_version"] = kTerminalFileFormatVersion;
  j["tcbench_version"] = kVersion;
  j["system"] = {{"name", system}, {"nx", problem.nx()}, {"nu", problem.nu()}, {"parameters", parameters}};
  j["strategy"] = {{"name", trained.strategy}, {"options", options}};
  j["cost"] = OrderedJson::parse(cost.dump());
  j["certificate"] = certificate_json(trained.certificate);
  j["offline_time_s"] = trained.offline_time_s;
  j["offline_cpu_s"] = trained.offline_cpu_s;
  return j.dump(2) + "\n";
}

TerminalFile parse_terminal_file(std::string_view text, std::string path) {
  Json json;
  try {
    json = Json::parse(text);
  } catch (const Json::parse_error& e) {
    throw TerminalFileError(path, "", fmt::format("not a valid JSON file ({})", e.what()));
  }
  TerminalFile f = in_file(path, [&] { return read_content(json, path); });
  f.text = std::string(text);
  return f;
}

TerminalFile read_terminal_file(const std::string& path) {
  const auto text = read_file_text(path);
  if (!text) throw TerminalFileError(path, "", "cannot read file");
  return parse_terminal_file(*text, path);
}

void check_terminal_file_fits(const TerminalFile& f, const std::string& system,
                              const ResolvedParameters& parameters, const Problem& problem) {
  const auto fail = [&](const std::string& field, const std::string& message) {
    throw TerminalFileError(f.path, field, message);
  };
  if (f.system != system)
    fail("system.name", fmt::format("the file is for system '{}', not '{}'", f.system, system));
  for (const auto& [name, value] : parameters) {
    const auto it = f.parameters.find(name);
    const std::string field = "system.parameters." + name;
    if (it == f.parameters.end())
      fail(field, fmt::format("missing (system '{}' has this parameter)", system));
    if (it->second != value)
      fail(field, fmt::format("the file was trained with {} = {}, not {}", name, it->second, value));
  }
  for (const auto& [name, value] : f.parameters) {
    if (!parameters.contains(name))
      fail("system.parameters." + name, fmt::format("system '{}' has no parameter '{}'", system, name));
  }
  if (f.nx != problem.nx())
    fail("system.nx", fmt::format("the file has {}, system '{}' has {}", counted(f.nx, "state", "states"),
                                  system, problem.nx()));
  if (f.nu != problem.nu())
    fail("system.nu", fmt::format("the file has {}, system '{}' has {}", counted(f.nu, "input", "inputs"),
                                  system, problem.nu()));
}

TrainedTerminal restore_trained_terminal(const TerminalFile& f, const Problem& problem) {
  TrainedTerminal t;
  t.strategy = f.strategy;
  t.certificate = f.certificate;
  t.offline_time_s = f.offline_time_s;
  t.offline_cpu_s = f.offline_cpu_s;
  const TerminalCostCodec codec = cost_codec(f.strategy);
  t.cost = in_file(f.path, [&] {
    try {
      return codec.restore(problem, CostFields(f.cost, "cost"));
    } catch (const CostFieldError&) {
      throw;
    } catch (const Error& e) {
      throw CostFieldError("cost", e.what());  // the cost refused its numbers (e.g. its constructor's check)
    }
  });
  return t;
}

}  // namespace tcbench
