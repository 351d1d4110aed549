// docs/files.md against the loaders: each table's keys are the keys the loader knows (read from its
// own "the keys of ... are" messages; the parameter file's generated from the loader's own slots,
// io::detail::param_slots, the lists validate() uses), each documented default is what the loader
// gives a file that leaves the key out, each "required" key is refused when missing, and the rows
// of controller.gains are the outer-loop registry's (tracking/outer_loops.hpp), generated here.
// The parameter table's units are those of docs/model.md's tables.
#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <ricimaf/io/schema.hpp>
#include <ricimaf/io/experiments_yaml.hpp>
#include <ricimaf/io/path_yaml.hpp>
#include <ricimaf/io/params_yaml.hpp>
#include <ricimaf/io/scenario_yaml.hpp>
#include <ricimaf/io/tracking_yaml.hpp>

using namespace ricimaf;

namespace {

struct Row {
  std::string key, applies, type, unit, range, fallback;
};

std::string read_doc(const std::string &name) {
  std::ifstream in(std::string(RICIMAF_SOURCE_DIR) + "/docs/" + name);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string page() {
  return read_doc("files.md");
}

std::string trim(const std::string &s) {
  const std::size_t a = s.find_first_not_of(' '), b = s.find_last_not_of(' ');
  return a == std::string::npos ? std::string() : s.substr(a, b - a + 1);
}

/// The key rows of the section `## <title>` (up to the next `## `).
std::vector<Row> rows_of(const std::string &title) {
  const std::string text = page();
  const std::size_t start = text.find("## " + title);
  REQUIRE(start != std::string::npos);
  const std::size_t end = text.find("\n## ", start + 3);
  std::istringstream in(text.substr(start, end == std::string::npos ? std::string::npos : end - start));
  std::vector<Row> rows;
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("| `", 0) != 0) continue;
    std::vector<std::string> cells;
    std::size_t a = 1;
    for (std::size_t b; (b = line.find('|', a)) != std::string::npos; a = b + 1)
      cells.push_back(trim(line.substr(a, b - a)));
    REQUIRE(cells.size() == 6);
    rows.push_back(
        {cells[0].substr(1, cells[0].size() - 2), cells[1], cells[2], cells[3], cells[4], cells[5]});
  }
  return rows;
}

std::string error_of(const std::function<void()> &f) {
  try {
    f();
  } catch (const io::InputError &e) {
    return e.what();
  }
  return "no error";
}

/// The keys a loader's message lists after `marker` ("the keys of initial are "), annotations
/// such as " (circle)" dropped.
std::set<std::string> listed_keys(const std::string &message, const std::string &marker) {
  const std::size_t at = message.find(marker);
  INFO(message);
  REQUIRE(at != std::string::npos);
  std::set<std::string> keys;
  std::istringstream in(message.substr(at + marker.size()));
  std::string k;
  while (std::getline(in, k, ',')) {
    k = trim(k);
    keys.insert(k.substr(0, k.find(' ')));
  }
  return keys;
}

/// The documented keys under `prefix` (one level: "reference." gives kind, centre, ...).
std::set<std::string> documented(const std::vector<Row> &rows, const std::string &prefix) {
  std::set<std::string> keys;
  for (const Row &r : rows)
    if (r.key.rfind(prefix, 0) == 0) {
      const std::string rest = r.key.substr(prefix.size());
      if (rest.find('.') == std::string::npos) keys.insert(rest);
    }
  return keys;
}

const char *const kTracking = "duration: 1.0\noutput_step: 0.01\n"
                              "reference: {kind: circle, size: 1.0, rate: 0.3}\n"
                              "controller: {outer: kanayama}\n"
                              "drive: {kind: torque}\n";

/// kTracking with `line` replacing the line of its section (or added).
std::string tracking_with(const std::string &section, const std::string &line) {
  std::istringstream in(kTracking);
  std::string out, l;
  bool replaced = false;
  while (std::getline(in, l)) {
    if (l.rfind(section + ":", 0) == 0) {
      out += line + "\n";
      replaced = true;
    } else {
      out += l + "\n";
    }
  }
  return replaced ? out : out + line + "\n";
}

double number_of(const std::string &text) {
  if (text.rfind("none", 0) == 0) return std::numeric_limits<double>::infinity();
  return std::stod(text);
}

} // namespace

