// Strict YAML -> CaseConfig reader: unknown, duplicate, missing, mistyped and out-of-range keys are
// all collected with their locations before anything is reported.
#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <map>
#include <set>

#include "freeflight/config/loader.hpp"
#include "freeflight/core/error.hpp"
#include "freeflight/core/text.hpp"
#include "traits.hpp"

namespace freeflight::config {
namespace {

using detail::is_array;
using detail::is_optional;
using detail::is_vector;
using detail::effective_rule;
using detail::Section;
using detail::type_name;

/// Where values came from: the file, or a --set override that replaced a subtree.
struct Context {
  std::string source_name;
  std::map<std::string, std::string> overridden;  // key path -> "--set ..." text
  Diagnostics* diagnostics = nullptr;

  std::string where(const std::string& path, const YAML::Mark& mark) const {
    // The longest overridden prefix of `path` (component-wise) owns the value.
    for (std::string p = path;;) {
      if (auto it = overridden.find(p); it != overridden.end()) return it->second;
      const auto cut = p.find_last_of(".[");
      if (cut == std::string::npos) break;
      p.resize(cut);
    }
    if (mark.is_null()) return source_name;
    return fmt::format("{}:{}:{}", source_name, mark.line + 1, mark.column + 1);
  }
  void error(const std::string& path, const YAML::Mark& mark, const std::string& message) const {
    diagnostics->error_at(where(path, mark), message);
  }
};

std::string describe_node(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Sequence: return "a list";
    case YAML::NodeType::Map: return "a mapping";
    case YAML::NodeType::Null: return "nothing";
    case YAML::NodeType::Scalar: return fmt::format("'{}'", n.Scalar());
    default: return "an undefined value";
  }
}

std::string trim(std::string_view s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string_view::npos) return {};
  const auto e = s.find_last_not_of(" \t");
  return std::string(s.substr(b, e - b + 1));
}

bool is_quoted(const YAML::Node& n) { return n.Tag() == "!"; }

template <class T>
bool parse_number(const std::string& text, T& out) {
  std::string t = text;
  if (!t.empty() && t[0] == '+') t.erase(0, 1);
  if (t.empty()) return false;
  const char* begin = t.data();
  const char* end = t.data() + t.size();
  auto [ptr, ec] = std::from_chars(begin, end, out);
  return ec == std::errc() && ptr == end;
}

/// Checks a text value against choices and the identifier rule.
void check_text(const std::string& value, const std::string& path, const Rule& rule, const YAML::Mark& mark,
                const Context& ctx) {
  if (!rule.choices.empty() &&
      std::find(rule.choices.begin(), rule.choices.end(), value) == rule.choices.end()) {
    const std::string guess = core::closest_match(value, rule.choices);
    ctx.error(path, mark,
              fmt::format("{} = '{}': must be one of: {}{}", path, value, fmt::join(rule.choices, ", "),
                          guess.empty() ? "" : fmt::format(" (did you mean '{}'?)", guess)));
    return;
  }
  if (value.size() < rule.min_size) {
    ctx.error(path, mark, fmt::format("{} must not be empty", path));
    return;
  }
  if (rule.identifier) {
    const bool ok = std::all_of(value.begin(), value.end(), [](char c) {
      return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-' ||
             c == '.';
    });
    if (!ok || value == "." || value == "..") {
      ctx.error(path, mark, fmt::format("{} = '{}': use letters, digits, '_', '-' and '.' only", path, value));
    }
  }
}

/// Element rule of a list: the bounds and choices apply per entry, the sizes to the list.
Rule element_rule(const Rule& rule) {
  Rule r = rule;
  r.min_size = rule.identifier ? 1 : 0;
  r.max_size = std::numeric_limits<std::size_t>::max();
  r.required = false;
  return r;
}

class Reader;

template <class T>
void read_value(const YAML::Node& node, const std::string& path, T& out, const Rule& rule, const Context& ctx);

/// Visits one mapping: reads the keys a section declares, then reports the keys it did not declare.
class Reader {
 public:
  Reader(const YAML::Node& map, std::string path, const Context& ctx, const YAML::Mark& mark)
      : m_map(map), m_path(std::move(path)), m_ctx(ctx), m_mark(mark) {}

