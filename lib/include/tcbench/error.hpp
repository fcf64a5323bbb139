#pragma once
/// \file error.hpp
/// The one exception type of tcbench: configuration mistakes (unknown names, wrong dimensions,
/// invalid options). Numerical outcomes are never exceptions; they are status enums in results.

#include <stdexcept>
#include <string>

namespace tcbench {

class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace tcbench
