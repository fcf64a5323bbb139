// The documentation holds together: every "theory §X.Y" reference in the repository (code comments,
// CLI and certificate texts, suites, reports, docs) resolves to an anchor of docs/theory.md, nothing
// points to a file outside the repository, and the relative links of the Markdown documentation
// resolve. The scanner itself is tested first, on strings that must and must not match.
//
// Scanned: lib/, tools/, tests/, bench/, docs/, suites/, reports/ (recursively, text files only, any
// directory named build or .git skipped) and README.md. This file is not scanned: its string literals
// are sample references, many of them deliberately broken.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cstddef>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

namespace {

namespace fs = std::filesystem;

constexpr std::string_view kSection = "§";  // U+00A7 in UTF-8, two bytes
constexpr std::string_view kEnDash = "–";   // U+2013
constexpr std::string_view kEmDash = "—";   // U+2014

// ---------------------------------------------------------------------------------------------
// The reference parser

// One cited section, e.g. "4.3" of "theory §4.3"; a range or list yields one entry per section.
struct SectionReference {
  int line = 0;         // 1-based line of the section number
  std::string section;  // "4", "4.3", ...
  std::string quoted;   // the whole reference as written, whitespace collapsed (for messages)
};

struct ParseResult {
  std::vector<SectionReference> references;
  // Byte offsets of every "§" that belongs to a recognised reference (for the stray-sign check).
  std::set<std::size_t> consumed_signs;
};

// 1-based line numbers of byte offsets.
class LineIndex {
 public:
  explicit LineIndex(std::string_view text) {
    for (std::size_t i = 0; i < text.size(); ++i) {
      if (text[i] == '\n') breaks_.push_back(i);
    }
  }
  [[nodiscard]] int line_of(std::size_t offset) const {
    return static_cast<int>(std::lower_bound(breaks_.begin(), breaks_.end(), offset) - breaks_.begin()) + 1;
  }

