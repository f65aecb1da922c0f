// SPDX-License-Identifier: Apache-2.0
#include "flyco/perception/dnn_segmenter.hpp"

#include <filesystem>
#include <opencv2/imgproc.hpp>

namespace flyco::perception {
namespace {

platform::Status read_net(const std::string& path, cv::dnn::Net& net) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) return platform::Status::error(path + ": no such model file");
  try {
    net = cv::dnn::readNetFromONNX(path);
  } catch (const cv::Exception& e) {
    return platform::Status::error(path + ": OpenCV cannot read the model: " + e.msg);
  }
  if (net.empty()) return platform::Status::error(path + ": the model has no layers");
  return platform::Status::ok();
}

platform::Status set_target(const std::string& target, cv::dnn::Net& net) {
  if (target == "cpu") {
    net.setPreferableBackend(cv::dnn::DNN_BACKEND_OPENCV);
    net.setPreferableTarget(cv::dnn::DNN_TARGET_CPU);
  } else if (target == "cuda" || target == "cuda_fp16") {
    net.setPreferableBackend(cv::dnn::DNN_BACKEND_CUDA);
    net.setPreferableTarget(target == "cuda" ? cv::dnn::DNN_TARGET_CUDA : cv::dnn::DNN_TARGET_CUDA_FP16);
  } else {
    return platform::Status::error("dnn segmenter: target '" + target + "' is not cpu, cuda or cuda_fp16");
  }
  return platform::Status::ok();
}

// The prompt the back end gives itself from a keyframe: its mask's box and centroid.
bool prompt_from_keyframe(const MemoryEntry& k, Prompt& out) {
  if (k.box.empty()) return false;
  const cv::Moments m = cv::moments(k.mask, true);
  if (m.m00 <= 0) return false;
  out.boxes.assign(1, cv::Rect2f(k.box));
  out.points.assign(1, {cv::Point2f(float(m.m10 / m.m00), float(m.m01 / m.m00)), true});
  return true;
}

}  // namespace

platform::Status validate(const DnnSegmenterConfig& c) {
  if (c.model_path.empty()) return platform::Status::error("dnn segmenter: model_path is empty");
  if (c.input_width < 8 || c.input_height < 8)
    return platform::Status::error("dnn segmenter: input_width and input_height must be at least 8");
  for (double s : c.std)
    if (!(s > 0)) return platform::Status::error("dnn segmenter: std must be positive per channel");
  if (c.image_input.empty() || c.mask_output.empty())
    return platform::Status::error("dnn segmenter: image_input and mask_output must be named");
  if (!c.decoder_path.empty() && (c.encoder_outputs.empty() || c.points_input.empty() || c.labels_input.empty()))
    return platform::Status::error("dnn segmenter: a decoder needs encoder_outputs, points_input and labels_input");
  return platform::Status::ok();
}

platform::Status DnnSegmenter::load(const DnnSegmenterConfig& config, std::unique_ptr<DnnSegmenter>& out) {
  if (platform::Status s = validate(config); !s) return s;
  std::unique_ptr<DnnSegmenter> seg(new DnnSegmenter(config));
  if (platform::Status s = read_net(config.model_path, seg->encoder_); !s) return s;
  if (platform::Status s = set_target(config.target, seg->encoder_); !s) return s;
  if (!config.decoder_path.empty()) {
    if (platform::Status s = read_net(config.decoder_path, seg->decoder_); !s) return s;
    if (platform::Status s = set_target(config.target, seg->decoder_); !s) return s;
  }
  out = std::move(seg);
  return platform::Status::ok();
}

