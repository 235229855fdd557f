// libFuzzer entry: any bytes as a case file, and as a --set argument applied to a valid case.
// The loader may refuse them (core::InputError), never crash, hang or leak.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "freeflight/config/loader.hpp"
#include "freeflight/core/error.hpp"

using namespace freeflight;

namespace {
const char* kValid = R"(case: {name: f, type: rigid_body}
flier: {mass: 1.0e-6, inertia: [1.0e-13, 2.0e-13, 3.0e-13]}
dynamics: {aerodynamics: none}
time: {dt: 1.0e-4, end: 1.0e-2}
)";
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  std::string resolved;
  try {
    const config::CaseSource source{"fuzz.yaml", text};
    config::check_case_text(source);
    resolved = config::to_yaml(config::load_case(source, {}));
  } catch (const core::InputError&) {
  }
  if (!resolved.empty()) {
    // What loads must write back to text that loads again, to the same case: a refusal or a change
    // here is a bug of the writer or the reader (trap, so libFuzzer keeps the input).
    std::string again;
    try {
      again = config::to_yaml(config::load_case(config::CaseSource{"resolved", resolved}, {}));
    } catch (const core::InputError& e) {
      std::fprintf(stderr, "the resolved case does not load again: %s\n%s\n", e.what(), resolved.c_str());
      std::abort();
    }
    if (again != resolved) {
      std::fprintf(stderr, "the resolved case changes on reloading:\n%s\n---\n%s\n", resolved.c_str(), again.c_str());
      std::abort();
    }
  }
  try {
    const auto line_end = text.find('\n');
    const config::Override o = config::parse_override(text.substr(0, line_end));
    (void)config::load_case(config::CaseSource{"valid.yaml", kValid}, {o});
  } catch (const core::InputError&) {
  }
  return 0;
}
