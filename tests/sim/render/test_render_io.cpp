// PNG files, the ffmpeg video writer and the render job over truth / estimate CSVs.
#include "render_test_util.hpp"
#include "sim/io/text_io.hpp"
#include "sim/render/image.hpp"
#include "sim/render/render_job.hpp"
#include "sim/render/video_writer.hpp"
#include "sim/truth/truth_io.hpp"
#include "tests/support/test_files.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

namespace armtwin::sim::render {
namespace {
using io::shell_quote;

namespace fs = std::filesystem;

fs::path temp_dir(const std::string& name) {
  return ::armtwin::test::fresh_process_dir("render_", name);
}

std::string run(const std::string& cmd) {
  std::FILE* p = popen(cmd.c_str(), "r");
  if (!p) return "";
  std::string out;
  char buf[512];
  while (std::fgets(buf, sizeof buf, p)) out += buf;
  pclose(p);
  while (!out.empty() && (out.back() == '\n' || out.back() == '\r')) out.pop_back();
  return out;
}

// "width,height,frames" of the first video stream, counted by decoding (ffprobe).
std::string probe(const fs::path& mp4) {
  return run(
      "ffprobe -v error -select_streams v:0 -count_frames -show_entries "
      "stream=width,height,nb_read_frames -of csv=p=0 " +
      shell_quote(mp4.string()) + " 2>&1");
}

Image pattern(int w, int h) {
  Image img{w, h, std::vector<uint8_t>(static_cast<size_t>(w) * h * 3)};
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < 3; ++c)
        img.rgb[3 * (static_cast<size_t>(y) * w + x) + c] =
            static_cast<uint8_t>((x * 7 + y * 13 + c * 101 + x * y) & 0xff);
  return img;
}

TEST(Png, GivenPatternImageWhenWrittenAndReadBackThenSamePixelsAndNoTemporaryLeft) {
  const fs::path d = temp_dir("png");
  const Image img = pattern(37, 23);  // odd sizes: no row padding assumptions
  const fs::path p = d / "a.png";
  write_png(p.string(), img);
  EXPECT_FALSE(fs::exists(p.string() + ".tmp"));
  std::ifstream f(p, std::ios::binary);
  char sig[8];
  f.read(sig, 8);
  EXPECT_EQ(std::string(sig + 1, 3), "PNG");
  const Image back = read_png(p.string());
  EXPECT_EQ(back.width, 37);
  EXPECT_EQ(back.height, 23);
  EXPECT_EQ(back.rgb, img.rgb);
  fs::remove_all(d);
}

TEST(Png, GivenRenderedFrameWhenRoundTrippedThenIdentical) {
  const models::ArmModel arm = models::load_arm_urdf("models/arm.urdf");
  ArmView view(arm, models::SceneOptions{}, 96, 72);
  TruthSample s;
  s.joint_count = 5;
  s.q_joint[3] = 1.0;
  const Image img = view.render(s, nullptr, Camera::arm_default());
  const fs::path d = temp_dir("png2");
  write_png((d / "f.png").string(), img);
  EXPECT_EQ(read_png((d / "f.png").string()).rgb, img.rgb);
  fs::remove_all(d);
}

TEST(Png, GivenAMissingDirectoryWhenWrittenThenItIsCreated) {
  const fs::path d = temp_dir("png_mkdir");
  const fs::path p = d / "a" / "b" / "x.png";
  write_png(p.string(), pattern(4, 4));
  EXPECT_EQ(read_png(p.string()).rgb, pattern(4, 4).rgb);
}

TEST(Png, GivenAPathBelowAPlainFileWhenWrittenThenErrorNamesPath) {
  // GIVEN a directory that cannot exist: its parent is a file
  const fs::path d = temp_dir("png_under_file");
  const fs::path file = d / "plain";
  std::ofstream(file) << "x";
  const std::string p = (file / "x.png").string();
  try {
    write_png(p, pattern(4, 4));
    FAIL() << "no exception";
  } catch (const RenderError& e) {
    EXPECT_NE(std::string(e.what()).find(p), std::string::npos) << e.what();
  }
}

TEST(VideoWriter, GivenTwelveFramesWhenClosedThenFfprobeCountsTwelveFramesOfTheRightSize) {
  const fs::path d = temp_dir("mp4");
  const fs::path p = d / "v.mp4";
  {
    VideoWriter v(p.string(), 64, 48, 25);
    for (int i = 0; i < 12; ++i) {
      Image f = pattern(64, 48);
      for (auto& b : f.rgb) b = static_cast<uint8_t>(b + 20 * i);
      v.write(f);
    }
    EXPECT_FALSE(fs::exists(p));  // only the temporary exists before close
    v.close();
    EXPECT_EQ(v.frames(), 12);
  }
  ASSERT_TRUE(fs::exists(p));
  EXPECT_GT(fs::file_size(p), 0u);
  EXPECT_FALSE(fs::exists(p.string() + ".tmp"));
  EXPECT_EQ(probe(p), "64,48,12");
  fs::remove_all(d);
}

TEST(VideoWriter, GivenWrongFrameSizeOrOddSizeThenThrowsAndLeavesNoFile) {
  const fs::path d = temp_dir("mp4bad");
  const fs::path p = d / "v.mp4";
  EXPECT_THROW(VideoWriter(p.string(), 63, 48, 25), RenderError);
  {
    VideoWriter v(p.string(), 64, 48, 25);
    EXPECT_THROW(v.write(pattern(32, 24)), RenderError);
  }  // destroyed without close
  EXPECT_FALSE(fs::exists(p));
  EXPECT_FALSE(fs::exists(p.string() + ".tmp"));
  fs::remove_all(d);
}

const std::vector<std::string> kJoints = {"shoulder_flexion", "shoulder_abduction",
                                          "shoulder_rotation", "elbow_flexion",
                                          "forearm_pronation"};

// 9 samples at 1 kHz with the elbow bending 0.1 rad per sample.
void write_truth(const fs::path& p) {
  TruthCsvWriter w(p.string(), kJoints);
  for (int k = 0; k < 9; ++k) {
    TruthSample s;
    s.k = k;
    s.t_ns = k * 1000000LL;
    s.joint_count = 5;
    s.q_joint[3] = 0.1 * k;
    w.write(s);
  }
  w.commit();
}

TEST(EstimateCsv, GivenRowsInSecondsWhenLookedUpThenZeroOrderHold) {
  const fs::path d = temp_dir("est");
  const fs::path p = d / "e.csv";
  {
    std::ofstream f(p);
    f << "t_s,x,ua_qw,ua_qx,ua_qy,ua_qz,fa_qw,fa_qx,fa_qy,fa_qz\n"
      << "0.002,9,1,0,0,0,1,0,0,0\n"
      << "0.005,9,0,0,0,1.2,0,1,0,0\n";  // not normalised: read as unit (0,0,0,1)
  }
  const auto rows = read_estimate_csv(p.string());
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].t_ns, 2000000);
  EXPECT_EQ(rows[1].t_ns, 5000000);
  EXPECT_DOUBLE_EQ(rows[1].q_WS[0].z(), 1.0);
  EXPECT_DOUBLE_EQ(rows[1].q_WS[1].x(), 1.0);
  EXPECT_EQ(estimate_at(rows, 1999999), nullptr);
  EXPECT_EQ(estimate_at(rows, 2000000), &rows[0]);
  EXPECT_EQ(estimate_at(rows, 4999999), &rows[0]);
  EXPECT_EQ(estimate_at(rows, 5000000), &rows[1]);
  EXPECT_EQ(estimate_at(rows, 99000000), &rows[1]);
  fs::remove_all(d);
}