 private:
  std::vector<std::size_t> breaks_;
};

bool is_digit(char c) { return c >= '0' && c <= '9'; }
bool is_alpha(char c) { return std::isalpha(static_cast<unsigned char>(c)) != 0; }
bool at(std::string_view text, std::size_t pos, std::string_view s) {
  return text.substr(pos, s.size()) == s;
}

bool at_word_ci(std::string_view text, std::size_t pos, std::string_view word) {
  if (pos + word.size() > text.size()) return false;
  for (std::size_t i = 0; i < word.size(); ++i) {
    if (std::tolower(static_cast<unsigned char>(text[pos + i])) != word[i]) return false;
  }
  return true;
}

// `word` (lower case) at `pos`, case-insensitively, not followed by a letter.
bool word_at(std::string_view text, std::size_t pos, std::string_view word) {
  const std::size_t end = pos + word.size();
  return at_word_ci(text, pos, word) && (end == text.size() || !is_alpha(text[end]));
}

std::size_t skip_blanks(std::string_view text, std::size_t pos) {
  while (pos < text.size() && (text[pos] == ' ' || text[pos] == '\t')) ++pos;
  return pos;
}

// Skips what may separate the parts of one reference: blanks, string-literal quotes, and at most one
// line break followed by a continuation leader (a comment marker //, ///, #, * or --, then a quote),
// e.g. `"... (theory "` + newline + `"§4.2)"` or `(theory` + newline + `/// §4.4)`.
std::size_t skip_gap(std::string_view text, std::size_t pos) {
  auto skip_same_line = [&](std::size_t p) {
    while (p < text.size() && (text[p] == ' ' || text[p] == '\t' || text[p] == '"')) ++p;
    return p;
  };
  pos = skip_same_line(pos);
  if (pos < text.size() && (text[pos] == '\n' || text[pos] == '\r')) {
    if (text[pos] == '\r') ++pos;
    if (pos < text.size() && text[pos] == '\n') ++pos;
    pos = skip_blanks(text, pos);
    if (at(text, pos, "--")) {
      pos += 2;
    } else {
      while (pos < text.size() && (text[pos] == '/' || text[pos] == '#' || text[pos] == '*')) ++pos;
    }
    pos = skip_same_line(pos);
  }
  return pos;
}

// A section number \d+(\.\d+)* at `pos`; a trailing full stop is not part of it ("§1.1.").
std::optional<std::string> read_number(std::string_view text, std::size_t& pos) {
  std::size_t p = pos;
  if (p >= text.size() || !is_digit(text[p])) return std::nullopt;
  while (p < text.size() && is_digit(text[p])) ++p;
  while (p + 1 < text.size() && text[p] == '.' && is_digit(text[p + 1])) {
    ++p;
    while (p < text.size() && is_digit(text[p])) ++p;
  }
  std::string number(text.substr(pos, p - pos));
  pos = p;
  return number;
}

std::vector<int> components(const std::string& number) {
  std::vector<int> out;
  std::stringstream in(number);
  std::string part;
  while (std::getline(in, part, '.')) out.push_back(std::stoi(part));
  return out;
}

std::string join(const std::vector<int>& parts) {
  std::string out;
  for (std::size_t i = 0; i < parts.size(); ++i) out += (i == 0 ? "" : ".") + std::to_string(parts[i]);
  return out;
}

// "4"-"6" -> 4, 5, 6; "5.1"-"5.3" -> 5.1, 5.2, 5.3; endpoints of another shape are kept as they are.
std::vector<std::string> expand_range(const std::string& first, const std::string& last) {
  const std::vector<int> a = components(first), b = components(last);
  const bool same_prefix = a.size() == b.size() && std::equal(a.begin(), a.end() - 1, b.begin());
  if (!same_prefix || a.back() > b.back() || b.back() - a.back() > 50) return {first, last};
  std::vector<std::string> out;
  for (int k = a.back(); k <= b.back(); ++k) {
    std::vector<int> parts = a;
    parts.back() = k;
    out.push_back(join(parts));
  }
  return out;
}

std::string collapse_whitespace(std::string_view s) {
  std::string out;
  bool blank = false;
  for (const char c : s) {
    if (c == ' ' || c == '\t' || c == '\n' || c == '\r') {
      blank = true;
    } else {
      if (blank && !out.empty()) out += ' ';
      out += c;
      blank = false;
    }
  }
  return out;
}

// Reads one cited item at `q`: a number, optionally a range "-"/"–" to a second number (which may carry
// its own sign). Appends the sections to `cited` and the sign of the range end to `signs`.
bool read_item(std::string_view text, std::size_t& q, std::vector<std::pair<std::size_t, std::string>>& cited,
               std::vector<std::size_t>& signs) {
  const std::size_t number_at = q;
  const std::optional<std::string> first = read_number(text, q);
  if (!first) return false;
  const std::size_t r = skip_blanks(text, q);
  std::size_t dash = 0;
  if (at(text, r, "-")) dash = 1;
  if (at(text, r, kEnDash) || at(text, r, kEmDash)) dash = kEnDash.size();
  if (dash > 0) {
    std::size_t s = skip_blanks(text, r + dash);
    const std::size_t end_sign = s;
    const bool signed_end = at(text, s, kSection);
    if (signed_end) s += kSection.size();
    if (const std::optional<std::string> last = read_number(text, s)) {
      if (signed_end) signs.push_back(end_sign);
      for (const std::string& section : expand_range(*first, *last)) cited.emplace_back(number_at, section);
      q = s;
      return true;
    }
  }
  cited.emplace_back(number_at, *first);
  return true;
}

// Reads a sign "§" or "§§" at `q` (recording its bytes in `signs`); true for "§§".
std::optional<bool> read_sign(std::string_view text, std::size_t& q, std::vector<std::size_t>& signs) {
  if (!at(text, q, kSection)) return std::nullopt;
  signs.push_back(q);
  q += kSection.size();
  if (!at(text, q, kSection)) return false;
  signs.push_back(q);
  q += kSection.size();
  return true;
}

bool is_theory_at(std::string_view text, std::size_t pos) {
  return at_word_ci(text, pos, "theory") &&
         (pos == 0 || !(is_alpha(text[pos - 1]) || is_digit(text[pos - 1])));
}

// Every theory reference in `text`. A reference starts with "theory", "Theory", "theory.md" or
// "docs/theory.md", then "§X.Y" (or "§§", or no sign at all: "theory 4.3", the CLI's wording), possibly
// on the next line of a comment or string literal. Its scope runs to the end of the clause: the ")" that
// closes the parenthesis it stands in, a full stop ending a sentence, a blank line or the next "theory";
// every "§X" (or "§§X") in the scope is cited too ("theory §5.3, §2.1 end, §3", "§4.4 / §9 item 1",
// "theory.md §4.4, §5.4 and\n// §6"). Ranges "§§4–6", "§5.1-5.3" cite each section; after "§§", bare
// numbers continue the list ("§§4.2, 4.3"); after a single "§" a bare number is prose ("§4.3, 2 samples").
// "Theory §" without a number is not a reference.
ParseResult parse_references(std::string_view text) {
  constexpr std::size_t kMaxScope = 400;  // bytes after the first section number
  ParseResult out;
  const LineIndex lines(text);
  for (std::size_t start = 0; (start = text.find_first_of("Tt", start)) != std::string_view::npos; ++start) {
    if (!is_theory_at(text, start)) continue;
    std::size_t pos = start + 6;
    if (at_word_ci(text, pos, ".md")) pos += 3;
    if (pos < text.size() && (is_alpha(text[pos]) || is_digit(text[pos]))) continue;  // "theoretical"

    std::vector<std::size_t> signs;
    std::vector<std::pair<std::size_t, std::string>> cited;  // offset of the number, section
    std::size_t p = skip_gap(text, pos);
    bool bare_numbers = false;  // "§§4.2, 4.3": list items need no sign of their own
    if (const std::optional<bool> doubled = read_sign(text, p, signs)) {
      bare_numbers = *doubled;
      p = skip_blanks(text, p);
    } else if (pos + 1 < text.size() && text[pos] == ' ' && is_digit(text[pos + 1])) {
      p = pos + 1;  // "theory 4.3"
    } else {
      continue;
    }
    if (!read_item(text, p, cited, signs)) continue;  // "Theory §" with no number: not a reference
    std::size_t end = p;                              // end of the last cited item
    while (bare_numbers) {                            // "§§4.2, 4.3 and 5"
      std::size_t q = skip_blanks(text, p);
      if (at(text, q, ",")) {
        q += 1;
      } else if (word_at(text, q, "and")) {
        q += 3;
      } else {
        break;
      }
      q = skip_blanks(text, q);
      if (!read_item(text, q, cited, signs)) break;
      p = end = q;
    }
    // The rest of the clause.
    int depth = 0;
    for (std::size_t q = p; q < text.size() && q < p + kMaxScope;) {
      const char c = text[q];
      if (c == '(') ++depth;
      if (c == ')' && --depth < 0) break;
      if (c == '.' &&
          (q + 1 == text.size() || text[q + 1] == ' ' || text[q + 1] == '\n' || text[q + 1] == '"'))
        break;
      if (c == '\n') {
        const std::size_t next = skip_blanks(text, q + 1);
        if (next >= text.size() || text[next] == '\n' || text[next] == '\r') break;  // blank line
      }
      if ((c == 'T' || c == 't') && is_theory_at(text, q)) break;
      std::size_t r = q;
      if (const std::optional<bool> doubled = read_sign(text, r, signs)) {
        r = skip_blanks(text, r);
        if (read_item(text, r, cited, signs)) {
          q = end = r;
          continue;
        }
        signs.resize(signs.size() - (*doubled ? 2 : 1));  // a sign without a number
      }
      ++q;
    }
    const std::string quoted = collapse_whitespace(text.substr(start, end - start));
    for (const auto& [offset, section] : cited)
      out.references.push_back({lines.line_of(offset), section, quoted});
    out.consumed_signs.insert(signs.begin(), signs.end());
    start = end - 1;
  }
  return out;
}

std::vector<std::string> sections_of(std::string_view text) {
  std::vector<std::string> out;
  for (const SectionReference& r : parse_references(text).references) out.push_back(r.section);
  return out;
}

// Offsets of "§" (optionally "§§") followed by a number that no theory reference accounts for.
std::vector<std::size_t> stray_section_signs(std::string_view text) {
  const ParseResult parsed = parse_references(text);
  std::vector<std::size_t> out;
  for (std::size_t pos = 0; (pos = text.find(kSection, pos)) != std::string_view::npos;
       pos += kSection.size()) {
    std::size_t p = pos + kSection.size();
    if (at(text, p, kSection)) p += kSection.size();
    p = skip_blanks(text, p);
    if (p < text.size() && is_digit(text[p]) && !parsed.consumed_signs.contains(pos)) out.push_back(pos);
  }
  return out;
}

// ---------------------------------------------------------------------------------------------
// References to things outside the repository

bool is_path_char(char c) {
  return is_alpha(c) || is_digit(c) || c == '_' || c == '-' || c == '.' || c == '/';
}

// The notes that live outside the repository, next to it in a directory "shared": a bare mention of one
// of these names refers to that directory unless the repository has a file of the same name.
const std::vector<std::string_view> kOutsideNoteNames = {"theory.md", "architecture.md", "style.md",
                                                         "riccati-ip.md"};

// Mentions of files that live outside the repository: the notes directory (the parent's "shared",
// "shared/NAME.md", and a bare "style.md" when no file of the repository has that name; `repo_names`
// are the file names the repository has) and absolute paths under /work/. Returns (offset, what) pairs.
std::vector<std::pair<std::size_t, std::string>> outside_references(std::string_view text,
                                                                    const std::set<std::string>& repo_names) {
  std::vector<std::pair<std::size_t, std::string>> out;
  for (const std::string_view name : kOutsideNoteNames) {
    if (repo_names.contains(std::string(name))) continue;
    for (std::size_t pos = 0; (pos = text.find(name, pos)) != std::string_view::npos; pos += name.size()) {
      const bool bare = pos == 0 || !is_path_char(text[pos - 1]);
      const std::size_t end = pos + name.size();
      if (bare && (end == text.size() || !(is_alpha(text[end]) || is_digit(text[end]))))
        out.emplace_back(pos, std::string(name));
    }
  }
  for (std::size_t pos = 0; (pos = text.find("shared", pos)) != std::string_view::npos; pos += 6) {
    if (pos >= 3 && at(text, pos - 3, "../")) {
      out.emplace_back(pos - 3,
                       "../"
                       "shared");  // split: this file must not mention it itself
      continue;
    }
    if (!at(text, pos + 6, "/")) continue;
    if (pos > 0 && is_path_char(text[pos - 1]) && text[pos - 1] != '/') continue;  // e.g. "my_shared/"
    std::size_t end = pos + 7;
    while (end < text.size() && (is_alpha(text[end]) || is_digit(text[end]) || text[end] == '_' ||
                                 text[end] == '-' || text[end] == '.')) {
      ++end;
    }
    std::string_view name = text.substr(pos, end - pos);
    while (!name.empty() && name.back() == '.') name.remove_suffix(1);  // sentence full stop
    if (name.size() > 10 && name.substr(name.size() - 3) == ".md") out.emplace_back(pos, std::string(name));
  }
  for (std::size_t pos = 0; (pos = text.find("/work/", pos)) != std::string_view::npos; pos += 6) {
    if (pos > 0 && is_path_char(text[pos - 1])) continue;  // "tests/work/..." is a relative path
    std::size_t end = pos + 6;
    while (end < text.size() && is_path_char(text[end])) ++end;
    out.emplace_back(pos, std::string(text.substr(pos, end - pos)));
  }
  std::sort(out.begin(), out.end());
  return out;
}

// ---------------------------------------------------------------------------------------------
// Markdown links and anchors

// The anchors `<a id="..."></a>` (or name="...") of a Markdown file.
std::set<std::string> explicit_anchors(std::string_view text) {
  std::set<std::string> out;
  for (std::size_t pos = 0; (pos = text.find("<a ", pos)) != std::string_view::npos; ++pos) {
    const std::size_t close = text.find('>', pos);
    if (close == std::string_view::npos) break;
    const std::string_view tag = text.substr(pos, close - pos);
    for (const std::string_view attribute : {"id=\"", "name=\""}) {
      const std::size_t a = tag.find(attribute);
      if (a == std::string_view::npos) continue;
      const std::size_t value = a + attribute.size();
      const std::size_t end = tag.find('"', value);
      if (end != std::string_view::npos) out.emplace(tag.substr(value, end - value));
    }
  }
  return out;
}

// `text` with fenced code blocks, inline code spans and math ($...$, $$...$$) blanked out (newlines
// kept), so that link-like text in code or in a formula is not taken for a link.
std::string without_code(std::string_view text) {
  std::string out(text);
  auto blank = [&](std::size_t from, std::size_t to) {
    for (std::size_t i = from; i < to && i < out.size(); ++i) {
      if (out[i] != '\n') out[i] = ' ';
    }
  };
  bool fenced = false;
  std::size_t line_start = 0;
  while (line_start < out.size()) {
    std::size_t line_end = out.find('\n', line_start);
    if (line_end == std::string::npos) line_end = out.size();
    const std::size_t first = skip_blanks(out, line_start);
    const bool fence = at(out, first, "```") || at(out, first, "~~~");
    if (fence || fenced) {
      blank(line_start, line_end);
      if (fence) fenced = !fenced;
      line_start = line_end + 1;
      continue;
    }
    for (std::size_t i = line_start; i < line_end; ++i) {
      if (out[i] == '`') {
        const std::size_t close = out.find('`', i + 1);
        if (close == std::string::npos || close > line_end) break;
        blank(i, close + 1);
        i = close;
      } else if (at(out, i, "$$")) {
        const std::size_t close = out.find("$$", i + 2);  // display math may span lines
        const std::size_t end = close == std::string::npos ? out.size() : close + 2;
        blank(i, end);
        if (end > line_end) {
          line_end = out.find('\n', end - 1);
          if (line_end == std::string::npos) line_end = out.size();
        }
        i = end - 1;
      } else if (out[i] == '$' && (i == 0 || out[i - 1] != '\\')) {
        const std::size_t close = out.find('$', i + 1);
        if (close == std::string::npos || close > line_end) continue;
        blank(i, close + 1);
        i = close;
      }
    }
    line_start = line_end + 1;
  }
  return out;
}

struct MarkdownLink {
  std::size_t offset = 0;
  std::string target;  // as written: "path", "path#anchor" or "#anchor"
};

// Inline links [text](target) and [text](target "title") outside code.
std::vector<MarkdownLink> markdown_links(std::string_view text) {
  const std::string plain = without_code(text);
  std::vector<MarkdownLink> out;
  for (std::size_t pos = 0; (pos = plain.find("](", pos)) != std::string::npos; pos += 2) {
    const std::size_t begin = pos + 2;
    std::size_t end = begin;
    while (end < plain.size() && plain[end] != ')' && plain[end] != ' ' && plain[end] != '\n') ++end;
    if (end == plain.size() || end == begin) continue;
    out.push_back({pos, plain.substr(begin, end - begin)});
  }
  return out;
}

// Anchors named as "theory.md#ANCHOR" anywhere in `text` (links and plain mentions alike).
std::vector<std::pair<std::size_t, std::string>> theory_anchor_mentions(std::string_view text) {
  std::vector<std::pair<std::size_t, std::string>> out;
  for (std::size_t pos = 0; (pos = text.find("theory.md#", pos)) != std::string_view::npos; ++pos) {
    std::size_t end = pos + 10;
    while (end < text.size() && (is_alpha(text[end]) || is_digit(text[end]) || text[end] == '.' ||
                                 text[end] == '-' || text[end] == '_')) {
      ++end;
    }
    std::string anchor(text.substr(pos + 10, end - pos - 10));
    while (!anchor.empty() && anchor.back() == '.') anchor.pop_back();
    out.emplace_back(pos, anchor);
  }
  return out;
}

// ---------------------------------------------------------------------------------------------
// The repository's files

const fs::path kSource = TCBENCH_SOURCE_DIR;

std::optional<std::string> read_text_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  std::ostringstream buffer;
  buffer << in.rdbuf();
  std::string text = buffer.str();
  if (text.find('\0') != std::string::npos) return std::nullopt;  // binary
  return text;
}

