#include "terminal/learning_common.hpp"

#include <fmt/format.h>

#include <charconv>

#include "tcbench/error.hpp"

namespace tcbench::detail {

std::vector<int> parse_degrees(const std::string& owner, const std::string& text) {
  std::vector<int> out;
  std::size_t pos = 0;
  while (pos <= text.size()) {
    const std::size_t comma = std::min(text.find(',', pos), text.size());
    const std::string item = text.substr(pos, comma - pos);
    int v = 0;
    auto [end, ec] = std::from_chars(item.data(), item.data() + item.size(), v);
    if (item.empty() || ec != std::errc() || end != item.data() + item.size()) {
      throw Error(
          fmt::format("strategy '{}': option 'degrees' must be a comma-separated list of integers, got '{}'",
                      owner, text));
    }
    out.push_back(v);
    pos = comma + 1;
  }
  return out;
}

std::optional<double> parse_vbar(const OptionReader& reader, const std::string& key) {
  if (reader.text(key) == "auto") return std::nullopt;
  return reader.number(key);
}

std::uint64_t parse_seed(const std::string& owner, const OptionReader& reader, const std::string& key) {
  const int v = reader.integer(key);
  if (v < 0) throw Error(fmt::format("strategy '{}': option '{}' must be >= 0, got {}", owner, key, v));
  return static_cast<std::uint64_t>(v);
}

bool parse_flag(const std::string& owner, const OptionReader& reader, const std::string& key) {
  const int v = reader.integer(key);
  if (v != 0 && v != 1)
    throw Error(fmt::format("strategy '{}': option '{}' must be 0 or 1, got {}", owner, key, v));
  return v == 1;
}

Matrix design_matrix(const MonomialBasis& basis, const Matrix& states) {
  Matrix Phi(states.cols(), basis.size());
  Vector phi(basis.size());
  for (Eigen::Index j = 0; j < states.cols(); ++j) {
    basis.values(states.col(j), phi);
    Phi.row(j) = phi.transpose();
  }
  return Phi;
}

Vector state_costs(const Matrix& Q, const Matrix& states) {
  Vector l(states.cols());
  for (Eigen::Index j = 0; j < states.cols(); ++j) l(j) = states.col(j).dot(Q * states.col(j));
  return l;
}

Matrix hcat(const Matrix& a, const Matrix& b) {
  if (a.cols() == 0) return b;
  if (b.cols() == 0) return a;
  Matrix out(a.rows(), a.cols() + b.cols());
  out << a, b;
  return out;
}

}  // namespace tcbench::detail
