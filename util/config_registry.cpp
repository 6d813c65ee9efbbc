#include "util/config_registry.h"

#include <fstream>
#include <sstream>

#include <yaml-cpp/yaml.h>

namespace kerb::util {
namespace {

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> d(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) d[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t prev = d[0];
    d[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t cur = d[j];
      d[j] = std::min({d[j] + 1, d[j - 1] + 1, prev + (a[i - 1] == b[j - 1] ? 0 : 1)});
      prev = cur;
    }
  }
  return d[b.size()];
}

}  // namespace

void bad_value(const std::string& key, const std::string& value, const std::string& want) {
  throw std::invalid_argument("config key '" + key + "': '" + value + "' is not " + want);
}

double parse_double(const std::string& k, const std::string& v) {
  try {
    std::size_t used = 0;
    const double d = std::stod(v, &used);
    if (used != v.size()) throw std::invalid_argument("");
    return d;
  } catch (const std::exception&) {
    bad_value(k, v, "a number");
  }
}

bool parse_bool(const std::string& k, const std::string& v) {
  if (v == "true" || v == "1" || v == "yes" || v == "on") return true;
  if (v == "false" || v == "0" || v == "no" || v == "off") return false;
  bad_value(k, v, "true or false");
}

std::string format_double(double d) {
  std::ostringstream ss;
  ss.precision(10);
  ss << d;
  return ss.str();
}

std::vector<int> parse_int_list(const std::string& key, const std::string& value) {
  std::vector<int> out;
  std::stringstream ss(value);
  std::string cell;
  while (std::getline(ss, cell, ',')) {
    cell.erase(std::remove_if(cell.begin(), cell.end(), [](char ch) { return ch == ' ' || ch == '[' || ch == ']'; }),
               cell.end());
    if (!cell.empty()) out.push_back(parse_int<int>(key, cell));
  }
  return out;
}

std::string format_int_list(const std::vector<int>& v) {
  std::string s = "[";
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + std::to_string(v[i]);
  return s + "]";
}

std::invalid_argument unknown_key(const std::string& key, const std::vector<std::string>& names) {
  std::string best;
  std::size_t best_d = 1000;
  for (const auto& n : names) {
    const std::size_t d = edit_distance(key, n);
    if (d < best_d) best_d = d, best = n;
  }
  return std::invalid_argument("unknown config key '" + key + "'" +
                               (best_d <= 3 ? "; did you mean '" + best + "'?" : "; see --print-config for the keys"));
}

std::vector<YamlEntry> read_yaml_mapping(const std::string& text, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument(source + ": malformed YAML at line " + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  std::vector<YamlEntry> out;
  if (root.IsNull()) return out;
  if (!root.IsMap()) throw std::invalid_argument(source + ": a run config is a mapping of key: value");
  for (const auto& kv : root) {
    const int line = kv.first.Mark().line + 1;
    if (!kv.first.IsScalar())
      throw std::invalid_argument(source + ":" + std::to_string(line) + ": a key must be a plain name (key: value)");
    YamlEntry e{kv.first.as<std::string>(), "", line};
    if (kv.second.IsSequence()) {
      for (const auto& item : kv.second) {
        if (!item.IsScalar())
          throw std::invalid_argument(source + ":" + std::to_string(item.Mark().line + 1) + ": '" + e.key +
                                      "' lists something that is not a plain value; write it as [a, b, ...]");
        if (!e.value.empty()) e.value += ',';
        e.value += item.as<std::string>();
      }
    } else if (kv.second.IsScalar()) {
      e.value = kv.second.as<std::string>();
    } else {
      throw std::invalid_argument(source + ":" + std::to_string(line) + ": '" + e.key + "' needs a value");
    }
    out.push_back(std::move(e));
  }
  return out;
}

std::string read_text_file(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw std::invalid_argument("cannot open config file '" + path + "'");
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

}  // namespace kerb::util
