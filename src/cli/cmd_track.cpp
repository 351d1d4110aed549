// ricimaf-sim track: closed-loop tracking of a reference trajectory (docs/model.md section 14,
// docs/files.md "Closed-loop tracking").
#include "commands.hpp"

#include <sys/socket.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <memory>
#include <string>

#include "ricimaf/commands/track.hpp"
#include "ricimaf/io/params_yaml.hpp"
#include "ricimaf/io/tracking_yaml.hpp"

#include "command_line.hpp"

namespace ricimaf {
namespace cli {

namespace {

/// The processor in the loop (`--pil CMD`, docs/firmware.md): the shell command CMD run with one
/// end of a socket pair as its standard input and output, talking pil_main.cpp's line protocol:
/// each control period "right left" (the encoder counters, floor(theta N counts / 2 pi) of the
/// true wheel angles) goes out and one line of outputs comes back, whose first two words are the
/// wheel-rate set-points as float bit patterns in hex. A socket rather than pipes: send() with
/// MSG_NOSIGNAL reports a program that died as an error instead of a SIGPIPE that would end
/// ricimaf-sim before it says what happened.
class PilLink {
public:
  PilLink(const std::string &command, double counts_per_wheel_rad)
      : command_(command), per_rad_(counts_per_wheel_rad) {
    int fds[2];
    if (::socketpair(AF_UNIX, SOCK_STREAM, 0, fds) != 0)
      throw std::runtime_error(std::string("--pil: cannot make a socket pair: ") + std::strerror(errno));
    pid_ = ::fork();
    if (pid_ < 0) throw std::runtime_error(std::string("--pil: cannot fork: ") + std::strerror(errno));
    if (pid_ == 0) {
      ::close(fds[0]);
      ::dup2(fds[1], 0);
      ::dup2(fds[1], 1);
      ::close(fds[1]);
      ::execl("/bin/sh", "sh", "-c", command.c_str(), static_cast<char *>(nullptr));
      ::_exit(127);
    }
    ::close(fds[1]);
    fd_ = fds[0];
  }
  ~PilLink() {
    if (fd_ >= 0) {
      const char end[] = "end\n";
      (void)::send(fd_, end, sizeof end - 1, MSG_NOSIGNAL);
      ::shutdown(fd_, SHUT_WR);
      ::close(fd_);
    }
    int status = 0;
    if (pid_ > 0) ::waitpid(pid_, &status, 0);
  }
  PilLink(const PilLink &) = delete;
  PilLink &operator=(const PilLink &) = delete;

  /// The set-points for the period that starts at sample k. \throws std::runtime_error when the
  /// program has gone or answers something else than the protocol's line.
  static void command(void *self, long long k, double, const Vector2<double> &wheels, Vector2<double> &eta) {
    static_cast<PilLink *>(self)->exchange(k, wheels, eta);
  }

private:
  void exchange(long long k, const Vector2<double> &wheels, Vector2<double> &eta) {
    const std::string line = std::to_string(static_cast<long long>(std::floor(wheels[0] * per_rad_))) + " " +
                             std::to_string(static_cast<long long>(std::floor(wheels[1] * per_rad_))) + "\n";
    for (std::size_t sent = 0; sent < line.size();) {
      const ssize_t n = ::send(fd_, line.data() + sent, line.size() - sent, MSG_NOSIGNAL);
      if (n <= 0) fail(k, std::string("cannot send the counters: ") + std::strerror(errno));
      sent += std::size_t(n);
    }
    std::string reply;
    for (;;) {
      const std::size_t at = buffer_.find('\n');
      if (at != std::string::npos) {
        reply = buffer_.substr(0, at);
        buffer_.erase(0, at + 1);
        break;
      }
      char chunk[512];
      const ssize_t n = ::recv(fd_, chunk, sizeof chunk, 0);
      if (n <= 0)
        fail(k, n == 0 ? std::string("it ended") : std::string("cannot read: ") + std::strerror(errno));
      buffer_.append(chunk, std::size_t(n));
    }
    unsigned long bits[2];
    if (std::sscanf(reply.c_str(), "%lx %lx", &bits[0], &bits[1]) != 2)
      fail(k, "it answered '" + reply.substr(0, 60) + "', not a line of set-points");
    for (int i = 0; i < 2; ++i) {
      const std::uint32_t u = static_cast<std::uint32_t>(bits[i]);
      float f;
      std::memcpy(&f, &u, sizeof f);
      eta[i] = double(f);
    }
  }
  [[noreturn]] void fail(long long k, const std::string &why) const {
    throw std::runtime_error("--pil '" + command_ + "': at control period " + std::to_string(k) + " " + why);
  }

  std::string command_, buffer_;
  double per_rad_;
  pid_t pid_ = -1;
  int fd_ = -1;
};

} // namespace

void add_track(CLI::App &app, int &exit_code) {
  add_command(app, commands::track_command(), exit_code, [](const Invocation &a) {
    commands::TrackOptions opt = checked_options([&] { return commands::track_options(a.values()); });
    const std::string &params_file = a.file("params"), &tracking_file = a.input_file();
    const DriveModel robot(io::load_params_file(params_file));
    const io::Tracking tracking = io::load_tracking_file(tracking_file);
    const Model controller = tracking.controller_params_file.empty()
                                 ? Model(robot)
                                 : Model(io::load_params_file(tracking.controller_params_file).robot);
    // the files the tracking file names are inputs too: --output must not be one of them
    if (!tracking.controller_params_file.empty())
      register_input_file(tracking_file + ": controller.params", tracking.controller_params_file);
    if (!tracking.samples_file.empty())
      register_input_file(tracking_file + ": reference.file", tracking.samples_file);
    // every control sample is a stop of the integrator: the default budget counts them
    opt.tolerances = a.run_tolerances(tracking.duration, tracking.output_step, tracking.controller.period);
    if (tracking::steps_commanded(tracking.drive) && !robot.stepper().has_value())
      throw BadInput(
          params_file + ": the tracking file " + tracking_file +
          " has drive.kind stepper, which needs the robot's stepper: section (docs/model.md section 13); "
          "this parameter file has none");
    std::unique_ptr<PilLink> pil;
    if (!a.file("pil").empty()) {
      if (!(tracking.sensing.counts_per_rev > 0))
        throw BadInput(tracking_file +
                       ": --pil needs controller.encoder_counts > 0 (the counters the firmware reads)");
      const double gear = robot.params().motor.gear_ratio;
      pil = std::make_unique<PilLink>(a.file("pil"), double(tracking.sensing.counts_per_rev) * gear /
                                                         (2.0 * 3.14159265358979323846));
      opt.external.command = &PilLink::command;
      opt.external.context = pil.get();
    }
    commands::TrackingReport figures;
    return run_to_csv(
        a, "the tracking run",
        [&](run::RowSink &sink, const run::RunHooks &hooks) {
          commands::TrackResult r = commands::track(robot, controller, tracking, opt, sink, hooks);
          figures = r.tracking;
          return r.run;
        },
        [&figures] { return commands::tracking_text(figures); });
  });
}

} // namespace cli
} // namespace ricimaf