struct RepoFile {
  std::string name;  // relative to the source tree, '/'-separated
  std::string text;
};

// The text files of the scanned part of the repository, in a fixed order.
const std::vector<RepoFile>& repository_files() {
  static const std::vector<RepoFile> files = [] {
    std::vector<fs::path> paths;
    for (const char* root : {"lib", "tools", "tests", "bench", "docs", "suites", "reports"}) {
      const fs::path dir = kSource / root;
      if (!fs::is_directory(dir)) continue;
      for (auto it = fs::recursive_directory_iterator(dir); it != fs::recursive_directory_iterator(); ++it) {
        const std::string name = it->path().filename().string();
        if (it->is_directory() && (name == "build" || name == ".git")) {
          it.disable_recursion_pending();
          continue;
        }
        if (it->is_regular_file()) paths.push_back(it->path());
      }
    }
    paths.push_back(kSource / "README.md");
    std::vector<RepoFile> out;
    for (const fs::path& p : paths) {
      const std::string name = p.lexically_relative(kSource).generic_string();
      if (name == "tests/docs_references_test.cpp") continue;  // sample references, see the file comment
      if (std::optional<std::string> text = read_text_file(p)) out.push_back({name, std::move(*text)});
    }
    std::sort(out.begin(), out.end(), [](const RepoFile& a, const RepoFile& b) { return a.name < b.name; });
    return out;
  }();
  return files;
}

