// The one error of the harness's TOML files (scenarios, BCU parameter files):
// one line naming the file, the dotted key and what is allowed.
#pragma once

#include <stdexcept>
#include <string>

namespace abs_hil {

class ConfigError : public std::runtime_error {
 public:
  ConfigError(std::string file, std::string key, const std::string& message);
  const std::string& file() const { return file_; }
  const std::string& key() const { return key_; }

 private:
  std::string file_;
  std::string key_;
};

}  // namespace abs_hil