  template <class T>
  void operator()(std::string_view key, T& value, std::string_view, const Rule& given, std::string_view) {
    const Rule rule = effective_rule<T>(given);
    const std::string k(key);
    m_known.push_back(k);
    const std::string path = m_path.empty() ? k : m_path + "." + k;
    YAML::Node child;
    bool present = false;
    if (m_map.IsMap()) {
      for (const auto& kv : m_map) {
        if (kv.first.IsScalar() && kv.first.Scalar() == k) {
          child = kv.second;
          present = true;
          m_ctx.diagnostics->locate(path, m_ctx.where(path, kv.first.Mark()));
          break;
        }
      }
    }
    if (!present) {
      if (rule.required) {
        m_ctx.error(path, m_mark,
                    fmt::format("missing required key '{}' ({}: {})", path, type_name<T>(), rule.describe().empty()
                                                                                             ? "no default"
                                                                                             : rule.describe()));
      }
      return;
    }
    if (child.IsNull() && rule.required && !is_optional<T>::value && !Section<T>) {
      m_ctx.error(path, child.Mark(), fmt::format("{} has no value (expected {})", path, type_name<T>()));
      return;
    }
    read_value(child, path, value, rule, m_ctx);
  }

  /// Reports keys that are not part of the section, with the nearest valid key, and duplicates.
  void finish() const {
    if (!m_map.IsMap()) return;
    std::set<std::string> seen;
    for (const auto& kv : m_map) {
      const YAML::Node& key = kv.first;
      if (!key.IsScalar()) {
        m_ctx.error(m_path, key.Mark(),
                    fmt::format("a key under '{}' is {}: keys must be plain words", m_path.empty() ? "the top level" : m_path,
                                describe_node(key)));
        continue;
      }
      const std::string& k = key.Scalar();
      const std::string path = m_path.empty() ? k : m_path + "." + k;
      if (!seen.insert(k).second) {
        m_ctx.error(path, key.Mark(), fmt::format("duplicate key '{}'", path));
        continue;
      }
      if (std::find(m_known.begin(), m_known.end(), k) != m_known.end()) continue;
      const std::string guess = core::closest_match(k, m_known);
      const std::string prefix = m_path.empty() ? "" : m_path + ".";
      m_ctx.error(path, key.Mark(),
                  guess.empty() ? fmt::format("unknown key '{}' (valid keys here: {})", path, fmt::join(m_known, ", "))
                                : fmt::format("unknown key '{}'; did you mean '{}{}'?", path, prefix, guess));
    }
  }

 private:
  const YAML::Node& m_map;
  std::string m_path;
  const Context& m_ctx;
  YAML::Mark m_mark;
  std::vector<std::string> m_known;
};

template <class T>
void read_scalar(const YAML::Node& node, const std::string& path, T& out, const Rule& rule, const Context& ctx) {
  if (!node.IsScalar()) {
    ctx.error(path, node.Mark(), fmt::format("{} is {}: expected {}", path, describe_node(node), type_name<T>()));
    return;
  }
  const std::string text = trim(node.Scalar());
  if constexpr (std::is_same_v<T, std::string>) {
    out = node.Scalar();
    check_text(out, path, rule, node.Mark(), ctx);
  } else if constexpr (std::is_same_v<T, bool>) {
    if (!is_quoted(node) && (text == "true" || text == "True" || text == "TRUE")) {
      out = true;
    } else if (!is_quoted(node) && (text == "false" || text == "False" || text == "FALSE")) {
      out = false;
    } else {
      ctx.error(path, node.Mark(), fmt::format("{} = '{}': expected true or false", path, node.Scalar()));
    }
  } else {
    T value{};
    if (is_quoted(node) || !parse_number(text, value)) {
      ctx.error(path, node.Mark(),
                fmt::format("{} = {}{}: expected {}", path, is_quoted(node) ? "the quoted text " : "",
                            describe_node(node), type_name<T>()));
      return;
    }
    if constexpr (std::is_floating_point_v<T>) {
      if (!std::isfinite(value)) {
        ctx.error(path, node.Mark(), fmt::format("{} = {}: must be a finite number", path, text));
        return;
      }
    }
    if (const std::string bad = rule.check_number(static_cast<double>(value)); !bad.empty()) {
      ctx.error(path, node.Mark(), fmt::format("{} = {}: {}", path, text, bad));
      return;
    }
    out = value;
  }
}

