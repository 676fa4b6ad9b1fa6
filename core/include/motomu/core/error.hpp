#pragma once
/// @file error.hpp
/// Errors for bad input (config, `.tir`, log files) and API misuse.

#include <stdexcept>
#include <string>

namespace motomu {

/// Bad input from a file: the message names the file, the line (when known), the key and what
/// was expected. Format: "FILE:LINE: key 'KEY': MESSAGE" (parts omitted when unknown).
class InputError : public std::runtime_error {
 public:
  InputError(const std::string& file, int line, const std::string& key, const std::string& what)
      : std::runtime_error(format(file, line, key, what)), file_(file), line_(line), key_(key) {}
  const std::string& file() const { return file_; }
  int line() const { return line_; }
  const std::string& key() const { return key_; }

  static std::string format(const std::string& file, int line, const std::string& key,
                            const std::string& what) {
    std::string s = file.empty() ? std::string("<input>") : file;
    if (line > 0) s += ":" + std::to_string(line);
    s += ": ";
    if (!key.empty()) s += "key '" + key + "': ";
    return s + what;
  }

 private:
  std::string file_;
  int line_;
  std::string key_;
};

}  // namespace motomu
