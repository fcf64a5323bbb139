#pragma once
// Private helpers shared by the learning strategies "avi" and "adp-pi": option parsing and design
// matrices of the monomial basis.

#include <optional>
#include <string>
#include <vector>

#include "tcbench/basis.hpp"
#include "tcbench/box.hpp"
#include "tcbench/terminal/option_reader.hpp"

namespace tcbench::detail {

/// "2,3" -> {2, 3}; throws tcbench::Error naming `owner` and the option on malformed text.
std::vector<int> parse_degrees(const std::string& owner, const std::string& text);
/// "auto" -> nullopt, otherwise the number (via OptionReader::number).
std::optional<double> parse_vbar(const OptionReader& reader, const std::string& key);
/// Non-negative integer option as a seed.
std::uint64_t parse_seed(const std::string& owner, const OptionReader& reader, const std::string& key);
/// "0" / "1" option.
bool parse_flag(const std::string& owner, const OptionReader& reader, const std::string& key);

/// Phi (M x nb): row j = phi(states.col(j))'.
Matrix design_matrix(const MonomialBasis& basis, const Matrix& states);
/// l(x, 0) per column.
Vector state_costs(const Matrix& Q, const Matrix& states);
/// Columns of a then b.
Matrix hcat(const Matrix& a, const Matrix& b);

}  // namespace tcbench::detail
