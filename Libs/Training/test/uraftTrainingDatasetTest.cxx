#include "uraftShiftedTexture.h"
#include "uraftTrainingDataset.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <unistd.h>

using namespace uraft;

namespace
{

std::filesystem::path
TemporaryFolder(const std::string & name)
{
  const auto folder = std::filesystem::temp_directory_path() / (name + "-" + std::to_string(::getpid()));
  std::filesystem::remove_all(folder);
  std::filesystem::create_directories(folder);
  return folder;
}

/** Two recordings of uint8 frames and four labelled 64-px pairs. */
TrainingDataset
SmallDataset()
{
  std::mt19937_64 random(3);
  TrainingDataset dataset;
  dataset.sequences.push_back(torch::randint(0, 256, { 5, 80, 96 }, torch::kUInt8));
  dataset.sequences.push_back(torch::randint(0, 256, { 3, 70, 70 }, torch::kUInt8));
  dataset.simulated = ConcatenateSamples({ ShiftedTexture(random), ShiftedTexture(random) });
  dataset.validation = { ShiftedTexture(random) };
  dataset.simulatedFraction = 0.7;
  dataset.description = "two recordings and textures";
  return dataset;
}

} // namespace

TEST(TrainingDataset, RoundTripsThroughItsFile)
{
  const auto folder = TemporaryFolder("uraft-dataset-test");
  const auto dataset = SmallDataset();
  WriteTrainingDataset(dataset, folder / "pairs.pt");
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(folder), std::filesystem::directory_iterator()), 1)
    << "nothing but the data set is left behind";

  const auto read = ReadTrainingDataset(folder / "pairs.pt");
  ASSERT_EQ(read.sequences.size(), 2u);
  EXPECT_EQ(read.sequences[0].scalar_type(), torch::kUInt8);
  EXPECT_TRUE(torch::equal(read.sequences[0], dataset.sequences[0]));
  EXPECT_TRUE(torch::equal(read.sequences[1], dataset.sequences[1]));
  ASSERT_EQ(read.simulated.fixed.sizes(), dataset.simulated.fixed.sizes());
  // float16: a relative rounding of 2^-11 of intensities up to 255.
  EXPECT_LT((read.simulated.fixed - dataset.simulated.fixed).abs().max().item<double>(), 0.13);
  EXPECT_LT((read.simulated.trueFlow - dataset.simulated.trueFlow).abs().max().item<double>(), 1e-3);
  ASSERT_EQ(read.validation.size(), 2u) << "one validation sample of two pairs comes back as two pairs";
  EXPECT_EQ(read.validation[1].fixed.sizes(), (torch::IntArrayRef{ 1, 1, 64, 64 }));
  EXPECT_LT((read.validation[1].moving - dataset.validation[0].moving.slice(0, 1, 2)).abs().max().item<double>(), 0.13);
  EXPECT_DOUBLE_EQ(read.simulatedFraction, 0.7);
  EXPECT_EQ(read.description, dataset.description);
  std::filesystem::remove_all(folder);
}

TEST(TrainingDataset, RefusesMissingTruncatedAndForeignFilesInOneLine)
{
  const auto folder = TemporaryFolder("uraft-dataset-bad-test");
  WriteTrainingDataset(SmallDataset(), folder / "pairs.pt");
  const auto size = std::filesystem::file_size(folder / "pairs.pt");
  std::filesystem::copy_file(folder / "pairs.pt", folder / "truncated.pt");
  std::filesystem::resize_file(folder / "truncated.pt", size / 2);
  std::ofstream(folder / "foreign.pt") << "not an archive";
  for (const auto * name : { "absent.pt", "truncated.pt", "foreign.pt" })
  {
    try
    {
      ReadTrainingDataset(folder / name);
      FAIL() << name << " was read";
    }
    catch (const std::runtime_error & error)
    {
      const std::string message = error.what();
      EXPECT_NE(message.find(name), std::string::npos) << message;
      EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    }
  }
  EXPECT_THROW(WriteTrainingDataset(SmallDataset(), folder / "absent-folder" / "pairs.pt"), std::runtime_error);
  std::filesystem::remove_all(folder);
}

TEST(TrainingDataset, GivesBatchesOfBothKindsInItsShares)
{
  const auto dataset = SmallDataset();
  SequencePairOptions recorded;
  recorded.size = 64;
  recorded.batchSize = 3;
  auto source = MakeDatasetSource(dataset, recorded);
  std::mt19937_64 random(1);
  int labelled = 0;
  for (int i = 0; i < 200; ++i)
  {
    const auto batch = source(random);
    EXPECT_EQ(batch.fixed.sizes(), (torch::IntArrayRef{ 3, 1, 64, 64 }));
    EXPECT_EQ(batch.fixed.scalar_type(), torch::kFloat);
    labelled += batch.trueFlow.defined() ? 1 : 0;
  }
  EXPECT_NEAR(labelled / 200.0, 0.7, 0.1);

  recorded.size = 32;
  EXPECT_THROW(MakeDatasetSource(dataset, recorded), std::invalid_argument);
  EXPECT_THROW(MakeDatasetSource(TrainingDataset{}, recorded), std::invalid_argument);
}
