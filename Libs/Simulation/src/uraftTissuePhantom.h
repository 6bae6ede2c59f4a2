#ifndef uraftTissuePhantom_h
#define uraftTissuePhantom_h

#include "uraftUltrasoundSimulator.h"

#include <array>
#include <cstdint>
#include <vector>

namespace uraft::simulation
{

/** A smooth random curve: a few sinusoids of long wavelength. */
struct Wave
{
  std::array<double, 3> amplitude{};
  std::array<double, 3> wavenumber{};
  std::array<double, 3> phase{};

  double
  operator()(double x) const;
  /** Samples the curve on [start, stop] so that later evaluations there interpolate the table (much faster). */
  void
  Tabulate(double start, double stop, double step);

private:
  double
  Evaluate(double x) const;
  std::vector<double> m_Table;
  double m_Start = 0.0;
  double m_InverseStep = 0.0;
};

/** A specular interface z = depth + wave(x) between tissues (pleura, liver capsule). */
struct Interface
{
  double depth = 0.0;
  Wave wave;
  double echo = 1.0;        ///< peak echo amplitude relative to the speckle of average soft tissue
  bool reverberates = false; ///< produces A-lines (reverberation between probe and interface)

  double
  Depth(double x) const
  {
    return depth + wave(x);
  }
};

/** Anatomy of a tissue preset in probe coordinates: x lateral (mm from the first column), z depth (mm from the first
 *  row). Echogenicity is the relative amplitude of the diffuse scattering (average soft tissue: 1). */
class TissuePhantom
{
public:
  TissuePhantom(Tissue tissue, double width, double depth, std::uint64_t seed);

  double
  Echogenicity(double x, double z) const;
  const std::vector<Interface> &
  Interfaces() const
  {
    return m_Interfaces;
  }
  /** Depth of the pleura; NaN if none. */
  double
  PleuraDepth(double x) const;

private:
  struct Layer
  {
    double top;  ///< mean depth of the upper boundary
    Wave wave;   ///< undulation of the upper boundary
    double echo; ///< echogenicity of the layer
    double striation = 0.0; ///< relative modulation by fibre-like bands (muscle)
  };
  struct Line
  {
    double depth; ///< mean depth of a thin bright band (fascia, septum)
    Wave wave;
    double thickness;
    double echo;
  };
  struct Vessel
  {
    double x, z;       ///< centre
    double a, b;       ///< semi-axes
    double cosAngle, sinAngle;
    double wall;       ///< echogenicity of a bright wall (portal vein); 0: none
  };

  double
  LayerEcho(double x, double z) const;
  void
  TabulateCurves();

  Tissue m_Tissue;
  double m_Width;
  double m_Depth;
  std::vector<Layer> m_Layers;
  std::vector<Line> m_Lines;
  std::vector<Vessel> m_Vessels;
  std::vector<Interface> m_Interfaces;
  Wave m_Texture; ///< slow variation of the parenchyma
  Wave m_TextureZ;
  Wave m_Striation;
};

} // namespace uraft::simulation

#endif
