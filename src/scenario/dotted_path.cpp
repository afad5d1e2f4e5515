#include "scenario/dotted_path.hpp"

namespace ofc::scenario {

std::vector<PathPart> parse_dotted_path(const std::string& path) {
  const std::invalid_argument malformed("expected a dotted path like controller.Kp or controller_model.inertia[1], got \"" +
                                        path + "\"");
  std::vector<PathPart> parts;
  std::string cur;
  auto flush = [&] {
    if (cur.empty()) throw malformed;
    parts.push_back({cur, -1});
    cur.clear();
  };
  for (std::size_t i = 0; i < path.size(); ++i) {
    const char c = path[i];
    if (c == '.') {
      // "a.b" and "a[0].b": a dot ends a key, or follows an element.
      if (!cur.empty() || parts.empty() || !parts.back().element()) flush();
    } else if (c == '[') {
      if (!cur.empty()) flush();
      const std::size_t close = path.find(']', i);
      if (close == std::string::npos || close == i + 1) throw malformed;
      const std::string idx = path.substr(i + 1, close - i - 1);
      if (idx.find_first_not_of("0123456789") != std::string::npos) throw malformed;
      if (idx.size() > 9) throw std::invalid_argument("expected an array index below 10^9 in \"" + path + "\"");
      parts.push_back({"", std::stol(idx)});
      i = close;
    } else {
      cur += c;
    }
  }
  if (!cur.empty()) parts.push_back({cur, -1});
  if (parts.empty()) throw malformed;
  return parts;
}

}  // namespace ofc::scenario
