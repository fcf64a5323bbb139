#pragma once
/// \file io/certificate_json.hpp
/// A certificate's checks and audits as a JSON array, the one shape `tcbench train --json` prints and
/// terminal files keep: {name, passed, worst_margin, detail} per entry. The caller chooses the JSON type
/// (terminal files keep keys in order) and the number policy of io/json_number.hpp (people read null,
/// files read back "inf").

#include <vector>

#include "tcbench/terminal/certificate.hpp"

namespace tcbench {

template <class Json, class Number>
[[nodiscard]] Json self_checks_json(const std::vector<SelfCheck>& list, Number number) {
  Json out = Json::array();
  for (const auto& s : list) {
    out.push_back({{"name", s.name},
                   {"passed", s.passed},
                   {"worst_margin", number(s.worst_margin)},
                   {"detail", s.detail}});
  }
  return out;
}

}  // namespace tcbench
