#ifndef uraftSequenceIO_h
#define uraftSequenceIO_h

#include "uraftImageTypes.h"

#include <filesystem>

namespace uraft
{

/** Reads a 2D+t sequence:
 *  - PLUS `.igs.mha`/`.igs.nrrd` (frame times from `Seq_FrameNNNN_Timestamp`),
 *  - a plain 3-D `.mha/.mhd/.nrrd/.nii.gz` (frame interval from the third spacing),
 *  - `.mp4`/`.avi` cine loops through OpenCV (frame rate from the file, gray levels).
 *  `frameRate` > 0 overrides the file's timing. Frames keep the in-plane spacing, origin and direction.
 *  Throws std::runtime_error for unreadable input or a sequence of fewer than `minimumFrames` frames. */
ImageSequence ReadSequence(const std::filesystem::path & path, double frameRate = 0.0, unsigned minimumFrames = 1);

/** Writes a sequence PLUS-style: one 3-D image (third axis = frame, third spacing = mean frame interval) with
 *  `Seq_FrameNNNN_Timestamp` lines for MetaImage. `.mha/.nrrd` keep float pixels unless `asUInt8` (gray levels
 *  rounded and clamped to 0-255, zlib-compressed with `compress`; speckle gains a fifth for twice the writing
 *  time). Atomic. */
void WriteSequence(const ImageSequence & sequence, const std::filesystem::path & path, bool asUInt8 = false,
                   bool compress = true);

/** Displacement fields of a sequence as one 3-D image (x, y, frame) of 2-D vectors in mm, with time stamps. */
void WriteDisplacementFieldSequence(const DisplacementFieldSequence & sequence, const std::filesystem::path & path);
DisplacementFieldSequence ReadDisplacementFieldSequence(const std::filesystem::path & path);

/** Conversions between frame lists and the 3-D image form (in-plane geometry from frame 0). */
SequenceImageType::Pointer StackFrames(const ImageSequence & sequence);
ImageSequence UnstackFrames(const SequenceImageType * image, const std::vector<double> & timestamps);

} // namespace uraft

#endif
