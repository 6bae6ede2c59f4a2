#include "uraftUltrasoundSimulator.h"

#include "uraftSimulationRandom.h"
#include "uraftTissuePhantom.h"

#include "itkImageRegionIteratorWithIndex.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <stdexcept>

namespace uraft
{

using simulation::DeriveSeed;
using simulation::Random;

namespace
{

constexpr double Pi = 3.141592653589793;
constexpr double FWHM = 2.3548200450309493; // full width at half maximum of a unit Gaussian

/** A sampled Gaussian of standard deviation `sigma` (in samples), normalised to unit energy. */
std::vector<float>
EnergyNormalisedGaussian(double sigma, int radius)
{
  std::vector<double> values(static_cast<std::size_t>(2 * radius + 1));
  double energy = 0.0;
  for (int k = -radius; k <= radius; ++k)
  {
    const double value = std::exp(-0.5 * (k * k) / (sigma * sigma));
    values[static_cast<std::size_t>(k + radius)] = value;
    energy += value * value;
  }
  std::vector<float> kernel(values.size());
  for (std::size_t i = 0; i < values.size(); ++i)
  {
    kernel[i] = static_cast<float>(values[i] / std::sqrt(energy));
  }
  return kernel;
}

Eigen::Matrix2d
ToEigen(const ImageType::DirectionType & direction)
{
  Eigen::Matrix2d matrix;
  matrix << direction[0][0], direction[0][1], direction[1][0], direction[1][1];
  return matrix;
}

} // namespace

std::string
ToString(Tissue tissue)
{
  return tissue == Tissue::Lung ? "lung" : "liver";
}

Tissue
TissueFromString(std::string_view name)
{
  std::string lower(name);
  std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return std::tolower(c); });
  if (lower == "lung")
  {
    return Tissue::Lung;
  }
  if (lower == "liver")
  {
    return Tissue::Liver;
  }
  throw std::invalid_argument("unknown tissue '" + std::string(name) + "' (expected lung or liver)");
}

struct UltrasoundSimulator::Implementation
{
  explicit Implementation(const UltrasoundSimulatorParameters & parameters);

  /** Point scatterers in probe coordinates (mm): x lateral from the first column, z depth from the first row. */
  struct Scatterers
  {
    std::vector<float> x, z, amplitude;
    void
    Reserve(std::size_t count)
    {
      x.reserve(count);
      z.reserve(count);
      amplitude.reserve(count);
    }
    void
    Add(double px, double pz, double a)
    {
      x.push_back(static_cast<float>(px));
      z.push_back(static_cast<float>(pz));
      amplitude.push_back(static_cast<float>(a));
    }
    std::size_t
    Size() const
    {
      return x.size();
    }
  };

  /** Displacement of probe-coordinate points by a field given in physical space, in probe coordinates. */
  struct FieldSampler
  {
    FieldSampler(const DisplacementFieldType * field, const Implementation & simulator);
    void
    operator()(double x, double z, double & ux, double & uz) const;

    const DisplacementFieldType * field;
    Eigen::Matrix2d toIndex;    // probe coordinates -> continuous field index
    Eigen::Vector2d indexOffset;
    Eigen::Matrix2d toProbe;    // physical vector -> probe-coordinate vector
    long sizeX, sizeY;
  };

  void
  Splat(float * buffer, double x, double z, double amplitude) const;
  void
  SplatSet(float * buffer, const Scatterers & set, const FieldSampler * sampler, const std::vector<float> * threshold,
           double fraction, bool keepAbove) const;
  ImageType::Pointer
  Render(const DisplacementFieldType * displacement, std::uint64_t noiseSeed, double outOfPlaneFraction) const;

  UltrasoundSimulatorParameters parameters;
  simulation::TissuePhantom phantom;

  // Acoustics.
  double twoK = 0.0;         ///< 2 x wavenumber (rad/mm): round-trip phase per mm of depth
  double sigmaAxial = 0.0;   ///< mm, pulse envelope
  double sigmaLateral = 0.0; ///< mm, beam at the focus
  double focus = 0.0;        ///< mm
  double rayleigh = 0.0;     ///< mm, beam widening range
  double attenuationPerMm = 0.0; ///< nepers per mm, round trip

