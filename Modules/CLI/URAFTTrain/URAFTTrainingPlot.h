#ifndef URAFTTrainingPlot_h
#define URAFTTrainingPlot_h

#include <filesystem>

/** Draws the training log (CSV of URAFTTrain --log) as a PNG of two charts: the loss per step (light, with a
 *  running mean) above the validation end-point error (px) at its steps. Written atomically. */
void PlotTrainingLog(const std::filesystem::path & log, const std::filesystem::path & png);

#endif
