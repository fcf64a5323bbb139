#include "report/executable_identity.hpp"

#include <elf.h>
#include <fmt/format.h>
#include <link.h>

#include <cstring>
#include <filesystem>

#include "tcbench/io/file_text.hpp"
#include "tcbench/suite/scenario.hpp"

namespace tcbench::detail {
namespace {

// The descriptor of the first NT_GNU_BUILD_ID note in one PT_NOTE segment, in hex; "" when none.
std::string build_id_in(const unsigned char* notes, std::size_t size) {
  const auto align4 = [](std::size_t n) { return (n + 3) & ~std::size_t{3}; };
  std::size_t at = 0;
  while (at + sizeof(ElfW(Nhdr)) <= size) {
    ElfW(Nhdr) header;
    std::memcpy(&header, notes + at, sizeof header);
    const std::size_t name_at = at + sizeof header;
    const std::size_t desc_at = name_at + align4(header.n_namesz);
    const std::size_t end = desc_at + align4(header.n_descsz);
    if (end > size) break;
    if (header.n_type == NT_GNU_BUILD_ID && header.n_namesz == 4 &&
        std::memcmp(notes + name_at, "GNU", 4) == 0) {
      std::string hex;
      for (std::size_t i = 0; i < header.n_descsz; ++i) hex += fmt::format("{:02x}", notes[desc_at + i]);
      return hex;
    }
    at = end;
  }
  return {};
}

// dl_iterate_phdr lists the main program first: its loaded notes hold the build id, no file read.
int find_build_id(dl_phdr_info* info, std::size_t /*size*/, void* out) {
  auto& id = *static_cast<std::string*>(out);
  for (ElfW(Half) i = 0; i < info->dlpi_phnum && id.empty(); ++i) {
    const ElfW(Phdr)& ph = info->dlpi_phdr[i];
    if (ph.p_type != PT_NOTE) continue;
    id = build_id_in(reinterpret_cast<const unsigned char*>(info->dlpi_addr + ph.p_vaddr), ph.p_memsz);
  }
  return 1;  // the main program only
}

}  // namespace

ExecutableIdentity this_executable() {
  ExecutableIdentity e;
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    e.path = exe.string();
    const std::filesystem::path cwd = std::filesystem::current_path(ec);
    if (!ec) {
      const std::filesystem::path relative = exe.lexically_relative(cwd);
      if (!relative.empty() && *relative.begin() != "..") e.path = relative.string();
    }
    const auto size = std::filesystem::file_size(exe, ec);
    if (!ec) e.size = size;
    // The whole file at once: a few megabytes, once per run.
    if (const auto text = read_file_text(exe)) e.fnv1a64 = fmt::format("{:016x}", fnv1a64(*text));
  }
  dl_iterate_phdr(find_build_id, &e.build_id);
  return e;
}

}  // namespace tcbench::detail
