#include "uraftForwardBackwardConfidence.h"

#include "uraftConfidenceEstimator.h"

#include "itkURAFTImageRegistrationFilter.h"
#include "uraftImageIO.h"
#include "uraftModelFile.h"
#include "uraftRegistrationMethods.h"
#include "uraftSyntheticImages.h"

#include "itkImageRegionIterator.h"

#include <gtest/gtest.h>

#include <optional>
#include <random>

namespace
{

using namespace uraft;

double Mean(const ImageType * image)
{
  double sum = 0.0;
  const std::size_t n = image->GetLargestPossibleRegion().GetNumberOfPixels();
  for (std::size_t i = 0; i < n; ++i)
  {
    sum += image->GetBufferPointer()[i];
  }
  return sum / static_cast<double>(n);
}

/** Mean confidence of the filter's second output over the left half, where the images match, and over the right
 *  half, where the moving image was replaced by noise (8 pixels from the middle and the edges left out). */
std::pair<double, double>
ConfidenceBesideNoise(const std::optional<ConfidenceEstimator> & estimator)
{
  const synthetic::Grid grid;
  const auto fixed = synthetic::MakeSpeckleImage(grid);
  auto moving = synthetic::MakeSpeckleImage(grid);
  std::mt19937 random(2);
  std::uniform_real_distribution<float> noise(0.0f, 255.0f);
  const auto size = moving->GetLargestPossibleRegion().GetSize();
  for (itk::ImageRegionIterator<ImageType> it(moving, moving->GetBufferedRegion()); !it.IsAtEnd(); ++it)
  {
    if (it.GetIndex()[0] >= static_cast<itk::IndexValueType>(size[0] / 2))
    {
      it.Set(noise(random));
    }
  }
  auto filter = itk::URAFTImageRegistrationFilter<ImageType, ImageType, DisplacementFieldType>::New();
  filter->SetFixedImage(fixed);
  filter->SetMovingImage(moving);
  URAFTSettings settings;
  settings.threads = 2;
  filter->SetSettings(settings);
  if (estimator)
  {
    filter->SetConfidenceEstimator(*estimator);
  }
  filter->ComputeConfidenceOn();
  filter->Update();
  const auto * confidence = filter->GetConfidenceOutput();
  EXPECT_TRUE(SameGrid(confidence, fixed));
  double left = 0.0, right = 0.0;
  std::size_t leftCount = 0, rightCount = 0;
  for (itk::ImageRegionConstIterator<ImageType> it(confidence, confidence->GetBufferedRegion()); !it.IsAtEnd(); ++it)
  {
    const auto x = it.GetIndex()[0];
    if (x >= 8 && x < static_cast<itk::IndexValueType>(size[0] / 2) - 8)
    {
      left += it.Get();
      ++leftCount;
    }
    else if (x >= static_cast<itk::IndexValueType>(size[0] / 2) + 8 && x < static_cast<itk::IndexValueType>(size[0]) - 8)
    {
      right += it.Get();
      ++rightCount;
    }
  }
  return { left / static_cast<double>(leftCount), right / static_cast<double>(rightCount) };
}

double
IdentityConfidence(const ConfidenceEstimator & estimator)
{
  const synthetic::Grid grid;
  const auto image = synthetic::MakeSpeckleImage(grid);
  RegistrationMethodSettings settings;
  settings.uraft.threads = 2;
  auto method = CreateRegistrationMethod("uraft", settings);
  const auto field = method->Register(image, image, nullptr);
  const auto confidence = RegistrationConfidence(*method, image, image, field, estimator);
  EXPECT_TRUE(SameGrid(confidence, image));
  return Mean(confidence);
}

} // namespace

TEST(ForwardBackwardConfidence, IsOneWhereTheFlowsAreInverseAndFallsWithTheirMismatch)
{
  auto forward = torch::zeros({ 2, 32, 32 });
  forward[0].fill_(2.0); // two pixels right ...
  auto backward = -forward.clone(); // ... and back
  const auto agreeing = ForwardBackwardConfidence(forward, backward);
  EXPECT_NEAR(agreeing.slice(1, 0, 29).min().item<double>(), 1.0, 1e-5);
  EXPECT_EQ(agreeing.slice(1, 30, 32).max().item<double>(), 0.0); // x + 2 leaves the image
  backward[1].fill_(1.5); // a 1.5-pixel mismatch
  const auto disagreeing = ForwardBackwardConfidence(forward, backward);
  EXPECT_NEAR(disagreeing[10][10].item<double>(), std::exp(-2.25 / (0.01 * (4.0 + 6.25) + 0.5)), 1e-4);
  EXPECT_THROW(ForwardBackwardConfidence(forward, torch::zeros({ 2, 16, 16 })), std::invalid_argument);
}

