// One result as a list of named fields, written as a JSON object or as a CSV
// header and row, so that the columns of a table and the keys of its JSON form
// come from one list and cannot drift apart.
//
// JSON: json::Object's form (17 significant digits, null for a non-finite
// number). CSV: numbers in the shortest form that reads back bit for bit, ""
// for a non-finite one; booleans true/false; free text in double quotes with
// inner quotes doubled.
#pragma once

#include <cmath>
#include <string>
#include <string_view>

#include <fmt/format.h>

#include "shakedem/base/escape.hpp"
#include "shakedem/io/json.hpp"

namespace shakedem {

// A CSV cell in double quotes, inner quotes doubled, on one line (escape::csv_field).
inline std::string csv_quote(std::string_view s) { return escape::csv_field(s, true); }

class Record {
 public:
  Record& num(std::string_view key, double v) {
    json_.num(key, v);
    return cell(key, std::isfinite(v) ? fmt::format("{}", v) : "");
  }
  Record& integer(std::string_view key, long long v) {
    json_.integer(key, v);
    return cell(key, fmt::format("{}", v));
  }
  Record& boolean(std::string_view key, bool v) {
    json_.boolean(key, v);
    return cell(key, v ? "true" : "false");
  }
  // A keyword: as it is in the CSV (quoted only if it holds a comma or a quote; escape::csv_field).
  Record& word(std::string_view key, std::string_view v) {
    json_.str(key, v);
    return cell(key, escape::csv_field(v));
  }
  // Free text: always quoted in the CSV.
  Record& text(std::string_view key, std::string_view v) {
    json_.str(key, v);
    return cell(key, csv_quote(v));
  }

  std::string json() const { return json_.str(); }
  const std::string& csv_header() const { return header_; }
  const std::string& csv_row() const { return row_; }

 private:
  Record& cell(std::string_view key, std::string_view value) {
    if (fields_++ > 0) header_ += ',', row_ += ',';
    header_ += key;
    row_ += value;
    return *this;
  }

  json::Object json_;
  std::string header_, row_;
  int fields_ = 0;
};

}  // namespace shakedem
