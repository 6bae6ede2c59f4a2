#ifndef uraftConfidenceRegistrations_h
#define uraftConfidenceRegistrations_h

#include "uraftConfidenceTraining.h"

namespace uraft
{

class RegistrationMethod;

/** What the confidence network learns from a labelled batch (true flows defined): each pair registered by `method`
 *  forward and swapped, both from zero, on a grid of 1 mm pixels; its ConfidenceEvidence, the forward field's true
 *  end-point error, and where the truth stays in the image. */
ConfidencePool RegisterForConfidence(RegistrationMethod & method, const TrainingSample & labelled);

} // namespace uraft

#endif