  // Sampling of the complex baseband (IQ) echo field.
  int overX = 1, overZ = 1;  ///< RF samples per pixel
  double dx = 0.0, dz = 0.0; ///< mm
  int rfWidth = 0, rfHeight = 0;
  int padX = 0, padZ = 0;
  int bufferWidth = 0, bufferHeight = 0;
  std::vector<float> axialKernel;
  std::vector<std::vector<float>> lateralKernels; ///< per RF row of the view

  // Tissue extent (probe coordinates).
  double xMin = 0.0, xMax = 0.0, zMax = 0.0;

  Scatterers diffuse;
  Scatterers replacement;           ///< diffuse scatterers seen after out-of-plane motion
  std::vector<float> threshold;     ///< per diffuse scatterer: replaced when the out-of-plane fraction exceeds it
  Scatterers specular;
  std::vector<unsigned char> reverberates;
  double reverberationLoss = 0.4;   ///< amplitude ratio between successive A-lines
};

UltrasoundSimulator::Implementation::Implementation(const UltrasoundSimulatorParameters & p)
  : parameters(p)
  , phantom(p.tissue, (p.width - 1) * p.spacing, p.height * p.spacing, p.seed)
{
  if (p.width < 2 || p.height < 2 || !(p.spacing > 0.0))
  {
    throw std::invalid_argument("UltrasoundSimulator: the image needs at least 2x2 pixels and a positive spacing");
  }
  if (!(p.centerFrequency > 0.0) || !(p.fractionalBandwidth > 0.0) || !(p.speedOfSound > 0.0) ||
      !(p.fNumber > 0.0) || !(p.dynamicRange > 0.0) || !(p.scatterersPerCell > 0.0) || p.noise < 0.0 ||
      p.margin < 0.0)
  {
    throw std::invalid_argument("UltrasoundSimulator: invalid transducer or display parameter");
  }
  if (std::abs(ToEigen(p.direction).determinant()) < 1e-6)
  {
    throw std::invalid_argument("UltrasoundSimulator: singular direction matrix");
  }
  const double s = p.spacing;
  const double width = (p.width - 1) * s;
  const double depth = (p.height - 1) * s;

  const double wavelength = p.speedOfSound / (p.centerFrequency * 1000.0); // mm
  twoK = 4.0 * Pi / wavelength;
  // Gaussian pulse whose spectrum has the requested -6 dB fractional bandwidth; depth = c t / 2.
  const double sigmaTime = 2.0 * std::sqrt(2.0 * std::log(2.0)) / (2.0 * Pi * p.fractionalBandwidth * p.centerFrequency); // us
  sigmaAxial = 0.5 * (p.speedOfSound / 1000.0) * sigmaTime;
  sigmaLateral = 1.02 * wavelength * p.fNumber / FWHM;
  focus = p.focusDepth > 0.0 ? p.focusDepth : 0.45 * depth;
  // The beam widens away from the focus over about the depth of field, 7 wavelength F-number^2.
  rayleigh = 7.0 * wavelength * p.fNumber * p.fNumber;
  attenuationPerMm = 2.0 * p.attenuation * p.centerFrequency / 10.0 * std::log(10.0) / 20.0; // dB/cm -> Np/mm

  // RF sampling fine enough for the point spread function and for the pixels to average the envelope over their
  // footprint (anti-aliasing).
  overX = std::clamp(static_cast<int>(std::ceil(1.5 * s / sigmaLateral)), 1, 8);
  overZ = std::clamp(static_cast<int>(std::ceil(1.5 * s / sigmaAxial)), 1, 8);
  dx = s / overX;
  dz = s / overZ;
  rfWidth = static_cast<int>(p.width) * overX;
  rfHeight = static_cast<int>(p.height) * overZ;

  const int axialRadius = static_cast<int>(std::ceil(3.0 * sigmaAxial / dz));
  axialKernel = EnergyNormalisedGaussian(sigmaAxial / dz, axialRadius);
  padZ = axialRadius;
  int lateralRadius = 1;
  lateralKernels.resize(static_cast<std::size_t>(rfHeight));
  for (int row = 0; row < rfHeight; ++row)
  {
    const double z = (row + 0.5) * dz - 0.5 * s;
    const double sigma = sigmaLateral * std::sqrt(1.0 + std::pow((z - focus) / rayleigh, 2.0));
    const int radius = static_cast<int>(std::ceil(3.0 * sigma / dx));
    lateralKernels[static_cast<std::size_t>(row)] = EnergyNormalisedGaussian(sigma / dx, radius);
    lateralRadius = std::max(lateralRadius, radius);
  }
  padX = lateralRadius;
  bufferWidth = rfWidth + 2 * padX;
  bufferHeight = rfHeight + 2 * padZ;

  // Tissue: the view plus the margin (no tissue above the probe).
  xMin = -p.margin - 0.5 * s;
  xMax = width + p.margin + 0.5 * s;
  zMax = depth + p.margin + 0.5 * s;
  const double zMin = 0.0;
  const double area = (xMax - xMin) * (zMax - zMin);
  const double cell = (FWHM * sigmaAxial) * (FWHM * sigmaLateral);
  const double density = p.scatterersPerCell / cell; // per mm^2
  const auto count = static_cast<std::size_t>(std::llround(density * area));
  // Diffuse scattering: E|IQ|^2 = echogenicity^2 with the unit-energy kernels.
  const double amplitudeScale = 1.0 / std::sqrt(density * dx * dz);

  Random random(DeriveSeed(p.seed, 1));
  Random replacementRandom(DeriveSeed(p.seed, 2));
  diffuse.Reserve(count);
  replacement.Reserve(count);
  threshold.reserve(count);
  for (std::size_t i = 0; i < count; ++i)
  {
    const double x = random.Uniform(xMin, xMax);
    const double z = random.Uniform(zMin, zMax);
    diffuse.Add(x, z, amplitudeScale * phantom.Echogenicity(x, z) * random.Normal());
    threshold.push_back(static_cast<float>(random.Uniform()));
    const double rx = replacementRandom.Uniform(xMin, xMax);
    const double rz = replacementRandom.Uniform(zMin, zMax);
    replacement.Add(rx, rz, amplitudeScale * phantom.Echogenicity(rx, rz) * replacementRandom.Normal());
  }

  // Specular interfaces: dense sheets of nearly coherent scatterers with slight roughness.
  Random specularRandom(DeriveSeed(p.seed, 3));
  const double step = 0.5 * dx;
  const float axialPeak = *std::max_element(axialKernel.begin(), axialKernel.end());
  for (const auto & interface : phantom.Interfaces())
  {
    for (double x = xMin; x < xMax; x += step)
    {
      const double z = interface.Depth(x) + 0.015 * specularRandom.Normal();
      const int row = std::clamp(static_cast<int>(std::lround((z + 0.5 * s) / dz - 0.5)), 0, rfHeight - 1);
      const auto & lateral = lateralKernels[static_cast<std::size_t>(row)];
      double lateralSum = 0.0;
      for (float value : lateral)
      {
        lateralSum += value;
      }
      const double peak = (dx / step) * lateralSum * axialPeak; // coherent sum of a flat sheet
      const double roughness = std::max(0.1, 1.0 + 0.35 * specularRandom.Normal());
      specular.Add(x, z, interface.echo * roughness / peak);
      reverberates.push_back(interface.reverberates ? 1 : 0);
    }
  }
}

