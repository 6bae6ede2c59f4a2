#ifndef uraftUltrasoundSimulator_h
#define uraftUltrasoundSimulator_h

#include "uraftImageTypes.h"

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace uraft
{

/** Tissue models of the simulator. */
enum class Tissue
{
  /** Skin, fat and muscle layers over a bright pleural line at ~40 % depth, reverberation A-lines and lung. */
  Lung,
  /** Skin, fat and muscle over the liver capsule and parenchyma with a few anechoic vessels. */
  Liver
};

/** "lung" or "liver". */
std::string ToString(Tissue tissue);
/** Parses "lung"/"liver" (case-insensitive); throws std::invalid_argument otherwise. */
Tissue TissueFromString(std::string_view name);

/** Imaging geometry, transducer and display settings of a simulated linear-array B-mode scan.
 *  Image axis 0 is lateral, axis 1 is depth (row 0 touches the probe). */
struct UltrasoundSimulatorParameters
{
  unsigned width = 256;  ///< pixels, lateral
  unsigned height = 256; ///< pixels, depth
  double spacing = 0.2;  ///< mm, isotropic pixel
  ImageType::PointType origin{ 0.0 };
  ImageType::DirectionType direction = IdentityDirection();

  Tissue tissue = Tissue::Lung;

  double centerFrequency = 5.0;     ///< MHz
  double fractionalBandwidth = 0.4; ///< -6 dB bandwidth / centre frequency of the Gaussian pulse
  double speedOfSound = 1540.0;     ///< m/s
  double fNumber = 3.0;             ///< lateral beam width at the focus ~ wavelength x F-number
  double focusDepth = 0.0;          ///< mm below the probe; <= 0: 45 % of the image depth
  double attenuation = 0.5;         ///< dB / (cm MHz), one way
  bool depthGain = true;            ///< time-gain compensation of the attenuation
  double dynamicRange = 55.0;       ///< dB of the log compression
  double noise = 0.01;              ///< electronic noise amplitude relative to the echo of average soft tissue
  double scatterersPerCell = 6.0;   ///< scatterers per resolution cell at the focus
  double margin = 6.0;              ///< mm of tissue simulated around the view, for motion bringing it into view
  std::uint64_t seed = 0;           ///< tissue layout and scatterers

  static ImageType::DirectionType
  IdentityDirection()
  {
    ImageType::DirectionType direction;
    direction.SetIdentity();
    return direction;
  }
};

/** B-mode ultrasound simulator built on physics rather than noise textures: the tissue is a field of random point
 *  scatterers whose amplitudes follow an echogenicity map (plus specular interfaces such as the pleura). A frame
 *  is formed by summing the scatterers' echoes through a depth-dependent point spread function (Gaussian-modulated
 *  pulse axially, a beam that widens away from the focus laterally) in complex baseband (IQ), followed by envelope
 *  detection, optional time-gain compensation, electronic noise and log compression to 0..255.
 *
 *  Scatterers have fixed reference positions, which are the tissue positions of the unrendered reference
 *  configuration; a frame is rendered for a displacement of the tissue, so speckle moves with the tissue. Rendering
 *  is single-threaded and deterministic: the same parameters, displacement and noise seed give bit-identical
 *  images. */
class UltrasoundSimulator
{
public:
  explicit UltrasoundSimulator(const UltrasoundSimulatorParameters & parameters);
  ~UltrasoundSimulator();
  UltrasoundSimulator(UltrasoundSimulator &&) noexcept;
  UltrasoundSimulator & operator=(UltrasoundSimulator &&) noexcept;

  const UltrasoundSimulatorParameters & GetParameters() const;

  /** An allocated, zero image on the output grid (size, spacing, origin, direction of rendered frames). */
  ImageType::Pointer MakeImageGrid() const;
  /** An allocated, zero field with the output's spacing and direction covering the view and the margin: all
   *  simulated tissue. Displacements given on it move the scatterers of the margin exactly. */
  DisplacementFieldType::Pointer MakeSimulationGrid() const;

  /** Renders the tissue after the displacement `displacement` (mm, physical space) of its reference positions:
   *  the tissue point at reference position x appears at x + u(x), so the unmoved rendering R and the result I
   *  satisfy R(x) ~ I(x + u(x)), and `u` resampled on the output grid is the ITK displacement field registering
   *  I (moving) to R (fixed). The field may lie on any grid (usually MakeImageGrid's or MakeSimulationGrid's);
   *  it is interpolated linearly and continued by its edge values outside its extent. nullptr: no motion.
   *  `noiseSeed` draws the electronic noise; `outOfPlaneFraction` in [0, 1] replaces that fraction of the
   *  diffuse scatterers by others (elevational motion out of the imaging plane). */
  ImageType::Pointer Render(const DisplacementFieldType * displacement = nullptr, std::uint64_t noiseSeed = 0,
                            double outOfPlaneFraction = 0.0) const;

  /** Number of point scatterers (diffuse and specular, without the out-of-plane replacements). */
  std::size_t NumberOfScatterers() const;
  /** Depth (mm below the probe) of the lung's pleural line at lateral position `lateral` (mm from the first
   *  column); NaN for tissues without a pleura. */
  double PleuraDepth(double lateral) const;

  struct Implementation;

private:
  std::unique_ptr<Implementation> m_Implementation;
};

/** A smooth random deformation: a sum of random plane-wave modes of wavelengths between 4 and 8 x
 *  `correlationLength` (mm; the field's autocorrelation falls to zero at about that distance), scaled so that its
 *  largest magnitude on `grid` is `maximumMagnitude` (mm). Its largest gradient is roughly
 *  maximumMagnitude / correlationLength; keep it well below 1 (no folding) and below ~0.1 for speckle that stays
 *  correlated, as in tissue. Deterministic for a seed; evaluated in physical space, so samples on different grids
 *  agree. */
class SmoothRandomDeformation
{
public:
  SmoothRandomDeformation(const itk::ImageBase<ImageDimension> * grid, double maximumMagnitude,
                          double correlationLength, std::uint64_t seed);

  VectorType Evaluate(const ImageType::PointType & point) const;
  /** The deformation sampled on `grid` (size, spacing, origin and direction of the field). */
  DisplacementFieldType::Pointer Sample(const itk::ImageBase<ImageDimension> * grid) const;

private:
  struct Mode
  {
    double kx, ky, phase, ax, ay;
  };
  std::vector<Mode> m_Modes;
  double m_Scale = 1.0;
};

/** SmoothRandomDeformation(grid, maximumMagnitude, correlationLength, seed) sampled on `grid`. */
DisplacementFieldType::Pointer MakeRandomSmoothDisplacement(const itk::ImageBase<ImageDimension> * grid,
                                                            double maximumMagnitude, double correlationLength,
                                                            std::uint64_t seed);

} // namespace uraft

#endif
