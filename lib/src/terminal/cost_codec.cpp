#include "tcbench/terminal/cost_codec.hpp"

#include <fmt/format.h>

#include <cmath>
#include <utility>

#include "plural.hpp"

namespace tcbench {
namespace {

std::string element(const std::string& path, std::size_t i) { return fmt::format("{}[{}]", path, i); }

// The finite number `j` at `path`.
double finite_number(const nlohmann::json& j, const std::string& path) {
  if (!j.is_number()) {
    throw CostFieldError(path, j.is_null() ? std::string("must be a finite number, got null")
                                           : fmt::format("must be a number, got {}", j.type_name()));
  }
  const double v = j.get<double>();
  if (!std::isfinite(v)) throw CostFieldError(path, fmt::format("must be a finite number, got {}", v));
  return v;
}

// The array `j` at `path`, of `size` entries unless size < 0.
const nlohmann::json& array(const nlohmann::json& j, const std::string& path, Eigen::Index size) {
  if (!j.is_array()) throw CostFieldError(path, fmt::format("must be an array, got {}", j.type_name()));
  if (size >= 0 && j.size() != static_cast<std::size_t>(size))
    throw CostFieldError(path,
                         fmt::format("must have {}, got {}", counted(size, "entry", "entries"), j.size()));
  return j;
}

Vector numbers(const nlohmann::json& j, const std::string& path, Eigen::Index size) {
  const nlohmann::json& a = array(j, path, size);
  Vector v(static_cast<Eigen::Index>(a.size()));
  for (std::size_t i = 0; i < a.size(); ++i)
    v(static_cast<Eigen::Index>(i)) = finite_number(a[i], element(path, i));
  return v;
}

}  // namespace

CostFieldError::CostFieldError(std::string field, const std::string& message)
    : Error(fmt::format("field '{}': {}", field, message)), field_(std::move(field)), message_(message) {}

CostFields::CostFields(const nlohmann::json& object, std::string path)
    : object_(object), path_(std::move(path)) {
  if (!object_.is_object())
    throw CostFieldError(path_, fmt::format("must be an object, got {}", object_.type_name()));
}

std::string CostFields::path_of(const std::string& name) const {
  return path_.empty() ? name : fmt::format("{}.{}", path_, name);
}

void CostFields::fail(const std::string& name, const std::string& message) const {
  throw CostFieldError(path_of(name), message);
}

const nlohmann::json& CostFields::at(const std::string& name) const {
  const auto it = object_.find(name);
  if (it == object_.end()) fail(name, "missing");
  return *it;
}

double CostFields::number(const std::string& name) const { return finite_number(at(name), path_of(name)); }

int CostFields::integer(const std::string& name, int min, int max) const {
  const nlohmann::json& j = at(name);
  if (!j.is_number_integer()) fail(name, fmt::format("must be an integer, got {}", j.dump()));
  const auto v = j.get<long long>();
  if (v < min || v > max) fail(name, fmt::format("must lie in [{}, {}], got {}", min, max, v));
  return static_cast<int>(v);
}

std::vector<int> CostFields::integers(const std::string& name) const {
  const nlohmann::json& a = array(at(name), path_of(name), -1);
  std::vector<int> out;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (!a[i].is_number_integer() || a[i].get<long long>() < INT_MIN || a[i].get<long long>() > INT_MAX)
      throw CostFieldError(element(path_of(name), i), fmt::format("must be an integer, got {}", a[i].dump()));
    out.push_back(a[i].get<int>());
  }
  return out;
}

Vector CostFields::vector(const std::string& name, Eigen::Index size) const {
  return numbers(at(name), path_of(name), size);
}

Matrix CostFields::matrix(const std::string& name, Eigen::Index rows, Eigen::Index cols) const {
  const std::string path = path_of(name);
  const nlohmann::json& a = array(at(name), path, rows);
  Matrix M(rows, cols);
  for (Eigen::Index r = 0; r < rows; ++r)
    M.row(r) =
        numbers(a[static_cast<std::size_t>(r)], element(path, static_cast<std::size_t>(r)), cols).transpose();
  return M;
}

std::string CostFields::text(const std::string& name) const {
  const nlohmann::json& j = at(name);
  if (!j.is_string()) fail(name, fmt::format("must be a string, got {}", j.type_name()));
  return j.get<std::string>();
}

bool CostFields::flag(const std::string& name) const {
  const nlohmann::json& j = at(name);
  if (!j.is_boolean()) fail(name, fmt::format("must be true or false, got {}", j.type_name()));
  return j.get<bool>();
}

CostFields CostFields::object(const std::string& name) const { return CostFields(at(name), path_of(name)); }

std::vector<CostFields> CostFields::objects(const std::string& name) const {
  const nlohmann::json& a = array(at(name), path_of(name), -1);
  std::vector<CostFields> out;
  for (std::size_t i = 0; i < a.size(); ++i) out.emplace_back(a[i], element(path_of(name), i));
  return out;
}

nlohmann::json json_vector(const VectorView& v) {
  nlohmann::json out = nlohmann::json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) out.push_back(v(i));
  return out;
}

nlohmann::json json_matrix(const Matrix& M) {
  nlohmann::json out = nlohmann::json::array();
  for (Eigen::Index r = 0; r < M.rows(); ++r) out.push_back(json_vector(M.row(r).transpose()));
  return out;
}

}  // namespace tcbench