const std::set<std::string>& theory_anchors() {
  static const std::set<std::string> anchors = [] {
    const std::optional<std::string> text = read_text_file(kSource / "docs/theory.md");
    return text ? explicit_anchors(*text) : std::set<std::string>{};
  }();
  return anchors;
}

std::string location(const std::string& file, std::string_view text, std::size_t offset) {
  return file + ":" + std::to_string(LineIndex(text).line_of(offset));
}

// ---------------------------------------------------------------------------------------------
// The parser on its own

TEST(ReferenceParser, RecognisesTheWrittenForms) {
  EXPECT_THAT(sections_of("see theory §4.3."), testing::ElementsAre("4.3"));
  EXPECT_THAT(sections_of("Theory §6: gamma_1 = 1"), testing::ElementsAre("6"));
  EXPECT_THAT(sections_of("(theory §1.1.)"), testing::ElementsAre("1.1"));
  EXPECT_THAT(sections_of("theory.md §4.4"), testing::ElementsAre("4.4"));
  EXPECT_THAT(sections_of("docs/theory.md §7.2"), testing::ElementsAre("7.2"));
  EXPECT_THAT(sections_of("theory § 5"), testing::ElementsAre("5"));
  EXPECT_THAT(sections_of("(theory 5.2)"), testing::ElementsAre("5.2"));
  EXPECT_THAT(sections_of("theory §5.3 item 2, greedy"), testing::ElementsAre("5.3"));
  EXPECT_THAT(sections_of("theory §3's argument"), testing::ElementsAre("3"));
}

