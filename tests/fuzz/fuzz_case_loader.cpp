// libFuzzer entry: any bytes as a case file, and as a --set argument applied to two valid cases (a
// rigid body, and a flow case with a grid and time section, whose derived quantities -- step counts,
// points, memory -- are computed too). The loader may refuse them (core::InputError), never crash,
// hang, overflow (UBSan) or leak.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "freeflight/config/derived.hpp"
#include "freeflight/config/loader.hpp"
#include "freeflight/core/error.hpp"

using namespace freeflight;

namespace {
const char* kValid = R"(case: {name: f, type: rigid_body}
flier: {mass: 1.0e-6, inertia: [1.0e-13, 2.0e-13, 3.0e-13]}
dynamics: {aerodynamics: none}
time: {dt: 1.0e-4, end: 1.0e-2}
)";
const char* kValidFlow = R"(case: {name: g, type: flow}
fluid: {reynolds: 20}
time: {dt: 0.05, end: 1.0}
flow: {max_subiterations: 5}
output: {snapshots: {every_steps: 4}}
grid:
  blocks:
    - name: box
      generator: cartesian
      dims: [9, 9, 3]
      cartesian: {extent_min: [0, 0, 0], extent_max: [1, 1, 0.25]}
      boundaries:
        imin: {type: periodic}
        imax: {type: periodic}
        jmin: {type: periodic}
        jmax: {type: periodic}
        kmin: {type: periodic}
        kmax: {type: periodic}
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
  try {
    const auto line_end = text.find('\n');
    const config::Override o = config::parse_override(text.substr(0, line_end));
    (void)config::derive(config::load_case(config::CaseSource{"flow.yaml", kValidFlow}, {o}));
  } catch (const core::InputError&) {
  }
  return 0;
}
