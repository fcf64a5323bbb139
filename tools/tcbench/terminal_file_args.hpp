#pragma once
// The command line's side of terminal files (tcbench/io/terminal_file.hpp): `train --save FILE` and
// `simulate --terminal-file FILE`.

#include <string>

#include "cli_common.hpp"
#include "tcbench/io/terminal_file.hpp"

namespace tcbench::cli {

/// simulate --terminal-file: reads and checks the file in itself and makes `args` name its strategy
/// and options, and its system and parameters where --system and --param did not, so that the verb
/// checks and reports them as if they had been given. Throws TerminalFileError for a bad file,
/// UsageError when --terminal or --set was given as well.
void take_terminal_from_file(ProblemArgs& args, const std::string& path);

/// The trained terminal the file holds, after checking that it was trained for the problem of the
/// command line (--system and every parameter with its --param overrides). Throws TerminalFileError.
TrainedTerminal load_terminal_file(const ProblemArgs& args, const std::string& path, const Problem& problem);

/// Throws UsageError naming `flag` when no file can be written at `path` (its directory is missing or
/// not writable): checked before the work whose result goes there.
void check_writable(const std::string& path, const std::string& flag);

/// train --save: throws UsageError, before any training, when the strategy cannot save its costs or
/// the file cannot be written.
void check_can_save(const ProblemArgs& args, const std::string& path);
/// Writes `trained` (trained on `problem` with the command line's options) to `path`.
void save_terminal_file(const ProblemArgs& args, const std::string& path, const TrainedTerminal& trained,
                        const Problem& problem);

}  // namespace tcbench::cli
