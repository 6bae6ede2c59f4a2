#include "uraftRefinementImages.h"

#include "uraftImagePreprocessing.h"

#include <opencv2/core/parallel/backend/parallel_for.openmp.hpp>
#include <opencv2/imgproc.hpp>

#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>

namespace uraft
{

cv::Mat
ToNormalizedGray8(const ImageType * image, double smoothingSigma)
{
  const auto size = image->GetBufferedRegion().GetSize();
  const cv::Mat pixels(static_cast<int>(size[1]), static_cast<int>(size[0]), CV_32FC1,
                       const_cast<float *>(image->GetBufferPointer()));
  cv::Mat smoothed; // never the image's own buffer, which it wraps
  if (smoothingSigma > 0.0)
  {
    cv::GaussianBlur(pixels, smoothed, cv::Size(), smoothingSigma, smoothingSigma, cv::BORDER_REPLICATE);
  }
  else
  {
    smoothed = pixels;
  }
  const auto normalized =
    NormalizeIntensity(torch::from_blob(smoothed.ptr<float>(), { 1, 1, smoothed.rows, smoothed.cols })).contiguous();
  const cv::Mat unit(smoothed.rows, smoothed.cols, CV_32FC1, normalized.data_ptr<float>());
  cv::Mat gray;
  unit.convertTo(gray, CV_8UC1, 127.5, 127.5); // saturates
  return gray;
}

void
RequireOneSize(const ImageType * fixed, const ImageType * moving, const torch::Tensor & flow, const char * what)
{
  const auto size = fixed->GetBufferedRegion().GetSize();
  if (moving->GetBufferedRegion().GetSize() != size || flow.dim() != 3 || flow.size(0) != 2 ||
      flow.size(1) != static_cast<int64_t>(size[1]) || flow.size(2) != static_cast<int64_t>(size[0]))
  {
    throw std::invalid_argument(std::string(what) + ": the fixed image, moving image and field differ in size");
  }
}

void
RunOpenCVOnLibTorchThreads()
{
  static const auto backend = std::make_shared<cv::parallel::openmp::ParallelForBackend>();
  static std::once_flag installed;
  std::call_once(installed, [] { cv::parallel::setParallelForBackend(backend, false); });
  // Follows LibTorch's count, which may have changed since. Frames refined on several threads at once (RegisterSequence)
  // all come here: only a changed count is written, under a lock.
  static std::mutex countLock;
  const int threads = at::get_num_threads();
  const std::lock_guard<std::mutex> lock(countLock);
  if (backend->getNumThreads() != threads)
  {
    backend->setNumThreads(threads);
  }
}

torch::Tensor
WritableFlowCopy(const torch::Tensor & flow)
{
  return flow.to(torch::kCPU, torch::kFloat).clone(torch::MemoryFormat::Contiguous);
}

} // namespace uraft