TEST(EstimateCsv, GivenBadCellOrMissingColumnThenErrorNamesFileLineAndColumn) {
  const fs::path d = temp_dir("estbad");
  const fs::path p = d / "e.csv";
  {
    std::ofstream f(p);
    f << "t_ns,ua_qw,ua_qx,ua_qy,ua_qz,fa_qw,fa_qx,fa_qy,fa_qz\n0,1,0,0,0,1,0,0,0\n"
      << "1000,1,0,zz,0,1,0,0,0\n";
  }
  try {
    read_estimate_csv(p.string());
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(p.string() + ":3: column 'ua_qy'"), std::string::npos)
        << e.what();
  }
  try {
    read_estimate_csv(p.string(), "after_");
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(":1: no column 'after_ua_qw'"), std::string::npos)
        << e.what();
  }
  fs::remove_all(d);
}

TEST(RenderJob, GivenNineSampleTruthWhenRenderedEverySecondThenFivePngsAndFiveFrameMp4) {
  // GIVEN a 9-sample truth CSV, used as its own estimate (its node q_WS columns are identity)
  const fs::path d = temp_dir("job");
  write_truth(d / "truth.csv");
  RenderJob job;
  job.truth_csv = (d / "truth.csv").string();
  job.estimate_csv = job.truth_csv;
  job.out_dir = (d / "out").string();
  job.every_n = 2;
  job.width = 96;
  job.height = 72;
  // WHEN rendered
  const RenderJobResult r = run_render_job(job);
  // THEN samples 0, 2, 4, 6, 8 give frames, at 1 / (2 ms) = 500 fps
  EXPECT_EQ(r.truth_rows, 9);
  EXPECT_EQ(r.frames, 5);
  EXPECT_DOUBLE_EQ(r.video_fps, 500.0);
  for (int i = 0; i < 5; ++i) {
    const Image img = read_png(frame_path(r.frames_dir, i));
    EXPECT_EQ(img.width, 96);
    EXPECT_EQ(img.height, 72);
  }
  EXPECT_FALSE(fs::exists(frame_path(r.frames_dir, 5)));
  EXPECT_EQ(probe(r.mp4_path), "96,72,5");
  // AND the frames differ (the elbow bends), the same sample gives the same picture
  EXPECT_NE(read_png(frame_path(r.frames_dir, 0)).rgb, read_png(frame_path(r.frames_dir, 4)).rgb);
  render_still(job, 0.0, (d / "still.png").string());
  EXPECT_EQ(read_png((d / "still.png").string()).rgb, read_png(frame_path(r.frames_dir, 0)).rgb);
  // AND the CLI entry reports success
  EXPECT_EQ(render_truth_csv(job.truth_csv, "", (d / "cli").string(), 4, false), 0);
  EXPECT_TRUE(fs::exists(frame_path((d / "cli" / "frames").string(), 2)));
  EXPECT_EQ(render_truth_csv((d / "missing.csv").string(), "", (d / "cli2").string(), 4, false), 1);
  fs::remove_all(d);
}

}  // namespace
}  // namespace armtwin::sim::render
