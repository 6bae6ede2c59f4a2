#ifndef URAFTTrainingPlot_h
#define URAFTTrainingPlot_h

#include <filesystem>

/** Draws the training log (CSV of URAFTTrain --log) as a PNG: the loss per step (light, with a running mean) and
 *  the validation end-point error (px) at its steps, on two vertical axes. Written atomically. */
void PlotTrainingLog(const std::filesystem::path & log, const std::filesystem::path & png);

#endif
