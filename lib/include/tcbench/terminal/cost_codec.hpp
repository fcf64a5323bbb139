#pragma once
/// \file terminal/cost_codec.hpp
/// A trained terminal cost as the JSON numbers that define it, and back. This is how a strategy lets
/// its costs be kept in a file (`tcbench train --save`, io/terminal_file.hpp) and used again without
/// training (`simulate --terminal-file`, a suite's `file = ...`). A strategy opts in by registering a
/// TerminalCostCodec with itself (register_strategy); every built-in strategy does:
///
///   none       {}
///   lqr        {"P": [[...], ...]}                         V_f = x'Px
///   lqr-tail   {"K": [[...], ...], "tail": M}              the K-rollout of M steps on the model
///   avi, adp-pi {"degrees": [2, 3], "scale": s, "weights": [...]}   V_f = w'phi(x / s)
///
/// `save` gets a cost the strategy's train() made and returns a JSON object of numbers, arrays of
/// numbers (vectors) and arrays of arrays (matrices, by rows). `restore` gets the problem the file is
/// used with and that object behind a CostFields reader, which checks each field as it is read
/// (present, of its type, finite, of the problem's dimensions) and throws CostFieldError naming it.
/// The restored cost must evaluate bit for bit like the saved one, so that a closed loop with it is
/// the closed loop with the trained cost: nlohmann::json writes a double in a form that reads back to
/// the same double, so a cost rebuilt from the same numbers by the same arithmetic qualifies.

#include <nlohmann/json.hpp>

#include <climits>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "tcbench/error.hpp"
#include "tcbench/linalg.hpp"
#include "tcbench/problem.hpp"
#include "tcbench/terminal/terminal_cost.hpp"

namespace tcbench {

/// A field of a saved cost that is missing, of the wrong type or value: what() is
/// "field 'PATH': message", e.g. "field 'cost.P[0][1]': must be a finite number, got null".
class CostFieldError : public Error {
 public:
  CostFieldError(std::string field, const std::string& message);
  /// The dotted path of the field, e.g. "cost.P".
  [[nodiscard]] const std::string& field() const { return field_; }
  /// The message without the field.
  [[nodiscard]] const std::string& message() const { return message_; }

 private:
  std::string field_;
  std::string message_;
};

/// Checked read access to a JSON object (a saved cost, or a part of it) whose fields are named by
/// `path` in errors ("cost" gives "cost.P", "cost.P[2][0]").
class CostFields {
 public:
  CostFields(const nlohmann::json& object, std::string path);

  /// A finite number.
  [[nodiscard]] double number(const std::string& name) const;
  /// An integer in [min, max].
  [[nodiscard]] int integer(const std::string& name, int min = INT_MIN, int max = INT_MAX) const;
  /// An array of integers.
  [[nodiscard]] std::vector<int> integers(const std::string& name) const;
  /// An array of `size` finite numbers (any length when size < 0).
  [[nodiscard]] Vector vector(const std::string& name, Eigen::Index size = -1) const;
  /// `rows` arrays of `cols` finite numbers each.
  [[nodiscard]] Matrix matrix(const std::string& name, Eigen::Index rows, Eigen::Index cols) const;
  /// A string.
  [[nodiscard]] std::string text(const std::string& name) const;
  /// true or false.
  [[nodiscard]] bool flag(const std::string& name) const;
  /// The object at `name`, for nested fields.
  [[nodiscard]] CostFields object(const std::string& name) const;
  /// The objects of the array at `name`, each named "name[i]".
  [[nodiscard]] std::vector<CostFields> objects(const std::string& name) const;
  /// Whether the field is there (a field that may be missing).
  [[nodiscard]] bool has(const std::string& name) const { return object_.contains(name); }

  /// Throws CostFieldError for field `name` (a value the strategy cannot use).
  [[noreturn]] void fail(const std::string& name, const std::string& message) const;
  /// The dotted path of field `name`.
  [[nodiscard]] std::string path_of(const std::string& name) const;
  [[nodiscard]] const nlohmann::json& json() const { return object_; }
  /// The field `name`, present (else CostFieldError "missing").
  [[nodiscard]] const nlohmann::json& at(const std::string& name) const;

 private:
  const nlohmann::json& object_;
  std::string path_;
};

/// A vector as a JSON array, a matrix as an array of its rows.
nlohmann::json json_vector(const VectorView& v);
nlohmann::json json_matrix(const Matrix& M);

/// How a strategy's trained costs become JSON and back (see the file comment). Both functions may
/// be called from any thread and must not keep state.
struct TerminalCostCodec {
  /// The numbers that define `cost`. Throws tcbench::Error when `cost` is not of the strategy's kind.
  std::function<nlohmann::json(const TerminalCost& cost)> save;
  /// The cost those numbers define, for `problem`. Throws CostFieldError (via CostFields) for a field
  /// that is missing or unusable.
  std::function<std::shared_ptr<const TerminalCost>(const Problem& problem, const CostFields& cost)> restore;

  /// Whether the strategy saves its costs (both functions given).
  explicit operator bool() const { return save && restore; }
};

}  // namespace tcbench
