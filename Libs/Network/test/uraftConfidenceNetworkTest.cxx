#include "uraftConfidenceNetwork.h"

#include <gtest/gtest.h>

#include <fstream>

#include <unistd.h>

namespace
{

using namespace uraft;

torch::Tensor
Texture(int64_t size = 32)
{
  torch::manual_seed(3);
  return torch::rand({ 1, 1, size, size }) * 200.0 + 10.0;
}

} // namespace

TEST(ConfidenceEvidence, OfAnExactIdentityIsAgreementInsideTheFrame)
{
  const auto image = Texture();
  const auto zero = torch::zeros({ 1, 2, 32, 32 });
  const auto evidence = ConfidenceEvidence(image, image, zero, zero);
  ASSERT_EQ(evidence.sizes(), (std::vector<int64_t>{ 1, ConfidenceEvidenceChannels, 32, 32 }));
  EXPECT_NEAR(evidence[0][0].mean().item<double>(), 0.0, 1e-5); // standardised
  EXPECT_NEAR(evidence[0][0].std().item<double>(), 1.0, 1e-2);
  EXPECT_LT(evidence[0][2].abs().max().item<double>(), 1e-5); // no residual
  EXPECT_EQ(evidence[0][3].abs().max().item<double>(), 0.0);  // no forward-backward mismatch
  EXPECT_EQ(evidence[0][4].min().item<double>(), 1.0);        // every pixel stays inside
  EXPECT_EQ(evidence[0][5].abs().max().item<double>(), 0.0);  // no motion
  EXPECT_EQ(evidence[0][7].abs().max().item<double>(), 0.0);  // a smooth field
}

TEST(ConfidenceEvidence, SeesWhereTheFieldIsRough)
{
  const auto image = Texture(64);
  auto forward = torch::zeros({ 1, 2, 64, 64 });
  forward[0][0].fill_(2.5); // a translation is as smooth as a field can be
  const auto smooth = ConfidenceEvidence(image, image, forward, -forward)[0][7];
  EXPECT_LT(smooth.abs().max().item<double>(), 1e-5);
  forward[0][1].slice(0, 40, 44).slice(1, 40, 44).fill_(1.5); // a jump in a small patch
  const auto rough = ConfidenceEvidence(image, image, forward, -forward)[0][7];
  EXPECT_GT(rough.slice(0, 40, 44).slice(1, 40, 44).min().item<double>(), 0.5);
  EXPECT_LT(rough.slice(0, 0, 8).slice(1, 0, 8).abs().max().item<double>(), 1e-5); // beyond the blur
}

TEST(ConfidenceEvidence, TellsEchoFreeRegionsFromTexturedOnes)
{
  // The left half flat, as echo-free water is, the right half textured.
  auto image = Texture(64);
  image.slice(3, 0, 32).fill_(20.0);
  const auto zero = torch::zeros({ 1, 2, 64, 64 });
  const auto texture = ConfidenceEvidence(image, image, zero, zero)[0][6];
  EXPECT_LT(texture.slice(1, 0, 16).max().item<double>(), -4.0);
  EXPECT_GT(texture.slice(1, 48, 64).min().item<double>(), -1.0);
  const auto brighter = ConfidenceEvidence(image * 3.0, image * 3.0, zero, zero)[0][6];
  EXPECT_LT((brighter - texture).abs().max().item<double>(), 1e-3); // blind to gain
}

TEST(ConfidenceEvidence, KnowsHowFarTheEchoesAreBeyondAnyReceptiveField)
{
  // Water, as in a tank: zero but for a bright line along the top rows of a tall image.
  auto image = torch::zeros({ 1, 1, 320, 64 });
  image.slice(2, 4, 8).fill_(150.0);
  const auto zero = torch::zeros({ 1, 2, 320, 64 });
  const auto channel = ConfidenceEvidence(image, image, zero, zero)[0][8];
  const auto distance = torch::expm1(channel).mean(1); // per row, px
  EXPECT_LT(distance[6].item<double>(), 1.0);
  // From the edge of the line's texture window (the blur reaches some 16 rows), in 8-pixel steps.
  EXPECT_GT(distance[64].item<double>(), 32.0);
  EXPECT_LT(distance[64].item<double>(), 64.0);
  for (const int64_t row : { 160, 300 })
  {
    EXPECT_NEAR((distance[row] - distance[64]).item<double>(), static_cast<double>(row - 64), 8.0) << "row " << row;
  }
  const auto brighter = ConfidenceEvidence(image * 3.0, image * 3.0, zero, zero)[0][8];
  EXPECT_LT((brighter - channel).abs().max().item<double>(), 1e-5);
  // Speckle everywhere: an echo at every pixel. No echo at all: as far as the image is.
  const auto still = torch::zeros({ 1, 2, 64, 64 });
  const auto textured = Texture(64);
  EXPECT_EQ(ConfidenceEvidence(textured, textured, still, still)[0][8].max().item<double>(), 0.0);
  const auto flat = torch::full({ 1, 1, 64, 64 }, 30.0);
  EXPECT_GE(torch::expm1(ConfidenceEvidence(flat, flat, still, still)[0][8]).min().item<double>(), 63.0);
}

