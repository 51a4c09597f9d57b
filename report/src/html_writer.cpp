#include "graspless/report/html_writer.hpp"

#include <cmath>
#include <cstdio>
#include <utility>

namespace graspless::report {

std::string escape_html(std::string_view text) {
  std::string escaped;
  escaped.reserve(text.size());
  for (const char c : text) {
    switch (c) {
      case '&':
        escaped += "&amp;";
        break;
      case '<':
        escaped += "&lt;";
        break;
      case '>':
        escaped += "&gt;";
        break;
      case '"':
        escaped += "&quot;";
        break;
      case '\'':
        escaped += "&#39;";
        break;
      default:
        escaped += c;
    }
  }
  return escaped;
}

std::string format_number(double value, int digits) {
  if (std::isnan(value)) return "-";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  char buffer[64];
  const double magnitude = std::fabs(value);
  if (magnitude != 0.0 && (magnitude >= 1e7 || magnitude < 1e-4)) {
    std::snprintf(buffer, sizeof buffer, "%.*e", digits - 1, value);
  } else {
    std::snprintf(buffer, sizeof buffer, "%.*g", digits, value);
  }
  return buffer;
}

std::string format_fixed(double value, int decimals) {
  if (std::isnan(value)) return "-";
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, value);
  return buffer;
}

HtmlTable::HtmlTable(std::initializer_list<std::string_view> headers, std::string css_class)
    : css_class_(std::move(css_class)) {
  for (const std::string_view header : headers) headers_.emplace_back(header);
}

void HtmlTable::add_row(std::vector<std::string> cells_html, std::string_view row_class) {
  std::string row = row_class.empty() ? "<tr>" : "<tr class=\"" + std::string(row_class) + "\">";
  for (const std::string& cell : cells_html) row += "<td>" + cell + "</td>";
  rows_.push_back(row + "</tr>\n");
}

std::string HtmlTable::html() const {
  std::string html = css_class_.empty() ? "<table>" : "<table class=\"" + css_class_ + "\">";
  html += "<thead><tr>";
  for (const std::string& header : headers_) html += "<th>" + escape_html(header) + "</th>";
  html += "</tr></thead>\n<tbody>\n";
  for (const std::string& row : rows_) html += row;
  return html + "</tbody></table>\n";
}

void KeyValueTable::add(std::string_view name, std::string value_html) {
  entries_.emplace_back(std::string(name), std::move(value_html));
}

std::string KeyValueTable::html() const {
  std::string html = "<table class=\"kv\"><tbody>\n";
  for (const auto& [name, value] : entries_) {
    html += "<tr><th>" + escape_html(name) + "</th><td>" + value + "</td></tr>\n";
  }
  return html + "</tbody></table>\n";
}

std::string base64(std::string_view bytes) {
  static constexpr char kAlphabet[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const auto n = (static_cast<unsigned>(static_cast<unsigned char>(bytes[i])) << 16) |
                   (static_cast<unsigned>(static_cast<unsigned char>(bytes[i + 1])) << 8) |
                   static_cast<unsigned>(static_cast<unsigned char>(bytes[i + 2]));
    out += {kAlphabet[(n >> 18) & 63], kAlphabet[(n >> 12) & 63], kAlphabet[(n >> 6) & 63],
            kAlphabet[n & 63]};
  }
  if (i < bytes.size()) {
    const bool two = i + 1 < bytes.size();
    const auto n =
        (static_cast<unsigned>(static_cast<unsigned char>(bytes[i])) << 16) |
        (two ? static_cast<unsigned>(static_cast<unsigned char>(bytes[i + 1])) << 8 : 0U);
    out += {kAlphabet[(n >> 18) & 63], kAlphabet[(n >> 12) & 63],
            two ? kAlphabet[(n >> 6) & 63] : '=', '='};
  }
  return out;
}

}  // namespace graspless::report
