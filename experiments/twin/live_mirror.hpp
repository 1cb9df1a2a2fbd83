// The live picture: a thread that, a few times a second, takes the newest frame from the feed,
// fits the MuJoCo arm to it (ArmMirror), renders the fitted arm offscreen (OSMesa) with the raw
// node attitudes as a translucent ghost, and publishes the PNG back into the feed. Both are turned
// by the feed's heading alignment when it has one (LiveFeed::align_heading). It reads only
// the newest point, so however slow rendering is, it never queues work or holds up the receiver.
#pragma once

#include "experiments/twin/live_feed.hpp"
#include "models/arm_model.hpp"
#include "models/scene.hpp"

#include <atomic>
#include <string>
#include <thread>

namespace armtwin::experiments::twin {

struct LiveMirrorParams {
  double fps = 10.0;              // pictures per second at most
  int width = 480, height = 360;  // [px], even
};

class LiveMirror {
 public:
  LiveMirror(LiveFeed& feed, const models::ArmModel& arm, const models::SceneOptions& scene,
             const LiveMirrorParams& params = {});
  ~LiveMirror();  // stops and joins
  LiveMirror(const LiveMirror&) = delete;
  LiveMirror& operator=(const LiveMirror&) = delete;

  void stop();
  uint64_t rendered() const { return rendered_; }
  const std::string& error() const { return error_; }  // set if the thread failed (then it ends)

 private:
  void run();

  LiveFeed& feed_;
  models::ArmModel arm_;
  models::SceneOptions scene_;
  LiveMirrorParams params_;
  std::atomic<bool> stop_{false};
  std::atomic<uint64_t> rendered_{0};
  std::string error_;
  std::thread thread_;
};

}  // namespace armtwin::experiments::twin
