#include "common/config.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

namespace tg::config {

Error::Error(std::string key, std::string value, std::string expected)
    : std::runtime_error("config key '" + key + "' = '" + value + "': expected " + expected),
      key_(std::move(key)),
      value_(std::move(value)),
      expected_(std::move(expected)) {}

struct Node::Impl {
  YAML::Node node;
  std::string path;
  std::string origin;  // file name, for messages about the whole file
  std::set<std::string> used;
};

namespace {

std::string show(const YAML::Node& n) {
  if (!n.IsDefined() || n.IsNull()) return "<missing>";
  if (n.IsScalar()) return n.Scalar();
  YAML::Emitter e;
  e << YAML::Flow << n;
  return e.c_str();
}

std::string range_text(const Range& r) {
  std::ostringstream s;
  s << r.min << " .. " << r.max;
  if (!r.unit.empty()) s << " " << r.unit;
  return s.str();
}

}  // namespace

Node::Node(std::shared_ptr<Impl> impl) : impl_(std::move(impl)) {}
Node::~Node() = default;
Node::Node(const Node&) = default;
Node& Node::operator=(const Node&) = default;

Node Node::load_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw Error("<file>", path, "a readable YAML configuration file (it does not exist or cannot be read)");
  std::stringstream text;
  text << in.rdbuf();
  return parse(text.str(), path);
}

Node Node::parse(const std::string& yaml_text, const std::string& origin) {
  auto impl = std::make_shared<Impl>();
  try {
    impl->node = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw Error("<file>", origin,
                "valid YAML (line " + std::to_string(e.mark.line + 1) + ", column " +
                    std::to_string(e.mark.column + 1) + ": " + e.msg + ")");
  }
  if (impl->node.IsNull()) impl->node = YAML::Node(YAML::NodeType::Map);
  if (!impl->node.IsMap()) throw Error("<root>", show(impl->node), "a YAML map of settings in " + origin);
  impl->origin = origin;
  return Node(std::move(impl));
}

const std::string& Node::path() const { return impl_->path; }

std::string Node::key_path(std::string_view key) const {
  return impl_->path.empty() ? std::string(key) : impl_->path + "." + std::string(key);
}

bool Node::has(std::string_view key) const {
  const auto v = impl_->node[std::string(key)];
  return v.IsDefined() && !v.IsNull();
}

namespace {

// Looks a key up and marks it used; returns an undefined node when absent.
YAML::Node lookup(Node::Impl& impl, std::string_view key) {
  impl.used.insert(std::string(key));
  return impl.node[std::string(key)];
}

bool absent(const YAML::Node& n) { return !n.IsDefined() || n.IsNull(); }

}  // namespace

double Node::number(std::string_view key, Range range, std::optional<double> fallback) {
  const auto n = lookup(*impl_, key);
  const std::string expected = "a number in " + range_text(range);
  if (absent(n)) {
    if (fallback) return *fallback;
    throw Error(key_path(key), "<missing>", expected + " (the key is required)");
  }
  double v = 0;
  if (!n.IsScalar() || !YAML::convert<double>::decode(n, v) || !std::isfinite(v)) {
    throw Error(key_path(key), show(n), expected);
  }
  if (v < range.min || v > range.max) throw Error(key_path(key), show(n), expected);
  return v;
}

int64_t Node::integer(std::string_view key, Range range, std::optional<int64_t> fallback) {
  const auto n = lookup(*impl_, key);
  const std::string expected = "an integer in " + range_text(range);
  if (absent(n)) {
    if (fallback) return *fallback;
    throw Error(key_path(key), "<missing>", expected + " (the key is required)");
  }
  int64_t v = 0;
  if (!n.IsScalar() || !YAML::convert<int64_t>::decode(n, v)) throw Error(key_path(key), show(n), expected);
  if (static_cast<double>(v) < range.min || static_cast<double>(v) > range.max) {
    throw Error(key_path(key), show(n), expected);
  }
  return v;
}

bool Node::boolean(std::string_view key, std::optional<bool> fallback) {
  const auto n = lookup(*impl_, key);
  if (absent(n)) {
    if (fallback) return *fallback;
    throw Error(key_path(key), "<missing>", "true or false (the key is required)");
  }
  bool v = false;
  if (!n.IsScalar() || !YAML::convert<bool>::decode(n, v)) throw Error(key_path(key), show(n), "true or false");
  return v;
}