TEST(ReferenceParser, ExpandsRangesAndLists) {
  EXPECT_THAT(sections_of("theory §§4–6"), testing::ElementsAre("4", "5", "6"));
  EXPECT_THAT(sections_of("theory §5.1-5.3"), testing::ElementsAre("5.1", "5.2", "5.3"));
  EXPECT_THAT(sections_of("(theory 5.1-5.2)"), testing::ElementsAre("5.1", "5.2"));
  EXPECT_THAT(sections_of("theory §4.3, §5.1-5.2, §6"), testing::ElementsAre("4.3", "5.1", "5.2", "6"));
  EXPECT_THAT(sections_of("theory.md §4.4, §5.4 and §6 reproduced"), testing::ElementsAre("4.4", "5.4", "6"));
  EXPECT_THAT(sections_of("Theory §4.4 / §9 item 1"), testing::ElementsAre("4.4", "9"));
  EXPECT_THAT(sections_of("theory §§4.2, 4.3 and 5"), testing::ElementsAre("4.2", "4.3", "5"));
  EXPECT_THAT(sections_of("theory §6 and §5 with c"), testing::ElementsAre("6", "5"));
  // A range of another shape keeps its endpoints.
  EXPECT_THAT(sections_of("theory §4.2–5"), testing::ElementsAre("4.2", "5"));
}

