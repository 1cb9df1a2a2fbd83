// The live view from the command line's options, and the simulated device's own live view: the
// frames its firmware makes, with the truth of the same step beside them (the page then draws
// the truth and the estimate's ghost, and plots the errors).
#pragma once

#include "experiments/twin/live_feed.hpp"
#include "experiments/twin/web/web_view.hpp"
#include "firmware/ports/host/simulated_system.hpp"
#include "models/scene.hpp"
#include "sim/truth/truth_sample.hpp"

#include <cstdint>
#include <string>

namespace armtwin::experiments::twin {

// A view on [HOST:]PORT (`http`, as --http takes it) drawing the arm of `urdf_path` (empty: no
// arm) with the nodes mounted as in `scene`.
WebViewParams web_view_params(const std::string& http, const std::string& urdf_path,
                              const models::SceneOptions& scene);

class DeviceLiveView {
 public:
  // Starts serving at once (WebView::start()'s errors).
  DeviceLiveView(const WebViewParams& params, const std::string& source);
  ~DeviceLiveView();  // stops the server (viewers get the stream's end)
  DeviceLiveView(const DeviceLiveView&) = delete;
  DeviceLiveView& operator=(const DeviceLiveView&) = delete;

  // On the device's thread, for every frame its firmware made (DeviceOptions::on_frame).
  void on_frame(const firmware::host::HostFrame& f, const sim::TruthSample& truth);
  void finish();  // the run ended
  std::string url() const { return view_.url(); }
  const LiveFeed& feed() const { return feed_; }

 private:
  LiveFeed feed_;
  WebView view_;
  IngestCounters counters_;
  uint64_t index_ = 0;
  bool have_t_ = false;
  uint32_t last_t_us_ = 0;
  int64_t t_us_ = 0;  // the device clock unwrapped [us]
};

}  // namespace armtwin::experiments::twin
