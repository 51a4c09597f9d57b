#pragma once

// Small helpers for writing HTML and SVG text by hand.

#include <initializer_list>
#include <string>
#include <string_view>
#include <vector>

namespace graspless::report {

// Escapes &, <, >, " and ' for text and attribute values.
std::string escape_html(std::string_view text);
// RFC 4648 base64, for data: URIs.
std::string base64(std::string_view bytes);

// A number with `digits` significant digits, without a trailing exponent for everyday magnitudes;
// "-" for NaN, "inf" / "-inf" for infinities.
std::string format_number(double value, int digits = 4);
// A number with `decimals` digits after the point.
std::string format_fixed(double value, int decimals);

// <table> rows from cells that are already HTML.
class HtmlTable {
 public:
  explicit HtmlTable(std::initializer_list<std::string_view> headers, std::string css_class = "");
  void add_row(std::vector<std::string> cells_html, std::string_view row_class = "");
  bool empty() const { return rows_.empty(); }
  std::string html() const;

 private:
  std::vector<std::string> headers_;
  std::string css_class_;
  std::vector<std::string> rows_;
};

// A two-column table of names (escaped) and values (HTML).
class KeyValueTable {
 public:
  void add(std::string_view name, std::string value_html);
  std::string html() const;

 private:
  std::vector<std::pair<std::string, std::string>> entries_;
};

}  // namespace graspless::report
