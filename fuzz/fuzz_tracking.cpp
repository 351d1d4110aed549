// libFuzzer target: bytes -> ricimaf::io::parse_tracking and ricimaf::io::parse_reference_csv, as
// the CLI reads a tracking file and a samples reference CSV (the same bytes through both). A return
// or an io::InputError with a proper message is the expected outcome; a failed check (abort), any
// other exception, a crash, a sanitizer report, a leak or a hang is a finding. See docs/reliability.md.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "loader_checks.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, std::size_t size) {
  const std::string problem =
      ricimaf::fuzz::check_tracking(std::string(reinterpret_cast<const char *>(data), size));
  if (!problem.empty()) {
    std::fprintf(stderr, "fuzz_tracking: %s\n", problem.c_str());
    std::abort();
  }
  return 0;
}