TEST_CASE("docs/files.md: the scenario and motion tables are the loaders' keys, with their defaults") {
  for (const bool motion : {false, true}) {
    const std::vector<Row> rows = rows_of(motion ? "Motion file" : "Scenario file");
    const auto parse = [motion](const std::string &text) {
      if (motion)
        io::parse_motion(text, "f.yaml");
      else
        io::parse_scenario(text, "f.yaml");
    };
    const std::string profile = motion ? "wheel_rates: [[0, 1, 1]]\n" : "torque: [[0, 0, 0]]\n";
    const std::string base = "duration: 1.0\noutput_step: 0.1\n" + profile;
    CHECK(documented(rows, "") ==
          listed_keys(error_of([&] { parse(base + "zz: 1\n"); }),
                      motion ? "the keys of a motion file are " : "the keys of a scenario file are "));
    CHECK(documented(rows, "initial.") ==
          listed_keys(error_of([&] { parse(base + "initial: {zz: 1}\n"); }), "the keys of initial are "));
    // the defaults: every initial value 0; the required keys refused when missing
    const io::Scenario s = motion ? io::Scenario{} : io::parse_scenario(base, "f.yaml");
    const io::Motion m = motion ? io::parse_motion(base, "f.yaml") : io::Motion{};
    for (const Row &r : rows) {
      INFO(r.key);
      if (r.key.rfind("initial.", 0) == 0) {
        CHECK(r.fallback == "0");
        CHECK((motion ? m.q0.norm() : s.q0.norm() + s.eta0.norm()) == 0.0);
      } else if (r.fallback == "required") {
        std::string without;
        std::istringstream in(base);
        for (std::string l; std::getline(in, l);)
          if (l.rfind(r.key + ":", 0) != 0) without += l + "\n";
        CHECK_THAT(error_of([&] { parse(without); }), Catch::Contains("missing required key(s): " + r.key));
      }
    }
  }
}

TEST_CASE("docs/files.md: the tracking table is the loader's keys, with its defaults") {
  const std::vector<Row> rows = rows_of("Tracking file");
  const auto parse = [](const std::string &text) { return io::parse_tracking(text, "t.yaml"); };
  CHECK(documented(rows, "") == listed_keys(error_of([&] { parse(std::string(kTracking) + "zz: 1\n"); }),
                                            "the keys of a tracking file are "));
  CHECK(documented(rows, "initial.") ==
        listed_keys(error_of([&] { parse(std::string(kTracking) + "initial: {zz: 1}\n"); }),
                    "the keys of initial are "));
  CHECK(documented(rows, "reference.") ==
        listed_keys(error_of([&] { parse(tracking_with("reference", "reference: {kind: circle, zz: 1}")); }),
                    "the keys of reference are "));
  CHECK(documented(rows, "controller.") ==
        listed_keys(
            error_of([&] { parse(tracking_with("controller", "controller: {outer: kanayama, zz: 1}")); }),
            "the keys of controller are "));
  CHECK(documented(rows, "drive.") ==
        listed_keys(error_of([&] { parse(tracking_with("drive", "drive: {kind: torque, zz: 1}")); }),
                    "the keys of drive are "));

  // The defaults: what the minimal file (which leaves every defaulted key out) loads as.
  const io::Tracking t = parse(kTracking);
  const std::map<std::string, std::function<std::string()>> loaded = {
      {"initial", [&] { return t.q0.norm() + t.eta0.norm() == 0.0 ? "all 0" : "not 0"; }},
      {"reference.centre",
       [&] {
         return "[" + io::detail::doc_number(t.circle.cx) + ", " + io::detail::doc_number(t.circle.cy) + "]";
       }},
      {"reference.start_phase", [&] { return io::detail::doc_number(t.circle.start_phase); }},
      {"reference.reverse", [&] { return std::string(t.reverse ? "true" : "false"); }},
      {"controller.gains", [&] { return std::string("the defaults below"); }}, // checked below
      {"controller.period", [&] { return io::detail::doc_number(t.controller.period); }},
      {"controller.max_wheel_rate",
       [&] { return std::string(std::isinf(t.controller.limits.max_rate) ? "none (no limit)" : "a limit"); }},
      {"controller.max_wheel_accel",
       [&] {
         return std::string(std::isinf(t.controller.limits.max_accel) ? "none (no limit)" : "a limit");
       }},
      {"controller.pose",
       [&] { return std::string(t.sensing.pose == tracking::PoseSensing::Odometry ? "odometry" : "other"); }},
      {"controller.encoder_counts", [&] { return std::to_string(t.sensing.counts_per_rev); }},
      {"controller.caster",
       [&] {
         return std::string(t.sensing.caster == tracking::CasterSensing::Tracked ? "tracked" : "other");
       }},
      {"controller.params",
       [&] { return std::string(t.controller_params_file.empty() ? "the robot's (`--params`)" : "a file"); }},
      {"drive.kv",
       [&] {
         return io::detail::doc_number(std::get<tracking::TorqueDriveSettingsTpl<double>>(t.drive).kv);
       }},
  };
  for (const Row &r : rows) {
    INFO(r.key << ": documented default " << r.fallback);
    if (r.key.rfind("controller.gains.", 0) == 0 || r.key.rfind("initial.", 0) == 0) continue;
    if (r.fallback == "required") {
      // a required key: the file without it is refused, naming it
      const std::string name = r.key.substr(r.key.find('.') + 1);
      const std::string section = r.key.substr(0, r.key.find('.'));
      std::string text;
      if (r.key.find('.') == std::string::npos) {
        std::istringstream in(kTracking);
        for (std::string l; std::getline(in, l);)
          if (l.rfind(r.key + ":", 0) != 0) text += l + "\n";
      } else if (r.key == "reference.file") {
        text = tracking_with("reference", "reference: {kind: samples}");
      } else {
        const std::map<std::string, std::string> without = {
            {"reference.kind", "reference: {size: 1.0, rate: 0.3}"},
            {"reference.size", "reference: {kind: circle, rate: 0.3}"},
            {"reference.rate", "reference: {kind: circle, size: 1.0}"},
            {"controller.outer", "controller: {period: 0.001}"},
            {"drive.kind", "drive: {kv: 50.0}"}};
        REQUIRE(without.count(r.key) == 1);
        text = tracking_with(section, without.at(r.key));
      }
      const std::string e = error_of([&] { parse(text); });
      CHECK((e.find(r.key) != std::string::npos || e.find(section + " has no " + name) != std::string::npos ||
             e.find(section + " has no outer loop") != std::string::npos));
      CHECK(e != "no error");
    } else {
      REQUIRE(loaded.count(r.key) == 1);
      CHECK(loaded.at(r.key)() == r.fallback);
    }
  }
  for (const Row &r : rows)
    if (r.key.rfind("initial.", 0) == 0) CHECK(r.fallback == "0");
}

