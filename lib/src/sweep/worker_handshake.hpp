#pragma once
// What a worker process says before its first job (docs/architecture.md, "Worker processes"): the
// systems and strategies it knows, each with a digest of what it declares. The parent compares them
// with its own registries before the sweep changes anything, because a worker that lacks one of the
// program's registrations (a setup that registers only for some verbs) would turn every scenario of
// it into an `error` row, about a name the parent had just validated. Private.

#include <nlohmann/json.hpp>

#include <string>

namespace tcbench::detail {

/// The key of the worker's first line: {"hello": registrations_json()}.
inline constexpr const char* kHelloKey = "hello";

/// {"systems": {NAME: DIGEST}, "strategies": {NAME: DIGEST}} of this process's registries. A digest
/// is 16 hex digits of FNV-1a 64 over what the entry declares that a job depends on: a system's
/// version and parameters (name, kind, default), a strategy's version, options (name, default) and
/// whether it has a cost codec (descriptions do not enter).
nlohmann::json registrations_json();

/// "" when `worker` (a worker's registrations_json) holds every system and strategy of `parent`
/// with the same digest (entries only the worker has do no harm); else the one line that says what
/// the workers lack or declare differently, and how to register for every mode.
std::string registrations_mismatch(const nlohmann::json& parent, const nlohmann::json& worker);

}  // namespace tcbench::detail
