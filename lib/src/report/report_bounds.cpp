// Which bound and set the theoretical horizon of each terminal rests on (docs/theory.md §8.1), so that
// the strategies table ranks theoretical horizons only between rows that rest on the same ones.
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>

#include "report/report_sections.hpp"
#include "tcbench/report/markdown.hpp"
#include "tcbench/terminal/certificate.hpp"

namespace tcbench::detail {
namespace {

std::string bound_text(const CertificateRecord& r) {
  return fmt::format("{}, constants on {}", r.bound.empty() ? "bound not stated" : r.bound,
                     r.bound_set.empty() ? "a set not stated" : r.bound_set);
}

const CertificateRecord* certificate_of(const ReportContext& c, const std::string& system,
                                        const std::string& terminal) {
  if (!c.in.certificates) return nullptr;
  for (const auto& r : *c.in.certificates) {
    if (r.system == system && r.terminal == terminal) return &r;
  }
  return nullptr;
}

}  // namespace

BoundLegend bound_legend(const ReportContext& c, const std::string& system,
                         const std::vector<Group>& groups) {
  BoundLegend out;
  std::vector<std::string> keys;
  std::vector<std::vector<std::string>> members;
  bool unbacked = false;
  for (const auto& g : groups) {
    const CertificateRecord* r = certificate_of(c, system, g.terminal);
    if (r == nullptr || !r->horizon || out.cell.contains(g.terminal)) continue;
    const std::string text = bound_text(*r);
    auto it = std::find(keys.begin(), keys.end(), text);
    if (it == keys.end()) {
      keys.push_back(text);
      members.emplace_back();
      it = keys.end() - 1;
    }
    const auto k = static_cast<std::size_t>(it - keys.begin());
    members[k].push_back(markdown_code(g.terminal));
    // A horizon whose hypotheses tcbench's audit refuted keeps its number but says so where it is read.
    const bool backed = r->horizon_audit != kHorizonAuditFailed;
    unbacked = unbacked || !backed;
    out.cell[g.terminal] = fmt::format("[{}]{}", k + 1, backed ? "" : " not backed");
  }
  if (keys.empty()) return out;
  const std::string unbacked_text =
      unbacked ? "`not backed`: tcbench's audit found that the certificate's gamma does not bound the value "
                 "functions its bound needs (see Certificates). "
               : "";
  if (keys.size() == 1) {
    out.text = fmt::format("Bound: every theoretical N rests on [1] {}. {}", markdown_escape(keys[0]),
                           unbacked_text);
    return out;
  }
  std::vector<std::string> items;
  for (std::size_t k = 0; k < keys.size(); ++k)
    items.push_back(
        fmt::format("[{}] {} ({})", k + 1, markdown_escape(keys[k]), fmt::join(members[k], ", ")));
  out.text = fmt::format(
      "Bound: {}. Theoretical N and conservatism compare only within one bound: rows of different bounds "
      "rest "
      "on different theorems or on constants measured on different sets, and are not ranked against each "
      "other. {}",
      fmt::join(items, "; "), unbacked_text);
  return out;
}

}  // namespace tcbench::detail
