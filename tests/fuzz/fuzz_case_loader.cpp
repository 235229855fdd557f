// libFuzzer entry: any bytes as a case file, and as a --set argument applied to a valid case.
// The loader may refuse them (core::InputError), never crash, hang or leak.
#include <cstddef>
#include <cstdint>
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
  try {
    const config::CaseSource source{"fuzz.yaml", text};
    config::check_case_text(source);
    const config::CaseConfig c = config::load_case(source, {});
    // What loads must write back to text that loads again.
    (void)config::load_case(config::CaseSource{"resolved", config::to_yaml(c)}, {});
  } catch (const core::InputError&) {
  }
  try {
    const auto line_end = text.find('\n');
    const config::Override o = config::parse_override(text.substr(0, line_end));
    (void)config::load_case(config::CaseSource{"valid.yaml", kValid}, {o});
  } catch (const core::InputError&) {
  }
  return 0;
}
