#pragma once
/// The C templates of the exported controller (src/export/templates/), embedded at build time by
/// cmake/embed_templates.cmake, and their substitution.
///
/// A template is a real C99 file with placeholders `@KEY@` (upper case, digits, `_`). fill()
/// replaces every placeholder of a set of templates by its value and refuses (std::logic_error
/// naming it) a placeholder without a value or a value that no template of the set uses: a
/// generator and its templates cannot drift apart silently.
#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace ofc::exporter {

/// The text of the template file `name` (e.g. "controller.h.in"); std::logic_error for none.
std::string_view template_text(std::string_view name);

/// Placeholder -> value.
using TemplateValues = std::map<std::string, std::string>;

/// Each of `names` filled with `values`, in order (one string per name). Throws std::logic_error
/// naming the template and the placeholder when a placeholder has no value, or naming the value
/// when no template of `names` uses it.
std::vector<std::string> fill(const std::vector<std::string>& names, const TemplateValues& values);

/// The same for texts given directly (the tests' templates): (name, text) pairs.
std::vector<std::string> fill_texts(const std::vector<std::pair<std::string, std::string>>& texts, const TemplateValues& values);

}  // namespace ofc::exporter