template <class T>
void read_value(const YAML::Node& node, const std::string& path, T& out, const Rule& rule, const Context& ctx) {
  if constexpr (is_optional<T>::value) {
    using U = typename is_optional<T>::inner;
    if (node.IsNull()) {
      out.reset();
      return;
    }
    U tmp = out ? *out : U{};
    read_value(node, path, tmp, rule, ctx);
    out = std::move(tmp);
  } else if constexpr (Section<T>) {
    if (!node.IsNull() && !node.IsMap()) {
      ctx.error(path, node.Mark(), fmt::format("{} is {}: expected a mapping of keys", path, describe_node(node)));
      return;
    }
    Reader reader(node, path, ctx, node.Mark());
    out.fields(reader);
    reader.finish();
  } else if constexpr (is_vector<T>::value || is_array<T>::value) {
    using U = detail::element_t<T>;
    if (node.IsNull() && is_vector<T>::value) {
      if (rule.min_size > 0) ctx.error(path, node.Mark(), fmt::format("{} must have at least {} entries", path, rule.min_size));
      if constexpr (is_vector<T>::value) out.clear();
      return;
    }
    if (!node.IsSequence()) {
      ctx.error(path, node.Mark(), fmt::format("{} is {}: expected {}", path, describe_node(node), type_name<T>()));
      return;
    }
    const std::size_t n = node.size();
    std::size_t lo = rule.min_size, hi = rule.max_size;
    if constexpr (is_array<T>::value) lo = hi = is_array<T>::size;
    if (n < lo || n > hi) {
      ctx.error(path, node.Mark(),
                lo == hi ? fmt::format("{} has {} entries: expected exactly {}", path, n, lo)
                         : fmt::format("{} has {} entries: expected {} to {}", path, n, lo, hi));
      return;
    }
    if constexpr (is_vector<T>::value) out.assign(n, U{});
    const Rule each = element_rule(rule);
    for (std::size_t i = 0; i < n; ++i) {
      read_value(node[i], fmt::format("{}[{}]", path, i), out[i], each, ctx);
    }
  } else {
    read_scalar(node, path, out, rule, ctx);
  }
}

/// Splits "a.b[2].c" into components {"a", "b", "[2]", "c"}; empty on a malformed path.
std::vector<std::string> split_path(const std::string& path) {
  std::vector<std::string> parts;
  std::string cur;
  for (std::size_t i = 0; i < path.size(); ++i) {
    const char c = path[i];
    if (c == '.') {
      if (cur.empty() && (parts.empty() || parts.back()[0] != '[')) return {};
      if (!cur.empty()) parts.push_back(cur);
      cur.clear();
    } else if (c == '[') {
      if (!cur.empty()) parts.push_back(cur);
      cur.clear();
      const auto close = path.find(']', i);
      if (close == std::string::npos || close == i + 1) return {};
      const std::string index = path.substr(i + 1, close - i - 1);
      // Digits only, and few enough to fit any list (a longer one is no list index); or `size`, the
      // entry one past the end (append).
      const bool digits = std::all_of(index.begin(), index.end(), [](char d) { return d >= '0' && d <= '9'; });
      if (index != "size" && (index.size() > 9 || !digits)) return {};
      parts.push_back("[" + index + "]");
      i = close;
    } else {
      cur += c;
    }
  }
  if (!cur.empty()) parts.push_back(cur);
  if (!path.empty() && path.back() == '.') return {};
  return parts;
}

