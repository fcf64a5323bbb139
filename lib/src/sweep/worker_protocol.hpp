#pragma once
// What the sweep and its worker processes say to each other (docs/architecture.md, "Worker
// processes"): one JSON object per line over a socket, a job from the parent, its answer from the
// worker. Both ends are the same executable, so the messages carry no version; they carry every
// number so that it reads back to the same double (non-finite ones as strings), because a scenario
// solved in a worker must give the row it gives in the parent, bit for bit. Private.

#include <nlohmann/json.hpp>

#include <string>

#include "tcbench/reference.hpp"
#include "tcbench/suite/scenario.hpp"

namespace tcbench::detail {

/// A scenario without its terminal file (a worker gets the trained cost instead).
nlohmann::json scenario_json(const Scenario& s);
Scenario scenario_from_json(const nlohmann::json& j);

nlohmann::json reference_json(const ReferenceResult& r);
ReferenceResult reference_from_json(const nlohmann::json& j);

/// How a worker gets a terminal cost: the numbers its strategy's codec saved, or, for a strategy
/// without a codec, the strategy and options to train it with (once per worker).
nlohmann::json terminal_json(const Scenario& s, const TrainedTerminal& trained);

/// A message as one line of JSON (text that is not UTF-8, e.g. in an error message, is replaced).
std::string message_text(const nlohmann::json& message);

/// Writes `text` and a line feed to the socket `fd` (without SIGPIPE); false when the other end is gone.
bool send_line(int fd, const std::string& text);

/// The job kinds.
inline constexpr const char* kScenarioJob = "scenario";    ///< answer: {"row": [fields]}
inline constexpr const char* kReferenceJob = "reference";  ///< answer: {"reference": {...}}

}  // namespace tcbench::detail
