#include "sweep/output_directory.hpp"

#include <fmt/format.h>

#include <utility>

#include "tcbench/error.hpp"

namespace tcbench::detail {
namespace fs = std::filesystem;

OutputDirectory::OutputDirectory(fs::path dir) : dir_(std::move(dir)) {
  std::error_code ec;
  const bool existed = fs::exists(dir_, ec);
  fs::create_directories(dir_, ec);
  if (ec) throw Error(fmt::format("cannot create output directory {}: {}", dir_.string(), ec.message()));
  created_ = !existed;
  try {
    lock_ = std::make_shared<const DirectoryLock>(dir_.string());
  } catch (const DirectoryInUse&) {
    throw;  // someone else's directory (it existed, or was created a moment ago by them): leave it
  } catch (const Error&) {
    if (created_) fs::remove_all(dir_, ec);
    throw;
  }
}

OutputDirectory::~OutputDirectory() {
  std::error_code ec;
  if (created_) fs::remove_all(dir_, ec);  // while still locked: nobody else starts writing it meanwhile
}

}  // namespace tcbench::detail
