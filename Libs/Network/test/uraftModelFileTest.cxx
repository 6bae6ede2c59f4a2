#include "uraftModelFile.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

using namespace uraft;

namespace
{

std::filesystem::path
TemporaryFile(const std::string & name)
{
  auto folder = std::filesystem::temp_directory_path() / ("uraft-model-test-" + std::to_string(::getpid()));
  std::filesystem::create_directories(folder);
  return folder / name;
}

Model
RandomModel(RAFTVariant variant)
{
  torch::manual_seed(11);
  Model model;
  model.metadata.variant = variant;
  model.metadata.iterations = 7;
  model.metadata.trainingData = "unit test";
  model.metadata.projectVersion = "0.1.0";
  model.network = RAFT(RAFTConfiguration::For(variant));
  model.network->eval();
  return model;
}

} // namespace

TEST(ModelFile, RoundTripKeepsWeightsAndMetadata)
{
  for (auto variant : { RAFTVariant::Small, RAFTVariant::Full })
  {
    auto model = RandomModel(variant);
    const auto path = TemporaryFile("model-" + ToString(variant) + ".pt");
    SaveModel(model, path);
    auto loaded = LoadModel(path);
    EXPECT_EQ(loaded.metadata.variant, variant);
    EXPECT_EQ(loaded.metadata.iterations, 7);
    EXPECT_EQ(loaded.metadata.trainingData, "unit test");
    torch::NoGradGuard noGrad;
    auto a = torch::randn({ 1, 1, 64, 64 });
    auto b = torch::randn({ 1, 1, 64, 64 });
    auto expected = model.network->forward(a, b, 2, {}, false).flows.back();
    auto actual = loaded.network->forward(a, b, 2, {}, false).flows.back();
    EXPECT_TRUE(torch::allclose(expected, actual, 1e-5, 1e-5));
  }
}

TEST(ModelFile, AFineUpdateTravelsWithItsIterationsAndAModelWithoutOneStaysReadableByOlderBuilds)
{
  for (auto storage : { WeightStorage::Float32, WeightStorage::Float16 })
  {
    auto model = RandomModel(RAFTVariant::Small);
    model.metadata.weightStorage = storage;
    model.fineUpdate = FineUpdateBlock();
    {
      torch::NoGradGuard noGrad;
      for (auto & parameter : model.fineUpdate->parameters())
      {
        parameter.normal_(0.0, 0.05);
      }
    }
    model.metadata.fineUpdateIterations = 3;
    const auto path = TemporaryFile("fine-" + ToString(storage) + ".pt");
    SaveModel(model, path);
    auto loaded = LoadModel(path);
    ASSERT_TRUE(loaded.fineUpdate);
    EXPECT_EQ(loaded.metadata.fineUpdateIterations, 3);
    EXPECT_EQ(loaded.metadata.weightStorage, storage);
    EXPECT_FALSE(loaded.fineUpdate->is_training());
    torch::NoGradGuard noGrad;
    const auto a = torch::randn({ 1, 1, 40, 40 });
    const auto b = torch::randn({ 1, 1, 40, 40 });
    const auto flow = torch::randn({ 1, 2, 40, 40 });
    const auto expected = model.fineUpdate->forward(a, b, flow, 2).back();
    const auto actual = loaded.fineUpdate->forward(a, b, flow, 2).back();
    const double tolerance = storage == WeightStorage::Float16 ? 1e-2 : 1e-5;
    EXPECT_TRUE(torch::allclose(expected, actual, tolerance, tolerance)) << ToString(storage);

    // A copy has a fine update of its own.
    auto copy = CloneModel(loaded);
    ASSERT_TRUE(copy.fineUpdate);
    EXPECT_NE(copy.fineUpdate->parameters()[0].data_ptr(), loaded.fineUpdate->parameters()[0].data_ptr());
    EXPECT_TRUE(torch::equal(copy.fineUpdate->parameters()[0], loaded.fineUpdate->parameters()[0]));
  }
  const auto plain = RandomModel(RAFTVariant::Small);
  const auto path = TemporaryFile("plain.pt");
  SaveModel(plain, path);
  const auto loaded = LoadModel(path);
  EXPECT_FALSE(loaded.fineUpdate);
  EXPECT_EQ(loaded.metadata.fineUpdateIterations, 0);
  Model withFine = CloneModel(loaded);
  withFine.fineUpdate = FineUpdateBlock();
  EXPECT_THROW(CopyWeights(loaded, withFine), std::invalid_argument);
}

