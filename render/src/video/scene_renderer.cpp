#include "scene_renderer.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <mutex>
#include <numbers>
#include <stdexcept>
#include <string>

#include <GL/gl.h>
#include <opencv2/imgproc.hpp>

#include "scene_decorations.hpp"
#include "stopwatch.hpp"

namespace render::detail {
namespace {

constexpr int kWallGroup = 1;

// Making and freeing GL contexts is serialised across recorders: mjr_makeContext fills MuJoCo's
// process-wide table of GL entry points, and Mesa sets up its JIT on the first context.
std::mutex& gl_setup_mutex() {
  static std::mutex mutex;
  return mutex;
}

// The full kinematic state rendering needs: poses, centres of mass, cameras and lights.
void forward_kinematics(const mjModel& model, mjData& data) {
  mj_kinematics(&model, &data);
  mj_comPos(&model, &data);
  mj_camlight(&model, &data);
}

// A camera straight above the walls (group 1 geoms that are above the floor), seeing all of them
// in a viewport of the given aspect; the model's extent when there are no walls.
mjvCamera topdown_camera(const mjModel& model, const mjData& data, double aspect) {
  double lo[2] = {std::numeric_limits<double>::max(), std::numeric_limits<double>::max()};
  double hi[2] = {std::numeric_limits<double>::lowest(), std::numeric_limits<double>::lowest()};
  for (int g = 0; g < model.ngeom; ++g) {
    if (model.geom_group[g] != kWallGroup) continue;
    const mjtNum* pos = data.geom_xpos + 3 * g;
    const mjtNum* mat = data.geom_xmat + 9 * g;
    double half[3];
    for (int k = 0; k < 3; ++k) {
      half[k] = model.geom_type[g] == mjGEOM_BOX
                    ? std::abs(mat[3 * k]) * model.geom_size[3 * g] + std::abs(mat[3 * k + 1]) * model.geom_size[3 * g + 1] +
                          std::abs(mat[3 * k + 2]) * model.geom_size[3 * g + 2]
                    : model.geom_rbound[g];
    }
    if (pos[2] + half[2] < 0.0) continue;  // parked under the floor
    for (int k = 0; k < 2; ++k) {
      lo[k] = std::min(lo[k], pos[k] - half[k]);
      hi[k] = std::max(hi[k], pos[k] + half[k]);
    }
  }
  double centre[2] = {model.stat.center[0], model.stat.center[1]};
  double half_w = model.stat.extent;
  double half_h = model.stat.extent;
  if (lo[0] <= hi[0]) {
    centre[0] = 0.5 * (lo[0] + hi[0]);
    centre[1] = 0.5 * (lo[1] + hi[1]);
    half_w = 0.5 * (hi[0] - lo[0]);
    half_h = 0.5 * (hi[1] - lo[1]);
  }
  const double tan_half_fovy = std::tan(0.5 * model.vis.global.fovy * std::numbers::pi / 180.0);
  mjvCamera camera;
  mjv_defaultCamera(&camera);
  camera.type = mjCAMERA_FREE;
  camera.lookat[0] = centre[0];
  camera.lookat[1] = centre[1];
  camera.lookat[2] = 0.0;
  camera.distance = 1.08 * std::max(half_h, half_w / aspect) / tan_half_fovy + 0.5;
  camera.azimuth = 90.0;  // image up is +y
  camera.elevation = -89.9;
  return camera;
}

}  // namespace

SceneRenderer::SceneRenderer(ModelPtr model, ModelBindings bindings, const RecorderOptions& options)
    : model_(std::move(model)),
      bindings_(std::move(bindings)),
      options_(options),
      layout_(frame_layout(options.width, options.height)),
      chase_(options.camera) {
  model_->vis.global.offwidth = options.width;
  model_->vis.global.offheight = options.height;
  model_->vis.quality.offsamples = options.multisamples;
  model_->vis.quality.shadowsize = options.shadow_size;
  // one quad per box face instead of 4 x 4: under directional lights and the headlight (what
  // the worlds use) it looks the same, and it cut llvmpipe's CPU time per office frame by a third
  model_->vis.quality.numquads = 1;
  data_.reset(mj_makeData(model_.get()));
  if (!data_) throw RenderError("render: mj_makeData failed");
  forward_kinematics(*model_, *data_);

  mjv_defaultScene(&scene_);
  mjv_defaultOption(&vis_option_);
  mjr_defaultContext(&context_);
  mjv_defaultCamera(&camera_);
  std::lock_guard setup(gl_setup_mutex());
  gl_ = std::make_unique<OsMesaContext>(options.width, options.height);
  try {
    mjv_makeScene(model_.get(), &scene_, std::max(2000, model_->ngeom + model_->nsite) + 2000);
    mjr_makeContext(model_.get(), &context_, mjFONTSCALE_100);
  } catch (const std::exception& e) {
    release_gl();
    throw RenderError(std::string("render: mjr_makeContext failed: ") + e.what());
  }
  mjr_setBuffer(mjFB_OFFSCREEN, &context_);
  if (context_.currentBuffer != mjFB_OFFSCREEN || context_.offWidth != options.width ||
      context_.offHeight != options.height) {
    release_gl();
    throw RenderError("render: no " + std::to_string(options.width) + "x" + std::to_string(options.height) +
                      " off-screen framebuffer (mjr_setBuffer)");
  }

  // draw what a viewer should see: geoms of the chosen groups, no sites, no rangefinder rays
  for (int g = 0; g < mjNGROUP; ++g) {
    vis_option_.geomgroup[g] = (options.geom_groups >> g) & 1u;
    vis_option_.sitegroup[g] = 0;
  }
  vis_option_.flags[mjVIS_RANGEFINDER] = 0;
  scene_.flags[mjRND_SHADOW] = options.shadow_size > 0;
  scene_.flags[mjRND_REFLECTION] = options.reflections;
  // the floor from the camera only: no shadow map, no reflection pass draws it
  if (options.cull_floor && options.shadow_size == 0 && !options.reflections) {
    floor_.emplace(*model_);
  }

  camera_.type = mjCAMERA_FREE;
  topdown_camera_ = topdown_camera(*model_, *data_,
                                   static_cast<double>(layout_.topdown.width) / layout_.topdown.height);
  rgb_.resize(static_cast<std::size_t>(options.multisamples == 0 ? 4 : 3) * options.width * options.height);
}

SceneRenderer::~SceneRenderer() {
  std::lock_guard setup(gl_setup_mutex());
  release_gl();
}

void SceneRenderer::release_gl() {
  mjr_freeContext(&context_);
  mjv_freeScene(&scene_);
  gl_.reset();
}

void SceneRenderer::load_state(const FrameState& frame) {
  std::copy(frame.qpos.begin(), frame.qpos.end(), data_->qpos);
  if (!frame.mocap_pos.empty()) std::copy(frame.mocap_pos.begin(), frame.mocap_pos.end(), data_->mocap_pos);
  if (!frame.mocap_quat.empty()) std::copy(frame.mocap_quat.begin(), frame.mocap_quat.end(), data_->mocap_quat);
  data_->time = frame.sim_time;
  forward_kinematics(*model_, *data_);
}

void SceneRenderer::aim_chase_camera(double sim_time) {
  const mjtNum* pos = data_->xpos + 3 * bindings_.robot_body;
  const mjtNum* mat = data_->xmat + 9 * bindings_.robot_body;
  const CameraPose pose = chase_.update(sim_time, pos[0], pos[1], pos[2], std::atan2(mat[3], mat[0]));
  std::copy(pose.lookat, pose.lookat + 3, camera_.lookat);
  camera_.distance = pose.distance;
  camera_.azimuth = pose.azimuth_deg;
  camera_.elevation = pose.elevation_deg;
}

void SceneRenderer::draw_topdown(std::vector<AlphaChange>& see_through) {
  // the ground truth shows the walls as they are, without shadows or reflections (cheaper)
  restore_alpha(scene_, see_through);
  mjv_updateCamera(model_.get(), data_.get(), &topdown_camera_, &scene_);
  if (floor_ && !topdown_view_) {
    // first top-down frame: the floor's lists now also hold what this camera sees
    topdown_view_ = CullView{mjv_averageCamera(scene_.camera, scene_.camera + 1),
                             static_cast<double>(layout_.topdown.width) / layout_.topdown.height};
    floor_->prepare(scene_, context_, {*main_view_, *topdown_view_});
  }
  const mjtByte shadow = scene_.flags[mjRND_SHADOW];
  const mjtByte reflection = scene_.flags[mjRND_REFLECTION];
  scene_.flags[mjRND_SHADOW] = 0;
  scene_.flags[mjRND_REFLECTION] = 0;
  const mjrRect viewport{layout_.topdown.x, options_.height - layout_.topdown.y - layout_.topdown.height,
                         layout_.topdown.width, layout_.topdown.height};
  mjr_render(viewport, &scene_, &context_);
  scene_.flags[mjRND_SHADOW] = shadow;
  scene_.flags[mjRND_REFLECTION] = reflection;
}

RenderTimes SceneRenderer::render(const FrameState& frame, cv::Mat& bgr) {
  RenderTimes times;
  const auto start = std::chrono::steady_clock::now();
  load_state(frame);
  aim_chase_camera(frame.sim_time);
  mjv_updateScene(model_.get(), data_.get(), &vis_option_, nullptr, &camera_, mjCAT_ALL, &scene_);

  mjtNum eye[3];
  mjv_cameraInModel(eye, nullptr, nullptr, &scene_);
  std::vector<AlphaChange> see_through;
  if (options_.see_through_walls) {
    const mjtNum* robot = data_->xpos + 3 * bindings_.robot_body;
    const mjtNum target[3] = {robot[0], robot[1], robot[2] + options_.camera.look_height_m};
    see_through = see_through_occluders(scene_, *model_, *data_, kWallGroup, eye, target);
  }
  const int first_decoration = scene_.ngeom;
  add_sonar_fans(scene_, frame.sonars);
  add_bumper_lights(scene_, *model_, *data_, bindings_.bumper_sites, frame.bumpers_pressed);
  finish_decorations(scene_, first_decoration, eye);

  const mjrRect full{0, 0, options_.width, options_.height};
  if (floor_) {
    main_view_ = CullView{mjv_averageCamera(scene_.camera, scene_.camera + 1),
                          static_cast<double>(options_.width) / options_.height};
    std::vector<CullView> views{*main_view_};
    if (topdown_view_) views.push_back(*topdown_view_);
    floor_->prepare(scene_, context_, views);
  }
  mjr_render(full, &scene_, &context_);
  if (options_.show_topdown) draw_topdown(see_through);
  mjr_finish();
  times.render_ms = ms_since(start);

  const auto readback = std::chrono::steady_clock::now();
  int channels = 3;
  if (options_.multisamples == 0) {
    // mjr_render left its off-screen framebuffer bound for reading (and with no multisampling
    // there is nothing to resolve): read it as stored, RGBA (callgrind: 1.3 M instructions a
    // 640x480 frame, against 3.5 M for mjr_readPixels' GL_RGB; the same bytes)
    glReadPixels(0, 0, options_.width, options_.height, GL_RGBA, GL_UNSIGNED_BYTE, rgb_.data());
    channels = 4;
  } else {
    mjr_readPixels(rgb_.data(), nullptr, full, &context_);
  }
  // bottom row first -> top row first, and to BGR, in one pass
  bgr.create(options_.height, options_.width, CV_8UC3);
  const std::size_t row_bytes = static_cast<std::size_t>(channels) * options_.width;
  for (int row = 0; row < options_.height; ++row) {
    const cv::Mat source(1, options_.width, channels == 4 ? CV_8UC4 : CV_8UC3,
                         rgb_.data() + row_bytes * static_cast<std::size_t>(options_.height - 1 - row));
    cv::Mat target = bgr.row(row);
    cv::cvtColor(source, target, channels == 4 ? cv::COLOR_RGBA2BGR : cv::COLOR_RGB2BGR);
  }
  times.readback_ms = ms_since(readback);
  return times;
}

}  // namespace render::detail
