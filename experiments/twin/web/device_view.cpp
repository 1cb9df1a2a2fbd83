#include "experiments/twin/web/device_view.hpp"

#include "experiments/twin/byte_source.hpp"
#include "experiments/twin/truth_match.hpp"
#include "models/arm_model.hpp"

namespace armtwin::experiments::twin {
namespace {
// The elbow's joints in models::kArmJointNames.
constexpr int kElbowJoint = 3, kPronationJoint = 4;
static_assert(models::kArmJointNames[kElbowJoint] == "elbow_flexion" &&
              models::kArmJointNames[kPronationJoint] == "forearm_pronation");
}  // namespace

WebViewParams web_view_params(const std::string& http, const std::string& urdf_path,
                              const models::SceneOptions& scene) {
  WebViewParams p;
  const Endpoint e = parse_endpoint(http);
  p.host = e.host;
  p.port = e.port;
  p.arm_urdf_path = urdf_path;
  p.upper_arm_mount = scene.upper_arm;
  p.forearm_mount = scene.forearm;
  return p;
}

DeviceLiveView::DeviceLiveView(const WebViewParams& params, const std::string& source)
    : view_(feed_, params) {
  feed_.set_source(source);
  view_.start();
}

DeviceLiveView::~DeviceLiveView() { view_.stop(); }

void DeviceLiveView::on_frame(const firmware::host::HostFrame& f, const sim::TruthSample& truth) {
  // The 32-bit device clock unwrapped, as the ingest does for received frames.
  if (!have_t_) {
    t_us_ = f.header.t_us;
    have_t_ = true;
  } else {
    t_us_ += static_cast<uint32_t>(f.header.t_us - last_t_us_);
  }
  last_t_us_ = f.header.t_us;
  TwinSample s;
  s.index = index_++;
  s.seq = f.header.seq;
  s.t_device_us = t_us_;
  s.frame = f.payload;
  // The arm's joints in models::kArmJointNames order; a rig scene has one joint and no elbow.
  const FrameTruth t = frame_truth(truth, kElbowJoint, kPronationJoint);
  feed_.publish(s, &t);
  ++counters_.link.frames;
  ++counters_.accepted;
  counters_.bytes += firmware::link::HostJointPayload::kBytes;
  for (int n = 0; n < 2; ++n) {
    const uint32_t status = n == 0 ? f.payload.status_U : f.payload.status_F;
    counters_.node[n].status = status;
    counters_.node[n].seen |= status;
  }
  if (s.index % 50 == 0) feed_.set_counters(counters_);
}

void DeviceLiveView::finish() {
  feed_.set_counters(counters_);
  feed_.set_running(false);
}

}  // namespace armtwin::experiments::twin