UltrasoundSimulator::Implementation::FieldSampler::FieldSampler(const DisplacementFieldType * f,
                                                                const Implementation & simulator)
  : field(f)
{
  const auto & p = simulator.parameters;
  const Eigen::Matrix2d direction = ToEigen(p.direction);
  Eigen::Matrix2d fieldMatrix = ToEigen(f->GetDirection());
  fieldMatrix.col(0) *= f->GetSpacing()[0];
  fieldMatrix.col(1) *= f->GetSpacing()[1];
  const Eigen::Matrix2d fieldInverse = fieldMatrix.inverse();
  // physical = origin + direction * probe;  index = fieldInverse * (physical - fieldOrigin)
  toIndex = fieldInverse * direction;
  const Eigen::Vector2d origin(p.origin[0], p.origin[1]);
  const Eigen::Vector2d fieldOrigin(f->GetOrigin()[0], f->GetOrigin()[1]);
  indexOffset = fieldInverse * (origin - fieldOrigin) -
                Eigen::Vector2d(f->GetBufferedRegion().GetIndex()[0], f->GetBufferedRegion().GetIndex()[1]);
  toProbe = direction.inverse();
  sizeX = static_cast<long>(f->GetBufferedRegion().GetSize()[0]);
  sizeY = static_cast<long>(f->GetBufferedRegion().GetSize()[1]);
}