TEST_CASE("docs/files.md: the gains table is the outer-loop registry's, defaults as loaded") {
  using Loops = tracking::OuterLoopSettingsTpl<double>;
  const std::vector<std::string> generated = io::detail::choice_table_rows<Loops>("controller.gains.");
  const std::string text = page();
  std::string all;
  for (const std::string &row : generated)
    all += row + "\n";
  INFO("the rows the registry gives (paste them into docs/files.md):\n" << all);
  for (const std::string &row : generated)
    CHECK(text.find(row + "\n") != std::string::npos);
  std::size_t documented_rows = 0;
  for (const Row &r : rows_of("Tracking file"))
    documented_rows += r.key.rfind("controller.gains.", 0) == 0 ? 1 : 0;
  CHECK(documented_rows == generated.size());
  // the word lists of the outer loops and the drives are the registries'
  for (const Row &r : rows_of("Tracking file")) {
    if (r.key == "controller.outer")
      CHECK(r.range == io::detail::join_words(io::detail::choice_words<Loops>(), ", "));
    if (r.key == "drive.kind")
      CHECK(r.range ==
            io::detail::join_words(io::detail::choice_words<tracking::DriveSettingsTpl<double>>(), ", "));
  }
  // and what a file without gains loads is the table's default, for every loop
  for (const std::string &word : io::detail::choice_words<Loops>()) {
    const io::Tracking t =
        io::parse_tracking(tracking_with("controller", "controller: {outer: " + word + "}"), "t.yaml");
    tracking::visit_choice(t.controller.outer, [&](const auto &loop) {
      std::decay_t<decltype(loop)>::for_each_setting(loop, [&](const tracking::Setting &s, double value) {
        bool found = false;
        for (const Row &r : rows_of("Tracking file"))
          if (r.key == std::string("controller.gains.") + s.name && r.applies == word) {
            found = true;
            CHECK(number_of(r.fallback) == value);
          }
        INFO(word << " " << s.name);
        CHECK(found);
      });
    });
  }
}

