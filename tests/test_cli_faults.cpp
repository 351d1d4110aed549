// Faults around a run of the ricimaf-sim binary (RICIMAF_SIM_EXE), issue #15 sections 2 and 3:
// stop signals, a closed reader, output that cannot be opened or written, an output that is an
// input, two runs on one output, a planned output too large, option bounds, the step budget, the
// heartbeat. Each run is a child process started here (fork and exec, so its signals, limits and
// descriptors are the test's to set), with a deadline. docs/reliability.md lists what each covers.
#include <catch2/catch.hpp>

#include <fcntl.h>
#include <grp.h>
#include <poll.h>
#include <pwd.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/ioctl.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace {

const std::string kExe = RICIMAF_SIM_EXE;
const std::string kTmp = RICIMAF_CLI_TMP;
const std::string kSrc = RICIMAF_SOURCE_DIR;
const std::string kParams = kSrc + "/data/params.yaml";

std::string slurp(const std::string &path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string write_file(const std::string &name, const std::string &text) {
  const std::string path = kTmp + "/" + name;
  std::ofstream(path, std::ios::binary | std::ios::trunc) << text;
  return path;
}

bool contains(const std::string &s, const std::string &part) {
  return s.find(part) != std::string::npos;
}

// A run of 10^7 rows (about 5 GB) that takes more than 2 min with rk (about 75 000 rows/s, Release),
// so that it is still running when a signal or a closed reader comes; the rows come at once.
std::string long_scenario() {
  return write_file("faults_long.scenario.yaml", "duration: 10000\noutput_step: 0.001\n"
                                                 "torque:\n  - [0, 0.01, 0.01]\n  - [1, 0.02, 0.0]\n");
}
std::string short_scenario() {
  return write_file("faults_short.scenario.yaml", "duration: 1\noutput_step: 0.01\n"
                                                  "torque:\n  - [0, 0.01, 0.01]\n");
}
std::string short_motion() {
  return write_file("faults_short.motion.yaml", "duration: 1\noutput_step: 0.01\n"
                                                "wheel_rates:\n  - [0, 0, 0]\n  - [0.5, 5, 4]\n");
}

/// How a child ended.
struct Status {
  bool exited = false;
  int code = -1;  ///< exit status when exited
  int signal = 0; ///< the signal that ended it otherwise
  bool timed_out = false;
  /// What a shell's $? would be.
  int shell() const { return exited ? code : 128 + signal; }
};

/// Settings of a child.
struct Spawn {
  std::vector<std::string> args; ///< after the executable
  int out = -1, err = -1;        ///< descriptors for its stdout, stderr (-1: /dev/null)
  long fsize_limit = -1;         ///< RLIMIT_FSIZE in bytes (-1: none)
  std::vector<int> ignore;       ///< signals it starts with ignored (as under nohup)
  bool as_nobody = false;        ///< drop root privileges first (uid/gid of "nobody")
};

pid_t spawn(const Spawn &s) {
  std::vector<std::string> argv_s = {kExe};
  argv_s.insert(argv_s.end(), s.args.begin(), s.args.end());
  std::vector<char *> argv;
  for (std::string &a : argv_s)
    argv.push_back(&a[0]);
  argv.push_back(nullptr);
  const pid_t pid = ::fork();
  if (pid != 0) return pid;
  // the child: default dispositions and an empty mask whatever the test runner had
  for (int sig : {SIGINT, SIGTERM, SIGHUP, SIGPIPE, SIGXFSZ})
    ::signal(sig, SIG_DFL);
  for (int sig : s.ignore)
    ::signal(sig, SIG_IGN);
  sigset_t none;
  sigemptyset(&none);
  ::sigprocmask(SIG_SETMASK, &none, nullptr);
  const int devnull = ::open("/dev/null", O_RDWR);
  ::dup2(devnull, STDIN_FILENO);
  ::dup2(s.out >= 0 ? s.out : devnull, STDOUT_FILENO);
  ::dup2(s.err >= 0 ? s.err : devnull, STDERR_FILENO);
  for (int fd = 3; fd < 1024; ++fd) // nothing else of the test: a pipe's read end kept here would
    ::close(fd);                    // hide a closed reader
  if (s.fsize_limit >= 0) {
    struct rlimit rl {};
    rl.rlim_cur = rl.rlim_max = rlim_t(s.fsize_limit);
    ::setrlimit(RLIMIT_FSIZE, &rl);
  }
  if (s.as_nobody) {
    const struct passwd *pw = ::getpwnam("nobody");
    if (!pw || ::setgroups(0, nullptr) != 0 || ::setgid(pw->pw_gid) != 0 || ::setuid(pw->pw_uid) != 0)
      _exit(125);
  }
  ::execv(kExe.c_str(), argv.data());
  _exit(127);
}

/// Waits for the child, killing it after `seconds`.
Status wait_for(pid_t pid, double seconds = 20.0) {
  Status st;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  int status = 0;
  for (;;) {
    const pid_t r = ::waitpid(pid, &status, WNOHANG);
    if (r == pid) break;
    if (std::chrono::steady_clock::now() > deadline) {
      st.timed_out = true;
      ::kill(pid, SIGKILL);
      ::waitpid(pid, &status, 0);
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  st.exited = WIFEXITED(status);
  st.code = st.exited ? WEXITSTATUS(status) : -1;
  st.signal = WIFSIGNALED(status) ? WTERMSIG(status) : 0;
  return st;
}

/// A run with stdout and stderr to files; returns its status, stdout and stderr.
struct Run {
  Status status;
  std::string out, err;
};
Run run(Spawn s, double seconds = 20.0) {
  static int counter = 0;
  const std::string base = kTmp + "/faults_run" + std::to_string(++counter);
  const int out = s.out >= 0 ? s.out : ::open((base + ".out").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  const int err = ::open((base + ".err").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  const bool own_out = s.out < 0;
  s.out = out;
  s.err = err;
  Run r;
  r.status = wait_for(spawn(s), seconds);
  if (own_out) ::close(out);
  ::close(err);
  r.out = own_out ? slurp(base + ".out") : "";
  r.err = slurp(base + ".err");
  return r;
}

/// A child with these arguments, the other settings as they come.
Spawn cmd(std::vector<std::string> args) {
  Spawn s;
  s.args = std::move(args);
  return s;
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

/// The CSV is a header and whole rows: it ends with a line end and every line has the header's
/// number of fields. \return the number of rows.
long check_whole_rows(const std::string &csv) {
  INFO("CSV of " << csv.size() << " bytes, ending \"" << csv.substr(csv.size() > 80 ? csv.size() - 80 : 0)
                 << "\"");
  REQUIRE(!csv.empty());
  CHECK(csv.back() == '\n');
  const std::vector<std::string> lines = lines_of(csv);
  REQUIRE(!lines.empty());
  CHECK(lines[0].rfind("t,x,y,", 0) == 0);
  const std::size_t n = fields(lines[0]);
  std::size_t bad = 0;
  for (const std::string &l : lines)
    bad += fields(l) != n;
  CHECK(bad == 0);
  return long(lines.size()) - 1;
}

/// The number N of "... N rows (to t = ...) ..." or "... N whole rows ..." in a message.
long rows_in(const std::string &message, const std::string &before) {
  const std::size_t at = message.find(before);
  if (at == std::string::npos) return -1;
  return std::strtol(message.c_str() + at + before.size(), nullptr, 10);
}

/// Reads `fd` until at least `bytes` have come (or EOF); appends to `into`.
void read_at_least(int fd, std::size_t bytes, std::string &into) {
  char buf[65536];
  while (into.size() < bytes) {
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n <= 0) return;
    into.append(buf, std::size_t(n));
  }
}
void read_to_end(int fd, std::string &into) {
  read_at_least(fd, std::string::npos, into);
}

/// Waits until the file at `path` holds more than `bytes` (the run is writing it). \return whether
/// it did within `seconds`, a bound on a hang only: the runs here write that much in well under a
/// second (Release), and the deadline leaves room for a sanitizer build on a loaded machine.
bool wait_for_size(const std::string &path, long bytes, double seconds = 60.0) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  struct stat st {};
  while (!(::stat(path.c_str(), &st) == 0 && st.st_size > bytes)) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return true;
}

/// An unoptimised build (no NDEBUG: CMake's Debug, as CI's sanitizer stage) or one with
/// AddressSanitizer runs the integrators 30 to 100 times slower than Release, test and binary alike.
#if !defined(NDEBUG) || defined(__SANITIZE_ADDRESS__)
constexpr bool kSlowBuild = true;
#else
constexpr bool kSlowBuild = false;
#endif

} // namespace

TEST_CASE("SIGINT, SIGTERM and SIGHUP on standard output: whole rows, all flushed, the process ends by the "
          "signal") {
  // Defect 1 of #15: a signal left a half row (6 of 7 runs) and lost the rows still queued.
  const std::string scen = long_scenario();
  for (int sig : {SIGINT, SIGTERM, SIGHUP, SIGINT, SIGTERM}) {
    int fds[2];
    REQUIRE(::pipe(fds) == 0);
    Spawn s;
    s.args = {"simulate", "--params", kParams, "--scenario", scen, "--integrator", "rk"};
    s.out = fds[1];
    const std::string errfile = kTmp + "/faults_sig.err";
    s.err = ::open(errfile.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const pid_t pid = spawn(s);
    ::close(fds[1]);
    ::close(s.err);
    std::string csv;
    read_at_least(fds[0], 200000, csv); // some thousand rows, the writers busy
    ::kill(pid, sig);
    read_to_end(fds[0], csv);
    ::close(fds[0]);
    const Status st = wait_for(pid);
    const std::string err = slurp(errfile);
    INFO("signal " << sig << ": " << err);
    CHECK_FALSE(st.timed_out);
    CHECK(st.signal == sig); // a shell reports 128 + sig: 130, 143, 129
    CHECK(st.shell() == 128 + sig);
    CHECK(contains(err, std::string("interrupted by ") + (sig == SIGINT    ? "SIGINT"
                                                          : sig == SIGTERM ? "SIGTERM"
                                                                           : "SIGHUP")));
    CHECK(contains(err, "all written whole and flushed"));
    const long rows = check_whole_rows(csv);
    CHECK(rows > 100);
    CHECK(rows_in(err, "stopped after ") == rows); // every row computed reached the reader
    CHECK(contains(err, "ricimaf-sim simulate: " + std::to_string(rows) + " rows")); // the summary
  }
}

TEST_CASE("SIGINT and SIGTERM with --output: the file holds whole rows, as many as the message says") {
  const std::string scen = long_scenario();
  const std::string out = kTmp + "/faults_sig.csv";
  for (int sig : {SIGINT, SIGTERM, SIGINT}) {
    std::remove(out.c_str());
    Spawn s;
    s.args = {"simulate", "--params", kParams, "--scenario", scen, "--integrator", "rk", "--output", out};
    const std::string errfile = kTmp + "/faults_sigo.err";
    s.err = ::open(errfile.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const pid_t pid = spawn(s);
    ::close(s.err);
    const bool writing = wait_for_size(out, 300000);
    ::kill(pid, sig);
    const Status status = wait_for(pid);
    const std::string err = slurp(errfile);
    INFO(err);
    REQUIRE(writing);
    CHECK(status.signal == sig);
    const long rows = check_whole_rows(slurp(out));
    CHECK(rows > 100);
    CHECK(rows_in(err, "stopped after ") == rows);
  }
}

TEST_CASE(
    "a stop signal before the output is open ends the run at once; one ignored at the start stays ignored") {
  const std::string scen = long_scenario();
  // a FIFO without a reader: the run waits in the open, with nothing written yet
  const std::string fifo = kTmp + "/faults_noreader.fifo";
  std::remove(fifo.c_str());
  REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
  Spawn s;
  s.args = {"simulate", "--params", kParams, "--scenario", scen, "--output", fifo};
  const pid_t pid = spawn(s);
  // the signal while the child waits in the FIFO's open (Linux: its wchan is fs/pipe.c's
  // wait_for_partner); where that cannot be seen, it comes during the loading, also before the
  // output is open, and the expectation is the same
  const std::string wchan = "/proc/" + std::to_string(pid) + "/wchan";
  bool waiting = false;
  for (int i = 0; i < 10000 && !waiting; ++i) {
    waiting = slurp(wchan) == "wait_for_partner";
    if (!waiting) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  if (!waiting) WARN("the child was not seen waiting in the open of the FIFO: the signal comes before");
  ::kill(pid, SIGINT);
  const Status st = wait_for(pid, 5.0);
  std::remove(fifo.c_str());
  CHECK_FALSE(st.timed_out);
  CHECK(st.signal == SIGINT);
  // SIGINT ignored from the start (nohup, a background job of a script): the run goes on; SIGTERM
  // still stops it cleanly
  int fds[2];
  REQUIRE(::pipe(fds) == 0);
  Spawn t;
  t.args = {"simulate", "--params", kParams, "--scenario", scen, "--integrator", "rk"};
  t.out = fds[1];
  t.ignore = {SIGINT};
  const pid_t pid2 = spawn(t);
  ::close(fds[1]);
  std::string csv;
  read_at_least(fds[0], 100000, csv);
  ::kill(pid2, SIGINT);
  read_at_least(fds[0], csv.size() + 2000000, csv); // still writing well after the SIGINT
  CHECK(csv.size() >= 2000000);
  ::kill(pid2, SIGTERM);
  read_to_end(fds[0], csv);
  ::close(fds[0]);
  const Status st2 = wait_for(pid2);
  CHECK(st2.signal == SIGTERM);
  check_whole_rows(csv);
}

TEST_CASE("a closed reader ends the run promptly and quietly (141), with SIGPIPE default or ignored") {
  const std::string scen = long_scenario();
  for (const bool ignore_pipe : {false, true}) {
    for (const bool via_output : {false, true}) {
      int fds[2];
      REQUIRE(::pipe(fds) == 0);
      Spawn s;
      s.args = {"simulate", "--params", kParams, "--scenario", scen, "--integrator", "rk"};
      if (via_output) s.args.insert(s.args.end(), {"--output", "/dev/stdout"});
      s.out = fds[1];
      if (ignore_pipe) s.ignore = {SIGPIPE};
      const std::string errfile = kTmp + "/faults_pipe.err";
      s.err = ::open(errfile.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      const pid_t pid = spawn(s);
      ::close(fds[1]);
      ::close(s.err);
      std::string head;
      read_at_least(fds[0], 100, head); // `| head -c 100`
      ::close(fds[0]);
      // No wall-clock check: 141 itself says the run stopped at the closed reader, since the
      // whole run (10^7 rows, more than 2 min in Release) would end with 0; the deadline only
      // catches a hang (a SIGKILLed child reports 137).
      const Status st = wait_for(pid, 60.0);
      INFO("SIGPIPE " << (ignore_pipe ? "ignored" : "default")
                      << (via_output ? ", --output /dev/stdout" : ""));
      CHECK_FALSE(st.timed_out);
      CHECK(st.shell() == 141);
      CHECK(slurp(errfile).empty());
    }
  }
}

TEST_CASE("a full device is a write error (exit 1) naming it and the reason; the inputs are untouched") {
  const std::string scen = short_scenario();
  const std::string before = slurp(scen), params_before = slurp(kParams);
  const Run r = run(cmd({"simulate", "--params", kParams, "--scenario", scen, "--output", "/dev/full"}));
  INFO(r.err);
  CHECK(r.status.shell() == 1);
  CHECK(contains(r.err, "writing the output file '/dev/full' failed: No space left on device"));
  CHECK(contains(r.err, "nothing was written"));
  CHECK(slurp(scen) == before);
  CHECK(slurp(kParams) == params_before);
}

TEST_CASE("a write error part-way ends the file on a row boundary and says how many rows it kept") {
  // Defect 6 of #15: a file-size limit (or ENOSPC) gave exit 1 with no path, errno or row count,
  // and the file ended in a half row.
  const std::string scen = long_scenario();
  for (const long limit : {100000L, 333333L}) {
    // --output
    const std::string out = kTmp + "/faults_fsize.csv";
    std::remove(out.c_str());
    Spawn s;
    s.args = {"simulate", "--params", kParams, "--scenario", scen, "--integrator", "rk", "--output", out};
    s.fsize_limit = limit;
    Run r = run(s);
    INFO(r.err);
    CHECK(r.status.shell() == 1);
    CHECK(contains(r.err, "writing the output file '" + out + "' failed: File too large"));
    std::string csv = slurp(out);
    CHECK(csv.size() <= std::size_t(limit));
    long rows = check_whole_rows(csv);
    CHECK(rows_in(r.err, "it holds the header and ") == rows);
    // standard output redirected to a file (the shell's `>`)
    const std::string redirected = kTmp + "/faults_fsize_stdout.csv";
    Spawn t = s;
    t.args.resize(t.args.size() - 2);
    t.out = ::open(redirected.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    r = run(t);
    ::close(t.out);
    INFO(r.err);
    CHECK(r.status.shell() == 1);
    CHECK(contains(r.err, "writing standard output failed: File too large"));
    csv = slurp(redirected);
    rows = check_whole_rows(csv);
    CHECK(rows_in(r.err, "it holds the header and ") == rows);
  }
}

TEST_CASE("an output that cannot be opened exits 2 with the path and the reason, before anything else") {
  const std::string scen = short_scenario();
  Run r =
      run(cmd({"simulate", "--params", kParams, "--scenario", scen, "-o", kTmp + "/no/such/dir/out.csv"}));
  CHECK(r.status.shell() == 2);
  CHECK(contains(r.err, "cannot open the output file '" + kTmp +
                            "/no/such/dir/out.csv' for writing: No such file or directory"));
  r = run(cmd({"simulate", "--params", kParams, "--scenario", scen, "-o", kTmp}));
  CHECK(r.status.shell() == 2);
  CHECK(contains(r.err, "'" + kTmp + "' for writing: Is a directory"));
  // a read-only file (as an unprivileged user: root may write it)
  const std::string ro = write_file("faults_readonly.csv", "old content\n");
  REQUIRE(::chmod(ro.c_str(), 0444) == 0);
  Spawn s;
  s.args = {"simulate", "--params", kParams, "--scenario", scen, "-o", ro};
  s.as_nobody = ::geteuid() == 0;
  r = run(s);
  if (s.as_nobody && (r.status.shell() == 125 || !contains(r.err, "for writing"))) {
    WARN("the read-only case was not checked: running as nobody failed: " << r.status.shell() << " "
                                                                          << r.err);
  } else {
    INFO(r.err);
    CHECK(r.status.shell() == 2);
    CHECK(contains(r.err, "cannot open the output file '" + ro + "' for writing: Permission denied"));
  }
  CHECK(slurp(ro) == "old content\n");
  ::chmod(ro.c_str(), 0644);
  // -o '' is not standard output (defect 9)
  r = run(cmd({"simulate", "--params", kParams, "--scenario", scen, "-o", ""}));
  CHECK(r.status.shell() == 2);
  CHECK(contains(r.err, "--output"));
  CHECK(contains(r.err, "empty file name"));
}

TEST_CASE("--output naming an input file is refused (exit 2), also through links and for standard output") {
  // Defect 2 of #15: --output naming the parameter or scenario file overwrote it, exit 0.
  const std::string params = write_file("faults_in.params.yaml", slurp(kParams));
  const std::string scen = write_file("faults_in.scenario.yaml", slurp(short_scenario()));
  const std::string mot = write_file("faults_in.motion.yaml", slurp(short_motion()));
  const std::string link = kTmp + "/faults_in.link.yaml", hard = kTmp + "/faults_in.hard.yaml";
  std::remove(link.c_str());
  std::remove(hard.c_str());
  REQUIRE(::symlink(scen.c_str(), link.c_str()) == 0);
  REQUIRE(::link(params.c_str(), hard.c_str()) == 0);
  const std::string p0 = slurp(params), s0 = slurp(scen), m0 = slurp(mot);
  struct Case {
    std::vector<std::string> args;
    std::string expect;
  };
  const std::vector<Case> cases = {
      {{"simulate", "--params", params, "--scenario", scen, "-o", params}, "given as --params"},
      {{"simulate", "--params", params, "--scenario", scen, "-o", scen}, "given as --scenario"},
      {{"simulate", "--params", params, "--scenario", scen, "-o", link}, "given as --scenario"},
      {{"simulate", "--params", params, "--scenario", scen, "-o", hard}, "given as --params"},
      {{"inverse", "--params", params, "--motion", mot, "-o", mot}, "given as --motion"},
      {{"drive", "--params", params, "--motion", mot, "-o", params}, "given as --params"},
      {{"pullout", "--params", params, "-o", hard}, "given as --params"},
  };
  for (const Case &c : cases) {
    const Run r = run(cmd(c.args));
    INFO(r.err);
    CHECK(r.status.shell() == 2);
    CHECK(contains(r.err, "refusing to overwrite an input"));
    CHECK(contains(r.err, c.expect));
  }
  // track: the files its tracking file names (a samples CSV, the controller's parameters) are
  // inputs too
  const std::string ex = kSrc + "/examples/tracking/";
  const std::string samples = write_file("s_curve.csv", slurp(ex + "s_curve.csv"));
  const std::string ctrl =
      write_file("controller_mass30.params.yaml", slurp(ex + "controller_mass30.params.yaml"));
  const std::string trs = write_file("faults_in.samples.yaml", slurp(ex + "samples_kanayama_torque.yaml"));
  const std::string trw = write_file("faults_in.wrong.yaml", slurp(ex + "wrong_model.yaml"));
  const std::string samples0 = slurp(samples), ctrl0 = slurp(ctrl);
  for (const Case &c : std::vector<Case>{
           {{"track", "--params", params, "--tracking", trs, "-o", samples}, ": reference.file"},
           {{"track", "--params", params, "--tracking", trw, "-o", ctrl}, ": controller.params"},
           {{"track", "--params", params, "--tracking", trw, "-o", trw}, "given as --tracking"}}) {
    const Run r = run(cmd(c.args));
    INFO(r.err);
    CHECK(r.status.shell() == 2);
    CHECK(contains(r.err, "refusing to overwrite an input"));
    CHECK(contains(r.err, c.expect));
  }
  CHECK(slurp(samples) == samples0);
  CHECK(slurp(ctrl) == ctrl0);
  // standard output appended to the scenario file (`>> scenario.yaml`)
  Spawn s;
  s.args = {"simulate", "--params", params, "--scenario", scen};
  s.out = ::open(scen.c_str(), O_WRONLY | O_APPEND);
  const Run r = run(s);
  ::close(s.out);
  CHECK(r.status.shell() == 2);
  CHECK(contains(r.err, "standard output is the input file given as --scenario"));
  CHECK(slurp(params) == p0);
  CHECK(slurp(scen) == s0);
  CHECK(slurp(mot) == m0);
}

TEST_CASE("a second run writing the same --output is refused (exit 2) while the first holds it") {
  // Defect 8 of #15: two runs writing one --output left NUL holes.
  const std::string scen = long_scenario();
  const std::string out = kTmp + "/faults_shared.csv";
  std::remove(out.c_str());
  Spawn first;
  first.args = {"simulate", "--params", kParams, "--scenario", scen, "--integrator", "rk", "-o", out, "-q"};
  const pid_t pid = spawn(first);
  const bool writing = wait_for_size(out, 1000);
  const Run second = run(cmd({"simulate", "--params", kParams, "--scenario", short_scenario(), "-o", out}));
  ::kill(pid, SIGTERM);
  const Status st1 = wait_for(pid);
  INFO(second.err);
  REQUIRE(writing);
  CHECK(second.status.shell() == 2);
  CHECK(contains(second.err, "the output file '" + out + "' is in use"));
  CHECK(st1.signal == SIGTERM);
  const std::string csv = slurp(out);
  CHECK(csv.find('\0') == std::string::npos);
  check_whole_rows(csv);
  // a lock held by another program: refused too, the file as it was
  write_file("faults_shared.csv", "someone else's\n");
  const int fd = ::open(out.c_str(), O_RDONLY);
  REQUIRE(::flock(fd, LOCK_EX) == 0);
  const Run third = run(cmd({"simulate", "--params", kParams, "--scenario", short_scenario(), "-o", out}));
  ::close(fd);
  CHECK(third.status.shell() == 2);
  CHECK(slurp(out) == "someone else's\n");
}

TEST_CASE("a run that plans more than 10 GB of CSV is refused up front with how to split it") {
  // Defect 3 of #15: under the 10^8 row cap a run could still plan ~50 GB.
  const std::string big = write_file("faults_big.scenario.yaml", "duration: 50\noutput_step: 1e-6\n"
                                                                 "torque:\n  - [0, 0.01, 0.01]\n");
  const std::string out = kTmp + "/faults_big.csv";
  write_file("faults_big.csv", "kept\n");
  // refused up front: the output is as it was (not even opened) and nothing is on standard output;
  // integrating 5e7 rows would take minutes, past the deadline of run(). A file-size limit of
  // 1 MiB keeps a binary that starts such a run anyway from filling the disk (and the test's
  // memory: run() reads the output back) before the deadline: the old one wrote 6 GB in 20 s.
  Spawn s = cmd({"simulate", "--params", kParams, "--scenario", big, "-o", out});
  s.fsize_limit = 1L << 20;
  Run r = run(s);
  INFO(r.err);
  CHECK(r.status.shell() == 2);
  CHECK(contains(r.err, "50000001 rows of 29 columns, up to 36.3 GB of CSV"));
  CHECK(contains(r.err, "the cap is 10 GB"));
  CHECK(contains(r.err, "split the run"));
  CHECK(slurp(out) == "kept\n");
  // the same to standard output, and for inverse; 1.3e7 rows are within it (planned, then stopped)
  s = cmd({"inverse", "--params", kParams, "--motion",
           write_file("faults_big.motion.yaml", "duration: 50\noutput_step: 1e-6\n"
                                                "wheel_rates:\n  - [0, 1, 1]\n")});
  s.fsize_limit = 1L << 20;
  r = run(s);
  CHECK(r.status.shell() == 2);
  CHECK(contains(r.err, "the cap is 10 GB"));
  CHECK(r.out.empty());
}

TEST_CASE("tolerances, alpha and --max-steps out of their bounds exit 2 saying what is allowed") {
  // Defect 7 of #15: rtol 1e-20 (rk, inverse) ran for ever, rtol 1e10 gave a residual of 1.2e4
  // m/s with exit 0, alpha 1e300 ran for ever. Defect 9: --max-steps -1 said ">= 1".
  const std::string scen = short_scenario(), mot = short_motion();
  const std::vector<std::string> sim = {"simulate", "--params", kParams, "--scenario", scen};
  struct Case {
    std::vector<std::string> extra;
    std::string expect;
  };
  const std::vector<Case> cases = {
      {{"--rtol", "1e-20", "--atol", "1e-30", "--integrator", "rk"},
       "--rtol 1e-20: the relative tolerance must be a number from 1e-14 to 0.01"},
      {{"--rtol", "1e10", "--integrator", "rk"},
       "--rtol 1e+10: the relative tolerance must be a number from 1e-14 to 0.01"},
      {{"--rtol", "0.1"}, "from 1e-14 to 0.01"},
      {{"--atol", "1e-30"}, "--atol 1e-30: the absolute tolerance must be a number from 1e-20 to 0.001"},
      {{"--atol", "0.1"}, "from 1e-20 to 0.001"},
      {{"--alpha", "1e300"}, "--alpha 1e+300: the Baumgarte damping must be a number from 0 to 1e+06"},
      {{"--max-steps", "-1"}, "--max-steps -1: must be >= 0 (0: no cap)"},
      {{"--heartbeat", "-1"}, "--heartbeat"},
  };
  for (const Case &c : cases) {
    std::vector<std::string> args = sim;
    args.insert(args.end(), c.extra.begin(), c.extra.end());
    const Run r = run(cmd(args), 10.0);
    INFO(r.err);
    CHECK(r.status.shell() == 2);
    CHECK(contains(r.err, c.expect));
    CHECK(r.out.empty());
  }
  for (const char *command : {"inverse", "drive"}) {
    const Run r =
        run(cmd({command, "--params", kParams, "--motion", mot, "--rtol", "1e-20", "--atol", "1e-30"}), 10.0);
    CHECK(r.status.shell() == 2);
    CHECK(contains(r.err, "--rtol 1e-20"));
  }
  // the bounds themselves are allowed
  const Run r = run(cmd({"simulate", "--params", kParams, "--scenario", scen, "--rtol", "1e-14", "--atol",
                         "1e-20", "--integrator", "rk", "-q"}));
  CHECK(r.status.shell() == 0);
}

TEST_CASE("a run stuck in tiny steps ends with the default step budget, saying so and how to lift it") {
  // Defect 7 of #15: caster_trail 1e-15 ran for ever (IDA: 1.5e6 steps, the budget of a 0.5 s
  // run, take 3 s there). With rk a 1e-10 m trail in a turn is as stiff and takes 0.3 us a step.
  std::istringstream in(slurp(kParams));
  std::string params_text, l;
  while (std::getline(in, l))
    params_text += (l.rfind("  caster_trail:", 0) == 0 ? std::string("  caster_trail: 1e-10") : l) + "\n";
  const std::string params = write_file("faults_trail.params.yaml", params_text);
  const std::string scen = write_file("faults_trail.scenario.yaml", "duration: 0.5\noutput_step: 0.1\n"
                                                                    "torque:\n  - [0, 0.02, 0.0]\n");
  if (kSlowBuild) {
    // 1.5e6 rk steps take 0.6 s in Release and more than 60 s unoptimised under ASan (CI's
    // sanitizer stage, which is Debug): there only the user's cap below is run; CI's Release
    // stage (the README's test command) runs this one
    WARN("an unoptimised or sanitized build: the default step budget (1.5e6 steps) is not run out here");
  } else {
    const Run r = run(cmd({"simulate", "--params", params, "--scenario", scen, "--integrator", "rk"}), 60.0);
    INFO(r.err);
    CHECK_FALSE(r.status.timed_out);
    CHECK(r.status.shell() == 1);
    // 10^6 + 10^6 x 0.5 s + 10 x 6 rows
    CHECK(
        contains(r.err, "step cap reached (max_steps 1500060); this is the default step budget of the run"));
    CHECK(contains(r.err, "--max-steps 0 removes it"));
    check_whole_rows(r.out);
  }
  // --max-steps given: the budget is the user's, and no hint
  const Run r = run(
      cmd({"simulate", "--params", params, "--scenario", scen, "--integrator", "rk", "--max-steps", "1000"}));
  CHECK(r.status.shell() == 1);
  CHECK(contains(r.err, "(max_steps 1000)"));
  CHECK_FALSE(contains(r.err, "default step budget"));
}

TEST_CASE("torques of 1e300 N m: IDA's failure says the input is out of scale, not 'tstop behind'") {
  const std::string scen = write_file("faults_huge.scenario.yaml", "duration: 1\noutput_step: 0.01\n"
                                                                   "torque:\n  - [0, 1e300, 1e300]\n");
  const Run r = run(cmd({"simulate", "--params", kParams, "--scenario", scen}));
  INFO(r.err);
  CHECK(r.status.shell() == 1);
  CHECK(contains(r.err, "the input is out of any physical scale (torques 1e+300, 1e+300 N m)"));
  CHECK_FALSE(contains(r.err, "tstop"));
  CHECK(check_whole_rows(r.out) == 1); // the row at t = 0
}

TEST_CASE("a solver failure other than the step cap names no step budget") {
  // The default budget is always set, so a failure message that named max_steps whenever it was
  // set blamed it for every failure: inverse with wheel rates of 1e300 rad/s said "step size too
  // small ... (max_steps 2001010); this is the default step budget of the run ...".
  const std::string mot = write_file("faults_huge.motion.yaml", "duration: 1\noutput_step: 0.01\n"
                                                                "wheel_rates:\n  - [0, 0, 0]\n"
                                                                "  - [0.5, 1e300, -1e300]\n");
  const std::string scen = write_file("faults_huge_rk.scenario.yaml", "duration: 1\noutput_step: 0.01\n"
                                                                      "torque:\n  - [0, 1e300, 1e300]\n");
  for (const auto &args : std::vector<std::vector<std::string>>{
           {"inverse", "--params", kParams, "--motion", mot},
           {"simulate", "--params", kParams, "--scenario", scen, "--integrator", "rk"}}) {
    const Run r = run(cmd(args));
    INFO(r.err);
    CHECK(r.status.shell() == 1);
    CHECK(contains(r.err, "integration failure at t = 0 s"));
    CHECK(contains(r.err, "step size too small"));
    CHECK_FALSE(contains(r.err, "max_steps"));
    CHECK_FALSE(contains(r.err, "step budget"));
    CHECK(check_whole_rows(r.out) == 1); // the row at t = 0
  }
}

TEST_CASE("a heartbeat on standard error when it is not a terminal, none with --quiet") {
  // The run is held up by its reader: standard output is a pipe that the test does not read until
  // the heartbeat has come (the 5001 rows, 2 MB, are 8 times what the pipe and the sink's queue
  // hold), so the run lasts as long as the test needs whatever the speed of the build, and the
  // heartbeat must come while the run is stuck between two rows, as in a run stalled by its
  // integrator.
  const std::string scen = write_file("faults_hb.scenario.yaml", "duration: 5\noutput_step: 0.001\n"
                                                                 "torque:\n  - [0, 0.01, 0.01]\n");
  for (const bool quiet : {false, true}) {
    int out[2], err[2];
    REQUIRE(::pipe(out) == 0);
    REQUIRE(::pipe(err) == 0);
    Spawn s;
    s.args = {"simulate",     "--params", kParams,       "--scenario", scen,
              "--integrator", "rk",       "--heartbeat", "0.05"};
    if (quiet) s.args.push_back("-q");
    s.out = out[1];
    s.err = err[1];
    const pid_t pid = spawn(s);
    ::close(out[1]);
    ::close(err[1]);
    std::string text; // standard error
    char buf[4096];
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60); // a hang only
    if (!quiet) {
      while (!contains(text, "ricimaf-sim: running for ") && std::chrono::steady_clock::now() < deadline) {
        struct pollfd p = {err[0], POLLIN, 0};
        if (::poll(&p, 1, 100) == 1) {
          const ssize_t n = ::read(err[0], buf, sizeof buf);
          if (n <= 0) break;
          text.append(buf, std::size_t(n));
        }
      }
    } else {
      // the run is writing (the pipe half full), and then six heartbeat periods pass unread
      int queued = 0;
      while (queued < 32768 && std::chrono::steady_clock::now() < deadline) {
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
        ::ioctl(out[0], FIONREAD, &queued);
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(300));
    }
    std::string csv;
    read_to_end(out[0], csv);
    ::close(out[0]);
    read_to_end(err[0], text);
    ::close(err[0]);
    const Status st = wait_for(pid, 60.0);
    INFO((quiet ? "--quiet: " : "") << text);
    CHECK(st.shell() == 0);
    CHECK(check_whole_rows(csv) == 5001);
    if (quiet) {
      CHECK(text.empty());
    } else {
      CHECK(contains(text, "ricimaf-sim: running for "));
      CHECK(contains(text, " of 5 s ("));
      CHECK(contains(text, "ricimaf-sim simulate: 5001 rows")); // the summary after it
    }
  }
}

TEST_CASE("a heartbeat period beyond the clock's range is no heartbeat, not a flood of lines") {
  // Issue 22 item 3: --heartbeat 1e10 (any period above ~9.2e9 s) overflowed the period in the
  // clock's int64 nanoseconds; the deadline wrapped into the past and the heartbeat thread wrote a
  // line at every turn of its loop, thousands in a short run. A run of well under a second can
  // have no line of a heartbeat of 1e9 s or more.
  const std::string scen = short_scenario();
  for (const char *period : {"1e9", "9.3e9", "1e10", "1e300"}) {
    const Run r = run(cmd(
        {"simulate", "--params", kParams, "--scenario", scen, "--integrator", "rk", "--heartbeat", period}));
    INFO("--heartbeat " << period << ": " << r.err.substr(0, 400));
    CHECK(r.status.shell() == 0);
    CHECK_FALSE(contains(r.err, "ricimaf-sim: running for"));
    CHECK(contains(r.err, "ricimaf-sim simulate: 101 rows"));
  }
}

TEST_CASE("track: the default step budget counts the control samples, each a stop of the integrator") {
  // Issue 22 item 7: a period of 1e-8 s is a valid controller.period, but every sample is an event
  // where the integrator stops (one step a period at least: measured 1 at 2e-8 and 1e-6 s), and the
  // budget of 10^6 + 10^6 per second + 10 per row did not count them: 1.2e6 samples in 12 ms ran
  // out of it with exit 1 ("too stiff"). Now 10 steps a sample are in the budget.
  if (kSlowBuild) {
    WARN("an unoptimised or sanitized build: 1.2e6 integrator steps are not run here");
    return;
  }
  std::istringstream in(slurp(kSrc + "/examples/tracking/circle_kanayama_torque.yaml"));
  std::string text, l;
  while (std::getline(in, l)) {
    if (l.rfind("duration:", 0) == 0) l = "duration: 0.012";
    if (l.rfind("output_step:", 0) == 0) l = "output_step: 0.001";
    if (l.rfind("  period:", 0) == 0) l = "  period: 1e-8";
    text += l + "\n";
  }
  const std::string tr = write_file("faults_fast_period.tracking.yaml", text);
  const Run r = run(cmd({"track", "--params", kParams, "--tracking", tr, "--integrator", "rk"}), 120.0);
  INFO(r.err);
  CHECK_FALSE(r.status.timed_out);
  CHECK(r.status.shell() == 0);
  CHECK(check_whole_rows(r.out) == 13);
  CHECK(rows_in(r.err, "limits active in ") >= 1199999); // 0.012 / 1e-8 periods, to rounding
}
