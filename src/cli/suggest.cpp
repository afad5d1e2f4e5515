#include "cli/suggest.hpp"

#include <algorithm>
#include <cstdlib>

namespace ofc::cli {

std::size_t edit_distance(const std::string& a, const std::string& b) {
  const std::size_t n = a.size(), m = b.size();
  std::vector<std::vector<std::size_t>> d(n + 1, std::vector<std::size_t>(m + 1));
  for (std::size_t i = 0; i <= n; ++i) d[i][0] = i;
  for (std::size_t j = 0; j <= m; ++j) d[0][j] = j;
  for (std::size_t i = 1; i <= n; ++i)
    for (std::size_t j = 1; j <= m; ++j) {
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  return d[n][m];
}

namespace {

std::string without_dashes(const std::string& s) { return s.substr(std::min(s.find_first_not_of('-'), s.size())); }

/// An argument CLI11 would have read as an option name (not "--", not a negative number).
bool option_like(const std::string& arg) {
  if (arg.size() < 2 || arg[0] != '-' || arg == "--") return false;
  char* end = nullptr;
  std::strtod(arg.c_str(), &end);
  return *end != '\0';
}

/// "--csv=x" -> "--csv", "-qj2" -> "-q": the name CLI11 looked up.
std::string option_name(const std::string& arg) {
  if (arg[1] != '-') return arg.substr(0, 2);
  return arg.substr(0, arg.find('='));
}

std::string hint(const std::optional<std::string>& near, const std::string& help) {
  return " (" + (near ? "did you mean '" + *near + "'? " : std::string()) + help + " --help lists them)";
}

std::optional<std::string> option_message(const CLI::App& app, const std::string& command, const std::string& arg) {
  const std::string name = option_name(arg);
  if (app.get_option_no_throw(name) != nullptr) return std::nullopt;  // known: the error is another one
  std::vector<std::string> names;
  for (const CLI::Option* o : app.get_options()) {
    for (const auto& l : o->get_lnames()) names.push_back("--" + l);
    for (const auto& s : o->get_snames()) names.push_back("-" + s);
  }
  return "unknown option '" + name + "' of '" + command + "'" + hint(nearest(name, names), command);
}

}  // namespace

std::optional<std::string> nearest(const std::string& name, const std::vector<std::string>& candidates) {
  const std::string bare = without_dashes(name);
  std::optional<std::string> best;
  std::size_t best_d = 0;
  for (const auto& c : candidates) {
    const std::size_t d = edit_distance(bare, without_dashes(c));
    const std::size_t n = without_dashes(c).size();  // one edit in a one-letter name is any name: none
    if (d < n && d <= std::max<std::size_t>(1, n / 3) && (!best || d < best_d)) {
      best = c;
      best_d = d;
    }
  }
  if (best || bare.size() < 3) return best;
  for (const auto& c : candidates)
    if (without_dashes(c).rfind(bare, 0) == 0) {
      if (best) return std::nullopt;  // a prefix of two: no guess
      best = c;
    }
  return best;
}

std::optional<std::string> unknown_name_message(CLI::App& app) {
  for (const CLI::App* sub : app.get_subcommands())  // the one that was parsed
    for (const std::string& arg : sub->remaining())
      if (option_like(arg)) return option_message(*sub, "ofc " + sub->get_name(), arg);
  for (const std::string& arg : app.remaining()) {
    if (option_like(arg)) return option_message(app, "ofc", arg);
    if (app.get_subcommands().empty()) {  // a word where the subcommand belongs
      std::vector<std::string> names;
      for (const CLI::App* s : app.get_subcommands([](CLI::App*) { return true; })) names.push_back(s->get_name());
      return "unknown command '" + arg + "'" + hint(nearest(arg, names), "ofc");
    }
  }
  return std::nullopt;
}

}  // namespace ofc::cli
