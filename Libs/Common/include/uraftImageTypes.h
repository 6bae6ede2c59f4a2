#ifndef uraftImageTypes_h
#define uraftImageTypes_h

#include "itkImage.h"
#include "itkVector.h"

#include <vector>

namespace uraft
{

constexpr unsigned int ImageDimension = 2;

using ImageType = itk::Image<float, ImageDimension>;
using VectorType = itk::Vector<float, ImageDimension>;
/** Displacement field, ITK convention: on the fixed grid, vectors in mm, fixed(x) ~ moving(x + u(x)). */
using DisplacementFieldType = itk::Image<VectorType, ImageDimension>;

/** A 2D+t sequence stored as one 3-D image whose third axis is the frame. */
using SequenceImageType = itk::Image<float, 3>;
using DisplacementFieldSequenceImageType = itk::Image<VectorType, 3>;

/** A 2D+t sequence as frames that share one 2-D grid, with a time stamp (s) per frame. */
struct ImageSequence
{
  std::vector<ImageType::Pointer> frames;
  std::vector<double> timestamps;
  /** The frames are the gray levels of 8-bit unsigned pixels (ReadSequence sets it from the file), so that what is
   *  derived from them can be written back as such (WriteSequence's asUInt8). */
  bool fromUInt8 = false;

  /** Frames per second from the median interval between time stamps. */
  double FrameRate() const;
};

/** One displacement field per frame, all on the reference frame's grid. */
struct DisplacementFieldSequence
{
  std::vector<DisplacementFieldType::Pointer> fields;
  std::vector<double> timestamps;
};

} // namespace uraft

#endif
