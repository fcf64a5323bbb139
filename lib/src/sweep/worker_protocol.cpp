#include "sweep/worker_protocol.hpp"

#include <fmt/format.h>
#include <sys/socket.h>

#include <cerrno>
#include <type_traits>
#include <variant>

#include "io/json_number.hpp"
#include "tcbench/error.hpp"
#include "tcbench/ocp/solver_setting_fields.hpp"
#include "tcbench/terminal/cost_codec.hpp"
#include "tcbench/terminal/strategy.hpp"

namespace tcbench::detail {
namespace {

using nlohmann::json;

// Every number goes by the lossless policy of io/json_number.hpp: the row a worker solves must be
// the row the parent would solve, bit for bit.
json number(double v) { return json_number_lossless(v); }

// Both ends are the same executable, so anything else is a bug in it, not bad input.
double number_from(const json& j) {
  if (const auto v = json_number_lossless_value(j)) return *v;
  throw Error(
      fmt::format("worker message: expected a number, \"nan\", \"inf\" or \"-inf\", got {}", j.dump()));
}

json numbers(const Vector& v) {
  json out = json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) out.push_back(number(v[i]));
  return out;
}

Vector numbers_from(const json& j) {
  Vector v(static_cast<Eigen::Index>(j.size()));
  for (Eigen::Index i = 0; i < v.size(); ++i) v[i] = number_from(j[static_cast<std::size_t>(i)]);
  return v;
}

json parameters(const std::map<std::string, double>& p) {
  json out = json::object();
  for (const auto& [name, value] : p) out[name] = number(value);
  return out;
}

std::map<std::string, double> parameters_from(const json& j) {
  std::map<std::string, double> out;
  for (const auto& [name, value] : j.items()) out[name] = number_from(value);
  return out;
}

template <class Enum>
int code(Enum e) {
  return static_cast<int>(e);
}

// Each field under its key, as the type of its member (solver_setting_fields()).
json solver_json(const SolverSettings& s) {
  json out = json::object();
  for (const SolverSettingField& field : solver_setting_fields().fields) {
    std::visit(
        [&](auto member) {
          const auto& value = s.*member;
          using T = std::remove_cvref_t<decltype(value)>;
          if constexpr (std::is_same_v<T, OcpBackend>) {
            out[field.key] = code(value);
          } else if constexpr (std::is_same_v<T, double>) {
            out[field.key] = number(value);
          } else {
            out[field.key] = value;
          }
        },
        field.member);
  }
  return out;
}

SolverSettings solver_from_json(const json& j) {
  SolverSettings s;
  for (const SolverSettingField& field : solver_setting_fields().fields) {
    std::visit(
        [&](auto member) {
          auto& value = s.*member;
          using T = std::remove_cvref_t<decltype(value)>;
          const json& text = j.at(field.key);
          if constexpr (std::is_same_v<T, OcpBackend>) {
            value = static_cast<OcpBackend>(text.get<int>());
          } else if constexpr (std::is_same_v<T, double>) {
            value = number_from(text);
          } else {
            value = text.get<T>();
          }
        },
        field.member);
  }
  return s;
}

}  // namespace

json scenario_json(const Scenario& s) {
  const ClosedLoopSettings& loop = s.closed_loop;
  return {{"id", s.id},
          {"training_id", s.training_id},
          {"system_index", s.system_index},
          {"system_label", s.system_label},
          {"system_name", s.system_name},
          {"system_params", parameters(s.system_params)},
          {"terminal_index", s.terminal_index},
          {"terminal_label", s.terminal_label},
          {"terminal_name", s.terminal_name},
          {"terminal_options", s.terminal_options},
          {"horizon", s.horizon},
          {"solver_profile", s.solver_profile},
          {"solver", solver_json(s.solver)},
          {"x0_index", s.x0_index},
          {"x0", numbers(s.x0)},
          {"closed_loop",
           {{"steps", loop.steps},
            {"convergence_tol", number(loop.convergence_tol)},
            {"warm_start", loop.warm_start},
            {"on_failure", code(loop.on_failure)},
            {"time_limit_s", number(loop.time_limit_s)}}},
          {"reference_horizon", s.reference.horizon},
          {"from_search", s.from_search}};
}

Scenario scenario_from_json(const json& j) {
  Scenario s;
  s.id = j.at("id").get<std::string>();
  s.training_id = j.at("training_id").get<std::string>();
  s.system_index = j.at("system_index").get<std::size_t>();
  s.system_label = j.at("system_label").get<std::string>();
  s.system_name = j.at("system_name").get<std::string>();
  s.system_params = parameters_from(j.at("system_params"));
  s.terminal_index = j.at("terminal_index").get<std::size_t>();
  s.terminal_label = j.at("terminal_label").get<std::string>();
  s.terminal_name = j.at("terminal_name").get<std::string>();
  s.terminal_options = j.at("terminal_options").get<StrategyOptions>();
  s.horizon = j.at("horizon").get<int>();
  s.solver_profile = j.at("solver_profile").get<std::string>();
  s.solver = solver_from_json(j.at("solver"));
  s.x0_index = j.at("x0_index").get<std::size_t>();
  s.x0 = numbers_from(j.at("x0"));
  const json& loop = j.at("closed_loop");
  s.closed_loop.steps = loop.at("steps").get<int>();
  s.closed_loop.convergence_tol = number_from(loop.at("convergence_tol"));
  s.closed_loop.warm_start = loop.at("warm_start").get<bool>();
  s.closed_loop.on_failure = static_cast<FailurePolicy>(loop.at("on_failure").get<int>());
  s.closed_loop.time_limit_s = number_from(loop.at("time_limit_s"));
  s.reference.horizon = j.at("reference_horizon").get<int>();
  s.from_search = j.at("from_search").get<bool>();
  return s;
}

json reference_json(const ReferenceResult& r) {
  return {{"v_inf", number(r.v_inf)},
          {"status", code(r.status)},
          {"iterations", r.iterations},
          {"wall_time_s", number(r.wall_time_s)},
          {"terminal_state_norm", number(r.terminal_state_norm)},
          {"non_finite", r.non_finite}};
}

ReferenceResult reference_from_json(const json& j) {
  ReferenceResult r;
  r.v_inf = number_from(j.at("v_inf"));
  r.status = static_cast<SolveStatus>(j.at("status").get<int>());
  r.iterations = j.at("iterations").get<int>();
  r.wall_time_s = number_from(j.at("wall_time_s"));
  r.terminal_state_norm = number_from(j.at("terminal_state_norm"));
  r.non_finite = j.at("non_finite").get<std::string>();
  return r;
}

std::string message_text(const json& message) {
  return message.dump(-1, ' ', false, json::error_handler_t::replace);
}

bool send_line(int fd, const std::string& text) {
  const std::string line = text + '\n';
  for (std::size_t sent = 0; sent < line.size();) {
    const ssize_t n = ::send(fd, line.data() + sent, line.size() - sent, MSG_NOSIGNAL);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    sent += static_cast<std::size_t>(n);
  }
  return true;
}

json terminal_json(const Scenario& s, const TrainedTerminal& trained) {
  const TerminalCostCodec codec = cost_codec(trained.strategy);
  if (codec) return {{"strategy", trained.strategy}, {"cost", codec.save(*trained.cost)}};
  // Without a codec the worker trains it itself, with what the parent trained it with.
  return {{"strategy", s.terminal_name}, {"options", s.terminal_options}};
}

}  // namespace tcbench::detail