TEST(ForwardBackwardConfidence, IdenticalImagesAreRegisteredWithFullConfidence)
{
  EXPECT_GT(IdentityConfidence(ConfidenceEstimator()), 0.95);
}

TEST(ForwardBackwardConfidence, IsLowWhereTheMovingImageIsNoise)
{
  const auto [left, right] = ConfidenceBesideNoise(ConfidenceEstimator());
  std::cout << "confidence where the images match " << left << ", over noise " << right << "\n";
  EXPECT_GT(left, 0.8);
  EXPECT_LT(right, 0.5 * left);
}

TEST(LearnedConfidence, IdenticalImagesAreRegisteredWithHighConfidence)
{
  // exp(-b): 0.9 is an expected error of 0.1 px.
  EXPECT_GT(IdentityConfidence(ConfidenceEstimator::Learned()), 0.9);
}

TEST(LearnedConfidence, IsTheFiltersDefaultAndIsLowWhereTheMovingImageIsNoise)
{
  const auto [left, right] = ConfidenceBesideNoise(std::nullopt);
  std::cout << "learned confidence where the images match " << left << ", over noise " << right << "\n";
  EXPECT_GT(left, 0.8);
  EXPECT_LT(right, 0.5 * left);
  const auto [explicitLeft, explicitRight] = ConfidenceBesideNoise(ConfidenceEstimator::Learned());
  EXPECT_DOUBLE_EQ(explicitLeft, left);
  EXPECT_DOUBLE_EQ(explicitRight, right);
}

TEST(LearnedConfidence, RefusesAFileThatIsNotAConfidenceModel)
{
  EXPECT_THROW(ConfidenceEstimator::Learned(DefaultModelPath()), std::runtime_error); // a U-RAFT model, not one
  EXPECT_THROW(ConfidenceEstimator::Learned("/no/such/confidence.pt"), std::runtime_error);
  EXPECT_FALSE(ConfidenceEstimator().IsLearned());
  EXPECT_TRUE(ConfidenceEstimator::Learned().IsLearned());
}

TEST(ForwardBackwardConfidence, TheFilterLeavesItEmptyUnlessAsked)
{
  const synthetic::Grid grid;
  const auto image = synthetic::MakeSpeckleImage(grid);
  auto filter = itk::URAFTImageRegistrationFilter<ImageType, ImageType, DisplacementFieldType>::New();
  filter->SetFixedImage(image);
  filter->SetMovingImage(image);
  filter->Update();
  EXPECT_EQ(filter->GetConfidenceOutput()->GetBufferedRegion().GetNumberOfPixels(), 0u);
  EXPECT_FALSE(filter->GetComputeConfidence());
}

TEST(ForwardBackwardConfidence, TheTextureTermDoubtsEchoFreeRegionsWhateverTheGain)
{
  const synthetic::Grid grid;
  auto image = synthetic::MakeSpeckleImage(grid);
  const auto size = image->GetLargestPossibleRegion().GetSize();
  for (itk::ImageRegionIterator<ImageType> it(image, image->GetBufferedRegion()); !it.IsAtEnd(); ++it)
  {
    if (it.GetIndex()[0] < static_cast<itk::IndexValueType>(size[0] / 2))
    {
      it.Set(10.0f); // echo-free water
    }
  }
  const auto texture = TextureConfidence(image);
  ASSERT_TRUE(SameGrid(texture, image));
  const auto at = [&](const ImageType * map, long x) { return map->GetPixel({ { x, static_cast<long>(size[1] / 2) } }); };
  EXPECT_LT(at(texture, 10), 0.05);
  EXPECT_GT(at(texture, static_cast<long>(size[0]) - 20), 0.8);
  // Twice the gain, the same texture.
  for (itk::ImageRegionIterator<ImageType> it(image, image->GetBufferedRegion()); !it.IsAtEnd(); ++it)
  {
    it.Set(2.0f * it.Get());
  }
  EXPECT_NEAR(at(TextureConfidence(image), static_cast<long>(size[0]) - 20), at(texture, static_cast<long>(size[0]) - 20), 1e-4);
}