/// Puts `value` at `path` in `root`, creating mappings on the way. Returns "" or what went wrong.
std::string apply_override(YAML::Node& root, const std::vector<std::string>& parts, const YAML::Node& value) {
  YAML::Node cur;
  cur.reset(root);
  std::string walked;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    const std::string& part = parts[i];
    const bool last = i + 1 == parts.size();
    if (part[0] == '[') {
      if (!cur.IsSequence()) return fmt::format("'{}' is not a list, so it has no entry {}", walked, part);
      const std::size_t index = part == "[size]" ? cur.size() : std::stoul(part.substr(1, part.size() - 2));
      if (index > cur.size()) {
        return fmt::format("'{}' has {} entries: {} is past its end (use [{}] to append)", walked, cur.size(), part,
                           cur.size());
      }
      if (index == cur.size()) cur.push_back(YAML::Node(last ? YAML::NodeType::Null : YAML::NodeType::Map));
      walked += part;
      if (last) {
        cur[index] = value;
        return {};
      }
      YAML::Node next = cur[index];
      cur.reset(next);
    } else {
      if (!cur.IsMap() && !cur.IsNull()) return fmt::format("'{}' is a value, not a section with keys", walked);
      walked += (walked.empty() ? "" : ".") + part;
      if (last) {
        cur[part] = value;
        return {};
      }
      // A missing section is created: a list when an entry of it comes next ([0] or [size]).
      const bool list_next = parts[i + 1][0] == '[';
      if (!cur[part] || cur[part].IsNull()) cur[part] = YAML::Node(list_next ? YAML::NodeType::Sequence : YAML::NodeType::Map);
      YAML::Node next = cur[part];
      cur.reset(next);
    }
  }
  return {};
}

/// Canonical form of a path ("a.b[0].c") as the reader spells it, for matching locations.
std::string join_path(const std::vector<std::string>& parts) {
  std::string s;
  for (const auto& p : parts) {
    if (p[0] == '[') {
      s += p;
    } else {
      s += (s.empty() ? "" : ".") + p;
    }
  }
  return s;
}

}  // namespace

/// The 1-based line of a document start marker ('---' at column 0) that follows content, i.e. where a
/// second document begins; 0 when there is none. A text scan, linear in the size: yaml-cpp's LoadAll
/// can take unbounded time on hostile input (the fuzzer found one).
static int second_document_line(const std::string& text) {
  bool content = false;
  int line_no = 0;
  std::size_t at = 0;
  while (at <= text.size()) {
    const std::size_t end = std::min(text.find('\n', at), text.size());
    const std::string_view line(text.data() + at, end - at);
    ++line_no;
    const bool marker = line.starts_with("---") &&
                        (line.size() == 3 || line[3] == ' ' || line[3] == '\t' || line[3] == '\r');
    if (marker && content) return line_no;
    const std::size_t first = line.find_first_not_of(" \t\r");
    if (!marker && first != std::string_view::npos && line[first] != '#' && !(first == 0 && line[0] == '%')) content = true;
    if (end == text.size()) break;
    at = end + 1;
  }
  return 0;
}

Override parse_override(const std::string& argument) {
  const auto eq = argument.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw core::InputError(fmt::format("--set '{}': expected key.path=value, e.g. --set time.steps=20", argument));
  }
  Override o{trim(argument.substr(0, eq)), argument.substr(eq + 1), argument};
  if (trim(o.value).empty()) {
    throw core::InputError(fmt::format("--set '{}': no value after '='; give one (null removes an optional key)", argument));
  }
  if (split_path(o.path).empty()) {
    throw core::InputError(
        fmt::format("--set '{}': '{}' is not a key path (dotted keys, [N] for list entries, [size] to append one)", argument, o.path));
  }
  return o;
}

