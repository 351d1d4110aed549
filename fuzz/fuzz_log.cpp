// libFuzzer target: bytes -> ricimaf::io::parse_csv_table, as the CSV of a logged run is read (the
// identification's logs, issue #24), with two callers' rules (fuzz/loader_checks.hpp, check_log). A
// return or an io::InputError with a proper message is the expected outcome; a failed check (abort),
// any other exception, a crash, a sanitizer report, a leak or a hang is a finding. See
// docs/reliability.md.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "loader_checks.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, std::size_t size) {
  const std::string problem =
      ricimaf::fuzz::check_log(std::string(reinterpret_cast<const char *>(data), size));
  if (!problem.empty()) {
    std::fprintf(stderr, "fuzz_log: %s\n", problem.c_str());
    std::abort();
  }
  return 0;
}
