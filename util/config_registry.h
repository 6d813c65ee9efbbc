#pragma once
// One registry of a learner's config keys, which YAML files, `--set key=value` and `--print-config`
// all go through: each key has a name, a type, a doc line, a setter from text and a getter to text.
// Unknown keys are errors with a suggestion for a misspelt one; a value of the wrong type or out of
// its type's range is an error naming the key. Range checks beyond the type are the learner's own
// validate().
#include <algorithm>
#include <charconv>
#include <cmath>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include <fmt/format.h>

namespace kerb::util {

struct KeyInfo {
  std::string name, type, doc;
};

[[noreturn]] void bad_value(const std::string& key, const std::string& value, const std::string& want);
double parse_double(const std::string& key, const std::string& value);
bool parse_bool(const std::string& key, const std::string& value);
std::string format_double(double d);  // 10 significant digits, as config.yaml stores floats
// "64,64", "[64, 64]" or a YAML list joined with commas.
std::vector<int> parse_int_list(const std::string& key, const std::string& value);
std::string format_int_list(const std::vector<int>& v);

// An integer key's value: a plain integer (exact), or a whole number in scientific notation (2e6);
// `_` separators allowed. A value outside T's range is an error naming the key and the range,
// never a silent wrap or clamp.
template <class T>
T parse_int(const std::string& k, const std::string& v) {
  std::string t = v;
  t.erase(std::remove(t.begin(), t.end(), '_'), t.end());
  using Wide = std::conditional_t<std::is_signed_v<T>, long long, unsigned long long>;
  const auto range = [&] {
    return fmt::format("'{}' is outside what the key can hold, [{}, {}]", v, std::numeric_limits<T>::min(),
                       std::numeric_limits<T>::max());
  };
  Wide w = 0;
  const char* end = t.data() + t.size();
  const auto [ptr, ec] = std::from_chars(t.data(), end, w);
  if (!t.empty() && ptr == end && ec == std::errc()) {
    if (w < static_cast<Wide>(std::numeric_limits<T>::min()) || w > static_cast<Wide>(std::numeric_limits<T>::max()))
      throw std::invalid_argument("config key '" + k + "': " + range());
    return static_cast<T>(w);
  }
  if (ec == std::errc::result_out_of_range && ptr == end) throw std::invalid_argument("config key '" + k + "': " + range());
  double d = 0;
  try {
    std::size_t used = 0;
    d = std::stod(t, &used);  // 2e6
    if (used != t.size()) throw std::invalid_argument("");
  } catch (const std::exception&) {
    bad_value(k, v, "an integer");
  }
  if (!std::isfinite(d) || d != std::floor(d)) bad_value(k, v, "an integer");
  if (d < static_cast<double>(std::numeric_limits<T>::min()) || d >= std::ldexp(1.0, std::numeric_limits<T>::digits))
    throw std::invalid_argument("config key '" + k + "': " + range());
  return static_cast<T>(d);
}

// The "unknown config key" error for `key`, suggesting the nearest of `names` when it is close.
std::invalid_argument unknown_key(const std::string& key, const std::vector<std::string>& names);

// A YAML mapping of plain keys to scalars or lists of scalars (lists joined with commas), with each
// key's line; malformed YAML, nested mappings and non-plain keys are errors naming the source and line.
struct YamlEntry {
  std::string key, value;
  int line = 0;
};
std::vector<YamlEntry> read_yaml_mapping(const std::string& text, const std::string& source);
std::string read_text_file(const std::string& path);  // throws "cannot open config file"

template <class C>
class KeyRegistry {
 public:
  struct Binding {
    KeyInfo info;
    std::function<void(C&, const std::string&)> set;
    std::function<std::string(const C&)> get;
  };
  explicit KeyRegistry(std::vector<Binding> bindings) : bindings_(std::move(bindings)) {
    for (const auto& b : bindings_) keys_.push_back(b.info);
  }

  const std::vector<KeyInfo>& keys() const { return keys_; }
  // Throws std::invalid_argument naming the key.
  void set(C& cfg, const std::string& key, const std::string& value) const {
    for (const auto& b : bindings_)
      if (b.info.name == key) return b.set(cfg, value);
    std::vector<std::string> names;
    for (const auto& b : bindings_) names.push_back(b.info.name);
    throw unknown_key(key, names);
  }
  std::string get(const C& cfg, const std::string& key) const {
    for (const auto& b : bindings_)
      if (b.info.name == key) return b.get(cfg);
    throw std::invalid_argument("unknown config key '" + key + "'");
  }
  void apply_yaml_text(C& cfg, const std::string& text, const std::string& source) const {
    for (const YamlEntry& e : read_yaml_mapping(text, source)) {
      try {
        set(cfg, e.key, e.value);
      } catch (const std::invalid_argument& err) {
        throw std::invalid_argument(source + ":" + std::to_string(e.line) + ": " + err.what());
      }
    }
  }
  void apply_yaml_file(C& cfg, const std::string& path) const { apply_yaml_text(cfg, read_text_file(path), path); }
  std::string to_yaml(const C& cfg) const {
    std::string out;
    for (const auto& b : bindings_) out += b.info.name + ": " + b.get(cfg) + "\n";
    return out;
  }

 private:
  std::vector<Binding> bindings_;
  std::vector<KeyInfo> keys_;
};

}  // namespace kerb::util

// Bindings of a config struct's plain members: KERB_KEY_FLOAT(PpoConfig, lr, "learning rate").
#define KERB_KEY_FLOAT(C, name, doc)                                                                   \
  {{#name, "float", doc}, [](C& c, const std::string& v) { c.name = ::kerb::util::parse_double(#name, v); }, \
   [](const C& c) { return ::kerb::util::format_double(c.name); }}
#define KERB_KEY_INT(C, name, doc)                                                                     \
  {{#name, "int", doc},                                                                               \
   [](C& c, const std::string& v) { c.name = ::kerb::util::parse_int<decltype(c.name)>(#name, v); },  \
   [](const C& c) { return std::to_string(c.name); }}
#define KERB_KEY_BOOL(C, name, doc)                                                                    \
  {{#name, "bool", doc}, [](C& c, const std::string& v) { c.name = ::kerb::util::parse_bool(#name, v); }, \
   [](const C& c) { return std::string(c.name ? "true" : "false"); }}
#define KERB_KEY_STRING(C, name, doc) \
  {{#name, "string", doc}, [](C& c, const std::string& v) { c.name = v; }, [](const C& c) { return c.name; }}
#define KERB_KEY_INT_LIST(C, name, doc)                                                                  \
  {{#name, "int list", doc}, [](C& c, const std::string& v) { c.name = ::kerb::util::parse_int_list(#name, v); }, \
   [](const C& c) { return ::kerb::util::format_int_list(c.name); }}
