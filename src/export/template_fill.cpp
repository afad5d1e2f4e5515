#include <set>
#include <stdexcept>

#include "export/templates.hpp"

namespace ofc::exporter {

namespace {

bool key_char(char c) { return (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_'; }

/// One pass over the text: each `@KEY@` replaced by its value (values are not scanned again).
std::string fill_one(const std::string& name, const std::string& text, const TemplateValues& values,
                     std::set<std::string>& used) {
  std::string out;
  out.reserve(text.size() * 2);
  std::size_t at = 0;
  while (at < text.size()) {
    const std::size_t open = text.find('@', at);
    if (open == std::string::npos) {
      out.append(text, at, std::string::npos);
      break;
    }
    std::size_t close = open + 1;
    while (close < text.size() && key_char(text[close])) ++close;
    if (close == open + 1 || close >= text.size() || text[close] != '@') {
      out.append(text, at, open + 1 - at);  // a lone '@' (C has none, but a comment might)
      at = open + 1;
      continue;
    }
    const std::string key = text.substr(open + 1, close - open - 1);
    const auto it = values.find(key);
    if (it == values.end()) throw std::logic_error("export template " + name + ": placeholder @" + key + "@ has no value");
    used.insert(key);
    out.append(text, at, open - at);
    out += it->second;
    at = close + 1;
  }
  return out;
}

}  // namespace

std::vector<std::string> fill_texts(const std::vector<std::pair<std::string, std::string>>& texts, const TemplateValues& values) {
  std::set<std::string> used;
  std::vector<std::string> out;
  std::string names;
  for (const auto& [name, text] : texts) {
    out.push_back(fill_one(name, text, values, used));
    names += (names.empty() ? "" : ", ") + name;
  }
  for (const auto& [key, value] : values)
    if (!used.count(key)) throw std::logic_error("export: the value of @" + key + "@ is used by none of the templates " + names);
  return out;
}

std::vector<std::string> fill(const std::vector<std::string>& names, const TemplateValues& values) {
  std::vector<std::pair<std::string, std::string>> texts;
  for (const auto& n : names) texts.emplace_back(n, std::string(template_text(n)));
  return fill_texts(texts, values);
}

}  // namespace ofc::exporter