void
UltrasoundSimulator::Implementation::FieldSampler::operator()(double x, double z, double & ux, double & uz) const
{
  const double ix = std::clamp(toIndex(0, 0) * x + toIndex(0, 1) * z + indexOffset(0), 0.0, sizeX - 1.0);
  const double iy = std::clamp(toIndex(1, 0) * x + toIndex(1, 1) * z + indexOffset(1), 0.0, sizeY - 1.0);
  const long x0 = std::min(static_cast<long>(ix), sizeX - 2 < 0 ? 0 : sizeX - 2);
  const long y0 = std::min(static_cast<long>(iy), sizeY - 2 < 0 ? 0 : sizeY - 2);
  const long x1 = std::min(x0 + 1, sizeX - 1);
  const long y1 = std::min(y0 + 1, sizeY - 1);
  const double wx = ix - x0;
  const double wy = iy - y0;
  const VectorType * data = field->GetBufferPointer();
  const VectorType & a = data[y0 * sizeX + x0];
  const VectorType & b = data[y0 * sizeX + x1];
  const VectorType & c = data[y1 * sizeX + x0];
  const VectorType & d = data[y1 * sizeX + x1];
  double physical[2];
  for (unsigned k = 0; k < 2; ++k)
  {
    physical[k] = (1.0 - wy) * ((1.0 - wx) * a[k] + wx * b[k]) + wy * ((1.0 - wx) * c[k] + wx * d[k]);
  }
  ux = toProbe(0, 0) * physical[0] + toProbe(0, 1) * physical[1];
  uz = toProbe(1, 0) * physical[0] + toProbe(1, 1) * physical[1];
}

void
UltrasoundSimulator::Implementation::Splat(float * buffer, double x, double z, double amplitude) const
{
  const double s = parameters.spacing;
  const double fx = (x + 0.5 * s) / dx - 0.5 + padX;
  const double fz = (z + 0.5 * s) / dz - 0.5 + padZ;
  if (!(fx >= 0.0 && fz >= 0.0 && fx < bufferWidth - 1 && fz < bufferHeight - 1))
  {
    return;
  }
  const int ix = static_cast<int>(fx);
  const int iz = static_cast<int>(fz);
  const double wx = fx - ix;
  const double wz = fz - iz;
  double gain = amplitude;
  if (!parameters.depthGain)
  {
    gain *= std::exp(-attenuationPerMm * std::max(z, 0.0));
  }
  const double phase = twoK * z;
  const auto re = static_cast<float>(gain * std::cos(phase));
  const auto im = static_cast<float>(gain * std::sin(phase));
  const auto w00 = static_cast<float>((1.0 - wx) * (1.0 - wz));
  const auto w10 = static_cast<float>(wx * (1.0 - wz));
  const auto w01 = static_cast<float>((1.0 - wx) * wz);
  const auto w11 = static_cast<float>(wx * wz);
  float * p0 = buffer + 2 * (static_cast<std::size_t>(iz) * bufferWidth + ix);
  float * p1 = p0 + 2 * bufferWidth;
  p0[0] += w00 * re;
  p0[1] += w00 * im;
  p0[2] += w10 * re;
  p0[3] += w10 * im;
  p1[0] += w01 * re;
  p1[1] += w01 * im;
  p1[2] += w11 * re;
  p1[3] += w11 * im;
}

void
UltrasoundSimulator::Implementation::SplatSet(float * buffer, const Scatterers & set, const FieldSampler * sampler,
                                              const std::vector<float> * thresholds, double fraction,
                                              bool keepAbove) const
{
  const std::size_t count = set.Size();
  for (std::size_t i = 0; i < count; ++i)
  {
    if (thresholds)
    {
      const bool above = (*thresholds)[i] >= fraction;
      if (above != keepAbove)
      {
        continue;
      }
    }
    double x = set.x[i];
    double z = set.z[i];
    if (sampler)
    {
      double ux = 0.0;
      double uz = 0.0;
      (*sampler)(x, z, ux, uz);
      x += ux;
      z += uz;
    }
    Splat(buffer, x, z, set.amplitude[i]);
  }
}

