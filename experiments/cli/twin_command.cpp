#include "experiments/cli/twin_command.hpp"

#include "experiments/runner/run_config.hpp"
#include "experiments/scenario/scenario.hpp"
#include "experiments/twin/arm_mirror.hpp"
#include "experiments/twin/byte_source.hpp"
#include "experiments/twin/device.hpp"
#include "experiments/twin/live_feed.hpp"
#include "experiments/twin/live_mirror.hpp"
#include "experiments/twin/receive_loop.hpp"
#include "experiments/twin/recording.hpp"
#include "experiments/twin/score.hpp"
#include "experiments/twin/truth_match.hpp"
#include "experiments/twin/session.hpp"
#include "experiments/cli/common_options.hpp"
#include "experiments/twin/web/device_view.hpp"
#include "experiments/twin/web/web_view.hpp"
#include "firmware/link/budget.hpp"
#include "sim/io/data_dir.hpp"

#include <atomic>
#include <chrono>
#include <thread>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>

namespace armtwin::experiments::cli {
namespace {

namespace tw = experiments::twin;

std::atomic<bool> g_stop{false};
void on_signal(int) {
  g_stop = true;
}

struct TwinOpts {
  tw::SourceChoice source;
  std::string out, scenario, truth;
  std::string http = "9760";
  bool no_http = false, no_render = false, quiet = false, align_heading = false;
  double duration_s = 0.0, idle_timeout_s = 0.0, fps = 10.0;
  uint64_t expect_frames = 0;
};

void print_counters(const tw::IngestCounters& c) {
  std::printf(
      "frames %llu accepted, %u lost, %u CRC errors, %llu rejected, %u bad headers, %u truncated, "
      "%llu gaps (longest %.1f ms), %u garbage bytes\n",
      static_cast<unsigned long long>(c.accepted), c.link.lost, c.link.crc_errors,
      static_cast<unsigned long long>(c.rejected), c.link.bad_header, c.link.truncated,
      static_cast<unsigned long long>(c.gaps), static_cast<double>(c.longest_gap_us) * 1e-3,
      c.link.garbage_bytes);
}

void print_delivery(const tw::DeliveryCounts& d) {
  const auto u = [](uint64_t v) { return static_cast<unsigned long long>(v); };
  if (d.received == 0) {
    std::printf("delivery: no frames received\n");
  } else {
    std::printf("delivery: %llu of %llu frames the device sent%s: %llu missing (%s%llu before the "
                "first, %llu inside, ",
                u(d.received), u(d.expected()),
                d.expected_frames ? " (--expect-frames)" : " up to the last received",
                u(d.missing()), d.before_first_exact ? "" : "at least ", u(d.missing_before_first),
                u(d.missing_inside));
    if (d.missing_after_last)
      std::printf("%llu after the last)\n", u(*d.missing_after_last));
    else
      std::printf("after the last unknown without --expect-frames)\n");
  }
  if (d.kernel_drops)
    std::printf("kernel: %llu datagrams dropped on the socket (receive buffer full)\n",
                u(*d.kernel_drops));
}

int run_twin(const TwinOpts& o) {
  namespace fs = std::filesystem;
  const tw::SourceChoice& sc = o.source;
  if (!sc.udp.empty() + !sc.tcp.empty() + !sc.serial.empty() + !sc.replay.empty() > 1) {
    std::fprintf(stderr, "armtwin twin: choose one source of --udp, --tcp, --serial, --replay\n");
    return 2;
  }
  const std::unique_ptr<tw::ByteSource> source = tw::open_source(sc);
  tw::SessionParams sp;
  sp.out_dir = o.out.empty() ? tw::new_session_dir() : o.out;
  sp.scenario_path = o.scenario;
  sp.source = source->describe();
  sp.align_heading = o.align_heading;
  sp.truth_csv = o.truth;
  if (!sc.replay.empty() &&
      (fs::absolute(sc.replay).parent_path() / "").lexically_normal() ==
          (fs::absolute(sp.out_dir) / "").lexically_normal()) {
    std::fprintf(stderr,
                 "armtwin twin: --replay %s would overwrite its own recording; give -o DIR\n",
                 sc.replay.c_str());
    return 2;
  }

  tw::LiveFeed feed;
  if (o.expect_frames > 0) feed.set_expected_frames(o.expect_frames);
  std::unique_ptr<tw::LiveMirror> mirror;
  bool arm = true;
  models::SceneOptions scene;
  std::string urdf = sim::io::data_path("models/arm.urdf");
  if (!o.scenario.empty()) {
    const Scenario scen = load_scenario(o.scenario);
    arm = scen.truth.scene != sim::SceneKind::kRig;
    scene = scen.truth.scene_options;
    urdf = scen.truth.arm_urdf_path;
  }
  // The arm the live views draw, read once; mirror.csv reads its own at the end.
  std::optional<models::ArmModel> arm_model;
  if (arm && !o.no_http && (o.align_heading || !o.no_render))
    arm_model = models::load_arm_urdf(urdf);
  // The live picture and the page turn the arm as mirror.csv does (heading_alignment.hpp).
  if (o.align_heading && arm_model)
    feed.align_heading(tw::ArmMirror(*arm_model, scene).zero_pose_sites());
  std::unique_ptr<tw::WebView> web;
  if (!o.no_http) {
    tw::WebViewParams wp = tw::web_view_params(o.http, arm ? urdf : "", scene);
    web = std::make_unique<tw::WebView>(feed, wp);
    web->start();
  }
  if (!arm && !o.no_render)
    std::fprintf(stderr, "armtwin twin: %s is a rig scenario: no arm to mirror, no picture\n",
                 o.scenario.c_str());
  if (!o.no_render && web && arm_model) {
    tw::LiveMirrorParams mp;
    mp.fps = o.fps;
    mirror = std::make_unique<tw::LiveMirror>(feed, *arm_model, scene, mp);
  }
  tw::Session session(sp, &feed);
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  std::fprintf(stderr, "armtwin twin: receiving from %s, recording into %s/\n", sp.source.c_str(),
               sp.out_dir.c_str());
  if (web) std::fprintf(stderr, "armtwin twin: live view at %s\n", web->url().c_str());

  tw::ReceiveParams rp;
  rp.duration_s = o.duration_s;
  rp.idle_timeout_s = o.idle_timeout_s;
  tw::ReceiveHooks hooks;
  hooks.stop = &g_stop;
  hooks.feed = &feed;
  if (!o.quiet)
    hooks.on_progress = [](const tw::IngestCounters& c) {
      std::fprintf(stderr, "\r  %llu frames, %u lost, %u CRC errors, %llu rejected   ",
                   static_cast<unsigned long long>(c.accepted), c.link.lost, c.link.crc_errors,
                   static_cast<unsigned long long>(c.rejected));
    };
  const tw::ReceiveEnd why_end = tw::receive(*source, session, rp, hooks);
  if (!o.quiet) std::fputc('\n', stderr);
  if (mirror) mirror->stop();
  tw::publish_kernel_drops(*source, feed);
  const tw::IngestCounters c = session.finish();
  if (web) web->stop();
  std::printf("armtwin twin: %s; %s\n", tw::describe(why_end), sp.source.c_str());
  print_counters(c);
  print_delivery(feed.status().delivery);
  if (!o.truth.empty())
    std::printf("truth: %llu of %llu accepted frames had a sample of %s within %.0f ms\n",
                static_cast<unsigned long long>(session.frames_with_truth()),
                static_cast<unsigned long long>(c.accepted), o.truth.c_str(),
                tw::kTruthMatchS * 1e3);
  if (!session.truth_error().empty())
    std::fprintf(stderr, "armtwin twin: the truth stopped: %s\n", session.truth_error().c_str());
  std::string files;
  for (const std::string& f : tw::recording_files(sp.out_dir))
    files += (files.empty() ? "" : ", ") + f;
  std::printf("wrote %s/ (%s)\n", sp.out_dir.c_str(), files.c_str());
  if (mirror && !mirror->error().empty())
    std::fprintf(stderr, "armtwin twin: the live picture stopped: %s\n", mirror->error().c_str());
  return session.truth_error().empty() ? 0 : 2;
}

struct DeviceOpts {
  std::string scenario, udp, tcp, serial, file, out, http;
  double speed = 1.0;
  uint32_t drop_every = 0, corrupt_every = 0;
  int truth_every = 1;
  bool quiet = false;
};

int run_device_command(const DeviceOpts& o) {
  const int chosen = !o.udp.empty() + !o.tcp.empty() + !o.serial.empty() + !o.file.empty();
  if (chosen > 1) {
    std::fprintf(stderr, "armtwin device: choose one sink of --udp, --tcp, --serial, --file\n");
    return 2;
  }
  const Scenario sc = load_scenario(o.scenario);
  const RunConfig rc = load_run_config(sc);
  std::unique_ptr<tw::FrameSink> sink;
  if (!o.tcp.empty())
    sink = tw::tcp_sink(tw::parse_endpoint(o.tcp));
  else if (!o.serial.empty())
    sink = tw::serial_sink(o.serial, firmware::link::kHostUartBaud);
  else if (!o.file.empty())
    sink = tw::file_sink(o.file);
  else
    sink = tw::udp_sink(tw::parse_endpoint(o.udp.empty() ? "127.0.0.1:9750" : o.udp));
  tw::DeviceOptions opt;
  opt.speed = o.speed;
  opt.drop_every = o.drop_every;
  opt.corrupt_every = o.corrupt_every;
  opt.out_dir = o.out;
  opt.truth_every = o.truth_every;
  std::unique_ptr<tw::DeviceLiveView> live;
  if (!o.http.empty()) {
    const bool arm = sc.truth.scene != sim::SceneKind::kRig;
    live = std::make_unique<tw::DeviceLiveView>(
        tw::web_view_params(o.http, arm ? sc.truth.arm_urdf_path : "", sc.truth.scene_options),
        "armtwin device: " + sc.name);
    opt.on_frame = [&live](const auto& f, const auto& truth) { live->on_frame(f, truth); };
    std::fprintf(stderr, "armtwin device: live view at %s\n", live->url().c_str());
  }
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  if (!o.quiet)
    std::fprintf(stderr, "armtwin device: %s to %s at %gx real time\n", sc.name.c_str(),
                 sink->describe().c_str(), o.speed);
  const tw::DeviceResult r = tw::run_device(sc, rc, *sink, opt, &g_stop);
  if (live) {
    // The page keeps the session to scrub through; the server stays until asked to stop.
    live->finish();
    if (!g_stop) std::fprintf(stderr, "armtwin device: run ended; live view open until Ctrl-C\n");
    while (!g_stop) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  if (o.quiet) return 0;
  std::printf(
      "armtwin device: %.1f s simulated; %llu host frames, %llu sent, %llu dropped, %llu "
      "corrupted\n",
      r.duration_s, static_cast<unsigned long long>(r.frames),
      static_cast<unsigned long long>(r.sent), static_cast<unsigned long long>(r.dropped),
      static_cast<unsigned long long>(r.corrupted));
  if (!o.out.empty())
    std::printf("wrote %s/ (truth.csv, scenario.toml, device.json)\n", o.out.c_str());
  return 0;
}

}  // namespace

void register_twin_commands(CLI::App& app, AddAction add) {
  {
    auto o = std::make_shared<TwinOpts>();
    auto* sub = app.add_subcommand(
        "twin",
        "The live digital twin: receive the master node's host frames (UDP by default), mirror "
        "the arm in MuJoCo, serve a live view on localhost and record everything.");
    sub->add_option("--udp", o->source.udp,
                    "Listen for UDP datagrams on [HOST:]PORT (default 9750 on 127.0.0.1)");
    sub->add_option("--tcp", o->source.tcp, "Listen for a TCP byte stream on [HOST:]PORT");
    sub->add_flag("--tcp-once", o->source.tcp_once,
                  "With --tcp: end when the first client that sent bytes disconnects");
    sub->add_option("--tcp-max-clients", o->source.tcp_params.max_clients,
                    "With --tcp: connections served at once; more are closed at once")
        ->check(CLI::PositiveNumber)
        ->capture_default_str();
    sub->add_option("--tcp-client-timeout", o->source.tcp_params.idle_timeout_s,
                    "With --tcp: drop a client that sent nothing for this long [s]")
        ->check(CLI::PositiveNumber)
        ->capture_default_str();
    sub->add_option("--expect-frames", o->expect_frames,
                    "Frames the device sent in all (e.g. `frames` of the device's device.json): "
                    "losses after the last frame received are counted against it");
    sub->add_option("--serial", o->source.serial, "Read a serial device (e.g. /dev/ttyUSB0)");
    sub->add_option("--baud", o->source.baud, "Serial baud rate; plain capture files are timed at it")
        ->capture_default_str();
    sub->add_option(
           "--replay", o->source.replay,
           "Replay a file: a raw log (raw.atwr) of an earlier session, or a plain byte capture")
        ->check(CLI::ExistingFile);
    sub->add_option("--speed", o->source.speed,
                    "Replay at this multiple of real time; 0: as fast as possible")
        ->check(CLI::NonNegativeNumber)
        ->capture_default_str();
    sub->add_option("-o,--out", o->out, "Recording directory (default: out/twin/session-<time>)");
    sub->add_option("--scenario", o->scenario,
                    "Scenario giving the arm model and node mounts (default: models/arm.urdf, "
                    "default mounts)")
        ->check(CLI::ExistingFile);
    sub->add_option("--truth", o->truth,
                    "A truth CSV of the run (`armtwin device -o`): the live view draws the truth "
                    "sample nearest each frame's device time beside the estimate, with the errors")
        ->check(CLI::ExistingFile);
    sub->add_option("--http", o->http,
                    "Serve the live view on [HOST:]PORT (127.0.0.1 unless a host is given)")
        ->capture_default_str();
    sub->add_flag("--no-http", o->no_http, "No live view");
    sub->add_flag("--no-render", o->no_render, "No rendered arm in the live view");
    sub->add_option("--fps", o->fps, "Rendered pictures per second in the live view")
        ->check(CLI::PositiveNumber)
        ->capture_default_str();
    sub->add_flag("--align-heading", o->align_heading,
                  "A real wearer faces any direction: hold the model's zero pose for the first "
                  "second, and the mirrored arm is turned about the vertical to face the model's "
                  "way (the recording's frames stay as received)");
    sub->add_option("--duration", o->duration_s, "Stop after this many seconds [s]")
        ->check(CLI::NonNegativeNumber);
    sub->add_option("--idle-timeout", o->idle_timeout_s,
                    "Stop when no bytes came for this long after the first [s]")
        ->check(CLI::NonNegativeNumber);
    add_quiet_flag(sub, o->quiet, "No progress line");
    add(sub, [o] { return run_twin(*o); });
  }
  {
    auto o = std::make_shared<DeviceOpts>();
    auto* sub = app.add_subcommand(
        "device",
        "The simulated device: run a scenario through both nodes' firmware (host build) and send "
        "the master's host frames like the ESP-01S (UDP to 127.0.0.1:9750 by default).");
    add_scenario_argument(sub, o->scenario);
    sub->add_option("--udp", o->udp, "Send one datagram per frame to HOST:PORT");
    sub->add_option("--tcp", o->tcp, "Connect to HOST:PORT and send the byte stream");
    sub->add_option("--serial", o->serial, "Write the byte stream to a serial device or pty");
    sub->add_option("--file", o->file, "Write the byte stream into a file");
    sub->add_option("--speed", o->speed, "Multiple of real time; 0: as fast as possible")
        ->check(CLI::NonNegativeNumber)
        ->capture_default_str();
    sub->add_option("--drop-every", o->drop_every, "Drop every N-th frame on purpose");
    sub->add_option("--corrupt-every", o->corrupt_every, "Corrupt one bit of every N-th frame");
    add_out_option(sub, o->out, "Write the truth (truth.csv), scenario and device.json here");
    sub->add_option("--truth-every", o->truth_every, "truth.csv keeps every N-th 1 kHz sample")
        ->check(CLI::PositiveNumber)
        ->capture_default_str();
    add_quiet_flag(sub, o->quiet, "No start line and no summary");
    sub->add_option("--http", o->http,
                    "Serve a live view of the device on [HOST:]PORT: the truth and the estimate's "
                    "ghost; it stays after the run until Ctrl-C");
    add(sub, [o] { return run_device_command(*o); });
  }
  {
    struct ScoreOpts {
      std::string dir, truth, json;
      std::vector<double> window;
      bool quiet = false;
    };
    auto o = std::make_shared<ScoreOpts>();
    auto* sub = app.add_subcommand(
        "twin-score",
        "Score a twin recording against a truth CSV (e.g. from `armtwin device -o`); writes "
        "<recording>/metrics.json.");
    sub->add_option("recording", o->dir, "Recording directory (from armtwin twin)")
        ->required()
        ->check(CLI::ExistingDirectory);
    sub->add_option("--truth", o->truth, "Truth CSV")->required()->check(CLI::ExistingFile);
    sub->add_option("--window", o->window, "Score only device times [T0, T1) [s]")->expected(2);
    add_quiet_flag(sub, o->quiet, "No table (metrics.json is written all the same)");
    add_json_option(sub, o->json, "Also write the scores (metrics.json's content) here");
    add(sub, [o] {
      tw::TwinScoreOptions opt;
      if (o->window.size() == 2) opt.window = {o->window[0], o->window[1]};
      const auto j = tw::score_recording(o->dir, o->truth, opt);
      write_json_file(o->json, j.dump(2));
      if (o->quiet) return 0;
      std::printf("%s: %lld frames scored against %s\n", o->dir.c_str(),
                  static_cast<long long>(j["scored_frames"].get<int64_t>()), o->truth.c_str());
      std::printf("  %-10s %-7s %12s %12s %12s\n", "node", "method", "total rms", "heading rms",
                  "incl. rms");
      for (const char* n : {"upper_arm", "forearm"})
        for (const char* m : {"before", "after"}) {
          const auto& s = j["nodes"][n][m];
          std::printf("  %-10s %-7s %11.3f° %11.3f° %11.3f°\n", n, m,
                      s["total"]["rms_deg"].get<double>(), s["heading"]["rms_deg"].get<double>(),
                      s["inclination"]["rms_deg"].get<double>());
        }
      if (j.contains("joints"))
        std::printf("  elbow flexion rms: %.3f° (relative rotation), %.3f° (paper's)\n",
                    j["joints"]["relative"]["elbow_flexion"]["rms_deg"].get<double>(),
                    j["joints"]["paper"]["elbow_flexion"]["rms_deg"].get<double>());
      std::printf("wrote %s/metrics.json\n", o->dir.c_str());
      return 0;
    });
  }
}

}  // namespace armtwin::experiments::cli
