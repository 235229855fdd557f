// The edge where YAML becomes a validated CaseConfig, and back (resolved case, key reference).
#pragma once

#include <string>
#include <vector>

#include "freeflight/config/case_config.hpp"
#include "freeflight/config/diagnostics.hpp"

namespace freeflight::config {

/// One `--set key.path=value` from the command line; value in YAML syntax.
struct Override {
  std::string path;   ///< e.g. "time.steps" or "grid.blocks[0].dims"
  std::string value;  ///< e.g. "20" or "[61, 69, 53]"
  std::string text;   ///< the argument as given, for messages
};

/// Splits "key.path=value"; throws core::InputError naming the argument when malformed.
Override parse_override(const std::string& argument);

/// An override that sets `path` to the text `value` as a YAML string (quoted: any characters).
Override string_override(const std::string& path, const std::string& value, const std::string& text);

/// A case file's text and the name used in messages.
struct CaseSource {
  std::string name;  ///< file path as given
  std::string text;  ///< its bytes
};

/// Reads a case file, refusing what cannot be one (missing, a directory, unreadable, empty, binary,
/// huge) with core::InputError naming the file and the problem.
CaseSource read_case_file(const std::string& path);

/// Refuses text that cannot be a case file (blank, NUL bytes, not UTF-8) with core::InputError.
void check_case_text(const CaseSource& source);

/// Parses `source` strictly, applies `overrides`, fills defaults and validates, collecting every
/// problem; throws core::InputError with all of them (file:line:column, key path, rule, suggestion).
CaseConfig load_case(const CaseSource& source, const std::vector<Override>& overrides);

/// Cross-field checks and derived defaults (output folder, default sections). Called by load_case.
void validate(CaseConfig& config, Diagnostics& diagnostics);

/// The case with every value, defaults filled in, as YAML that load_case reads back to the same case.
std::string to_yaml(const CaseConfig& config);

/// Markdown reference of every key: meaning, type, unit, default, allowed values (docs/case-reference.md).
std::string case_reference_markdown();

/// The `case.name` of a case text (a run's case.resolved.yaml), or "" when it has none or is no YAML.
std::string case_name_in(const std::string& text);

/// Where two case texts (resolved cases) differ inside the top-level `sections`: the dotted paths of
/// differing values (at most `limit`), comparing only the keys both hold (and none named in `ignore`),
/// lists entry by entry. Empty when they agree or a text is no YAML mapping.
std::vector<std::string> differing_keys(const std::string& a, const std::string& b,
                                        const std::vector<std::string>& sections,
                                        const std::vector<std::string>& ignore = {}, std::size_t limit = 4);

}  // namespace freeflight::config
