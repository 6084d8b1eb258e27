#include "test_world.hpp"

#include <cmath>
#include <mutex>
#include <stdexcept>
#include <string>

#include <opencv2/core.hpp>

namespace render::testing {
namespace {

const char* const kWorld = R"(
<mujoco model="render_test_world">
  <visual><global offwidth="640" offheight="480"/></visual>
  <asset>
    <texture name="floor" type="2d" builtin="checker" rgb1=".55 .55 .5" rgb2=".38 .38 .36" width="256" height="256"/>
    <material name="floor" texture="floor" texrepeat="8 8"/>
  </asset>
  <worldbody>
    <light pos="0 0 6" dir="0 0 -1" directional="true" castshadow="true"/>
    <geom name="floor" type="plane" size="6 6 0.1" material="floor"/>
    <geom name="wall_east"  type="box" pos="4 0 0.4"  size="0.05 4 0.4" rgba=".75 .75 .7 1" group="1"/>
    <geom name="wall_west"  type="box" pos="-4 0 0.4" size="0.05 4 0.4" rgba=".75 .75 .7 1" group="1"/>
    <geom name="wall_north" type="box" pos="0 4 0.4"  size="4 0.05 0.4" rgba=".7 .75 .75 1" group="1"/>
    <geom name="wall_south" type="box" pos="0 -4 0.4" size="4 0.05 0.4" rgba=".7 .75 .75 1" group="1"/>
    <geom name="pillar" type="cylinder" pos="1.5 1.5 0.4" size="0.2 0.4" rgba=".2 .5 .8 1" group="1"/>
    <body name="obstacle0" mocap="true" pos="10 10 -1">
      <geom type="box" size="0.15 0.15 0.25" rgba=".1 .6 .2 1" group="1"/>
    </body>
    <body name="pioneer" pos="0 0 0.12">
      <freejoint name="pioneer_root"/>
      <geom name="chassis" type="box" size="0.22 0.19 0.1" rgba="0.85 0.1 0.1 1" group="2"/>
      <geom name="deck" type="box" pos="0 0 0.105" size="0.2 0.17 0.005" rgba=".12 .12 .12 1" group="2"/>
      <site name="bumper_front_0" type="box" size="0.012 0.045 0.03" pos=" 0.148 -0.189 0" euler="0 0 -52"/>
      <site name="bumper_front_1" type="box" size="0.012 0.045 0.03" pos=" 0.227 -0.078 0" euler="0 0 -19"/>
      <site name="bumper_front_2" type="box" size="0.012 0.045 0.03" pos=" 0.240  0     0" euler="0 0 0"/>
      <site name="bumper_front_3" type="box" size="0.012 0.045 0.03" pos=" 0.227  0.078 0" euler="0 0 19"/>
      <site name="bumper_front_4" type="box" size="0.012 0.045 0.03" pos=" 0.148  0.189 0" euler="0 0 52"/>
      <site name="bumper_rear_0"  type="box" size="0.012 0.045 0.03" pos="-0.148  0.189 0" euler="0 0 -52"/>
      <site name="bumper_rear_1"  type="box" size="0.012 0.045 0.03" pos="-0.227  0.078 0" euler="0 0 -19"/>
      <site name="bumper_rear_2"  type="box" size="0.012 0.045 0.03" pos="-0.240  0     0" euler="0 0 0"/>
      <site name="bumper_rear_3"  type="box" size="0.012 0.045 0.03" pos="-0.227 -0.078 0" euler="0 0 19"/>
      <site name="bumper_rear_4"  type="box" size="0.012 0.045 0.03" pos="-0.148 -0.189 0" euler="0 0 52"/>
    </body>
  </worldbody>
</mujoco>
)";

struct VfsDeleter {
  void operator()(mjVFS* vfs) const {
    mj_deleteVFS(vfs);
    delete vfs;
  }
};

}  // namespace

ModelPtr load_mjcf(const char* xml) {
  std::unique_ptr<mjVFS, VfsDeleter> vfs(new mjVFS);
  mj_defaultVFS(vfs.get());
  const int size = static_cast<int>(std::string(xml).size());
  if (mj_makeEmptyFileVFS(vfs.get(), "world.xml", size) != 0) throw std::runtime_error("VFS is full");
  const int index = mj_findFileVFS(vfs.get(), "world.xml");
  std::copy(xml, xml + size, static_cast<char*>(vfs->filedata[index]));
  char error[1000] = "";
  ModelPtr model(mj_loadXML("world.xml", vfs.get(), error, sizeof error));
  if (!model) throw std::runtime_error(std::string("inline MJCF: ") + error);
  return model;
}

ModelPtr load_test_world() { return load_mjcf(kWorld); }

ModelPtr load_file(const char* path) {
  char error[1000] = "";
  ModelPtr model(mj_loadXML(path, nullptr, error, sizeof error));
  if (!model) throw std::runtime_error(std::string(path) + ": " + error);
  return model;
}

FrameState robot_at(const mjModel& model, double t, double x, double y, double heading) {
  FrameState frame;
  frame.sim_time = t;
  frame.qpos.assign(model.qpos0, model.qpos0 + model.nq);
  const int joint = mj_name2id(&model, mjOBJ_JOINT, "pioneer_root");
  const int adr = model.jnt_qposadr[joint];
  frame.qpos[adr + 0] = x;
  frame.qpos[adr + 1] = y;
  frame.qpos[adr + 3] = std::cos(0.5 * heading);
  frame.qpos[adr + 4] = 0.0;
  frame.qpos[adr + 5] = 0.0;
  frame.qpos[adr + 6] = std::sin(0.5 * heading);
  return frame;
}

RecorderOptions small_frames(int width, int height) {
  RecorderOptions options;
  options.width = width;
  options.height = height;
  options.show_text = false;
  options.show_map_inset = false;
  return options;
}

std::string start_failure(const mjModel& model, RecorderOptions options) {
  try {
    Recorder recorder(model, std::move(options));
  } catch (const RenderError& e) {
    return e.what();
  }
  return "";
}

std::vector<cv::Mat> render_frames(const mjModel& model, RecorderOptions options,
                                   const std::vector<FrameState>& frames) {
  std::mutex mutex;
  std::vector<cv::Mat> images;
  options.on_frame = [&](const FrameImage& image) {
    const cv::Mat view(image.height, image.width, CV_8UC3, const_cast<std::uint8_t*>(image.bgr.data()));
    std::lock_guard lock(mutex);
    images.push_back(view.clone());
  };
  Recorder recorder(model, std::move(options));
  for (const FrameState& frame : frames) recorder.submit(frame);
  recorder.close();
  return images;
}

double mean_difference(const cv::Mat& a, const cv::Mat& b) {
  cv::Mat diff;
  cv::absdiff(a, b, diff);
  const cv::Scalar per_channel = cv::mean(diff);
  return (per_channel[0] + per_channel[1] + per_channel[2]) / 3.0;
}

}  // namespace render::testing
