#include "video_file.hpp"

#include <mutex>
#include <string>
#include <system_error>

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/dict.h>
#include <libavutil/error.h>
#include <libavutil/frame.h>
#include <libavutil/log.h>
#include <libavutil/rational.h>
#include <libswscale/swscale.h>
}

#include "mp4_boxes.hpp"
#include "render/recorder.hpp"

namespace render::detail {
namespace {

std::string reason(int error) {
  char text[AV_ERROR_MAX_STRING_SIZE] = "";
  av_strerror(error, text, sizeof text);
  return text;
}

// A dictionary of options, freed on every path.
struct Options {
  AVDictionary* dict = nullptr;
  ~Options() { av_dict_free(&dict); }
  Options& set(const char* key, const char* value) {
    av_dict_set(&dict, key, value, 0);
    return *this;
  }
};

// FFmpeg's own log lines (libx264's statistics at the end of every file) stay out of the
// episode's output: failures come back as RenderError instead.
void quiet_ffmpeg() {
  static std::once_flag once;
  std::call_once(once, [] { av_log_set_level(AV_LOG_QUIET); });
}

}  // namespace

VideoFile::VideoFile(std::filesystem::path path, int width, int height, double fps)
    : path_(std::move(path)), partial_(partial_video_path(path_)), width_(width), height_(height) {
  quiet_ffmpeg();
  const std::string where = "'" + partial_.string() + "'";
  const auto fail = [&](const std::string& what) {
    release();
    throw RenderError("render: cannot open an H.264 (avc1) MP4 writer for " + where + ": " + what);
  };
  if (avformat_alloc_output_context2(&format_, nullptr, "mp4", partial_.c_str()) < 0 || !format_) {
    fail("no MP4 muxer");
  }
  const AVCodec* x264 = avcodec_find_encoder_by_name("libx264");
  if (!x264) fail("FFmpeg has no libx264 encoder");
  stream_ = avformat_new_stream(format_, nullptr);
  codec_ = avcodec_alloc_context3(x264);
  frame_ = av_frame_alloc();
  packet_ = av_packet_alloc();
  if (!stream_ || !codec_ || !frame_ || !packet_) fail("out of memory");

  const AVRational rate = av_d2q(fps, 1000000);
  codec_->width = width;
  codec_->height = height;
  codec_->pix_fmt = AV_PIX_FMT_YUV420P;
  codec_->framerate = rate;
  codec_->time_base = av_inv_q(rate);
  if (format_->oformat->flags & AVFMT_GLOBALHEADER) codec_->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
  Options encoder;
  encoder.set("preset", kX264Preset).set("crf", kX264Crf).set("profile", "high");
  if (const int e = avcodec_open2(codec_, x264, &encoder.dict); e < 0) fail("libx264: " + reason(e));
  if (const int e = avcodec_parameters_from_context(stream_->codecpar, codec_); e < 0) fail(reason(e));
  stream_->time_base = codec_->time_base;
  stream_->avg_frame_rate = rate;

  frame_->format = AV_PIX_FMT_YUV420P;
  frame_->width = width;
  frame_->height = height;
  if (const int e = av_frame_get_buffer(frame_, 0); e < 0) fail(reason(e));
  // the colour conversion OpenCV's writer used (bicubic chroma filtering): the same picture
  convert_ = sws_getContext(width, height, AV_PIX_FMT_BGR24, width, height, AV_PIX_FMT_YUV420P, SWS_BICUBIC,
                            nullptr, nullptr, nullptr);
  if (!convert_) fail("no BGR to YUV 4:2:0 conversion");

  if (const int e = avio_open(&format_->pb, partial_.c_str(), AVIO_FLAG_WRITE); e < 0) fail(reason(e));
  Options muxer;
  muxer.set("movflags", "+faststart");
  if (const int e = avformat_write_header(format_, &muxer.dict); e < 0) fail(reason(e));
}

VideoFile::~VideoFile() { release(); }

void VideoFile::release() {
  if (format_ && format_->pb) avio_closep(&format_->pb);  // an unfinished file keeps its temporary name
  sws_freeContext(convert_);
  convert_ = nullptr;
  av_packet_free(&packet_);
  av_frame_free(&frame_);
  avcodec_free_context(&codec_);
  avformat_free_context(format_);
  format_ = nullptr;
}

void VideoFile::write(const cv::Mat& bgr) {
  if (bgr.cols != width_ || bgr.rows != height_ || bgr.type() != CV_8UC3) {
    throw RenderError("render: a " + std::to_string(bgr.cols) + "x" + std::to_string(bgr.rows) +
                      " frame for a " + std::to_string(width_) + "x" + std::to_string(height_) + " video");
  }
  if (const int e = av_frame_make_writable(frame_); e < 0) throw RenderError("render: encoder frame: " + reason(e));
  const std::uint8_t* source[1] = {bgr.data};
  const int stride[1] = {static_cast<int>(bgr.step[0])};
  sws_scale(convert_, source, stride, 0, height_, frame_->data, frame_->linesize);
  frame_->pts = next_pts_++;
  send(frame_);
}

void VideoFile::send(const AVFrame* frame) {
  if (const int e = avcodec_send_frame(codec_, frame); e < 0) throw RenderError("render: libx264: " + reason(e));
  for (;;) {
    const int e = avcodec_receive_packet(codec_, packet_);
    if (e == AVERROR(EAGAIN) || e == AVERROR_EOF) return;
    if (e < 0) throw RenderError("render: libx264: " + reason(e));
    av_packet_rescale_ts(packet_, codec_->time_base, stream_->time_base);
    packet_->stream_index = stream_->index;
    const int w = av_interleaved_write_frame(format_, packet_);  // takes the packet's data
    if (w < 0) throw RenderError("render: writing '" + partial_.string() + "': " + reason(w));
  }
}

void VideoFile::finish() {
  send(nullptr);
  if (const int e = av_write_trailer(format_); e < 0) {
    throw RenderError("render: finishing '" + partial_.string() + "': " + reason(e));
  }
  if (const int e = avio_closep(&format_->pb); e < 0) {
    throw RenderError("render: closing '" + partial_.string() + "': " + reason(e));
  }
  std::error_code error;
  if (std::filesystem::file_size(partial_, error) == 0 || error) {
    throw RenderError("render: the video writer left no data in '" + partial_.string() + "'");
  }
  // the writer reports no write error: a full disk shows only in the file
  if (const std::optional<std::string> problem = mp4_problem(partial_)) {
    throw RenderError("render: the video '" + partial_.string() + "' is incomplete: " + *problem);
  }
  std::filesystem::rename(partial_, path_, error);
  if (error) {
    throw RenderError("render: cannot rename '" + partial_.string() + "' to '" + path_.string() +
                      "': " + error.message());
  }
}

}  // namespace render::detail
