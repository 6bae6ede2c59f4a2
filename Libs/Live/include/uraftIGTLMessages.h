#ifndef uraftIGTLMessages_h
#define uraftIGTLMessages_h

#include "uraftImageTypes.h"

#include <igtlImageMessage.h>
#include <igtlMath.h>
#include <igtlSocket.h>
#include <igtlStringMessage.h>
#include <igtlTransformMessage.h>

#include <chrono>
#include <string>

namespace uraft::live
{

/** A frame of an IMAGE message: the image on its physical grid (ITK's LPS), and what the results sent back for it
 *  reuse: the message's device name, time stamp and matrix. */
struct ReceivedFrame
{
  ImageType::Pointer image;
  double timestamp = 0.0; ///< s, the message's (0 when it carried none)
  std::string device;
  igtl::Matrix4x4 matrix; ///< the message's, in its coordinate system
  int coordinateSystem = igtl::ImageMessage::COORDINATE_RAS;
  std::chrono::steady_clock::time_point arrival; ///< when it was received whole
};

/** The first slice of an unpacked IMAGE message of one component and any scalar type, as a float image. OpenIGTLink
 *  places the origin at the image's centre and may give RAS coordinates: the image gets ITK's corner origin in
 *  LPS. Throws std::runtime_error for more than one slice or component, or a body shorter than its pixels. */
ReceivedFrame ToReceivedFrame(igtl::ImageMessage * message);

/** A float32 IMAGE message of a frame or field on `like`'s grid (its matrix and coordinate system), stamped with
 *  `timestamp`. A field is sent as 3 components in mm, the third 0. */
igtl::ImageMessage::Pointer ToImageMessage(const ImageType * image, const ReceivedFrame & like, const std::string & device);
igtl::ImageMessage::Pointer ToImageMessage(const DisplacementFieldType * field, const ReceivedFrame & like,
                                           const std::string & device);

/** An IMAGE message of a frame whose geometry is its own (LPS, origin at the centre), as a recording is replayed. */
igtl::ImageMessage::Pointer ToImageMessage(const ImageType * image, const std::string & device, double timestamp);

/** A TRANSFORM message: a translation by `displacement` (mm, the image's LPS axes), sent in RAS as Slicer reads
 *  transforms. */
igtl::TransformMessage::Pointer ToTranslationMessage(const VectorType & displacement, const std::string & device,
                                                     double timestamp);

/** A STRING message. */
igtl::StringMessage::Pointer ToStringMessage(const std::string & text, const std::string & device, double timestamp);

/** Packs and sends a message; false when the peer is gone. */
bool SendMessage(igtl::Socket * socket, igtl::MessageBase * message);

} // namespace uraft::live

#endif
