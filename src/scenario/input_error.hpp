#pragma once
/// Input errors: a scenario, sweep, tune or robot file that cannot be used as written.
/// They arise in io/ (a file as written) and in the assembly of a scenario (scenario/: a value that
/// does not fit the system's block structure). The CLI maps them to exit status 2. Every message names the file, the key path and
/// what was expected, e.g. `configs/x.json: controller.Lv.attitude: expected a positive number, got -3`.
#include <stdexcept>
#include <string>

namespace ofc {

class InputError : public std::runtime_error {
 public:
  InputError(const std::string& file, const std::string& key_path, const std::string& what)
      : std::runtime_error(file + ": " + (key_path.empty() ? std::string("(top level)") : key_path) + ": " + what), file_(file),
        key_path_(key_path) {}
  const std::string& file() const { return file_; }
  const std::string& key_path() const { return key_path_; }

 private:
  std::string file_;
  std::string key_path_;
};

}  // namespace ofc