ImageType::Pointer
UltrasoundSimulator::Implementation::Render(const DisplacementFieldType * displacement, std::uint64_t noiseSeed,
                                            double outOfPlaneFraction) const
{
  const auto & p = parameters;
  const double s = p.spacing;
  std::unique_ptr<FieldSampler> sampler;
  if (displacement)
  {
    if (displacement->GetBufferedRegion().GetNumberOfPixels() == 0)
    {
      throw std::invalid_argument("UltrasoundSimulator::Render: empty displacement field");
    }
    sampler = std::make_unique<FieldSampler>(displacement, *this);
  }
  const double fraction = std::clamp(outOfPlaneFraction, 0.0, 1.0);

  // 1. Complex baseband echoes of all scatterers, splatted at their sub-sample positions.
  // Scratch memory is kept per thread: fresh megabytes per frame would cost more in page faults than the work.
  thread_local std::vector<float> buffer;
  thread_local std::vector<float> axial;
  thread_local std::vector<float> lateral;
  thread_local std::vector<float> envelope;
  buffer.assign(2 * static_cast<std::size_t>(bufferWidth) * bufferHeight, 0.0f);
  SplatSet(buffer.data(), diffuse, sampler.get(), fraction > 0.0 ? &threshold : nullptr, fraction, true);
  if (fraction > 0.0)
  {
    SplatSet(buffer.data(), replacement, sampler.get(), &threshold, fraction, false);
  }
  const double probeFace = -0.5 * s;
  const double viewBottom = rfHeight * dz - 0.5 * s + padZ * dz;
  for (std::size_t i = 0; i < specular.Size(); ++i)
  {
    double x = specular.x[i];
    double z = specular.z[i];
    if (sampler)
    {
      double ux = 0.0;
      double uz = 0.0;
      (*sampler)(x, z, ux, uz);
      x += ux;
      z += uz;
    }
    Splat(buffer.data(), x, z, specular.amplitude[i]);
    if (reverberates[i])
    {
      // A-lines: echoes bouncing between the interface and the probe appear at multiples of its depth.
      double amplitude = specular.amplitude[i];
      for (int order = 2; order < 16; ++order)
      {
        const double depth = probeFace + order * (z - probeFace);
        if (depth > viewBottom)
        {
          break;
        }
        amplitude *= reverberationLoss;
        Splat(buffer.data(), x, depth, amplitude);
      }
    }
  }

  // 2. Axial point spread function (pulse envelope), rows of the view only.
  const std::size_t rowFloats = 2 * static_cast<std::size_t>(bufferWidth);
  axial.assign(rowFloats * rfHeight, 0.0f);
  const int axialRadius = padZ;
  for (int row = 0; row < rfHeight; ++row)
  {
    float * out = axial.data() + row * rowFloats;
    for (int k = -axialRadius; k <= axialRadius; ++k)
    {
      const float weight = axialKernel[static_cast<std::size_t>(k + axialRadius)];
      const float * in = buffer.data() + static_cast<std::size_t>(row + padZ + k) * rowFloats;
      for (std::size_t i = 0; i < rowFloats; ++i)
      {
        out[i] += weight * in[i];
      }
    }
  }

  // 3. Lateral beam profile of each depth, electronic noise, envelope detection, and 4. area sampling of the
  // envelope by the pixels (the scanner's anti-aliasing before display).
  const std::size_t outFloats = 2 * static_cast<std::size_t>(rfWidth);
  lateral.resize(outFloats);
  envelope.assign(static_cast<std::size_t>(p.width) * p.height, 0.0f);
  const float decimation = 1.0f / static_cast<float>(overX * overZ);
  Random noise(DeriveSeed(DeriveSeed(p.seed, 4), noiseSeed));
  const auto noiseSigma = static_cast<float>(p.noise / std::sqrt(2.0));
  for (int row = 0; row < rfHeight; ++row)
  {
    const auto & kernel = lateralKernels[static_cast<std::size_t>(row)];
    const int radius = static_cast<int>(kernel.size() / 2);
    std::fill(lateral.begin(), lateral.end(), 0.0f);
    const float * in = axial.data() + row * rowFloats;
    for (int k = -radius; k <= radius; ++k)
    {
      const float weight = kernel[static_cast<std::size_t>(k + radius)];
      const float * shifted = in + 2 * (padX + k);
      for (std::size_t i = 0; i < outFloats; ++i)
      {
        lateral[i] += weight * shifted[i];
      }
    }
    if (noiseSigma > 0.0f)
    {
      for (std::size_t i = 0; i < outFloats; ++i)
      {
        lateral[i] += noiseSigma * noise.FastNormal();
      }
    }
    float * pixelRow = envelope.data() + static_cast<std::size_t>(row / overZ) * p.width;
    for (int column = 0; column < rfWidth; ++column)
    {
      const float re = lateral[2 * static_cast<std::size_t>(column)];
      const float im = lateral[2 * static_cast<std::size_t>(column) + 1];
      pixelRow[column / overX] += decimation * std::sqrt(re * re + im * im);
    }
  }

  // 5. Log compression to 0..255.
  auto image = ImageType::New();
  ImageType::SizeType size = { { p.width, p.height } };
  image->SetRegions(size);
  ImageType::SpacingType spacing;
  spacing.Fill(s);
  image->SetSpacing(spacing);
  image->SetOrigin(p.origin);
  image->SetDirection(p.direction);
  image->Allocate();
  const double top = 30.0; // dB above the speckle of average soft tissue that maps to white
  const double floor = top - p.dynamicRange;
  const double scale = 255.0 / p.dynamicRange;
  float * out = image->GetBufferPointer();
  for (std::size_t i = 0; i < envelope.size(); ++i)
  {
    const double decibels = 20.0 * std::log10(std::max(static_cast<double>(envelope[i]), 1e-15));
    out[i] = static_cast<float>(std::clamp((decibels - floor) * scale, 0.0, 255.0));
  }
  return image;
}

