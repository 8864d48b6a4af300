// The one configuration loader: YAML files read through a Node that checks every value against what
// is expected (type, range, choice) and, at finish(), rejects keys nobody asked for, so that a typo in
// a config file is an error at start-up and not a silently ignored setting. Errors name the full key
// path, the value found and what was expected; processes exit with code 2 on them.
#pragma once

#include <cstdint>
#include <initializer_list>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace tg::config {

class Error : public std::runtime_error {
 public:
  Error(std::string key, std::string value, std::string expected);
  const std::string& key() const { return key_; }
  const std::string& value() const { return value_; }
  const std::string& expected() const { return expected_; }

 private:
  std::string key_, value_, expected_;
};

struct Range {
  double min;
  double max;
  std::string_view unit = {};
};

class Node {
 public:
  // Reads and parses a YAML file; a missing or unparsable file is an Error naming the file.
  static Node load_file(const std::string& path);
  static Node parse(const std::string& yaml_text, const std::string& origin = "<string>");

  ~Node();
  Node(const Node&);
  Node& operator=(const Node&);

  // Scalars. Without a fallback the key is required.
  double number(std::string_view key, Range range, std::optional<double> fallback = {});
  int64_t integer(std::string_view key, Range range, std::optional<int64_t> fallback = {});
  bool boolean(std::string_view key, std::optional<bool> fallback = {});
  std::string text(std::string_view key, std::optional<std::string> fallback = {});
  std::string choice(std::string_view key, std::initializer_list<std::string_view> allowed,
                     std::optional<std::string> fallback = {});
  // A sequence of numbers; count 0 accepts any length.
  std::vector<double> numbers(std::string_view key, size_t count, Range range,
                              std::optional<std::vector<double>> fallback = {});
  std::vector<std::string> texts(std::string_view key, std::optional<std::vector<std::string>> fallback = {});

  // Nested maps and sequences of maps.
  Node map(std::string_view key);
  std::optional<Node> optional_map(std::string_view key);
  std::vector<Node> list(std::string_view key, bool required = true);

  bool has(std::string_view key) const;
  // Full path of this node ("" for the root), for messages.
  const std::string& path() const;
  // Full path of a key of this node.
  std::string key_path(std::string_view key) const;
  // Throws for the first key of this map that no accessor asked for.
  void finish() const;

 public:
  struct Impl;  // public so that the loader's helpers can name it; its definition stays in config.cpp

 private:
  explicit Node(std::shared_ptr<Impl> impl);
  std::shared_ptr<Impl> impl_;
};

}  // namespace tg::config
