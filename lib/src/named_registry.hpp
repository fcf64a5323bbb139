#pragma once
// A thread-safe list of named entries (systems, strategies): the built-ins first, then the user's
// registrations in their order. Registration usually happens before the work starts, but any
// thread may register or look up at any time. Private to the library.

#include <algorithm>
#include <cctype>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace tcbench::detail {

/// A registrable name: non-empty and of [A-Za-z0-9_.-].
inline bool is_registry_name(std::string_view name) {
  return !name.empty() && std::all_of(name.begin(), name.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_' || c == '-' || c == '.';
  });
}

/// A version a program, system or strategy declares: non-empty and of [A-Za-z0-9_.+-] ("1.2.0",
/// "2024.1+git.abc"), so that it reads the same in file names, ids' canonical text and one-line messages.
inline bool is_version_text(std::string_view version) {
  return !version.empty() && std::all_of(version.begin(), version.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_' || c == '-' || c == '.' || c == '+';
  });
}

/// `Entry` has a member `info` with a member `name`.
template <class Entry>
class NamedRegistry {
 public:
  /// Throws tcbench::Error when `entry` may not join `registered`.
  using Check = std::function<void(const Entry& entry, const std::vector<Entry>& registered)>;

  NamedRegistry(std::vector<Entry> built_ins, Check check)
      : entries_(std::move(built_ins)), check_(std::move(check)) {}

  void add(Entry entry) {
    const std::lock_guard lock(mutex_);
    check_(entry, entries_);
    entries_.push_back(std::move(entry));
  }
  [[nodiscard]] std::vector<Entry> entries() const {
    const std::lock_guard lock(mutex_);
    return entries_;
  }
  /// Every entry's info, in registry order.
  [[nodiscard]] auto infos() const {
    std::vector<decltype(Entry::info)> out;
    for (const auto& e : entries()) out.push_back(e.info);
    return out;
  }
  [[nodiscard]] std::vector<std::string> names() const {
    std::vector<std::string> out;
    for (const auto& e : entries()) out.push_back(e.info.name);
    return out;
  }
  /// Copies only the entry found: scenario ids look up versions by name, once per scenario.
  [[nodiscard]] std::optional<Entry> find(const std::string& name) const {
    const std::lock_guard lock(mutex_);
    for (const auto& e : entries_) {
      if (e.info.name == name) return e;
    }
    return std::nullopt;
  }
  [[nodiscard]] bool contains(const std::string& name) const { return find(name).has_value(); }
  /// The version the entry of that name declares (`info.version`); "" when it declares none or there
  /// is no such entry.
  [[nodiscard]] std::string version(const std::string& name) const {
    const std::lock_guard lock(mutex_);
    for (const auto& e : entries_) {
      if (e.info.name == name) return e.info.version;
    }
    return {};
  }

 private:
  mutable std::mutex mutex_;
  std::vector<Entry> entries_;
  Check check_;
};

}  // namespace tcbench::detail
