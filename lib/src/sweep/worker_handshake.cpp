#include "sweep/worker_handshake.hpp"

#include <fmt/format.h>

#include <vector>

#include "suite/canonical.hpp"
#include "tcbench/suite/scenario.hpp"
#include "tcbench/systems/catalog.hpp"
#include "tcbench/terminal/strategy.hpp"

namespace tcbench::detail {
namespace {

using nlohmann::json;

std::string digest(const std::string& text) { return fmt::format("{:016x}", fnv1a64(text)); }

std::string system_digest(const SystemInfo& info) {
  std::string text = fmt::format("version={}\n", escape(info.version, false));
  for (const auto& p : info.parameters) {
    text += fmt::format("parameter={} {} {}\n", escape(p.name, false), static_cast<int>(p.kind),
                        canonical_double(p.default_value));
  }
  return digest(text);
}

std::string strategy_digest(const StrategyInfo& info) {
  std::string text = fmt::format("version={}\n", escape(info.version, false));
  for (const auto& o : info.options)
    text += fmt::format("option={}={}\n", escape(o.name, true), escape(o.default_value, false));
  text += fmt::format("codec={}\n", cost_codec(info.name) ? 1 : 0);
  return digest(text);
}

// "a", "a and b", "a, b and c".
std::string listed(const std::vector<std::string>& items) {
  std::string out;
  for (std::size_t i = 0; i < items.size(); ++i)
    out += (i == 0 ? "" : i + 1 == items.size() ? " and " : ", ") + items[i];
  return out;
}

// The parent's entries of `kind` ("system", "strategy") that the worker lacks or declares otherwise.
void compare(const json& parent, const json& worker, const char* key, const char* kind,
             std::vector<std::string>& lacking, std::vector<std::string>& different) {
  const json& theirs = worker.contains(key) ? worker.at(key) : json::object();
  for (const auto& [name, mine] : parent.at(key).items()) {
    const auto it = theirs.find(name);
    if (it == theirs.end()) {
      lacking.push_back(fmt::format("{} '{}'", kind, name));
    } else if (*it != mine) {
      different.push_back(fmt::format("{} '{}'", kind, name));
    }
  }
}

}  // namespace

json registrations_json() {
  json systems = json::object(), strategies = json::object();
  for (const auto& s : system_catalog()) systems[s.name] = system_digest(s);
  for (const auto& s : strategy_catalog()) strategies[s.name] = strategy_digest(s);
  return {{"systems", systems}, {"strategies", strategies}};
}

std::string registrations_mismatch(const json& parent, const json& worker) {
  std::vector<std::string> lacking, different;
  compare(parent, worker, "systems", "system", lacking, different);
  compare(parent, worker, "strategies", "strategy", lacking, different);
  if (lacking.empty() && different.empty()) return "";
  std::string what;
  if (!lacking.empty())
    what = "lack " + listed(lacking) + (different.empty() ? ", which this program registered" : "");
  if (!different.empty()) {
    what += fmt::format("{}declare {} differently from this program (parameters, options or version)",
                        what.empty() ? "" : " and ", listed(different));
  }
  return fmt::format(
      "the sweep's worker processes {}: register every system and strategy in the setup function of "
      "TCBENCH_MAIN(setup), which runs for every verb and in the worker processes, not only for some verbs; "
      "nothing was run",
      what);
}

}  // namespace tcbench::detail
