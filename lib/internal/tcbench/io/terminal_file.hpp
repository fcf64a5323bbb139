#pragma once
/// \file io/terminal_file.hpp
/// A trained terminal cost kept in a file: `tcbench train --save FILE` writes it, `tcbench simulate
/// --terminal-file FILE` and a suite's `[[terminal]] file = "FILE"` use it instead of training. The
/// closed loop with a loaded cost is the closed loop with the trained one, bit for bit. JSON, format
/// version 1:
///
///   {
///     "format": "tcbench-terminal-cost",
///     "format_version": 1,
///     "tcbench_version": "0.1.0",
///     "system": {"name": "orbital", "nx": 4, "nu": 2, "parameters": {"dt": 0.05, "q": 50.0, ...}},
///     "strategy": {"name": "lqr", "options": {"omega": "0.12", "samples": "1000", ...}},
///     "cost": {"P": [[...], [...], [...], [...]]},
///     "certificate": {"horizon": 12, "horizon_source": "...",
///                     "constants": [{"name": "gamma", "value": 1.9, "how": "..."}, ...],
///                     "checks": [{"name": "...", "passed": true, "worst_margin": 0.1, "detail": "..."}]},
///     "offline_time_s": 0.4, "offline_cpu_s": 0.4
///   }
///
/// `system` is what the cost was trained for (every parameter, defaults filled in), `strategy` how
/// (every declared option), `cost` the numbers that define V_f as the strategy's codec writes them
/// (terminal/cost_codec.hpp), `certificate` and the offline times those of the training. Numbers are
/// written so that they read back to the same double; a certificate value that is not finite is
/// the string "nan", "inf" or "-inf" (JSON has no such numbers), a number of the cost never is.
///
/// Reading checks everything before anything runs, and every mistake is one TerminalFileError whose
/// what() is "FILE: field 'X': message", e.g.
///
///   cost.json: field 'format_version': unknown format version 2 (this tcbench reads version 1)
///   cost.json: field 'system.parameters.dt': the file was trained with dt = 0.05, not 0.1
///   cost.json: field 'cost.P': must have 4 entries, got 3
///   cost.json: field 'cost.P[0][0]': must be a finite number, got null

#include <nlohmann/json.hpp>

#include <string>
#include <string_view>

#include "tcbench/error.hpp"
#include "tcbench/problem.hpp"
#include "tcbench/systems/catalog.hpp"
#include "tcbench/terminal/certificate.hpp"
#include "tcbench/terminal/strategy.hpp"

namespace tcbench {

inline constexpr std::string_view kTerminalFileFormat = "tcbench-terminal-cost";
inline constexpr int kTerminalFileFormatVersion = 1;

/// A mistake in a terminal file: what() is "FILE: field 'FIELD': message" ("FILE: message" when the
/// file as a whole is unusable: unreadable, not JSON).
class TerminalFileError : public Error {
 public:
  TerminalFileError(const std::string& file, const std::string& field, const std::string& message);
};

/// A terminal file's content, checked in itself (format, types, the strategy registered with a codec
/// and its options valid) but not yet against the problem it is used with.
struct TerminalFile {
  std::string path;  ///< as given; names the file in messages
  std::string text;  ///< the file's text, byte for byte (a sweep keeps a copy in its output)
  std::string tcbench_version;
  std::string system;
  ResolvedParameters parameters;
  int nx = 0;
  int nu = 0;
  std::string strategy;
  StrategyOptions options;  ///< every declared option of the strategy
  nlohmann::json cost;      ///< the numbers that define V_f
  Certificate certificate;
  double offline_time_s = 0.0;
  double offline_cpu_s = 0.0;
  /// 16 hex digits, FNV-1a 64 of `cost` in compact form: what a scenario id hashes for a cost read
  /// from a file (docs/suite-format.md), so that two files with the same numbers give the same ids.
  std::string cost_digest;
};

/// The file's text for `trained`, trained on `problem` (system `system` with `parameters`, every one)
/// with `options` (every declared one). Throws tcbench::Error when the strategy has no cost codec or
/// the cost has a number that is not finite.
std::string terminal_file_text(const TrainedTerminal& trained, const std::string& system,
                               const ResolvedParameters& parameters, const Problem& problem,
                               const StrategyOptions& options);

/// Parses and checks a terminal file's text; `path` names it in messages.
TerminalFile parse_terminal_file(std::string_view text, std::string path);
/// Reads and checks the terminal file at `path`.
TerminalFile read_terminal_file(const std::string& path);

/// Throws TerminalFileError unless the file was trained for system `system` with exactly `parameters`
/// (every one, bit for bit) and has the problem's dimensions.
void check_terminal_file_fits(const TerminalFile& file, const std::string& system,
                              const ResolvedParameters& parameters, const Problem& problem);

/// The trained terminal the file holds, for `problem`: the cost rebuilt by the strategy's codec, the
/// certificate and offline times as recorded. Throws TerminalFileError for a cost field the codec
/// refuses (missing, not finite, other dimensions).
TrainedTerminal restore_trained_terminal(const TerminalFile& file, const Problem& problem);

}  // namespace tcbench
