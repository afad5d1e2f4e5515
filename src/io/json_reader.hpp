#pragma once
/// A strict, path-aware view of a JSON document: every accessor either returns a value of the
/// expected shape or throws InputError naming the file, the dotted key path and what was expected.
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "io/input_error.hpp"
#include "math/types.hpp"

namespace ofc::io {

using nlohmann::json;
/// Any exception of the JSON library: `main` maps one that escaped io/'s checks to an input error.
using JsonError = nlohmann::json::exception;

/// Caps on every input file ofc reads (scenario, robot, sweep, tune, sweep CSV): a file larger
/// than kMaxInputBytes, or JSON nested deeper than kMaxJsonDepth arrays/objects, is an InputError
/// before any document is built (ofc's own files nest at most 5 levels and weigh kilobytes).
inline constexpr std::size_t kMaxInputBytes = 16u << 20;  // 16 MiB
inline constexpr std::size_t kMaxJsonDepth = 64;

/// Parse a JSON file; throws InputError for an unreadable file or a syntax error.
json read_json_file(const std::string& path);
/// The whole file as text; throws InputError for an unreadable file, a folder or a file over
/// kMaxInputBytes.
std::string read_text_file(const std::string& path);
/// Parse JSON text that came from `file` (the one text-to-JSON function of ofc): throws InputError
/// naming the file for any JSON error, with line:column and, for a number out of double's range,
/// the key path (`simulation.t_final: number 1e999 out of range at line 3, column 20`); nesting
/// deeper than kMaxJsonDepth is refused while parsing, so no deep tree is ever built.
json parse_json_text(const std::string& text, const std::string& file);
/// The same parse, keeping the file's key order (sweep grids vary the last key fastest).
nlohmann::ordered_json parse_ordered_json_text(const std::string& text, const std::string& file);

class JsonNode {
 public:
  JsonNode(const json& j, std::string file, std::string path = "") : j_(&j), file_(std::move(file)), path_(std::move(path)) {}

  const json& raw() const { return *j_; }
  const std::string& path() const { return path_; }
  const std::string& file() const { return file_; }

  bool has(const std::string& key) const { return j_->is_object() && j_->contains(key); }
  JsonNode operator[](const std::string& key) const;  ///< required key
  JsonNode operator[](std::size_t index) const;       ///< array element
  std::optional<JsonNode> get(const std::string& key) const;
  /// Every key of this object must be among `known` (docs/reference/scenario.md: an unknown key is an error).
  void only_keys(std::initializer_list<const char*> known) const;

  bool is_number() const { return j_->is_number(); }
  bool is_string() const { return j_->is_string(); }
  bool is_array() const { return j_->is_array(); }
  bool is_object() const { return j_->is_object(); }
  std::size_t size() const;  ///< array length (throws if not an array)

  double number() const;
  double positive() const;      ///< > 0
  double non_negative() const;  ///< >= 0
  long integer() const;
  bool boolean() const;
  std::string string() const;
  std::string one_of(std::initializer_list<const char*> choices) const;
  std::vector<double> numbers() const;               ///< array of numbers
  std::vector<double> numbers(std::size_t n) const;  ///< array of exactly n numbers
  Vector3d vector3() const;
  Matrix3d matrix3() const;  ///< 3x3 array of arrays

  [[noreturn]] void fail(const std::string& expected) const;

 private:
  const json* j_;
  std::string file_;
  std::string path_;
};

}  // namespace ofc::io