TEST(ModelFile, AnUntrainedCopyKeepsTheArchitectureAndMetadataWithNewWeights)
{
  Model model = RandomModel(RAFTVariant::Small);
  model.fineUpdate = FineUpdateBlock();
  const auto original = model.network->parameters().front().clone();
  const Model untrained = UntrainedCopy(model);
  EXPECT_EQ(untrained.metadata.trainingData, model.metadata.trainingData);
  EXPECT_EQ(untrained.metadata.iterations, model.metadata.iterations);
  EXPECT_EQ(untrained.network->parameters().size(), model.network->parameters().size());
  EXPECT_FALSE(torch::equal(untrained.network->parameters().front(), model.network->parameters().front()));
  ASSERT_TRUE(untrained.fineUpdate);
  EXPECT_NE(untrained.fineUpdate.get(), model.fineUpdate.get());
  EXPECT_FALSE(torch::equal(untrained.fineUpdate->parameters().front(), model.fineUpdate->parameters().front()));
  EXPECT_TRUE(torch::equal(model.network->parameters().front(), original)); // the model itself is untouched
  EXPECT_FALSE(UntrainedCopy(RandomModel(RAFTVariant::Small)).fineUpdate);
}

TEST(ModelFile, HalfPrecisionStorageHalvesTheFileAndLoadsAsFloat)
{
  auto model = RandomModel(RAFTVariant::Full);
  const auto single = TemporaryFile("full-float32.pt");
  const auto half = TemporaryFile("full-float16.pt");
  SaveModel(model, single);
  model.metadata.weightStorage = WeightStorage::Float16;
  SaveModel(model, half);
  EXPECT_LT(std::filesystem::file_size(half), 0.55 * std::filesystem::file_size(single));

  auto loaded = LoadModel(half);
  EXPECT_EQ(loaded.metadata.weightStorage, WeightStorage::Float16);
  EXPECT_EQ(LoadModel(single).metadata.weightStorage, WeightStorage::Float32);
  for (const auto & parameter : loaded.network->named_parameters())
  {
    EXPECT_EQ(parameter.value().scalar_type(), torch::kFloat) << parameter.key();
  }
  for (const auto & buffer : loaded.network->named_buffers())
  {
    // Batch norm's step counters are integers and stay so.
    EXPECT_NE(buffer.value().scalar_type(), torch::kHalf) << buffer.key();
  }
  torch::NoGradGuard noGrad;
  auto a = torch::randn({ 1, 1, 64, 64 });
  auto b = torch::randn({ 1, 1, 64, 64 });
  auto expected = model.network->forward(a, b, 2, {}, false).flows.back();
  auto actual = loaded.network->forward(a, b, 2, {}, false).flows.back();
  EXPECT_LT((expected - actual).abs().max().item<double>(), 1e-2 * (expected.abs().max().item<double>() + 1e-3));
  EXPECT_THROW(ParseWeightStorage("int8"), std::invalid_argument);
}

TEST(ModelFile, MissingForeignAndTruncatedFilesFailClearly)
{
  auto expectMessage = [](const std::filesystem::path & path, const std::string & fragment) {
    try
    {
      LoadModel(path);
      FAIL() << "no error for " << path;
    }
    catch (const std::runtime_error & error)
    {
      const std::string message = error.what();
      EXPECT_NE(message.find(fragment), std::string::npos) << message;
      EXPECT_EQ(message.find('\n'), std::string::npos) << "message is not one line: " << message;
    }
  };
  expectMessage(TemporaryFile("absent.pt"), "does not exist");

  const auto text = TemporaryFile("foreign.pt");
  std::ofstream(text) << "this is not a model\n";
  expectMessage(text, "not a U-RAFT model file");

  const auto good = TemporaryFile("good.pt");
  SaveModel(RandomModel(RAFTVariant::Small), good);
  const auto truncated = TemporaryFile("truncated.pt");
  std::filesystem::copy_file(good, truncated, std::filesystem::copy_options::overwrite_existing);
  std::filesystem::resize_file(truncated, std::filesystem::file_size(good) / 2);
  expectMessage(truncated, "not a U-RAFT model file");

  // A LibTorch archive without the U-RAFT format tag.
  const auto other = TemporaryFile("other.pt");
  torch::save(torch::ones({ 3 }), other.string());
  expectMessage(other, "not a U-RAFT model file");
}

TEST(ModelFile, WritesAtomically)
{
  const auto path = TemporaryFile("atomic.pt");
  SaveModel(RandomModel(RAFTVariant::Small), path);
  for (const auto & entry : std::filesystem::directory_iterator(path.parent_path()))
  {
    EXPECT_EQ(entry.path().string().find(".partial"), std::string::npos) << entry.path();
  }
  EXPECT_THROW(SaveModel(RandomModel(RAFTVariant::Small), "/nonexistent-folder/model.pt"), std::runtime_error);
}

TEST(ModelFile, ShippedModelsAreFoundBesideTheExecutable)
{
  // The build tree mirrors the install tree, so the test executable finds what the project ships.
  const auto small = ShippedModelPath("uraft-small.pt");
  ASSERT_FALSE(small.empty());
  EXPECT_EQ(LoadModel(small).metadata.variant, RAFTVariant::Small);
  EXPECT_TRUE(ShippedModelPath("no-such-model.pt").empty());
}
