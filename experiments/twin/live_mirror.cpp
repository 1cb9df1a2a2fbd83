#include "experiments/twin/live_mirror.hpp"

#include "experiments/twin/arm_mirror.hpp"
#include "experiments/twin/session.hpp"
#include "sim/render/arm_view.hpp"
#include "sim/render/image.hpp"

#include <chrono>
#include <exception>
#include <memory>

namespace armtwin::experiments::twin {

LiveMirror::LiveMirror(LiveFeed& feed, const models::ArmModel& arm,
                       const models::SceneOptions& scene, const LiveMirrorParams& params)
    : feed_(feed), arm_(arm), scene_(scene), params_(params) {
  thread_ = std::thread([this] { run(); });
}

LiveMirror::~LiveMirror() {
  stop();
}

void LiveMirror::stop() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
}

void LiveMirror::run() {
  try {
    // The GL context belongs to this thread: made here, used only here.
    ArmMirror mirror(arm_, scene_);
    sim::render::ArmView view(arm_, scene_, params_.width, params_.height);
    const sim::render::Camera camera = sim::render::Camera::arm_default();
    sim::render::Image image;
    const auto period = std::chrono::duration<double>(1.0 / params_.fps);
    uint64_t last_index = UINT64_MAX;
    auto next = std::chrono::steady_clock::now();
    while (!stop_) {
      next += std::chrono::duration_cast<std::chrono::steady_clock::duration>(period);
      LivePoint p;
      if (feed_.latest(p) && p.index != last_index) {
        last_index = p.index;
        Eigen::Quaterniond q_U(p.q_WU[0], p.q_WU[1], p.q_WU[2], p.q_WU[3]);
        Eigen::Quaterniond q_F(p.q_WF[0], p.q_WF[1], p.q_WF[2], p.q_WF[3]);
        // The feed's heading turn (LiveFeed::align_heading), once known; the page applies the same.
        const Eigen::Quaterniond q_align =
            feed_.heading_alignment().value_or(Eigen::Quaterniond::Identity());
        q_U = q_align * q_U;
        q_F = q_align * q_F;
        const MirrorSolution s = mirror.solve(q_U, q_F);
        const sim::TruthSample pose =
            mirror.pose_sample(s, static_cast<int64_t>(p.index), static_cast<int64_t>(p.t_s * 1e9));
        const sim::render::EstimateQ ghost{q_U, q_F};
        view.render(pose, &ghost, camera, image);
        auto png = std::make_shared<const std::vector<uint8_t>>(sim::render::encode_png(image));
        feed_.publish_image(std::move(png), p.index);
        ++rendered_;
      }
      // Sleep in short slices so stop() is prompt.
      while (!stop_ && std::chrono::steady_clock::now() < next)
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
      if (std::chrono::steady_clock::now() > next + period) next = std::chrono::steady_clock::now();
    }
  } catch (const std::exception& e) {
    error_ = e.what();
  }
}

}  // namespace armtwin::experiments::twin
