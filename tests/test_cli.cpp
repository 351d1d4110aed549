// Tests of the ricimaf-sim command line, driving the built executable (RICIMAF_SIM_EXE) through
// the shell: exit codes, messages on standard error, the CSV on standard output.
#include <catch2/catch.hpp>

#include <fcntl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#if __has_include("reference_support.hpp")
#include "reference_support.hpp"
#define RICIMAF_HAVE_REFERENCE_SUPPORT 1
#endif

namespace {

const std::string kExe = RICIMAF_SIM_EXE;
const std::string kTmp = RICIMAF_CLI_TMP;
const std::string kSrc = RICIMAF_SOURCE_DIR;
const std::string kParams = kSrc + "/data/params.yaml";

struct Result {
  int code = -1;
  std::string out, err;
};

std::string slurp(const std::string &path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Writes `text` to kTmp/name and returns the path.
std::string write_file(const std::string &name, const std::string &text) {
  const std::string path = kTmp + "/" + name;
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

/// Runs ricimaf-sim with `args` (shell words), capturing exit code, stdout and stderr.
Result run(const std::string &args) {
  static int counter = 0;
  const std::string base = kTmp + "/run" + std::to_string(++counter);
  const std::string cmd = "'" + kExe + "' " + args + " >'" + base + ".out' 2>'" + base + ".err' </dev/null";
  const int status = std::system(cmd.c_str());
  Result r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(base + ".out");
  r.err = slurp(base + ".err");
  return r;
}

bool contains(const std::string &s, const std::string &part) {
  return s.find(part) != std::string::npos;
}

std::vector<std::string> lines_of(const std::string &text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  std::string l;
  while (std::getline(in, l))
    lines.push_back(l);
  return lines;
}

std::size_t fields(const std::string &line) {
  std::size_t n = 1;
  for (char c : line)
    n += c == ',';
  return n;
}

const std::string kScenario = "duration: 0.5\noutput_step: 0.1\ninitial:\n  sigma: 0.2\n"
                              "torque:\n  - [0.0, 0.01, 0.01]\n  - [0.3, 0.02, 0.0]\n";
const std::string kMotion = "duration: 0.5\noutput_step: 0.1\ninitial:\n  sigma: 0.2\n"
                            "wheel_rates:\n  - [0.0, 0.0, 0.0]\n  - [0.3, 5.0, 4.0]\n";

std::string simulate_args(const std::string &params, const std::string &scenario) {
  return "simulate --params '" + params + "' --scenario '" + scenario + "'";
}
std::string inverse_args(const std::string &params, const std::string &motion) {
  return "inverse --params '" + params + "' --motion '" + motion + "'";
}

/// A parameter file: data/params.yaml with the line of `name` replaced by `line`.
std::string params_with(const std::string &name, const std::string &line) {
  std::istringstream in(slurp(kParams));
  std::string out, l;
  bool done = false;
  while (std::getline(in, l)) {
    if (l.rfind("  " + name + ":", 0) == 0) {
      out += line + "\n";
      done = true;
    } else {
      out += l + "\n";
    }
  }
  REQUIRE(done);
  return out;
}

} // namespace

TEST_CASE("--help and --version exit 0") {
  Result r = run("--help");
  CHECK(r.code == 0);
  CHECK(contains(r.out, "simulate"));
  CHECK(contains(r.out, "inverse"));
  r = run("simulate --help");
  CHECK(r.code == 0);
  CHECK(contains(r.out, "--scenario"));
  CHECK(contains(r.out, "--rtol"));
  r = run("inverse --help");
  CHECK(r.code == 0);
  CHECK(contains(r.out, "--motion"));
  r = run("--version");
  CHECK(r.code == 0);
  CHECK(contains(r.out, "ricimaf-sim 0."));
}

TEST_CASE("a simulation runs: header, one row per output time, a summary on stderr") {
  const std::string scen = write_file("ok.scenario.yaml", kScenario);
  const Result r = run(simulate_args(kParams, scen));
  REQUIRE(r.code == 0);
  const std::vector<std::string> lines = lines_of(r.out);
  REQUIRE(lines.size() == 7); // header, t = 0, 0.1, ..., 0.5
  CHECK(lines[0].rfind("t,x,y,psi,", 0) == 0);
  CHECK(fields(lines[0]) == 29);
  for (std::size_t i = 1; i < lines.size(); ++i)
    CHECK(fields(lines[i]) == 29);
  CHECK(lines[1].rfind("0,", 0) == 0);
  CHECK(lines[6].rfind("0.5,", 0) == 0);
  CHECK(contains(r.err, "simulate: 6 rows"));
  CHECK(contains(r.err, "max constraint residual"));
  CHECK(contains(r.err, "power balance error"));
  CHECK(contains(r.err, "slip"));
  CHECK(contains(r.err, "lift"));
  CHECK_FALSE(contains(r.err, "\r")); // no progress: stderr is not a terminal here
}

TEST_CASE("--output writes the CSV to a file and --quiet silences stderr") {
  const std::string scen = write_file("ok2.scenario.yaml", kScenario);
  const std::string out = kTmp + "/out.csv";
  std::remove(out.c_str());
  const Result r = run(simulate_args(kParams, scen) + " --quiet --output '" + out + "'");
  REQUIRE(r.code == 0);
  CHECK(r.out.empty());
  CHECK(r.err.empty());
  CHECK(lines_of(slurp(out)).size() == 7);
}

TEST_CASE("--output replaces an existing longer file entirely (it is truncated, after the inputs are read)") {
  // RowSink opens an existing file without truncating it and truncates it in the writer thread
  // before the header: the result must be exactly the CSV, nothing of the old content after it.
  const std::string scen = write_file("ok3.scenario.yaml", kScenario);
  const std::string out = kTmp + "/out_long.csv";
  const std::string old_content(200000, 'x');
  write_file("out_long.csv", old_content);
  REQUIRE(slurp(out) == old_content);
  const Result r = run(simulate_args(kParams, scen) + " --quiet --output '" + out + "'");
  REQUIRE(r.code == 0);
  const Result to_stdout = run(simulate_args(kParams, scen) + " --quiet");
  REQUIRE(to_stdout.code == 0);
  CHECK(slurp(out) == to_stdout.out);
  // bad input leaves an existing output file as it was: the inputs are read before the output
  // is opened (this guards that order, which the deferred truncation must not change)
  write_file("out_long.csv", old_content);
  const std::string bad = write_file("bad3.scenario.yaml", "duration: 1\n");
  const Result rb = run(simulate_args(kParams, bad) + " --output '" + out + "'");
  CHECK(rb.code == 2);
  CHECK(slurp(out) == old_content);
}

TEST_CASE("--output to a FIFO waits for its reader and delivers every row") {
  // A FIFO is opened for writing as the shell's `>` opens it (the open waits for a reader), never
  // for update: a reader that comes 300 ms late still gets the whole CSV. (Opened read-write, the
  // process would hold a read end itself, not wait, and the rows would be lost with it.)
  const std::string scen = write_file("fifo.scenario.yaml", kScenario);
  const std::string fifo = kTmp + "/out.fifo";
  std::remove(fifo.c_str());
  REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
  std::atomic<bool> opened{false};
  std::string received;
  std::thread reader([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    const int fd = ::open(fifo.c_str(), O_RDONLY);
    opened = true;
    if (fd < 0) return;
    char buf[4096];
    for (ssize_t n; (n = ::read(fd, buf, sizeof buf)) > 0;)
      received.append(buf, std::size_t(n));
    ::close(fd);
  });
  const Result r = run(simulate_args(kParams, scen) + " --quiet --output '" + fifo + "'");
  // If ricimaf-sim has gone without waiting, the reader's open would wait for ever: a writer end
  // held here until it is through lets it return (and read nothing).
  const int hold = ::open(fifo.c_str(), O_RDWR | O_NONBLOCK);
  for (int i = 0; i < 500 && !opened; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  if (hold >= 0) ::close(hold);
  reader.join();
  std::remove(fifo.c_str());
  REQUIRE(r.code == 0);
  const Result to_stdout = run(simulate_args(kParams, scen) + " --quiet");
  REQUIRE(to_stdout.code == 0);
  CHECK(received == to_stdout.out);
}

TEST_CASE("an inverse run: header and rows; the torques it needs") {
  const std::string mot = write_file("ok.motion.yaml", kMotion);
  const Result r = run(inverse_args(kParams, mot));
  REQUIRE(r.code == 0);
  const std::vector<std::string> lines = lines_of(r.out);
  REQUIRE(lines.size() == 7);
  CHECK(contains(r.err, "inverse: 6 rows"));
  // Row t = 0: accelerating from rest, so tau_r (column 15) is positive.
  std::vector<std::string> cols;
  std::istringstream row(lines[1]);
  std::string c;
  while (std::getline(row, c, ','))
    cols.push_back(c);
  // data/params.yaml has a stepper: section, so after the 29 columns come the motors' torque
  // limits (docs/files.md, "inverse with a stepper: section"), and the summary the torque report
  REQUIRE(cols.size() == 31);
  CHECK(lines[0].size() > 30);
  CHECK(lines[0].substr(lines[0].size() - 30) == ",torque_limit_r,torque_limit_l");
  CHECK(std::strtod(cols[14].c_str(), nullptr) > 0.0);
  CHECK(contains(r.err, "more torque than the motors give (they would lose steps): none"));
  // the reference parameters have no stepper section: the 29 columns
  const Result plain = run(inverse_args(kSrc + "/tests/reference/params_default.yaml", mot));
  REQUIRE(plain.code == 0);
  CHECK(fields(lines_of(plain.out)[1]) == 29);
  CHECK_FALSE(contains(plain.err, "torque than the motors"));
}

TEST_CASE("missing files, malformed YAML and an unwritable output exit 2 with a message") {
  const std::string scen = write_file("ok3.scenario.yaml", kScenario);
  Result r = run(simulate_args(kTmp + "/no_such_params.yaml", scen));
  CHECK(r.code == 2);
  CHECK(contains(r.err, "no_such_params.yaml"));
  CHECK(r.out.empty());
  r = run(simulate_args(kParams, kTmp + "/no_such_scenario.yaml"));
  CHECK(r.code == 2);
  CHECK(contains(r.err, "no_such_scenario.yaml"));
  r = run(inverse_args(kParams, kTmp + "/no_such_motion.yaml"));
  CHECK(r.code == 2);
  CHECK(contains(r.err, "no_such_motion.yaml"));
  const std::string bad = write_file("malformed.yaml", "geometry:\n  wheel_radius: [0.04\n");
  r = run(simulate_args(bad, scen));
  CHECK(r.code == 2);
  CHECK(contains(r.err, "malformed.yaml"));
  CHECK(contains(r.err, "malformed YAML"));
  r = run(simulate_args(kParams, write_file("malformed_scen.yaml", "duration: {1\n")));
  CHECK(r.code == 2);
  CHECK(contains(r.err, "malformed YAML"));
  r = run(simulate_args(kParams, scen) + " --output '" + kTmp + "/no/such/dir/out.csv'");
  CHECK(r.code == 2);
  CHECK(contains(r.err, "output file"));
}

TEST_CASE("each kind of bad parameter exits 2 naming the key") {
  const std::string scen = write_file("ok4.scenario.yaml", kScenario);
  struct Case {
    std::string file, expect1, expect2;
  };
  const std::vector<Case> cases = {
      {params_with("wheel_radius", "  # gone"), "geometry.wheel_radius", "missing"},
      {params_with("wheel_radius", "  wheel_radius: -0.04"), "geometry.wheel_radius = -0.04", "> 0"},
      {params_with("wheel_mass", "  wheel_mass: -1"), "inertia.wheel_mass = -1", ">= 0"},
      {params_with("chassis_mass", "  chassis_mass: .nan"), "inertia.chassis_mass = .nan", "not finite"},
      {params_with("track_width", "  track_width: .inf"), "geometry.track_width = .inf", "not finite"},
      {params_with("track_width", "  track_width: wide"), "geometry.track_width = wide", "not a number"},
      {params_with("track_width", "  track_width: [0.2]"), "geometry.track_width", "sequence"},
      {params_with("gear_ratio", "  gear_ratio: 0"), "motor.gear_ratio = 0", "> 0"},
      {params_with("ground_mu", "  ground_mu: -0.5"), "friction.ground_mu = -0.5", ">= 0"},
      {params_with("ground_mu", "  ground_mu: 0.8\n  ground_nu: 1"), "friction.ground_nu", "unknown key"},
      {slurp(kParams) + "battery:\n  volts: 12\n", "battery", "unknown section"},
  };
  int i = 0;
  for (const Case &c : cases) {
    const std::string file = write_file("bad_params" + std::to_string(i++) + ".yaml", c.file);
    const Result r = run(simulate_args(file, scen));
    INFO(r.err);
    CHECK(r.code == 2);
    CHECK(contains(r.err, "bad_params"));
    CHECK(contains(r.err, c.expect1));
    CHECK(contains(r.err, c.expect2));
    CHECK(r.out.empty());
  }
  // The same loader serves `inverse`.
  const Result r = run(
      inverse_args(write_file("bad_params_inv.yaml", cases[1].file), write_file("ok4.motion.yaml", kMotion)));
  CHECK(r.code == 2);
  CHECK(contains(r.err, "geometry.wheel_radius"));
}

TEST_CASE("each kind of bad scenario exits 2 with a clear message") {
  const std::string tq = "torque:\n  - [0, 0.01, 0.01]\n";
  struct Case {
    std::string text, expect;
  };
  const std::vector<Case> cases = {
      {"output_step: 0.1\n" + tq, "missing required key(s): duration"},
      {"duration: 1\n" + tq, "output_step"},
      {"duration: 1\noutput_step: 0.1\n", "torque"},
      {"duration: 0\noutput_step: 0.1\n" + tq, "duration = 0 is out of range"},
      {"duration: 1\noutput_step: -0.1\n" + tq, "output_step = -0.1 is out of range"},
      {"duration: .nan\noutput_step: 0.1\n" + tq, "duration = .nan is not finite"},
      {"duration: 1\noutput_step: 0.1\nspeed: 1\n" + tq, "unknown key speed"},
      {"duration: 1\noutput_step: 0.1\ninitial:\n  phi: 1\n" + tq, "unknown key initial.phi"},
      {"duration: 1\noutput_step: 0.1\ninitial:\n  sigma: \"0.1\"\n" + tq, "initial.sigma"},
      {"duration: 1\noutput_step: 0.1\ntorque: []\n", "torque is empty"},
      {"duration: 1\noutput_step: 0.1\ntorque:\n  - [0, 0.01]\n", "a list of 3 numbers"},
      {"duration: 1\noutput_step: 0.1\ntorque:\n  - [0, 0.01, .inf]\n", "tau_l = .inf is not finite"},
      {"duration: 1\noutput_step: 0.1\ntorque:\n  - [0.5, 0, 0]\n  - [0.5, 1, 1]\n", "strictly increasing"},
  };
  int i = 0;
  for (const Case &c : cases) {
    const std::string file = write_file("bad_scenario" + std::to_string(i++) + ".yaml", c.text);
    const Result r = run(simulate_args(kParams, file));
    INFO(c.text << "\n" << r.err);
    CHECK(r.code == 2);
    CHECK(contains(r.err, "bad_scenario"));
    CHECK(contains(r.err, c.expect));
    CHECK(r.out.empty());
  }
}

TEST_CASE("each kind of bad motion exits 2 with a clear message") {
  const std::string wr = "wheel_rates:\n  - [0, 1, 1]\n";
  struct Case {
    std::string text, expect;
  };
  const std::vector<Case> cases = {
      {"duration: 1\noutput_step: 0.1\ninitial:\n  dtheta_r: 2\n" + wr, "initial.dtheta_r is not allowed"},
      {"duration: 1\noutput_step: 0.1\ninitial:\n  dtheta_l: 2\n" + wr, "the wheel_rates profile gives"},
      {"duration: 1\noutput_step: 0.1\n", "missing required key(s): wheel_rates"},
      {"duration: 1\noutput_step: 0.1\ntorque:\n  - [0, 1, 1]\n", "belongs in a scenario file"},
      {"duration: -1\noutput_step: 0.1\n" + wr, "duration = -1 is out of range"},
      {"duration: 1\noutput_step: 0.1\nwheel_rates:\n  - [0, 1, 1, 1]\n", "[t, dtheta_r, dtheta_l]"},
      {"duration: 1\noutput_step: 0.1\nwheel_rates:\n  - [1, 1, 1]\n  - [0, 1, 1]\n", "strictly increasing"},
      {"duration: 1\noutput_step: 0.1\nwheel_rates:\n  - [0, .nan, 1]\n", "dtheta_r = .nan is not finite"},
      {"duration: 1\noutput_step: 0.1\nwheel_rates: 5\n", "wheel_rates = 5 is a scalar"},
  };
  int i = 0;
  for (const Case &c : cases) {
    const std::string file = write_file("bad_motion" + std::to_string(i++) + ".yaml", c.text);
    const Result r = run(inverse_args(kParams, file));
    INFO(c.text << "\n" << r.err);
    CHECK(r.code == 2);
    CHECK(contains(r.err, "bad_motion"));
    CHECK(contains(r.err, c.expect));
    CHECK(r.out.empty());
  }
}

TEST_CASE("unknown options, a missing subcommand and bad tolerances exit 2") {
  const std::string scen = write_file("ok5.scenario.yaml", kScenario);
  const std::string mot = write_file("ok5.motion.yaml", kMotion);
  const std::string sim = simulate_args(kParams, scen);
  struct Case {
    std::string args, expect;
  };
  const std::vector<Case> cases = {
      {sim + " --frobnicate", "--frobnicate"},
      {"", "subcommand"},
      {"fly " + sim, "fly"},
      {"simulate --scenario '" + scen + "'", "--params"},
      {sim + " --rtol 0", "--rtol"},
      {sim + " --rtol -1e-8", "--rtol"},
      {sim + " --rtol nan", "--rtol"},
      {sim + " --rtol inf", "--rtol"},
      {sim + " --rtol tight", "--rtol"},
      {sim + " --atol 0", "--atol"},
      {sim + " --atol -1", "--atol"},
      {sim + " --alpha -1", "--alpha"},
      {sim + " --integrator rk --interpolate", "--interpolate"},     // ida only
      {sim + " --integrator rk --no-projection", "--no-projection"}, // ida only
      {sim + " --max-steps -3", "--max-steps"},
      {inverse_args(kParams, mot) + " --rtol 0", "--rtol"},
      {inverse_args(kParams, mot) + " --alpha 1", "--alpha"}, // simulate only
  };
  for (const Case &c : cases) {
    const Result r = run(c.args);
    INFO(c.args << "\n" << r.err);
    CHECK(r.code == 2);
    CHECK(contains(r.err, c.expect));
    CHECK(r.out.empty());
  }
}

TEST_CASE("a forced solver failure exits 1 after writing the rows computed so far") {
  const std::string scen = write_file("long.scenario.yaml", "duration: 2\noutput_step: 0.01\n"
                                                            "torque:\n  - [0, 0.02, 0.01]\n");
  const std::string mot = write_file("long.motion.yaml", "duration: 2\noutput_step: 0.01\n"
                                                         "wheel_rates:\n  - [0, 0, 0]\n  - [1, 10, 5]\n");
  for (const std::string &args : {simulate_args(kParams, scen), inverse_args(kParams, mot)}) {
    const Result r = run(args + " --max-steps 5");
    INFO(args << "\n" << r.err);
    CHECK(r.code == 1);
    CHECK(contains(r.err, "rows written"));
    CHECK(contains(r.err, "error"));
    const std::vector<std::string> lines = lines_of(r.out);
    REQUIRE(lines.size() >= 2); // the header and at least the row at t = 0
    CHECK(lines.size() < 202);  // and not the whole run
    CHECK(lines[0].rfind("t,x,y,", 0) == 0);
    CHECK(r.out.back() == '\n'); // the last line is complete
    // 29 columns, and inverse's two torque limits (data/params.yaml has a stepper: section)
    CHECK(fields(lines.back()) == fields(lines[0]));
    CHECK(fields(lines[0]) == (args.rfind("inverse", 0) == 0 ? 31u : 29u));
  }
}

TEST_CASE("the example scenarios and motions run") {
  for (const std::string name : {"straight", "turn", "reverse_flip", "spin_in_place", "default"}) {
    const Result r = run(simulate_args(kParams, kSrc + "/examples/scenarios/" + name + ".yaml") + " --quiet");
    INFO(name << "\n" << r.err);
    CHECK(r.code == 0);
    CHECK(lines_of(r.out).size() > 10);
  }
  const Result r = run(inverse_args(kParams, kSrc + "/examples/motions/trapezoid_turn.yaml") + " --quiet");
  INFO(r.err);
  CHECK(r.code == 0);
  CHECK(lines_of(r.out).size() > 10);
}

#ifdef RICIMAF_HAVE_REFERENCE_SUPPORT
TEST_CASE("ricimaf-sim matches the reference trajectories at tight tolerances") {
  using ricimaf_test::reference_path;
  struct Case {
    const char *name, *command, *input_flag, *input;
  };
  const std::vector<Case> cases = {
      {"straight_then_turn", "simulate", "--scenario", "straight_then_turn.scenario.yaml"},
      {"reverse_flip", "simulate", "--scenario", "reverse_flip.scenario.yaml"},
      {"trapezoid_turn", "inverse", "--motion", "trapezoid_turn.motion.yaml"},
      {"hard_stop", "inverse", "--motion", "hard_stop.motion.yaml"},
  };
  for (const Case &c : cases) {
    if (!std::ifstream(reference_path(std::string(c.name) + ".csv")).good()) {
      WARN("no reference " << c.name);
      continue;
    }
    const std::string out = kTmp + "/" + c.name + ".csv";
    const Result r = run(std::string(c.command) + " --params '" + reference_path("params_default.yaml") +
                         "' " + c.input_flag + " '" + reference_path(c.input) +
                         "' --rtol 1e-10 --atol 1e-12 --output '" + out + "'");
    INFO(c.name << "\n" << r.err);
    REQUIRE(r.code == 0);
    const ricimaf_test::Comparison cmp = ricimaf_test::compare_to_reference(
        ricimaf_test::read_csv(reference_path(std::string(c.name) + ".csv")), ricimaf_test::read_csv(out));
    INFO(cmp.summary());
    CHECK(cmp.ok);
  }
}

TEST_CASE("ricimaf-sim drive matches the stepper reference cases with both integrators") {
  using ricimaf_test::reference_path;
  for (const char *name : {"stepper_gentle", "stepper_stall"}) {
    for (const char *integrator : {"ida", "rk"}) {
      const std::string out = kTmp + "/" + name + "." + integrator + ".csv";
      const std::string base = reference_path(name);
      const Result r = run("drive --params '" + base + ".params.yaml' --motion '" + base +
                           ".motion.yaml' --rtol 1e-10 --atol 1e-12 --integrator " + integrator +
                           " --output '" + out + "'");
      INFO(name << " " << integrator << "\n" << r.err);
      REQUIRE(r.code == 0);
      CHECK(contains(r.err, "ricimaf-sim drive: "));
      CHECK(contains(r.err, "steppers: right motor"));
      // N_r N = 50 (stepper_*.params.yaml: rotor_teeth 50, gear_ratio 1)
      const ricimaf_test::Comparison cmp = ricimaf_test::compare_to_reference(
          ricimaf_test::read_csv(base + ".csv"), ricimaf_test::read_csv(out), 50.0);
      INFO(cmp.summary());
      CHECK(cmp.ok);
    }
  }
}

TEST_CASE(
    "ricimaf-sim drive and pullout reproduce the electrical reference cases (docs/model.md section 15)") {
  // edrive_current_gentle through the binary with both integrators by the reference rule
  // (tests/reference_support.hpp: the electrical columns 1e-5 of their largest value), and
  // epullout_voltage: the dynamometer's grid is the reference's, so every row is compared at its
  // speed (torque within 1e-4 (T_ideal(0) + 1e-3 N m) = 2.9e-5 N m, the flag equal; the onset row
  // within 2e-3 N m); the summary names the driver and the unstable speeds.
  using ricimaf_test::reference_path;
  const std::string base = reference_path("edrive_current_gentle");
  for (const char *integrator : {"ida", "rk"}) {
    const std::string out = kTmp + "/edrive." + integrator + ".csv";
    const Result r =
        run("drive --params '" + base + ".params.yaml' --motion '" + base +
            ".motion.yaml' --rtol 1e-10 --atol 1e-12 --integrator " + integrator + " --output '" + out + "'");
    INFO(integrator << "\n" << r.err);
    REQUIRE(r.code == 0);
    CHECK(contains(r.err, "; electrical: right motor max current "));
    CHECK(contains(r.err, " balance error "));
    const ricimaf_test::Comparison cmp = ricimaf_test::compare_to_reference(
        ricimaf_test::read_csv(base + ".csv"), ricimaf_test::read_csv(out), 50.0);
    INFO(cmp.summary());
    CHECK(cmp.ok);
  }
  const std::string pv = reference_path("epullout_voltage");
  const Result r = run("pullout --params '" + pv + ".params.yaml'");
  INFO(r.err);
  REQUIRE(r.code == 0);
  CHECK(contains(r.err, "ricimaf-sim pullout (dynamometer, voltage driver): 30 rows"));
  CHECK(contains(r.err, "unstable from 1371.44 full steps/s"));
  std::istringstream csv(r.out);
  const ricimaf_test::Table t = ricimaf_test::parse_csv(csv);
  const ricimaf_test::Table e = ricimaf_test::read_csv(pv + ".csv");
  REQUIRE(t.columns == e.columns);
  REQUIRE(t.rows.size() == e.rows.size());
  for (std::size_t i = 0; i < t.rows.size(); ++i) {
    INFO("row " << i << " at " << e.rows[i][0] << " full steps/s");
    CHECK(std::abs(t.rows[i][0] - e.rows[i][0]) <= 1e-9 * std::max(1.0, e.rows[i][0]));
    CHECK(t.rows[i][7] == e.rows[i][7]);
    CHECK(std::abs(t.rows[i][4] - e.rows[i][4]) <= (std::abs(e.rows[i][0] - 1136.63) < 0.01 ? 2e-3 : 2.9e-5));
  }
  // the dynamometer's options are bounded (bounds.hpp), exit 2 naming the option
  for (const char *bad : {"--acceleration 0", "--load-inertia -1", "--speed-step 1e6"}) {
    const Result b = run("pullout --params '" + pv + ".params.yaml' " + bad);
    INFO(bad << ": " << b.err);
    CHECK(b.code == 2);
    CHECK(contains(b.err, std::string(bad).substr(0, std::string(bad).find(' '))));
  }
}

TEST_CASE(
    "drive, voltage driver: a commanded rate reaching 0 at a breakpoint that is a row (a root at an event)") {
  // The voltage drive's switching function omega_cmd(t) (the corner of |omega_cmd| in V_a,
  // docs/model.md section 15) vanishes exactly where the command stops at a breakpoint that is also an
  // output time. A build of 2026-12-22 failed here: IDA's root finder returned a root within
  // rounding of that stop, from where IDA cannot step ("tout too close to t0": exit 1 at t = 1 s,
  // and at 5 s on examples/motions/stepper_gentle.yaml). Where the root falls depends on the step
  // sequence, and the final code does not put it there without the guard either; the guard
  // (ida::detail::Integrator::at_root: a root within 1000 rounding units of the target is taken at
  // it) stays, and this run with it. Both integrators run through, at the default tolerances.
  const std::string params = std::string(RICIMAF_SOURCE_DIR) + "/examples/electrical/voltage.params.yaml";
  const std::string mot = write_file("stop_at_row.yaml", "duration: 1.2\noutput_step: 0.01\nwheel_rates:\n"
                                                         "  - [0.0, 0.0, 0.0]\n  - [0.2, 7.5, 7.5]\n"
                                                         "  - [1.0, 0.0, 0.0]\n  - [1.2, 0.0, 0.0]\n");
  for (const char *integrator : {"ida", "rk"}) {
    const Result r = run("drive --params '" + params + "' --motion '" + mot + "' --integrator " + integrator);
    INFO(integrator << ": " << r.err);
    CHECK(r.code == 0);
    CHECK(lines_of(r.out).size() == 122); // the header and 121 rows
  }
}

TEST_CASE("drive and pullout need a stepper section; a bad stepper key writes nothing") {
  using ricimaf_test::reference_path;
  const std::string mot = write_file("drive_motion.yaml", kMotion);
  const std::string no_stepper = reference_path("params_default.yaml");
  Result r = run("drive --params '" + no_stepper + "' --motion '" + mot + "'");
  CHECK(r.code == 2);
  CHECK(contains(r.err, "no stepper: section"));
  CHECK(contains(r.err, "params_default.yaml"));
  r = run("pullout --params '" + no_stepper + "'");
  CHECK(r.code == 2);
  CHECK(contains(r.err, "no stepper: section"));
  const std::string out = kTmp + "/drive_bad_out.csv";
  std::remove(out.c_str());
  const std::string bad =
      write_file("bad_stepper.yaml", params_with("supply_voltage", "  supply_voltage: -12"));
  r = run("drive --params '" + bad + "' --motion '" + mot + "' --output '" + out + "'");
  CHECK(r.code == 2);
  CHECK(contains(r.err, "stepper.supply_voltage"));
  CHECK_FALSE(std::ifstream(out).good()); // nothing was written
}

TEST_CASE("pullout: the curve from 0 to its end, the onset of the voltage limit on the grid") {
  const Result r = run("pullout --params '" + kParams + "'");
  INFO(r.err);
  REQUIRE(r.code == 0);
  const std::vector<std::string> lines = lines_of(r.out);
  REQUIRE(lines.size() == 202); // the header and the default 201 rows
  CHECK(lines[0] == "full_steps_per_s,motor_rev_per_s,wheel_rate,robot_speed,torque_motor,torque_wheel");
  std::istringstream csv(r.out);
  const ricimaf_test::Table t = ricimaf_test::parse_csv(csv);
  CHECK(t.rows.front()[0] == 0.0);
  // at standstill the pull-out torque is T_hold I_run / I_rated (data/params.yaml: 0.40 * 1.2 / 1.7)
  CHECK(std::abs(t.rows.front()[4] - 0.40 * 1.2 / 1.7) < 1e-12);
  CHECK(t.rows.back()[4] == 0.0);
  for (std::size_t i = 1; i < t.rows.size(); ++i) {
    CHECK(t.rows[i][0] > t.rows[i - 1][0]);
    CHECK(t.rows[i][4] <= t.rows[i - 1][4]);                     // falls with speed
    CHECK(std::abs(t.rows[i][3] - 0.04 * t.rows[i][2]) < 1e-15); // robot_speed = r x wheel rate
  }
  CHECK(contains(r.err, "voltage limit from"));
  CHECK(contains(r.err, "supply 12 V"));
  CHECK_FALSE(contains(r.err, "beyond the curve's end"));
}

TEST_CASE("pullout at 24 V: the damping estimate sets the top speed, the onset lies beyond the curve") {
  // At 24 V the voltage limit would set in at 2464 full steps/s; the curve T_0 - b_m omega_m has
  // reached 0 before, at T_0 / b_m = (0.4 * 1.2 / 1.7) / 5e-3 = 56.47 rad/s = 1797.6 full steps/s.
  const std::string params =
      write_file("supply24.params.yaml", params_with("supply_voltage", "  supply_voltage: 24.0"));
  const Result r = run("pullout --params '" + params + "'");
  INFO(r.err);
  REQUIRE(r.code == 0);
  std::istringstream csv(r.out);
  const ricimaf_test::Table t = ricimaf_test::parse_csv(csv);
  const double end_rad_s = (0.4 * 1.2 / 1.7) / 5e-3;                // at the shaft (N = 1)
  const double end_steps = end_rad_s * 2.0 * 50 / 3.14159265358979; // 4 N_r / (2 pi) full steps per rad
  CHECK(std::abs(t.rows.back()[0] - end_steps) < 1e-6 * end_steps);
  CHECK(t.rows.back()[4] == Approx(0.0).margin(1e-12));
  // the torque falls linearly with b_m all the way (no voltage limit inside the curve)
  for (const auto &row : t.rows)
    CHECK(std::abs(row[4] - (0.4 * 1.2 / 1.7 - 5e-3 * row[2])) < 1e-12);
  CHECK(contains(r.err, "voltage limit beyond the curve's end, from"));
  CHECK(contains(r.err, "the top speed is set by the damping estimate, where b_m omega_m = T_0 (b_m 0.005"));
  CHECK(contains(r.err, "supply 24 V"));
}

TEST_CASE("ricimaf-sim at the default tolerances: constraint_residual below 1e-9 m/s on every row") {
  // Issue #4's requirement, through the binary: the default IDA path projects v after every step
  // (docs/ida.md). --interpolate keeps it (outputs projected too); --no-projection is the plain
  // index-1 DAE, whose drift (measured 2.4e-7 and 7.7e-7 m/s) shows the column measures something.
  using ricimaf_test::reference_path;
  for (const char *name : {"straight_then_turn", "reverse_flip"}) {
    struct Mode {
      const char *flags;
      bool below;
    };
    for (const Mode &m : {Mode{"", true}, Mode{" --interpolate", true}, Mode{" --no-projection", false}}) {
      const std::string out = kTmp + "/" + name + "_default.csv";
      const Result r =
          run("simulate --params '" + reference_path("params_default.yaml") + "' --scenario '" +
              reference_path(std::string(name) + ".scenario.yaml") + "' --output '" + out + "'" + m.flags);
      INFO(name << m.flags << "\n" << r.err);
      REQUIRE(r.code == 0);
      const ricimaf_test::Table t = ricimaf_test::read_csv(out);
      const int j = t.column("constraint_residual");
      double worst = 0.0;
      for (const auto &row : t.rows)
        worst = std::max(worst, row[std::size_t(j)]);
      INFO("max constraint_residual " << worst << " m/s");
      // a build without the projection (SUNDIALS without IDA's internals) says so and drifts
      const bool projected = !contains(r.err, "no velocity projection in this build");
      if (!projected) WARN("no velocity projection in this build: " << r.err);
      CHECK((worst < 1e-9) == (m.below && projected));
    }
  }
}

TEST_CASE("simulate --integrator rk reproduces the reference and agrees with the IDA path") {
  using ricimaf_test::reference_path;
  for (const char *name : {"straight_then_turn", "reverse_flip"}) {
    std::string out[2];
    const char *integrators[2] = {"ida", "rk"};
    for (int i = 0; i < 2; ++i) {
      out[i] = kTmp + "/" + name + "." + integrators[i] + ".csv";
      const Result r =
          run(std::string("simulate --params '") + reference_path("params_default.yaml") + "' --scenario '" +
              reference_path(std::string(name) + ".scenario.yaml") +
              "' --rtol 1e-10 --atol 1e-12 --integrator " + integrators[i] + " --output '" + out[i] + "'");
      INFO(name << " " << integrators[i] << "\n" << r.err);
      REQUIRE(r.code == 0);
    }
    const ricimaf_test::Table ida = ricimaf_test::read_csv(out[0]), rk = ricimaf_test::read_csv(out[1]);
    const ricimaf_test::Comparison vs_ref = ricimaf_test::compare_to_reference(
        ricimaf_test::read_csv(reference_path(std::string(name) + ".csv")), rk);
    INFO(name << " rk vs reference: " << vs_ref.summary());
    CHECK(vs_ref.ok);
    // the two paths against each other, by the same rule (each is within it of the reference)
    const ricimaf_test::Comparison vs_ida = ricimaf_test::compare_to_reference(rk, ida);
    INFO(name << " ida vs rk: " << vs_ida.summary());
    CHECK(vs_ida.ok);
  }
}

TEST_CASE("the summary reports the slip and lift of reverse_flip and hard_stop") {
  using ricimaf_test::reference_path;
  Result r = run("simulate --params '" + reference_path("params_default.yaml") + "' --scenario '" +
                 reference_path("reverse_flip.scenario.yaml") + "' --rtol 1e-10 --atol 1e-12");
  REQUIRE(r.code == 0);
  INFO(r.err);
  // README: grip first exceeds 0.8 at 2.00 s on the left wheel; the left wheel lifts 2.21-2.55 s
  // (35 rows), the right wheel 2.66-3.01 s (36 rows).
  CHECK(contains(r.err, "left wheel from t = 2 s"));
  CHECK(contains(r.err, "left wheel on the rows from t = 2.21 to 2.55 s (35 rows)"));
  CHECK(contains(r.err, "right wheel on the rows from t = 2.66 to 3.01 s (36 rows)"));
  r = run("inverse --params '" + reference_path("params_default.yaml") + "' --motion '" +
          reference_path("hard_stop.motion.yaml") + "'");
  REQUIRE(r.code == 0);
  INFO(r.err);
  CHECK(contains(r.err, "left wheel from t = 1.5 s, max grip 2.06"));
  CHECK(contains(r.err, "lift (N <= 0): none"));
}
#endif

TEST_CASE("collinear contacts: nan loads in the CSV and 'loads indeterminate' in the summary") {
  // The caster contact sits on the axle line when p = d and sigma = 0; a straight run keeps sigma 0.
  const std::string params =
      write_file("collinear.yaml", params_with("caster_pivot_offset", "  caster_pivot_offset: 0.02"));
  const std::string scen = write_file("collinear.scenario.yaml", "duration: 0.2\noutput_step: 0.1\n"
                                                                 "torque:\n  - [0, 0.01, 0.01]\n");
  const Result r = run(simulate_args(params, scen));
  INFO(r.err);
  REQUIRE(r.code == 0);
  CHECK(contains(r.err, "loads indeterminate (contacts collinear) on 3 rows from t = 0 s"));
  const std::vector<std::string> lines = lines_of(r.out);
  REQUIRE(lines.size() == 4);
  CHECK(lines[1].substr(lines[1].size() - 24) == ",nan,nan,nan,nan,nan,nan");
}

TEST_CASE("a tall robot turning fast lifts its inner wheel, and the summary says so") {
  // com_height 0.5 m instead of 0.05 m; a left turn at u = 1 m/s, omega = 6 rad/s (right 40,
  // left 10 rad/s): the lateral acceleration u omega = 6 m/s^2 moves h_G m a / (l/2) = 49 N of
  // load onto the right wheel, far more than the 6 N the left one carries.
  const std::string params = write_file("tall.yaml", params_with("com_height", "  com_height: 0.5"));
  const std::string motion = write_file("tall_turn.motion.yaml", "duration: 2.0\noutput_step: 0.05\n"
                                                                 "wheel_rates:\n  - [0, 0, 0]\n"
                                                                 "  - [1.0, 40, 10]\n");
  const Result r = run(inverse_args(params, motion));
  INFO(r.err);
  REQUIRE(r.code == 0);
  CHECK(contains(r.err, "lift (N <= 0): left wheel"));
  // and with the RICIMAF height the same turn lifts nothing
  const Result low = run(inverse_args(kParams, motion));
  INFO(low.err);
  REQUIRE(low.code == 0);
  CHECK(contains(low.err, "lift (N <= 0): none"));
}

// --- track: closed-loop tracking (docs/model.md section 14, docs/files.md "Closed-loop tracking") ------

namespace {

/// A short tracking run: a circle from 2 cm off, 0.5 s, rows every 0.1 s.
std::string tracking_file(const std::string &drive, const std::string &extra = "") {
  return "duration: 0.5\noutput_step: 0.1\ninitial: {y: -0.02}\n"
         "reference: {kind: circle, centre: [0.0, 1.0], size: 1.0, rate: 0.3, start_phase: "
         "-1.5707963267948966}\n"
         "controller:\n  outer: kanayama\n  gains: {kx: 2.0, ky: 16.0, ktheta: 8.0}\n  max_wheel_rate: 25.0\n"
         "  max_wheel_accel: 100.0\n" +
         extra + "drive: {kind: " + drive + "}\n";
}
std::string track_args(const std::string &params, const std::string &tracking) {
  return "track --params '" + params + "' --tracking '" + tracking + "'";
}

} // namespace

TEST_CASE("track: the columns of docs/files.md, one row per output time, the tracking summary") {
  const std::string fixed =
      "t,x,y,psi,theta_r,theta_l,sigma,theta_c,dtheta_r,dtheta_l,dsigma,dtheta_c,v,omega,tau_r,"
      "tau_l,lambda_lat,lambda_r,lambda_l,lambda_caster_roll,lambda_caster_lat,kinetic_energy,"
      "constraint_residual,normal_r,normal_l,normal_caster,grip_r,grip_l,grip_caster";
  const std::string stepper = "theta_cmd_r,theta_cmd_l,load_angle_r,load_angle_l,lost_steps_r,lost_steps_l,"
                              "torque_limit_r,torque_limit_l";
  const std::string tracking = "x_ref,y_ref,psi_ref,e_x,e_y,e_psi,dtheta_cmd_r,dtheta_cmd_l";
  const std::string extra = "x_est,y_est,psi_est,sigma_est,limit_active";
  for (const std::string drive : {"stepper", "torque"}) {
    for (const std::string integrator : {"ida", "rk"}) {
      const std::string file = write_file("ok." + drive + ".tracking.yaml", tracking_file(drive));
      const Result r = run(track_args(kParams, file) + " --integrator " + integrator);
      INFO(drive << ", " << integrator << "\n" << r.err);
      REQUIRE(r.code == 0);
      const std::vector<std::string> lines = lines_of(r.out);
      REQUIRE(lines.size() == 7); // header, t = 0, 0.1, ..., 0.5
      const std::string want =
          fixed + "," + (drive == "stepper" ? stepper + "," : std::string()) + tracking + "," + extra;
      CHECK(lines[0] == want);
      for (std::size_t i = 1; i < lines.size(); ++i)
        CHECK(fields(lines[i]) == fields(want));
      CHECK(contains(r.err, "ricimaf-sim track: 6 rows to t = 0.5 s"));
      CHECK(contains(r.err, "; floor slip (grip > mu"));
      CHECK(contains(r.err, "position error RMS"));
      CHECK(contains(r.err, "heading error RMS"));
      CHECK(contains(r.err, "limits active in"));
      CHECK(contains(r.err, "of 500 periods"));
      CHECK(contains(r.err, "integral of tau^T tau"));
      CHECK(contains(r.err, "; steppers: right motor no pole slip") ==
            (drive == "stepper")); // drive's report
    }
  }
}

TEST_CASE("track --from T: the errors over the late window in the summary, beside the whole run's") {
  const std::string file = write_file("window.tracking.yaml", tracking_file("torque"));
  // default: the second half of the 0.5 s run, the rows at 0.3, 0.4 and 0.5 s
  Result r = run(track_args(kParams, file) + " --integrator rk");
  INFO(r.err);
  REQUIRE(r.code == 0);
  CHECK(contains(r.err, "; from t = 0.25 s (3 rows): position error RMS "));
  r = run(track_args(kParams, file) + " --integrator rk --from 0.4");
  REQUIRE(r.code == 0);
  CHECK(contains(r.err, "; from t = 0.4 s (2 rows): position error RMS "));
  // after the last row: no rows, no figures
  r = run(track_args(kParams, file) + " --integrator rk --from 9");
  REQUIRE(r.code == 0);
  CHECK(contains(r.err, "; from t = 9 s (0 rows): position error RMS nan m"));
  r = run(track_args(kParams, file) + " --from -1");
  INFO(r.err);
  CHECK(r.code == 2);
  CHECK(contains(r.err, "--window-from -1: must be a number of seconds >= 0"));
}

TEST_CASE("track: bad tracking files and impossible combinations exit 2 naming file, key and value") {
  struct Case {
    std::string text, message;
  };
  const Case cases[] = {
      {tracking_file("torque", "  pose: steps\n"),
       "controller.pose = steps (the commanded step counts) needs drive.kind stepper"},
      {tracking_file("stepper", "  colour: red\n"), "unknown key controller.colour"},
      {tracking_file("stepper", "  period: -1\n"), "controller.period = -1 is out of range"},
      {tracking_file("wheels"), "drive.kind = wheels is not allowed; allowed: stepper | torque"},
      {tracking_file("torque", "  params: no_such_params.yaml\n"),
       "no_such_params.yaml', which does not exist"},
  };
  for (const Case &c : cases) {
    const std::string file = write_file("bad.tracking.yaml", c.text);
    const Result r = run(track_args(kParams, file));
    INFO(r.err);
    CHECK(r.code == 2);
    CHECK(contains(r.err, file));
    CHECK(contains(r.err, c.message));
    CHECK(r.out.empty()); // nothing written before the inputs are accepted
  }
  // the stepper drive needs the robot's stepper section
  std::string no_stepper;
  {
    std::istringstream in(slurp(kParams));
    std::string l;
    while (std::getline(in, l)) {
      if (l.rfind("stepper:", 0) == 0) break;
      no_stepper += l + "\n";
    }
  }
  const std::string params = write_file("nostepper.params.yaml", no_stepper);
  const Result r = run(track_args(params, write_file("s.tracking.yaml", tracking_file("stepper"))));
  CHECK(r.code == 2);
  CHECK(contains(r.err, "drive.kind stepper, which needs the robot's stepper: section"));
  CHECK(run(track_args(params, write_file("t.tracking.yaml", tracking_file("torque")))).code == 0);
}

TEST_CASE("track: a forced solver failure exits 1 after writing the rows computed so far") {
  const std::string file = write_file("fail.tracking.yaml", tracking_file("torque"));
  for (const std::string integrator : {"ida", "rk"}) {
    const Result r = run(track_args(kParams, file) + " --integrator " + integrator + " --max-steps 150");
    INFO(integrator << "\n" << r.err);
    CHECK(r.code == 1);
    CHECK(contains(r.err, "rows written"));
    const std::vector<std::string> lines = lines_of(r.out);
    REQUIRE(lines.size() >= 2); // the header and the rows before the failure
    CHECK(lines.size() < 7);
    CHECK(r.out.back() == '\n');
  }
}

TEST_CASE("track: the example tracking files run") {
  const std::string dir = kSrc + "/examples/tracking/";
  int ran = 0;
  for (const auto &entry : std::filesystem::directory_iterator(dir)) {
    const std::string path = entry.path().string();
    if (entry.path().extension() != ".yaml" || contains(path, ".params.")) continue;
    const std::string params = contains(path, "lost_steps") ? dir + "weak_motors.params.yaml" : kParams;
    const Result r = run(track_args(params, path) + " --integrator rk --quiet");
    INFO(path << "\n" << r.err);
    CHECK(r.code == 0);
    CHECK(lines_of(r.out).size() > 100);
    ++ran;
  }
  CHECK(ran >= 10);
}

TEST_CASE(
    "plan: a motion file out that drive accepts, exit 2 for bad input, exit 1 for an impossible start") {
  const std::string dir = kSrc + "/examples/plan/";
  const std::string motion = kTmp + "/plan.motion.yaml";
  Result r = run("plan --params '" + kParams + "' --path '" + dir + "circle.path.yaml' -o '" + motion + "'");
  INFO(r.err);
  CHECK(r.code == 0);
  CHECK(r.out.empty());
  CHECK(contains(r.err, "ricimaf-sim plan: "));
  CHECK(contains(r.err, "binding: "));
  const Result d = run("drive --integrator rk --quiet --params '" + kParams + "' --motion '" + motion + "'");
  INFO(d.err);
  CHECK(d.code == 0);
  CHECK(lines_of(d.out).size() > 100);
  // to standard output without --output
  r = run("plan --quiet --params '" + kParams + "' --path '" + dir + "slalom.path.yaml'");
  CHECK(r.code == 0);
  CHECK(contains(r.out, "wheel_rates:\n  - [0, 0, 0]\n"));
  CHECK(r.err.empty());
  // bad input: exit 2 naming what is wrong
  const std::string cusp_csv = write_file("cusp.csv", "t,x,y\n0,0,0\n1,1,0\n2,0.2,0.1\n");
  const std::string cusp =
      write_file("cusp.path.yaml", "reference: {kind: samples, file: " + cusp_csv +
                                       "}\nlimits: {max_wheel_rate: 25, max_wheel_accel: 100, "
                                       "torque_reserve: 0.3, grip_reserve: 0.2}\n");
  r = run("plan --params '" + kParams + "' --path '" + cusp + "'");
  CHECK(r.code == 2);
  CHECK(contains(r.err, "row 2 is a cusp"));
  const std::string zero = write_file(
      "zero.path.yaml", "reference: {kind: circle, size: 1, rate: 0.3}\nlimits: {max_wheel_rate: 25, "
                        "max_wheel_accel: 0, torque_reserve: 0.3, grip_reserve: 0.2}\n");
  r = run("plan --params '" + kParams + "' --path '" + zero + "'");
  CHECK(r.code == 2);
  CHECK(contains(r.err, "limits.max_wheel_accel = 0 is out of range"));
  r = run("plan --params '" + kParams + "' --path '" + dir + "circle.path.yaml' --intervals 5");
  CHECK(r.code == 2);
  CHECK(contains(r.err, "--intervals"));
  // an impossible start: exit 1 naming the binding constraint
  const std::string slippery = write_file("slippery.params.yaml", slurp(kParams) + "");
  std::string text = slurp(kParams);
  const std::size_t at = text.find("ground_mu:");
  REQUIRE(at != std::string::npos);
  text.replace(at, text.find('\n', at) - at, "ground_mu: 0.0");
  write_file("slippery.params.yaml", text);
  r = run("plan --params '" + slippery + "' --path '" + dir + "circle.path.yaml'");
  CHECK(r.code == 1);
  CHECK(contains(r.err, "cannot even start"));
  CHECK(contains(r.err, "grip"));
}
