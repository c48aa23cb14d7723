// Which configuration a restart may use: the checkpoint's resolved configuration and the
// restart's are flattened to key -> value text and compared, so a restart that would
// silently change the physics is refused, while run length, output cadence and where things
// go may change (restart_overridable_keys).
#include <map>
#include <sstream>

#include <fmt/format.h>
#include <toml++/toml.h>

#include "io/checkpoint/checkpoint.hpp"

namespace rockdem {

namespace {

// A value as text: numbers in their shortest exact form (so equal text = equal value).
std::string value_text(const toml::node& n) {
  if (const auto d = n.value_exact<double>()) return fmt::format("{}", *d);
  if (const auto i = n.value_exact<std::int64_t>()) return fmt::format("{}", *i);
  if (const auto b = n.value_exact<bool>()) return *b ? "true" : "false";
  if (const auto s = n.value_exact<std::string>()) return fmt::format("\"{}\"", *s);
  if (const auto* a = n.as_array()) {
    std::vector<std::string> parts;
    for (const auto& x : *a) parts.push_back(value_text(x));
    return fmt::format("[{}]", fmt::join(parts, ", "));
  }
  std::ostringstream ss;
  n.visit([&](const auto& x) { ss << x; });
  return ss.str();
}

void flatten(const toml::table& t, const std::string& prefix, std::map<std::string, std::string>& out) {
  for (const auto& [k, v] : t) {
    const std::string key = prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
    if (const auto* sub = v.as_table())
      flatten(*sub, key, out);
    else
      out[key] = value_text(v);
  }
}

std::map<std::string, std::string> flat_toml(const std::string& path, const std::string& text, const char* which) {
  std::map<std::string, std::string> out;
  try {
    flatten(toml::parse(text), "", out);
  } catch (const toml::parse_error& e) {
    throw CheckpointError(fmt::format("checkpoint {}: the {} configuration is not valid TOML: {}", path, which,
                                      std::string(e.description())));
  }
  return out;
}

}  // namespace

const std::vector<std::string>& restart_overridable_keys() {
  static const std::vector<std::string> keys{"run.output", "output.*", "checkpoint.*", "pack.settle_steps_max",
                                             "pack.servo_steps_max"};
  return keys;
}

bool restart_key_overridable(std::string_view key) {
  for (const std::string& k : restart_overridable_keys()) {
    if (k.size() > 2 && k.ends_with(".*")) {
      const std::string_view table(k.data(), k.size() - 1);  // "output."
      if (key.starts_with(table)) return true;
    } else if (key == k) {
      return true;
    }
  }
  return false;
}

void check_restart_config(const std::string& path, const std::string& checkpoint_toml,
                          const std::string& restart_toml) {
  const auto saved = flat_toml(path, checkpoint_toml, "checkpoint's");
  const auto now = flat_toml(path, restart_toml, "restart's");
  std::vector<std::string> lines;
  for (const auto& [k, v] : saved) {
    if (restart_key_overridable(k)) continue;
    const auto it = now.find(k);
    if (it == now.end())
      lines.push_back(fmt::format("  {}: {} in the checkpoint, not used by this run", k, v));
    else if (it->second != v)
      lines.push_back(fmt::format("  {}: {} in the checkpoint, {} now", k, v, it->second));
  }
  for (const auto& [k, v] : now)
    if (!restart_key_overridable(k) && !saved.count(k))
      lines.push_back(fmt::format("  {}: not in the checkpoint's configuration, {} now", k, v));
  if (lines.empty()) return;
  std::string allowed;
  for (const auto& k : restart_overridable_keys()) allowed += (allowed.empty() ? "" : ", ") + k;
  throw CheckpointError(
      fmt::format("checkpoint {}: the configuration conflicts with the checkpoint's "
                  "(a restart may change only {}):\n{}",
                  path, allowed, fmt::join(lines, "\n")));
}

}  // namespace rockdem
