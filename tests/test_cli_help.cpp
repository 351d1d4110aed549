// ricimaf-sim's --help against the commands' descriptions (ricimaf/commands/command.hpp): every
// subcommand is listed with its one-line help, and its --help lists each option of the command
// line with its flags, placeholder, default (where shown), REQUIRED (input files) and help text,
// and no option besides them.
#include <catch2/catch.hpp>

#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "ricimaf/commands/drive.hpp"
#include "ricimaf/commands/identify.hpp"
#include "ricimaf/commands/inverse.hpp"
#include "ricimaf/commands/simulate.hpp"
#include "ricimaf/commands/track.hpp"

namespace {

using ricimaf::commands::CommandInfo;
using ricimaf::commands::OptionInfo;
using ricimaf::commands::OptionKind;

const std::string kExe = RICIMAF_SIM_EXE;
const std::string kTmp = RICIMAF_CLI_TMP;

/// Standard output of ricimaf-sim with `args` (its exit status must be 0).
std::string help_of(const std::string &args) {
  const std::string out = kTmp + "/help.out";
  const int status = std::system(("'" + kExe + "' " + args + " >'" + out + "' 2>/dev/null").c_str());
  REQUIRE(WIFEXITED(status));
  REQUIRE(WEXITSTATUS(status) == 0);
  std::ifstream in(out);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<std::string> lines_of(const std::string &text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);)
    lines.push_back(l);
  return lines;
}

/// The default as --help shows it (CLI11 writes the bound value with operator<<).
std::string shown_default(const OptionInfo &o) {
  std::ostringstream s;
  if (o.kind == OptionKind::Choice) return o.default_text;
  if (o.kind == OptionKind::Integer)
    s << long(o.default_value);
  else if (o.kind == OptionKind::Count)
    s << int(o.default_value);
  else
    s << o.default_value;
  return s.str();
}

/// The names CLI11 shows for `flags` ("--output,-o" -> "-o,--output": short names first).
std::string shown_flags(const std::string &flags) {
  std::vector<std::string> shorts, longs;
  std::istringstream in(flags);
  for (std::string f; std::getline(in, f, ',');)
    (f.rfind("--", 0) == 0 ? longs : shorts).push_back(f);
  std::string out;
  for (const auto *group : {&shorts, &longs})
    for (const std::string &f : *group)
      out += (out.empty() ? "" : ",") + f;
  return out;
}

const std::vector<const CommandInfo *> kCommands = {
    &ricimaf::commands::simulate_command(), &ricimaf::commands::inverse_command(),
    &ricimaf::commands::drive_command(),    &ricimaf::commands::pullout_command(),
    &ricimaf::commands::track_command(),    &ricimaf::commands::identify_command()};

} // namespace

TEST_CASE("the top-level --help lists every described command with its help line") {
  const std::string top = help_of("--help");
  for (const CommandInfo *c : kCommands) {
    INFO(c->name);
    bool found = false;
    for (const std::string &line : lines_of(top))
      found = found || (line.find("  " + c->name + " ") == 0 && line.find(c->help) != std::string::npos);
    CHECK(found);
  }
}

TEST_CASE("each command's --help lists each option of its description, with its default") {
  for (const CommandInfo *c : kCommands) {
    const std::vector<std::string> lines = lines_of(help_of(c->name + " --help"));
    REQUIRE_FALSE(lines.empty());
    CHECK(lines[0] == c->help);
    std::size_t listed = 0, described = 0;
    for (const std::string &line : lines)
      listed += line.rfind("  -", 0) == 0 && line.rfind("  -h,--help", 0) != 0;
    for (const OptionInfo &o : c->options) {
      ++described;
      INFO(c->name << " " << o.flags);
      // the option's line, and the next one (CLI11 moves the help text there after a long name)
      std::size_t k = 0;
      const std::string head = "  " + shown_flags(o.flags);
      while (k < lines.size() && !(lines[k].rfind(head, 0) == 0 &&
                                   (lines[k].size() == head.size() || lines[k][head.size()] == ' ')))
        ++k;
      REQUIRE(k < lines.size());
      const std::string text = lines[k] + (k + 1 < lines.size() ? " " + lines[k + 1] : std::string());
      std::string usage = head; // "  --rtol R=1e-08", "  --integrator TEXT:{ida,rk}=ida"
      if (!o.type_name.empty()) usage += " " + o.type_name;
      if (o.kind == OptionKind::Choice) {
        usage += " TEXT:{";
        for (std::size_t j = 0; j < o.choices.size(); ++j)
          usage += (j ? "," : "") + o.choices[j];
        usage += "}";
      }
      if (o.show_default) usage += "=" + shown_default(o);
      if (o.required) usage += " REQUIRED";
      CHECK(text.rfind(usage + " ", 0) == 0);
      CHECK(text.find(o.help) != std::string::npos);
    }
    CHECK(listed == described); // no option on the command line that the description lacks (or the reverse)
  }
}