CaseConfig load_case(const CaseSource& source, const std::vector<Override>& overrides) {
  Diagnostics diagnostics(source.name);
  Context ctx;
  ctx.source_name = source.name;
  ctx.diagnostics = &diagnostics;

  YAML::Node root;
  try {
    root = YAML::Load(source.text);
  } catch (const YAML::Exception& e) {
    const std::string where = e.mark.is_null() ? source.name
                                               : fmt::format("{}:{}:{}", source.name, e.mark.line + 1, e.mark.column + 1);
    throw core::InputError(fmt::format("{}: not valid YAML: {}", where, e.msg));
  }
  if (const int line = second_document_line(source.text)) {
    throw core::InputError(fmt::format("{}:{}: a second YAML document begins here: a case file is one document; "
                                       "remove the '---' or split the file",
                                       source.name, line));
  }
  if (root.IsNull()) {
    if (overrides.empty()) throw core::InputError(fmt::format("{}: the case file is empty", source.name));
    root = YAML::Node(YAML::NodeType::Map);
  }
  if (!root.IsMap()) {
    throw core::InputError(fmt::format("{}: the top level of a case file must be a mapping of sections "
                                       "(case:, time:, ...), not {}",
                                       source.name, describe_node(root)));
  }

  for (const Override& o : overrides) {
    YAML::Node value;
    try {
      value = YAML::Load(o.value);
    } catch (const YAML::Exception& e) {
      diagnostics.error_at("--set " + o.text, fmt::format("the value '{}' is not valid YAML: {}", o.value, e.msg));
      continue;
    }
    if (second_document_line(o.value) != 0) {
      diagnostics.error_at("--set " + o.text, fmt::format("the value '{}' holds a second YAML document ('---'): a "
                                                          "value is one document",
                                                          o.value));
      continue;
    }
    const auto parts = split_path(o.path);
    if (const std::string bad = apply_override(root, parts, value); !bad.empty()) {
      diagnostics.error_at("--set " + o.text, bad);
      continue;
    }
    ctx.overridden[join_path(parts)] = "--set " + o.text;
  }

  CaseConfig config;
  Reader reader(root, "", ctx, YAML::Mark::null_mark());
  config.fields(reader);
  reader.finish();
  if (diagnostics.empty()) validate(config, diagnostics);
  diagnostics.throw_if_any();
  return config;
}

std::string case_name_in(const std::string& text) {
  try {
    const YAML::Node root = YAML::Load(text);
    if (root.IsMap() && root["case"] && root["case"].IsMap() && root["case"]["name"] && root["case"]["name"].IsScalar())
      return root["case"]["name"].as<std::string>();
  } catch (const YAML::Exception&) {
  }
  return "";
}

namespace {

void compare_nodes(const YAML::Node& a, const YAML::Node& b, const std::string& path, std::vector<std::string>& out,
                   const std::vector<std::string>& ignore, std::size_t limit) {
  if (out.size() >= limit) return;
  if (a.IsMap() && b.IsMap()) {
    for (const auto& kv : a) {
      const std::string key = kv.first.as<std::string>();
      if (std::find(ignore.begin(), ignore.end(), key) != ignore.end()) continue;
      if (b[key]) compare_nodes(kv.second, b[key], path + "." + key, out, ignore, limit);
    }
  } else if (a.IsSequence() && b.IsSequence()) {
    if (a.size() != b.size()) {
      out.push_back(fmt::format("{} ({} against {} entries)", path, a.size(), b.size()));
      return;
    }
    for (std::size_t i = 0; i < a.size(); ++i) compare_nodes(a[i], b[i], fmt::format("{}[{}]", path, i), out, ignore, limit);
  } else if (a.IsScalar() && b.IsScalar()) {
    if (a.Scalar() != b.Scalar()) out.push_back(fmt::format("{} ({} against {})", path, a.Scalar(), b.Scalar()));
  } else if (a.Type() != b.Type()) {
    out.push_back(path);
  }
}

}  // namespace

std::vector<std::string> differing_keys(const std::string& a, const std::string& b,
                                        const std::vector<std::string>& sections,
                                        const std::vector<std::string>& ignore, std::size_t limit) {
  std::vector<std::string> out;
  try {
    const YAML::Node x = YAML::Load(a), y = YAML::Load(b);
    if (!x.IsMap() || !y.IsMap()) return out;
    for (const auto& s : sections) {
      if (x[s] && y[s]) compare_nodes(x[s], y[s], s, out, ignore, limit);
      else if (bool(x[s]) != bool(y[s])) out.push_back(s + (x[s] ? " (only in the snapshot's case)" : " (only in this case)"));
    }
  } catch (const YAML::Exception&) {
  }
  return out;
}

}  // namespace freeflight::config