std::string Node::text(std::string_view key, std::optional<std::string> fallback) {
  const auto n = lookup(*impl_, key);
  if (absent(n)) {
    if (fallback) return *fallback;
    throw Error(key_path(key), "<missing>", "a string (the key is required)");
  }
  if (!n.IsScalar()) throw Error(key_path(key), show(n), "a string");
  return n.Scalar();
}

std::string Node::choice(std::string_view key, std::initializer_list<std::string_view> allowed,
                         std::optional<std::string> fallback) {
  std::string list;
  for (auto a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
  const auto n = lookup(*impl_, key);
  if (absent(n)) {
    if (fallback) return *fallback;
    throw Error(key_path(key), "<missing>", "one of: " + list + " (the key is required)");
  }
  if (n.IsScalar()) {
    for (auto a : allowed)
      if (n.Scalar() == a) return n.Scalar();
  }
  throw Error(key_path(key), show(n), "one of: " + list);
}

std::vector<double> Node::numbers(std::string_view key, size_t count, Range range,
                                  std::optional<std::vector<double>> fallback) {
  const auto n = lookup(*impl_, key);
  const std::string expected = (count ? "a list of " + std::to_string(count) + " numbers" : std::string("a list of numbers")) +
                               " in " + range_text(range);
  if (absent(n)) {
    if (fallback) return *fallback;
    throw Error(key_path(key), "<missing>", expected + " (the key is required)");
  }
  if (!n.IsSequence() || (count && n.size() != count)) throw Error(key_path(key), show(n), expected);
  std::vector<double> out;
  for (const auto& e : n) {
    double v = 0;
    if (!e.IsScalar() || !YAML::convert<double>::decode(e, v) || !std::isfinite(v) || v < range.min ||
        v > range.max) {
      throw Error(key_path(key), show(n), expected);
    }
    out.push_back(v);
  }
  return out;
}

std::vector<std::string> Node::texts(std::string_view key, std::optional<std::vector<std::string>> fallback) {
  const auto n = lookup(*impl_, key);
  if (absent(n)) {
    if (fallback) return *fallback;
    throw Error(key_path(key), "<missing>", "a list of strings (the key is required)");
  }
  if (!n.IsSequence()) throw Error(key_path(key), show(n), "a list of strings");
  std::vector<std::string> out;
  for (const auto& e : n) {
    if (!e.IsScalar()) throw Error(key_path(key), show(n), "a list of strings");
    out.push_back(e.Scalar());
  }
  return out;
}

Node Node::map(std::string_view key) {
  auto m = optional_map(key);
  if (!m) throw Error(key_path(key), "<missing>", "a map of settings (the key is required)");
  return *m;
}

std::optional<Node> Node::optional_map(std::string_view key) {
  const auto n = lookup(*impl_, key);
  if (absent(n)) return std::nullopt;
  if (!n.IsMap()) throw Error(key_path(key), show(n), "a map of settings");
  auto impl = std::make_shared<Impl>();
  impl->node = n;
  impl->path = key_path(key);
  impl->origin = impl_->origin;
  return Node(std::move(impl));
}

std::vector<Node> Node::list(std::string_view key, bool required) {
  const auto n = lookup(*impl_, key);
  if (absent(n)) {
    if (!required) return {};
    throw Error(key_path(key), "<missing>", "a list of maps (the key is required)");
  }
  if (!n.IsSequence()) throw Error(key_path(key), show(n), "a list of maps");
  std::vector<Node> out;
  for (size_t i = 0; i < n.size(); ++i) {
    const std::string p = key_path(key) + "[" + std::to_string(i) + "]";
    if (!n[i].IsMap()) throw Error(p, show(n[i]), "a map of settings");
    auto impl = std::make_shared<Impl>();
    impl->node = n[i];
    impl->path = p;
    impl->origin = impl_->origin;
    out.push_back(Node(std::move(impl)));
  }
  return out;
}

void Node::finish() const {
  for (const auto& kv : impl_->node) {
    const std::string k = kv.first.as<std::string>();
    if (!impl_->used.count(k)) {
      std::string known;
      for (const auto& u : impl_->used) known += (known.empty() ? "" : ", ") + u;
      throw Error(key_path(k), show(kv.second), "no such key here (known keys: " + known + ")");
    }
  }
}

}  // namespace tg::config