TEST(ReferenceParser, FollowsContinuationLinesOfCommentsAndStringLiterals) {
  const std::string cpp_string = "  \"exact C(rho) (theory \"\n          \"§4.2)\");";
  const ParseResult a = parse_references(cpp_string);
  ASSERT_EQ(a.references.size(), 1U);
  EXPECT_EQ(a.references[0].section, "4.2");
  EXPECT_EQ(a.references[0].line, 2);
  EXPECT_THAT(sections_of("/// seed's C = 3.66 (theory\n/// §4.4), so that"), testing::ElementsAre("4.4"));
  EXPECT_THAT(sections_of("// numbers of theory.md §4.4, §5.4 and\n// §6 reproduced"),
              testing::ElementsAre("4.4", "5.4", "6"));
  EXPECT_THAT(sections_of("# (theory §1,\n# §2.3, §6): V_k"), testing::ElementsAre("1", "2.3", "6"));
  EXPECT_EQ(a.references[0].quoted, "theory \" \"§4.2");
}

TEST(ReferenceParser, CitesEverySignInTheClauseOfAReference) {
  EXPECT_THAT(sections_of("(theory §5.3, §2.1 end, §3): the"), testing::ElementsAre("5.3", "2.1", "3"));
  EXPECT_THAT(sections_of("// (theory §5.1, §5.2, table of §5.4)"),
              testing::ElementsAre("5.1", "5.2", "5.4"));
  const std::string text = "(theory.md §4.3 KA, §5.1-5.2 the seed, §6 Grune), with §7 later";
  EXPECT_THAT(sections_of(text), testing::ElementsAre("4.3", "5.1", "5.2", "6"));
  EXPECT_THAT(stray_section_signs(text), testing::ElementsAre(text.find("§7")));  // after the ")"
  EXPECT_THAT(sections_of("theory §2.1 step 4 and §5.3: points. Then §6"),
              testing::ElementsAre("2.1", "5.3"));
}

