// pf-joystick-emulate: a gamepad for machines without one. Plays a stick session script into a
// FIFO as the kernel's js_event records, in real time, so pf-joystick --device FIFO flies from it.
#include <CLI/CLI.hpp>
#include <csignal>
#include <cstdio>
#include <thread>

#include "joystick_emulate/fifo_gamepad.hpp"
#include "joystick_emulate/stick_script.hpp"

namespace {
volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "pf-joystick-emulate: plays a stick session (YAML script of timed connects, disconnects, stick\n"
      "moves and button presses by function name) into a FIFO as Linux joystick API records, in real\n"
      "time. Point pf-joystick at the FIFO: pf-joystick --device FIFO. Script format: see\n"
      "tools/joystick_emulate/stick_script.hpp; examples in tests/joystick/fixtures/.",
      "pf-joystick-emulate"};
  std::string fifo, script_path, mapping;
  double connect_timeout_s = 30.0, hold_s = 1.0;
  app.add_option("--fifo", fifo, "FIFO to write (created if missing)")->required();
  app.add_option("--script", script_path, "Stick session script (YAML)")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--mapping", mapping, "Mapping the script's names refer to (overrides the script's)");
  app.add_option("--connect-timeout", connect_timeout_s, "Seconds to wait for a reader at each connect")
      ->capture_default_str();
  app.add_option("--hold", hold_s, "Seconds to stay connected after the last event")->capture_default_str();
  CLI11_PARSE(app, argc, argv);

  std::signal(SIGPIPE, SIG_IGN);  // a reader that goes away is an EPIPE to report, not a death
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  try {
    const auto script = pf::joystick_emulate::load_stick_script(script_path, mapping);
    pf::joystick_emulate::FifoGamepad pad(fifo, script.axes, script.buttons);
    pad.create();
    std::printf("pf-joystick-emulate: %zu steps over %.1f s, mapping %s, FIFO %s\n", script.steps.size(),
                script.end_s, script.mapping_name.c_str(), fifo.c_str());
    std::fflush(stdout);
    const auto start = std::chrono::steady_clock::now();
    using Kind = pf::joystick_emulate::ScriptStep::Kind;
    for (const auto& step : script.steps) {
      const auto at = start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                  std::chrono::duration<double>(step.t_s));
      while (!g_stop && std::chrono::steady_clock::now() < at) {
        std::this_thread::sleep_for(std::min<std::chrono::steady_clock::duration>(
            at - std::chrono::steady_clock::now(), std::chrono::milliseconds(20)));
      }
      if (g_stop) break;
      bool ok = true;
      switch (step.kind) {
        case Kind::Connect:
          pad.connect(std::chrono::milliseconds(static_cast<long>(connect_timeout_s * 1000)));
          break;
        case Kind::Disconnect:
          pad.disconnect();
          break;
        case Kind::Axis:
          ok = pad.set_axis(step.number, step.value);
          break;
        case Kind::Button:
          ok = pad.set_button(step.number, step.value != 0);
          break;
      }
      const double late_ms =
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - at).count();
      std::printf("t=%8.3f s  %-28s%s (%.1f ms late)\n", step.t_s, step.text.c_str(),
                  ok ? "" : "  NOT SENT: the reader went away", late_ms);
      std::fflush(stdout);
    }
    const auto end =
        std::chrono::steady_clock::now() + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                               std::chrono::duration<double>(hold_s));
    while (!g_stop && std::chrono::steady_clock::now() < end)
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    pad.disconnect();
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pf-joystick-emulate: error: %s\n", e.what());
    return 1;
  }
}