UltrasoundSimulator::UltrasoundSimulator(const UltrasoundSimulatorParameters & parameters)
  : m_Implementation(std::make_unique<Implementation>(parameters))
{}

UltrasoundSimulator::~UltrasoundSimulator() = default;
UltrasoundSimulator::UltrasoundSimulator(UltrasoundSimulator &&) noexcept = default;
UltrasoundSimulator & UltrasoundSimulator::operator=(UltrasoundSimulator &&) noexcept = default;

const UltrasoundSimulatorParameters &
UltrasoundSimulator::GetParameters() const
{
  return m_Implementation->parameters;
}

ImageType::Pointer
UltrasoundSimulator::MakeImageGrid() const
{
  const auto & p = m_Implementation->parameters;
  auto image = ImageType::New();
  ImageType::SizeType size = { { p.width, p.height } };
  image->SetRegions(size);
  ImageType::SpacingType spacing;
  spacing.Fill(p.spacing);
  image->SetSpacing(spacing);
  image->SetOrigin(p.origin);
  image->SetDirection(p.direction);
  image->Allocate(true);
  return image;
}

DisplacementFieldType::Pointer
UltrasoundSimulator::MakeSimulationGrid() const
{
  const auto & impl = *m_Implementation;
  const auto & p = impl.parameters;
  const double s = p.spacing;
  // Pixel centres covering [xMin, xMax] x [0 - s, zMax] in probe coordinates.
  const long first = static_cast<long>(std::floor(impl.xMin / s));
  const long last = static_cast<long>(std::ceil(impl.xMax / s));
  const long top = -1;
  const long bottom = static_cast<long>(std::ceil(impl.zMax / s));
  auto field = DisplacementFieldType::New();
  DisplacementFieldType::SizeType size = { { static_cast<itk::SizeValueType>(last - first + 1),
                                             static_cast<itk::SizeValueType>(bottom - top + 1) } };
  field->SetRegions(size);
  ImageType::SpacingType spacing;
  spacing.Fill(s);
  field->SetSpacing(spacing);
  field->SetDirection(p.direction);
  const Eigen::Vector2d corner = ToEigen(p.direction) * Eigen::Vector2d(first * s, top * s);
  ImageType::PointType origin;
  origin[0] = p.origin[0] + corner(0);
  origin[1] = p.origin[1] + corner(1);
  field->SetOrigin(origin);
  field->Allocate();
  field->FillBuffer(VectorType(0.0f));
  return field;
}