TEST_CASE("docs/files.md: the experiments table is the loader's keys, required as documented") {
  const std::vector<Row> rows = rows_of("Experiments file");
  const std::string top = error_of([] { io::parse_experiments("colour: 1\n", "e.yaml", ""); });
  CHECK(documented(rows, "") == listed_keys(top, "the keys of an experiments file are "));
  const std::string entry = error_of([] {
    io::parse_experiments("fit: [inertia.chassis_mass]\nexperiments:\n  - {colour: 1}\n", "e.yaml", "");
  });
  CHECK(documented(rows, "experiments[i].") == listed_keys(entry, "the keys of an experiment are "));
  // the keys documented as required, in table order, are those the loader names when all are missing
  std::string top_required, entry_required;
  for (const Row &r : rows) {
    if (r.fallback != "required") continue;
    std::string &list = r.key.rfind("experiments[i].", 0) == 0 ? entry_required : top_required;
    list += (list.empty() ? "" : ", ") +
            r.key.substr(r.key.rfind('.') == std::string::npos ? 0 : r.key.rfind('.') + 1);
  }
  CHECK(error_of([] {
          io::parse_experiments("bounds: {}\n", "e.yaml", "");
        }).find("missing required key(s): " + top_required + " (") != std::string::npos);
  CHECK(error_of([] {
          io::parse_experiments("fit: [inertia.chassis_mass]\nexperiments:\n  - {holdout: false}\n", "e.yaml",
                                "");
        }).find("lacks the required key(s) " + entry_required + " (") != std::string::npos);
}

TEST_CASE("docs/files.md: the path table is the loader's keys, required and defaulted as documented") {
  const std::vector<Row> rows = rows_of("Planning: plan (path file)");
  const std::string top = error_of([] { io::parse_path("colour: 1\n", "p.yaml"); });
  CHECK(documented(rows, "") == listed_keys(top, "the keys of a path file are "));
  const std::string ref = "reference: {kind: circle, size: 1.0, rate: 0.3}\n";
  const std::string lim = error_of([&] { io::parse_path(ref + "limits: {colour: 1}\n", "p.yaml"); });
  CHECK(documented(rows, "limits.") == listed_keys(lim, "the keys of limits are "));
  std::string top_required, limits_required;
  for (const Row &r : rows) {
    if (r.fallback != "required") continue;
    std::string &list = r.key.rfind("limits.", 0) == 0 ? limits_required : top_required;
    list += (list.empty() ? "" : ", ") +
            r.key.substr(r.key.rfind('.') == std::string::npos ? 0 : r.key.rfind('.') + 1);
  }
  CHECK(error_of([] {
          io::parse_path("laps: 1\n", "p.yaml");
        }).find("missing required key(s): " + top_required + " (") != std::string::npos);
  CHECK(error_of([&] {
          io::parse_path(ref + "limits: {}\n", "p.yaml");
        }).find("limits misses " + limits_required + " (") != std::string::npos);
  // laps' default is what a file without it loads
  for (const Row &r : rows)
    if (r.key == "laps")
      CHECK(io::parse_path(
                ref + "limits: {max_wheel_rate: 25, max_wheel_accel: 100, torque_reserve: 0.3, grip_reserve: "
                      "0.2}\n",
                "p.yaml")
                .laps == number_of(r.fallback));
}

namespace {

/// The unit cell after each backticked parameter key in docs/model.md's tables (sections 3, 13, 15).
std::map<std::string, std::string> model_units() {
  std::map<std::string, std::string> units;
  std::istringstream in(read_doc("model.md"));
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("|", 0) != 0) continue;
    std::vector<std::string> cells;
    std::size_t a = 1;
    for (std::size_t b; (b = line.find('|', a)) != std::string::npos; a = b + 1)
      cells.push_back(trim(line.substr(a, b - a)));
    for (std::size_t i = 0; i + 1 < cells.size() && i < 2; ++i) {
      const std::string &c = cells[i];
      if (c.size() > 2 && c.front() == '`' && c.back() == '`' && c.find('.') != std::string::npos) {
        units[c.substr(1, c.size() - 2)] = cells[i + 1];
        break;
      }
    }
  }
  return units;
}

const char *const kStepperSection =
    "stepper:\n  rotor_teeth: 50\n  holding_torque: 0.4\n  rated_current: 1.7\n"
    "  phase_resistance: 1.5\n  phase_inductance: 0.0028\n  detent_torque: 0.015\n"
    "  damping: 0.005\n  supply_voltage: 12\n";

} // namespace