platform::Status DnnSegmenter::infer(const cv::Mat3b& image, const Prompt& prompt, cv::Mat1f& logits) {
  const cv::Size input(config_.input_width, config_.input_height);
  cv::dnn::blobFromImage(image, 1.0, input, cv::Scalar(config_.mean[0], config_.mean[1], config_.mean[2]),
                         /*swapRB=*/true, /*crop=*/false, CV_32F)
      .copyTo(blob_);
  // blobFromImage subtracts the mean; divide each channel plane by its std.
  for (int c = 0; c < 3; ++c) {
    cv::Mat plane(input, CV_32F, blob_.ptr<float>(0, c));
    plane /= config_.std[std::size_t(c)];
  }
  cv::Mat raw;
  try {
    if (config_.decoder_path.empty()) {
      encoder_.setInput(blob_, config_.image_input);
      raw = encoder_.forward(config_.mask_output);
    } else {
      encoder_.setInput(blob_, config_.image_input);
      std::vector<cv::Mat> embeddings;
      encoder_.forward(embeddings, config_.encoder_outputs);
      for (std::size_t i = 0; i < embeddings.size(); ++i) decoder_.setInput(embeddings[i], config_.encoder_outputs[i]);
      // SAM's prompt convention, in the model's input pixels.
      const float sx = float(input.width) / float(image.cols), sy = float(input.height) / float(image.rows);
      std::vector<float> coords, labels;
      for (const PointPrompt& p : prompt.points) {
        coords.insert(coords.end(), {p.pixel.x * sx, p.pixel.y * sy});
        labels.push_back(p.positive ? 1.0F : 0.0F);
      }
      for (const cv::Rect2f& b : prompt.boxes) {
        coords.insert(coords.end(), {b.x * sx, b.y * sy, (b.x + b.width) * sx, (b.y + b.height) * sy});
        labels.insert(labels.end(), {2.0F, 3.0F});
      }
      const int n = int(labels.size());
      const int coord_dims[3] = {1, n, 2}, label_dims[2] = {1, n};
      decoder_.setInput(cv::Mat(3, coord_dims, CV_32F, coords.data()).clone(), config_.points_input);
      decoder_.setInput(cv::Mat(2, label_dims, CV_32F, labels.data()).clone(), config_.labels_input);
      raw = decoder_.forward(config_.mask_output);
    }
  } catch (const cv::Exception& e) {
    return platform::Status::error("dnn segmenter: inference failed: " + e.msg);
  }
  if (raw.dims != 4 || raw.size[0] != 1 || raw.size[1] < 1)
    return platform::Status::error("dnn segmenter: " + config_.mask_output + " is not [1, K, h, w]");
  const cv::Mat first(raw.size[2], raw.size[3], CV_32F, raw.ptr<float>(0, 0));
  cv::resize(first, logits, image.size(), 0, 0, cv::INTER_LINEAR);
  return platform::Status::ok();
}

void DnnSegmenter::select_regions(const Prompt& prompt, cv::Mat1b& mask) const {
  cv::Mat1i regions;
  const int n = cv::connectedComponents(mask, regions, 8, CV_32S);
  std::vector<std::uint8_t> keep(std::size_t(n), 0);
  for (const PointPrompt& p : prompt.points) {
    const int u = int(p.pixel.x), v = int(p.pixel.y);
    if (p.positive && u >= 0 && v >= 0 && u < mask.cols && v < mask.rows && regions(v, u) > 0) keep[std::size_t(regions(v, u))] = 1;
  }
  if (!prompt.boxes.empty()) {
    // A region is the boxed object when most of it lies inside the box.
    std::vector<int> inside(std::size_t(n), 0), total(std::size_t(n), 0);
    const cv::Rect box = cv::Rect(prompt.boxes.front()) & cv::Rect(0, 0, mask.cols, mask.rows);
    for (int v = 0; v < mask.rows; ++v)
      for (int u = 0; u < mask.cols; ++u) {
        const int r = regions(v, u);
        if (r == 0) continue;
        ++total[std::size_t(r)];
        inside[std::size_t(r)] += box.contains({u, v});
      }
    for (int r = 1; r < n; ++r)
      if (total[std::size_t(r)] > 0 && 2 * inside[std::size_t(r)] > total[std::size_t(r)]) keep[std::size_t(r)] = 1;
  }
  for (int v = 0; v < mask.rows; ++v)
    for (int u = 0; u < mask.cols; ++u) mask(v, u) = keep[std::size_t(regions(v, u))] ? 255 : 0;
}

platform::Status DnnSegmenter::segment(const SegmentRequest& request, Segmentation& out) {
  out.mask.release();
  out.features.release();
  out.score = 0;
  if (request.image.empty()) return platform::Status::error("dnn segmenter: empty image");
  Prompt prompt;
  if (request.prompt != nullptr) prompt = *request.prompt;
  if (!prompt.has_visual()) {
    bool found = false;
    for (const MemoryEntry* k : request.keyframes)
      if (k != nullptr && (found = prompt_from_keyframe(*k, prompt))) break;
    if (!found) {  // nothing to track: an empty mask, as a lost tracker gives
      out.mask = cv::Mat1b(request.image.size(), std::uint8_t{0});
      return platform::Status::ok();
    }
  }
  if (platform::Status s = infer(request.image, prompt, logits_); !s) return s;
  cv::compare(logits_, cv::Scalar(config_.mask_threshold), out.mask, cv::CMP_GT);
  if (config_.decoder_path.empty()) select_regions(prompt, out.mask);
  // Score: the mean sigmoid of the logits over the mask, the model's own confidence in it.
  const double area = cv::countNonZero(out.mask);
  if (area > 0) {
    cv::Mat probability;
    cv::exp(-logits_, probability);
    probability += 1.0;
    cv::divide(1.0, probability, probability);
    out.score = float(cv::mean(probability, out.mask)[0]);
  }
  return platform::Status::ok();
}

}  // namespace flyco::perception
