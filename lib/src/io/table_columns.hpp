#pragma once
// Typed columns of a CSV table: a column is a name and a pointer to the record member it holds, so
// that writing a record and reading it back are generated from one declaration per table
// (io/results_schema.hpp). Private to the library.

#include <fmt/format.h>

#include <cmath>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "tcbench/error.hpp"
#include "tcbench/io/csv.hpp"
#include "tcbench/io/results_schema.hpp"

namespace tcbench::detail {

template <typename Record>
using MemberField = std::variant<std::string Record::*, int Record::*, std::size_t Record::*,
                                 double Record::*, bool Record::*, std::optional<int> Record::*,
                                 ScenarioStatus Record::*, std::vector<int> Record::*>;

template <typename Record>
struct TableColumn {
  std::string_view name;
  MemberField<Record> field;
  bool required = false;
};

/// A column named `name` holding `member`; a required one must be in a file that is read.
template <typename Record, typename Value>
TableColumn<Record> column(std::string_view name, Value Record::*member, bool required = false) {
  return {name, MemberField<Record>(member), required};
}

/// The columns of one table, in file order.
template <typename Record, typename... More>
std::vector<TableColumn<Record>> columns_of(TableColumn<Record> first, More... more) {
  return {std::move(first), std::move(more)...};
}

std::string field_text(const std::string& v);
std::string field_text(int v);
std::string field_text(std::size_t v);
std::string field_text(double v);
std::string field_text(bool v);
std::string field_text(const std::optional<int>& v);
std::string field_text(ScenarioStatus v);
std::string field_text(const std::vector<int>& v);

// Parsers of one field; `where` and `column` name it in the error ("SOURCE:LINE: 'column' must ...").
struct FieldSite {
  std::string where;
  std::string_view column;
};
void parse_field(const std::string& text, const FieldSite& site, std::string& out);
void parse_field(const std::string& text, const FieldSite& site, int& out);
void parse_field(const std::string& text, const FieldSite& site, std::size_t& out);
void parse_field(const std::string& text, const FieldSite& site, double& out);
void parse_field(const std::string& text, const FieldSite& site, bool& out);
void parse_field(const std::string& text, const FieldSite& site, std::optional<int>& out);
void parse_field(const std::string& text, const FieldSite& site, ScenarioStatus& out);
void parse_field(const std::string& text, const FieldSite& site, std::vector<int>& out);

template <typename Record>
std::string column_text(const Record& record, const TableColumn<Record>& column) {
  return std::visit([&](auto member) { return field_text(record.*member); }, column.field);
}

template <typename Record>
void append_fields(const Record& record, const std::vector<TableColumn<Record>>& columns,
                   std::vector<std::string>& out) {
  for (const auto& c : columns) out.push_back(column_text(record, c));
}

// A field as reading its text gives it back: a non-finite number is written empty and read as missing;
// every other type reads back as it was.
inline void store_field(double& v) {
  if (!std::isfinite(v)) v = kMissingNumber;
}
template <typename Value>
void store_field(Value& /*unchanged*/) {}

template <typename Record>
void store_fields(Record& record, const std::vector<TableColumn<Record>>& columns) {
  for (const auto& c : columns) std::visit([&](auto member) { store_field(record.*member); }, c.field);
}

template <typename Record>
void append_names(const std::vector<TableColumn<Record>>& columns, std::vector<std::string>& out) {
  for (const auto& c : columns) out.emplace_back(c.name);
}

// Where each declared column stands in `table` (nullopt: absent); a required one must be there.
template <typename Record>
std::vector<std::optional<std::size_t>> locate_columns(const CsvTable& table,
                                                       const std::vector<TableColumn<Record>>& columns) {
  std::vector<std::optional<std::size_t>> at;
  for (const auto& c : columns)
    at.push_back(c.required ? table.require_column(c.name) : table.column(c.name));
  return at;
}

template <typename Record>
void read_fields(const CsvTable& table, std::size_t row, const std::vector<TableColumn<Record>>& columns,
                 const std::vector<std::optional<std::size_t>>& at, Record& record) {
  for (std::size_t i = 0; i < columns.size(); ++i) {
    if (!at[i]) continue;
    const FieldSite site{table.location(row), columns[i].name};
    std::visit([&](auto member) { parse_field(table.rows[row][*at[i]], site, record.*member); },
               columns[i].field);
  }
}

}  // namespace tcbench::detail