TEST_CASE("docs/files.md: the parameter table is the loader's keys, ranges and defaults") {
  const std::vector<Row> rows = rows_of("Parameter file");
  Params p;
  Stepper st;
  const std::vector<io::detail::ParamSlot> slots = io::detail::param_slots(p, st);
  // the rows, in file order, are the loader's slots: key, type, range, required
  std::string generated;
  for (const io::detail::ParamSlot &slot : slots)
    generated += "| `" + slot.full + "` | " + (slot.section == "stepper" ? "with a stepper section" : "all") +
                 " | " +
                 (slot.driver    ? "word"
                  : slot.integer ? "integer"
                                 : "number") +
                 " | ... | " + io::detail::allowed_text(slot) + " | " +
                 (slot.required ? "required" : "(a default)") + " |\n";
  INFO("the loader's parameters (docs/files.md, \"Parameter file\", must list them so):\n" << generated);
  REQUIRE(rows.size() == slots.size());
  const std::map<std::string, std::string> units = model_units();
  for (std::size_t i = 0; i < slots.size(); ++i) {
    const io::detail::ParamSlot &slot = slots[i];
    const Row &r = rows[i];
    INFO(slot.full << " (row " << i + 1 << ": " << r.key << ")");
    CHECK(r.key == slot.full);
    CHECK(r.applies == (slot.section == "stepper" ? "with a stepper section" : "all"));
    CHECK(r.type == (slot.driver ? "word" : slot.integer ? "integer" : "number"));
    CHECK(r.range == io::detail::allowed_text(slot));
    CHECK((r.fallback == "required") == slot.required);
    // the unit is docs/model.md's for the same key
    REQUIRE(units.count(slot.full) == 1);
    CHECK(r.unit == units.at(slot.full));
  }

  // a required key is refused when missing, naming it; a defaulted key loads as documented
  std::string full;
  {
    std::ifstream in(std::string(RICIMAF_SOURCE_DIR) + "/data/params.yaml");
    std::stringstream ss;
    ss << in.rdbuf();
    full = ss.str();
  }
  REQUIRE(full.find("stepper:") != std::string::npos);
  const std::string robot_only = full.substr(0, full.find("stepper:"));
  // the RICIMAF file with only the required keys: every defaulted key left out
  const auto without = [](const std::string &text, const std::string &name) {
    std::istringstream in(text);
    std::string out;
    for (std::string l; std::getline(in, l);) {
      const std::size_t a = l.find_first_not_of(' ');
      if (a != std::string::npos && a > 0 && l.compare(a, name.size() + 1, name + ":") == 0) continue;
      out += l + "\n";
    }
    return out;
  };
  std::string minimal = robot_only;
  for (const char *k : {"rotor_inertia", "gear_ratio", "axle_viscous", "swivel_viscous", "ground_mu"})
    minimal = without(minimal, k);
  minimal += kStepperSection;
  const DriveParams loaded = io::parse_params(minimal, "p.yaml");
  REQUIRE(loaded.stepper.has_value());
  std::map<std::string, std::string> got;
  for_each_parameter(loaded.robot,
                     [&](const char *k, const double &v, Range) { got[k] = io::detail::doc_number(v); });
  for_each_stepper_parameter(*loaded.stepper, [&](const char *k, const auto &v, Range) {
    using V = std::decay_t<decltype(v)>;
    if constexpr (std::is_same<V, StepperDriver>::value)
      got[k] = driver_name(v);
    else
      got[k] = io::detail::doc_number(double(v));
  });
  for (const Row &r : rows) {
    INFO(r.key << ": documented default " << r.fallback);
    const std::string name = r.key.substr(r.key.find('.') + 1);
    if (r.fallback == "required") {
      const std::string text =
          r.key.rfind("stepper.", 0) == 0 ? robot_only + without(kStepperSection, name) : without(full, name);
      CHECK_THAT(error_of([&] { io::parse_params(text, "p.yaml"); }), Catch::Contains(r.key));
    } else if (r.key == "stepper.run_current") {
      CHECK(r.fallback == "`stepper.rated_current`");
      CHECK(loaded.stepper->run_current == loaded.stepper->rated_current);
    } else if (r.key == "stepper.voltage_gradient") {
      CHECK(r.fallback == "K_m = holding_torque / (sqrt(2) rated_current)");
      CHECK(loaded.stepper->voltage_gradient ==
            Approx(default_voltage_gradient(*loaded.stepper)).epsilon(1e-15));
    } else {
      CHECK(got.at(r.key) == r.fallback);
    }
  }
}