ImageType::Pointer
UltrasoundSimulator::Render(const DisplacementFieldType * displacement, std::uint64_t noiseSeed,
                            double outOfPlaneFraction) const
{
  return m_Implementation->Render(displacement, noiseSeed, outOfPlaneFraction);
}

std::size_t
UltrasoundSimulator::NumberOfScatterers() const
{
  return m_Implementation->diffuse.Size() + m_Implementation->specular.Size();
}

double
UltrasoundSimulator::PleuraDepth(double lateral) const
{
  return m_Implementation->phantom.PleuraDepth(lateral);
}

// ---- SmoothRandomDeformation

SmoothRandomDeformation::SmoothRandomDeformation(const itk::ImageBase<ImageDimension> * grid,
                                                 double maximumMagnitude, double correlationLength,
                                                 std::uint64_t seed)
{
  if (!grid || !(correlationLength > 0.0) || maximumMagnitude < 0.0)
  {
    throw std::invalid_argument("SmoothRandomDeformation: needs a grid, a positive correlation length and a "
                                "non-negative magnitude");
  }
  Random random(DeriveSeed(seed, 201));
  const int count = 12;
  for (int i = 0; i < count; ++i)
  {
    const double wavelength = correlationLength * random.Uniform(4.0, 8.0);
    const double angle = random.Uniform(0.0, 2.0 * Pi);
    const double k = 2.0 * Pi / wavelength;
    Mode mode;
    mode.kx = k * std::cos(angle);
    mode.ky = k * std::sin(angle);
    mode.phase = random.Uniform(0.0, 2.0 * Pi);
    mode.ax = random.Normal();
    mode.ay = random.Normal();
    m_Modes.push_back(mode);
  }
  // And a uniform translation.
  Mode translation{ 0.0, 0.0, 0.5 * Pi, random.Normal(), random.Normal() };
  m_Modes.push_back(translation);

  m_Scale = 1.0;
  double largest = 0.0;
  const auto region = grid->GetLargestPossibleRegion();
  const auto size = region.GetSize();
  for (itk::SizeValueType y = 0; y < size[1]; ++y)
  {
    for (itk::SizeValueType x = 0; x < size[0]; ++x)
    {
      itk::Index<2> index = { { region.GetIndex()[0] + static_cast<itk::IndexValueType>(x),
                                region.GetIndex()[1] + static_cast<itk::IndexValueType>(y) } };
      ImageType::PointType point;
      grid->TransformIndexToPhysicalPoint(index, point);
      largest = std::max(largest, static_cast<double>(Evaluate(point).GetNorm()));
    }
  }
  m_Scale = largest > 0.0 ? maximumMagnitude / largest : 0.0;
}

VectorType
SmoothRandomDeformation::Evaluate(const ImageType::PointType & point) const
{
  double ux = 0.0;
  double uy = 0.0;
  for (const auto & mode : m_Modes)
  {
    const double wave = std::sin(mode.kx * point[0] + mode.ky * point[1] + mode.phase);
    ux += mode.ax * wave;
    uy += mode.ay * wave;
  }
  VectorType vector;
  vector[0] = static_cast<float>(m_Scale * ux);
  vector[1] = static_cast<float>(m_Scale * uy);
  return vector;
}

DisplacementFieldType::Pointer
SmoothRandomDeformation::Sample(const itk::ImageBase<ImageDimension> * grid) const
{
  auto field = DisplacementFieldType::New();
  field->SetRegions(grid->GetLargestPossibleRegion());
  field->SetSpacing(grid->GetSpacing());
  field->SetOrigin(grid->GetOrigin());
  field->SetDirection(grid->GetDirection());
  field->Allocate();
  itk::ImageRegionIteratorWithIndex<DisplacementFieldType> it(field, field->GetLargestPossibleRegion());
  for (; !it.IsAtEnd(); ++it)
  {
    ImageType::PointType point;
    field->TransformIndexToPhysicalPoint(it.GetIndex(), point);
    it.Set(Evaluate(point));
  }
  return field;
}

DisplacementFieldType::Pointer
MakeRandomSmoothDisplacement(const itk::ImageBase<ImageDimension> * grid, double maximumMagnitude,
                             double correlationLength, std::uint64_t seed)
{
  return SmoothRandomDeformation(grid, maximumMagnitude, correlationLength, seed).Sample(grid);
}

} // namespace uraft