TEST(ReferenceParser, IgnoresTextThatIsNotAReference) {
  EXPECT_THAT(sections_of("\"Theory §\" refers to the project's theory note."), testing::IsEmpty());
  EXPECT_THAT(sections_of("theoretical §4.3"), testing::IsEmpty());
  EXPECT_THAT(sections_of("the theory note. §4.3 of the seed"), testing::IsEmpty());
  EXPECT_THAT(sections_of("in theory, 2 samples"), testing::IsEmpty());
  EXPECT_THAT(sections_of("seed Sec. 4, Theorem 5"), testing::IsEmpty());
  EXPECT_THAT(sections_of("theory\n\nparagraph §4"), testing::IsEmpty());  // a blank line ends it
  // A bare number after a single sign is prose, not a list item.
  EXPECT_THAT(sections_of("theory §4.3, 2 samples"), testing::ElementsAre("4.3"));
  EXPECT_THAT(sections_of("theory §5.3 and 1000 probes"), testing::ElementsAre("5.3"));
}

TEST(ReferenceParser, FindsSectionSignsOutsideReferences) {
  EXPECT_THAT(stray_section_signs("theory §4.3 and §5"), testing::IsEmpty());
  EXPECT_THAT(stray_section_signs("\"Theory §\" refers to the note"), testing::IsEmpty());
  const std::string text = "theory §4.3. Later: see §5.2";
  EXPECT_THAT(stray_section_signs(text), testing::ElementsAre(text.find("§5.2")));
}

TEST(OutsideReferences, FindsPrivatePathsOnly) {
  const std::string text =
      "see ../"
      "shared"
      "/theory.md; `shared"
      "/architecture.md`, shared"
      "/style.md. and shared"
      "/riccati-ip.md\n"
      "git clone /work/main /tmp/x\n";
  const std::set<std::string> repo_names = {"theory.md", "architecture.md"};
  std::vector<std::string> found;
  for (const auto& [offset, what] : outside_references(text, repo_names)) found.push_back(what);
  EXPECT_THAT(found, testing::ElementsAre("../"
                                          "shared",
                                          "shared"
                                          "/architecture.md",
                                          "shared"
                                          "/style.md",
                                          "shared"
                                          "/riccati-ip.md",
                                          "/work/main"));
  EXPECT_THAT(outside_references("tests/work/x, build_shared/a.md, shared memory, the shared/ folder, "
                                 "docs/theory.md, architecture.md",
                                 repo_names),
              testing::IsEmpty());
  // A bare name of a note the repository does not have.
  std::vector<std::string> bare;
  for (const auto& [offset, what] : outside_references("(style.md #8) and docs/style.md", repo_names))
    bare.push_back(what);
  EXPECT_THAT(bare, testing::ElementsAre("style.md"));
}

TEST(MarkdownLinks, ExtractsLinksOutsideCodeAndAnchors) {
  const std::string md =
      "<a id=\"s4.3\"></a>\n### 4.3 Horizon\nSee [the bound](#s4.3) and [metrics](metrics.md).\n"
      "`[not](a link)` and\n```\n[neither](this.md)\n```\n[theory](theory.md#s5.2 \"title\")\n"
      "math $\\big[a\\big](x)$ and\n$$\n[b](y)\n$$\n";
  std::vector<std::string> targets;
  for (const MarkdownLink& l : markdown_links(md)) targets.push_back(l.target);
  EXPECT_THAT(targets, testing::ElementsAre("#s4.3", "metrics.md", "theory.md#s5.2"));
  EXPECT_THAT(explicit_anchors(md), testing::ElementsAre("s4.3"));
  std::vector<std::string> anchors;
  for (const auto& [offset, anchor] : theory_anchor_mentions("docs/theory.md#s4.3. and theory.md#s9"))
    anchors.push_back(anchor);
  EXPECT_THAT(anchors, testing::ElementsAre("s4.3", "s9"));
}

// ---------------------------------------------------------------------------------------------
// The repository

