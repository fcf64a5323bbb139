#pragma once
/// \file io/json_number.hpp
/// Doubles in JSON, the one place for them. JSON has numbers but no NaN or infinity (nlohmann writes
/// null for them, which reads back as no number at all), so each writer must say what a non-finite
/// value becomes. There are two purposes, hence two policies:
///
/// - JSON for people and their scripts (`tcbench simulate --json`, `train --json`, `horizon --json`):
///   json_number_or_null(), null. jq, Python's json module and the like read null as "no value",
///   which is what a non-finite cost ratio or an absent log term means there, and a field stays a
///   number or null rather than sometimes a string.
/// - JSON that tcbench reads back (terminal files of `train --save`, the worker protocol):
///   json_number_lossless(), the strings "nan", "inf" and "-inf", read back by
///   json_number_lossless_value(). A trained cost or a row solved in a worker must come back as the
///   same doubles, and null would lose which non-finite value it was. Every finite double is written
///   as a number that nlohmann reads back to the same double. A NaN's sign and payload are not kept: tcbench
///   gives none of them a meaning.
///
/// Private to the library and the command line. The writers are templates because the files use
/// nlohmann::ordered_json (keys in the order written) and the messages nlohmann::json.

#include <nlohmann/json.hpp>

#include <cmath>
#include <optional>

namespace tcbench {

/// `v` as a JSON number, or null when it is not finite: for JSON written for people and scripts.
template <class Json = nlohmann::json>
[[nodiscard]] Json json_number_or_null(double v) {
  return std::isfinite(v) ? Json(v) : Json(nullptr);
}

/// `v` as a JSON number, or "nan" / "inf" / "-inf" when it is not finite: for JSON tcbench reads back
/// (with json_number_lossless_value).
template <class Json = nlohmann::json>
[[nodiscard]] Json json_number_lossless(double v) {
  if (std::isfinite(v)) return Json(v);
  if (std::isnan(v)) return Json("nan");
  return Json(v > 0 ? "inf" : "-inf");
}

/// The double json_number_lossless() wrote as `j`: a JSON number, or one of the strings "nan", "inf",
/// "-inf". Nothing for any other value, so that each reader reports it in its own terms.
[[nodiscard]] std::optional<double> json_number_lossless_value(const nlohmann::json& j);

}  // namespace tcbench
