// CaseConfig -> YAML (the resolved case) and -> Markdown (the key reference), from the same
// `fields` lists the reader uses, so the three cannot drift apart.
#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include "freeflight/config/loader.hpp"
#include "freeflight/core/text.hpp"
#include "traits.hpp"

namespace freeflight::config {
namespace {

using detail::is_array;
using detail::is_optional;
using detail::is_vector;
using detail::Section;
using detail::type_name;

template <class T>
void emit(YAML::Emitter& out, const T& value);

class Writer {
 public:
  explicit Writer(YAML::Emitter& out) : m_out(out) {}
  template <class T>
  void operator()(std::string_view key, T& value, std::string_view unit, const Rule&, std::string_view) {
    // An absent optional section is left out; an unset optional value is written as ~ (explicitly unset).
    if constexpr (is_optional<T>::value && Section<detail::unwrap_optional_t<T>>) {
      if (!value) return;
    }
    m_out << YAML::Key << std::string(key) << YAML::Value;
    emit(m_out, value);
    constexpr bool scalar_like = !Section<detail::unwrap_optional_t<T>>;
    if (scalar_like && !unit.empty()) m_out << YAML::Comment(std::string(unit));
  }

 private:
  YAML::Emitter& m_out;
};

template <class T>
void emit(YAML::Emitter& out, const T& value) {
  if constexpr (is_optional<T>::value) {
    if (value) {
      emit(out, *value);
    } else {
      out << YAML::Null;
    }
  } else if constexpr (Section<T>) {
    out << YAML::BeginMap;
    T copy = value;
    Writer w(out);
    copy.fields(w);
    out << YAML::EndMap;
  } else if constexpr (is_vector<T>::value || is_array<T>::value) {
    using U = detail::element_t<T>;
    if (!Section<U> || value.empty()) out << YAML::Flow;
    out << YAML::BeginSeq;
    for (const auto& v : value) emit(out, v);
    out << YAML::EndSeq;
  } else if constexpr (std::is_same_v<T, bool>) {
    out << YAML::TrueFalseBool << value;
  } else if constexpr (std::is_floating_point_v<T>) {
    out << core::format_double(value);
  } else if constexpr (std::is_integral_v<T>) {
    out << static_cast<long long>(value);
  } else {
    out << value;
  }
}

// ---- Markdown reference ---------------------------------------------------------------------------

template <class T>
std::string default_text(const T& value) {
  if constexpr (is_optional<T>::value) {
    return value ? default_text(*value) : "unset";
  } else if constexpr (is_vector<T>::value || is_array<T>::value) {
    std::vector<std::string> parts;
    for (const auto& v : value) parts.push_back(default_text(v));
    return "[" + fmt::format("{}", fmt::join(parts, ", ")) + "]";
  } else if constexpr (std::is_same_v<T, bool>) {
    return value ? "true" : "false";
  } else if constexpr (std::is_floating_point_v<T>) {
    return core::format_double(value);
  } else if constexpr (std::is_integral_v<T>) {
    return std::to_string(value);
  } else {
    return value.empty() ? "(empty)" : value;
  }
}

std::string cell(std::string_view text) {
  std::string s(text);
  for (std::size_t p = 0; (p = s.find('|', p)) != std::string::npos; p += 2) s.replace(p, 1, "\\|");
  return s;
}

class DocWriter {
 public:
  DocWriter(std::string prefix, std::string& out) : m_prefix(std::move(prefix)), m_out(out) {}
  template <class T>
  void operator()(std::string_view key, T& value, std::string_view unit, const Rule& given, std::string_view meaning) {
    const Rule rule = detail::effective_rule<T>(given);
    const std::string path = m_prefix.empty() ? std::string(key) : m_prefix + "." + std::string(key);
    using Inner = detail::unwrap_optional_t<T>;
    std::string dflt;
    if constexpr (Section<Inner>) {
      dflt = is_optional<T>::value ? "absent" : "see below";
    } else if constexpr (is_vector<Inner>::value && Section<detail::element_t<Inner>>) {
      dflt = value.empty() ? "[]" : fmt::format("{} entries", value.size());
    } else {
      dflt = default_text(value);
    }
    if (rule.required) dflt = "**required**";
    m_out += fmt::format("| `{}` | {} | {} | {} | {} | {} |\n", path, type_name<T>(), unit.empty() ? "-" : cell(unit),
                         cell(dflt), rule.describe().empty() ? "-" : cell(rule.describe()), cell(meaning));
    if constexpr (Section<Inner>) {
      Inner copy{};
      if constexpr (is_optional<T>::value) {
        if (value) copy = *value;
      } else {
        copy = value;
      }
      DocWriter inner(path, m_out);
      copy.fields(inner);
    } else if constexpr (is_vector<Inner>::value) {
      using U = detail::element_t<Inner>;
      if constexpr (Section<U>) {
        U element{};
        DocWriter inner(path + "[]", m_out);
        element.fields(inner);
      }
    }
  }

 private:
  std::string m_prefix;
  std::string& m_out;
};

/// Splits the top level into one table per section.
class TopDocWriter {
 public:
  explicit TopDocWriter(std::string& out) : m_out(out) {}
  template <class T>
  void operator()(std::string_view key, T& value, std::string_view unit, const Rule& rule, std::string_view meaning) {
    m_out += fmt::format("\n## `{}`\n\n{}\n\n", key, meaning);
    m_out += "| key | type | unit | default | allowed | meaning |\n|---|---|---|---|---|---|\n";
    DocWriter inner("", m_out);
    inner(key, value, unit, rule, meaning);
  }

 private:
  std::string& m_out;
};

}  // namespace

std::string to_yaml(const CaseConfig& config) {
  YAML::Emitter out;
  out.SetIndent(2);
  emit(out, config);
  return std::string(out.c_str()) + "\n";
}

std::string case_reference_markdown() {
  std::string out =
      "# Case file reference\n\n"
      "<!-- Generated by `freeflight --print-case-reference`; a test checks that this file is current. -->\n\n"
      "Every key a case file may hold. Keys are strict: an unknown key is an error naming the file, line,\n"
      "column and the nearest valid key. Any key can be overridden from the command line with\n"
      "`--set key.path=value` (YAML syntax for the value; `[N]` selects a list entry, `[size]` appends one).\n"
      "The run writes every value it used, defaults filled in, to `OUTPUT/case.resolved.yaml`.\n\n"
      "Units: SI for `flier` and `rigid_body` cases. `flow` cases are non-dimensional (unit reference length,\n"
      "velocity and density; nu = 1/Re). `L_ref` is the reference length (the mean chord for a flier),\n"
      "`u_ref` the reference velocity, `t_ref = L_ref / u_ref`, `T` the wingbeat period, `L_w` the wing length.\n"
      "\"unset\" marks an optional key with no default; \"absent\" an optional section.\n";
  CaseConfig defaults;
  TopDocWriter top(out);
  defaults.fields(top);
  return out;
}

Override string_override(const std::string& path, const std::string& value, const std::string& text) {
  YAML::Emitter e;
  e << YAML::DoubleQuoted << value;
  return {path, e.c_str(), text};
}

}  // namespace freeflight::config