TEST(ConfidenceEvidence, IsBlindToGainAndSeesTheMismatchAndTheFrame)
{
  const auto image = Texture();
  auto forward = torch::zeros({ 1, 2, 32, 32 });
  forward[0][0].fill_(3.0);
  auto backward = -forward.clone();
  const auto reference = ConfidenceEvidence(image, image, forward, backward);
  const auto brighter = ConfidenceEvidence(image, image * 1.7, forward, backward);
  EXPECT_LT((reference.slice(1, 0, 3) - brighter.slice(1, 0, 3)).abs().max().item<double>(), 1e-4);
  EXPECT_LT(reference[0][3].slice(1, 0, 28).abs().max().item<double>(), 1e-5); // inverse flows agree
  EXPECT_EQ(reference[0][4].slice(1, 30, 32).max().item<double>(), 0.0);       // x + 3 leaves the image
  EXPECT_NEAR(reference[0][5][5][5].item<double>(), std::log1p(3.0), 1e-5);
  backward[0][1].fill_(2.0);
  const auto disagreeing = ConfidenceEvidence(image, image, forward, backward);
  EXPECT_NEAR(disagreeing[0][3][5][5].item<double>(), std::log1p(2.0), 1e-5);
  EXPECT_THROW(ConfidenceEvidence(image, image, forward, torch::zeros({ 1, 2, 16, 16 })), std::invalid_argument);
  EXPECT_THROW(ConfidenceEvidence(image, image.squeeze(0), forward, backward), std::invalid_argument);
}

TEST(ConfidenceNetwork, GivesAPositiveExpectedErrorAndAConfidenceInTheUnitInterval)
{
  ConfidenceNetwork network;
  const auto image = Texture(40);
  const auto zero = torch::zeros({ 1, 2, 40, 40 });
  const auto expected = network->forward(ConfidenceEvidence(image, image, zero, zero));
  ASSERT_EQ(expected.sizes(), (std::vector<int64_t>{ 1, 1, 40, 40 }));
  EXPECT_GE(expected.min().item<double>(), 0.01);
  const auto confidence = ConfidenceFromExpectedError(expected);
  EXPECT_GT(confidence.min().item<double>(), 0.0);
  EXPECT_LT(confidence.max().item<double>(), 1.0);
  EXPECT_NEAR(ConfidenceFromExpectedError(torch::zeros({ 1 })).item<double>(), 1.0, 0.0);
  EXPECT_NEAR(ConfidenceFromExpectedError(torch::ones({ 1 })).item<double>(), std::exp(-1.0), 1e-7);
}

TEST(ConfidenceNetwork, SeesEvidenceFartherThanItsFullResolutionPath)
{
  // A pixel 60 pixels from a change, twice the full-resolution path's reach, still feels it through the coarse one.
  torch::manual_seed(9);
  ConfidenceNetwork network;
  const auto evidence = torch::randn({ 1, ConfidenceEvidenceChannels, 128, 128 });
  auto changed = evidence.clone();
  changed.slice(2, 0, 8).slice(3, 0, 8) += 5.0;
  torch::NoGradGuard noGradient;
  const auto difference = (network->forward(changed) - network->forward(evidence)).abs();
  EXPECT_GT(difference[0][0][64][64].item<double>(), 0.0);
  EXPECT_EQ(difference[0][0].slice(0, 120, 128).slice(1, 120, 128).max().item<double>(), 0.0); // beyond both reaches
}

TEST(ConfidenceModelFile, RoundTripsAndRefusesWhatIsNotOne)
{
  const auto directory = std::filesystem::temp_directory_path() / ("uraft-confidence-" + std::to_string(::getpid()));
  std::filesystem::create_directories(directory);
  torch::manual_seed(5);
  ConfidenceModel model;
  model.network = ConfidenceNetwork();
  model.trainingData = "test pairs";
  model.trainingSteps = 7;
  SaveConfidenceModel(model, directory / "c.pt");
  auto loaded = LoadConfidenceModel(directory / "c.pt");
  EXPECT_EQ(loaded.trainingData, "test pairs");
  EXPECT_EQ(loaded.trainingSteps, 7);
  EXPECT_FALSE(loaded.network->is_training());
  const auto evidence = torch::randn({ 1, ConfidenceEvidenceChannels, 24, 24 });
  EXPECT_TRUE(torch::allclose(model.network->forward(evidence), loaded.network->forward(evidence)));
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(directory), {}), 1); // no temporary file left

  std::ofstream(directory / "garbage.pt") << "not an archive";
  torch::serialize::OutputArchive older; // a model of the first format, without the coarse path
  older.write("uraft.format", c10::IValue(std::string("U-RAFT confidence model")));
  older.write("uraft.format_version", c10::IValue(int64_t{ 1 }));
  older.save_to((directory / "version-1.pt").string());
  try
  {
    LoadConfidenceModel(directory / "version-1.pt");
    ADD_FAILURE() << "a version-1 file was loaded";
  }
  catch (const std::runtime_error & error)
  {
    EXPECT_NE(std::string(error.what()).find("format version"), std::string::npos) << error.what();
  }
  std::filesystem::remove(directory / "version-1.pt");
  for (const auto & name : { "garbage.pt", "missing.pt" })
  {
    try
    {
      LoadConfidenceModel(directory / name);
      ADD_FAILURE() << name << " was loaded";
    }
    catch (const std::runtime_error & error)
    {
      EXPECT_NE(std::string(error.what()).find(name), std::string::npos) << error.what();
      EXPECT_EQ(std::string(error.what()).find('\n'), std::string::npos);
    }
  }
  EXPECT_THROW(SaveConfidenceModel(model, directory / "no-such-folder" / "c.pt"), std::runtime_error);
  std::filesystem::remove_all(directory);
}