TEST(TheoryReferences, EveryCitedSectionHasAnAnchorInDocsTheory) {
  ASSERT_TRUE(fs::exists(kSource / "docs/theory.md")) << "docs/theory.md is missing";
  const std::set<std::string>& anchors = theory_anchors();
  ASSERT_FALSE(anchors.empty()) << "docs/theory.md has no <a id=\"...\"></a> anchors";
  ASSERT_GT(repository_files().size(), 50U) << "scanned too few files under " << kSource;
  std::size_t references = 0;
  for (const RepoFile& f : repository_files()) {
    for (const SectionReference& r : parse_references(f.text).references) {
      ++references;
      EXPECT_TRUE(anchors.contains("s" + r.section))
          << f.name << ":" << r.line << ": \"" << r.quoted << "\" cites §" << r.section
          << ", which has no anchor <a id=\"s" << r.section << "\"></a> in docs/theory.md";
    }
    for (const auto& [offset, anchor] : theory_anchor_mentions(f.text)) {
      EXPECT_TRUE(anchors.contains(anchor)) << location(f.name, f.text, offset) << ": theory.md#" << anchor
                                            << " names no anchor of docs/theory.md";
    }
  }
  EXPECT_GT(references, 0U) << "no theory references found at all: is the scanner broken?";
}

TEST(TheoryReferences, NoSectionSignOutsideATheoryReference) {
  // A "§5.2" that the parser does not recognise as a theory reference would escape the check above;
  // docs/theory.md itself is exempt (its own cross-references are links to its anchors).
  for (const RepoFile& f : repository_files()) {
    if (f.name == "docs/theory.md") continue;
    for (const std::size_t offset : stray_section_signs(f.text)) {
      const std::size_t line_end = std::min(f.text.find('\n', offset), f.text.size());
      ADD_FAILURE() << location(f.name, f.text, offset) << ": \"" << f.text.substr(offset, line_end - offset)
                    << "\" is not part of a theory reference (write \"theory §X.Y\")";
    }
  }
}

// Lists every reference the scanner finds (run with --gtest_also_run_disabled_tests): the list a
// renumbering of docs/theory.md has to be checked against.
TEST(TheoryReferences, DISABLED_PrintAll) {
  for (const RepoFile& f : repository_files()) {
    for (const SectionReference& r : parse_references(f.text).references) {
      std::printf("%s:%d\t§%s\t%s\n", f.name.c_str(), r.line, r.section.c_str(), r.quoted.c_str());
    }
  }
}

TEST(RepositoryBoundary, NothingPointsOutsideTheRepository) {
  std::set<std::string> repo_names;
  for (auto it = fs::recursive_directory_iterator(kSource); it != fs::recursive_directory_iterator(); ++it) {
    const std::string name = it->path().filename().string();
    if (it->is_directory() && (name == "build" || name == ".git")) {
      it.disable_recursion_pending();
    } else if (it->is_regular_file()) {
      repo_names.insert(name);
    }
  }
  for (const RepoFile& f : repository_files()) {
    for (const auto& [offset, what] : outside_references(f.text, repo_names)) {
      ADD_FAILURE() << location(f.name, f.text, offset) << ": names " << what
                    << ", which is outside the repository";
    }
  }
}

TEST(MarkdownLinks, RelativeLinksOfTheDocumentationResolve) {
  std::vector<fs::path> documents{kSource / "README.md"};
  for (const auto& entry : fs::directory_iterator(kSource / "docs")) {
    if (entry.path().extension() == ".md") documents.push_back(entry.path());
  }
  const fs::path theory = (kSource / "docs/theory.md").lexically_normal();
  for (const fs::path& doc : documents) {
    const std::optional<std::string> text = read_text_file(doc);
    ASSERT_TRUE(text) << doc;
    const std::string name = doc.lexically_relative(kSource).generic_string();
    for (const MarkdownLink& link : markdown_links(*text)) {
      if (link.target.find("://") != std::string::npos || link.target.starts_with("mailto:")) continue;
      const std::size_t hash = link.target.find('#');
      const std::string path = link.target.substr(0, hash);
      const std::string anchor = hash == std::string::npos ? "" : link.target.substr(hash + 1);
      const fs::path target = path.empty() ? doc : (doc.parent_path() / path).lexically_normal();
      const std::string where = location(name, *text, link.offset);
      const std::string relative = target.lexically_relative(kSource).generic_string();
      if (relative.starts_with("..")) {
        ADD_FAILURE() << where << ": link " << link.target << " leaves the repository";
        continue;
      }
      if (!fs::exists(target)) {
        ADD_FAILURE() << where << ": link " << link.target << " names " << relative
                      << ", which does not exist";
        continue;
      }
      if (!anchor.empty() && target == theory) {
        EXPECT_TRUE(theory_anchors().contains(anchor))
            << where << ": link " << link.target << " names no anchor of docs/theory.md";
      }
    }
  }
}

}  // namespace
