<?xml version="1.0" encoding="utf-8"?>
<executable>
  <category>Ultrasound.U-RAFT</category>
  <title>Respiratory Motion Compensation</title>
  <description><![CDATA[Compensates respiratory motion in a 2D+t ultrasound sequence. Every frame is registered to a reference frame (U-RAFT network, or a demons baseline), each registration starting from the previous frame's field, and warped onto the reference. The compensated frames are registered to the reference again to measure the residual motion. Reports the mean displacement before and after compensation and its reduction, the displacement of a tracked point through the sequence, and the temporal spectrum of the motion: per-pixel dominant frequency and the respiration rate (spectral peak of the motion's first principal component in a physiological band). Frames are read, registered, warped, measured and written one at a time, so that memory does not grow with the recording (a compressed MetaImage is first inflated to a temporary uncompressed copy; videos and DICOM are read whole). Displacement fields follow the ITK convention: on the reference grid, in mm, reference(x) ~ frame(x + u(x)).]]></description>
  <version>0.1.0</version>
  <documentation-url>https://example.org/uraft/modules/RespiratoryMotionCompensation</documentation-url>
  <license>BSD-3-Clause</license>
  <contributor>U-RAFT project</contributor>
  <acknowledgements><![CDATA[Built on the Insight Toolkit (ITK) for registration and resampling, the Visualization Toolkit (VTK) for the FFT, and OpenCV for video input and the report's plots. The network follows RAFT (Teed and Deng, 2020).]]></acknowledgements>

  <parameters>
    <label>Input and outputs</label>
    <description><![CDATA[The sequence to compensate and the results to write.]]></description>
    <file fileExtensions=".igs.mha,.igs.nrrd,.mha,.mhd,.nrrd,.nii.gz,.mp4,.avi">
      <name>inputSequence</name>
      <label>Input sequence</label>
      <description><![CDATA[2D+t sequence: a PLUS recording (.igs.mha/.igs.nrrd, frame times from Seq_FrameNNNN_Timestamp), a plain 3-D .mha/.nrrd whose third axis is the frame (frame interval = third spacing), or an .mp4/.avi cine loop (frame rate from the file). NaN or infinite pixels count as background (the smallest finite value of their frame).]]></description>
      <channel>input</channel>
      <longflag>inputSequence</longflag>
    </file>
    <file fileExtensions=".igs.mha,.mha">
      <name>outputSequence</name>
      <label>Compensated sequence</label>
      <description><![CDATA[Every frame warped onto the reference frame, written frame by frame to an uncompressed MetaImage: same grid, same time stamps; 8-bit pixels (rounded) when the input sequence's are, float pixels otherwise.]]></description>
      <channel>output</channel>
      <longflag>outputSequence</longflag>
    </file>
    <file fileExtensions=".mha">
      <name>outputDisplacementFieldSequence</name>
      <label>Displacement fields</label>
      <description><![CDATA[The displacement field of every frame as one 3-D image (x, y, frame) of 2-D vectors in mm on the reference grid, with the frames' time stamps.]]></description>
      <channel>output</channel>
      <longflag>outputDisplacementFieldSequence</longflag>
    </file>
    <file fileExtensions=".igs.mha,.mha">
      <name>outputConfidenceSequence</name>
      <label>Confidence sequence</label>
      <description><![CDATA[Every frame's field confidence in [0, 1] on the reference grid, learned from the field, a registration of the swapped pair and the images; adds a mean-confidence column to the table and a red tint where the field is doubtful to the report. Costs one more registration per frame.]]></description>
      <channel>output</channel>
      <longflag>outputConfidenceSequence</longflag>
    </file>
    <file fileExtensions=".pt">
      <name>confidenceModel</name>
      <label>Confidence model</label>
      <description><![CDATA[The confidence model that estimates the confidence (URAFTTrainConfidence); default: the shipped one.]]></description>
      <channel>input</channel>
      <longflag>confidenceModel</longflag>
    </file>
    <table fileExtensions=".csv">
      <name>outputTable</name>
      <label>Per-frame table</label>
      <description><![CDATA[CSV, one row per frame: index, time (s), mean displacement before compensation (mm), mean residual displacement after (mm), displacement of the tracked point before and after (mm).]]></description>
      <channel>output</channel>
      <longflag>outputTable</longflag>
    </table>
    <table fileExtensions=".csv">
      <name>outputSpectrum</name>
      <label>Spectrum</label>
      <description><![CDATA[CSV: frequency (Hz), rate (breaths/min) and amplitude (mm) of the spectrum of the respiratory signal.]]></description>
      <channel>output</channel>
      <longflag>outputSpectrum</longflag>
    </table>
    <directory>
      <name>outputReport</name>
      <label>Report folder</label>
      <description><![CDATA[Folder (created if needed) receiving PNG plots: displacement of the tracked point and mean displacement over time before and after compensation, the spectrum with its peak, the dominant-frequency map, and the reference, original and compensated frames side by side.]]></description>
      <channel>output</channel>
      <longflag>outputReport</longflag>
    </directory>
    <double>
      <name>meanDisplacementBefore</name>
      <label>Mean displacement before (mm)</label>
      <description><![CDATA[Mean over the frames (the reference excluded) of the mean net displacement ||u(x)||.]]></description>
      <channel>output</channel>
    </double>
    <double>
      <name>meanDisplacementAfter</name>
      <label>Mean displacement after (mm)</label>
      <description><![CDATA[The same for the residual motion of the compensated frames; "not measured" with --skipResidual.]]></description>
      <channel>output</channel>
    </double>
    <double>
      <name>reductionPercent</name>
      <label>Reduction (%)</label>
      <description><![CDATA[100 (1 - after / before); "not measured" with --skipResidual.]]></description>
      <channel>output</channel>
    </double>
    <double>
      <name>meanConfidence</name>
      <label>Mean confidence</label>
      <description><![CDATA[Mean field confidence over the frames but the reference; "not measured" without --outputConfidenceSequence.]]></description>
      <channel>output</channel>
    </double>
    <double>
      <name>respirationRate</name>
      <label>Respiration rate (breaths/min)</label>
      <description><![CDATA[Peak of the respiratory spectrum in the physiological band; 0 when it cannot be measured.]]></description>
      <channel>output</channel>
    </double>
    <double>
      <name>dominantFrequency</name>
      <label>Dominant frequency (Hz)</label>
      <description><![CDATA[The respiration rate in Hz.]]></description>
      <channel>output</channel>
    </double>
  </parameters>

  <parameters>
    <label>Registration</label>
    <description><![CDATA[Method, reference and timing.]]></description>
    <string-enumeration>
      <name>registrationMethod</name>
      <label>Method</label>
      <description><![CDATA[uraft: the U-RAFT network (the shipped model, or --model); demons, symmetricDemons, diffeomorphicDemons: ITK's demons with Thirion, symmetric or diffeomorphic forces; dis and farneback: OpenCV's optical flows; elastix: an elastix B-spline registration, where elastix is installed.]]></description>
      <longflag>registrationMethod</longflag>
      <default>uraft</default>
      <element>uraft</element>
      <element>demons</element>
      <element>symmetricDemons</element>
      <element>diffeomorphicDemons</element>
      <element>dis</element>
      <element>farneback</element>
      <element>elastix</element>
    </string-enumeration>
    <file fileExtensions=".pt">
      <name>model</name>
      <label>Network model</label>
      <description><![CDATA[U-RAFT model file (uraft method only); by default the model shipped with the project.]]></description>
      <channel>input</channel>
      <longflag>model</longflag>
    </file>
    <integer>
      <name>iterations</name>
      <label>Iterations</label>
      <description><![CDATA[uraft: refinement iterations of the network; demons: iterations at every pyramid level. 0 uses the method's default (uraft: the model's for the first frame, one for the frames that start from their neighbour's field).]]></description>
      <longflag>iterations</longflag>
      <default>0</default>
      <constraints>
        <minimum>0</minimum>
        <maximum>10000</maximum>
        <step>1</step>
      </constraints>
    </integer>
    <integer>
      <name>referenceFrame</name>
      <label>Reference frame</label>
      <description><![CDATA[Index of the frame every other frame is registered to (0 is the first).]]></description>
      <longflag>referenceFrame</longflag>
      <default>0</default>
    </integer>
    <double>
      <name>frameRate</name>
      <label>Frame rate (frames/s)</label>
      <description><![CDATA[Overrides the timing of the file (must be positive); by default the frame rate comes from the time stamps, the third spacing or the video.]]></description>
      <longflag>frameRate</longflag>
    </double>
    <double-vector>
      <name>trackPoint</name>
      <label>Tracked point (mm)</label>
      <description><![CDATA[Physical point x,y (mm) whose displacement is followed through the sequence; by default the centre of the image.]]></description>
      <longflag>trackPoint</longflag>
    </double-vector>
    <boolean>
      <name>coldStart</name>
      <label>Cold start</label>
      <description><![CDATA[Register every frame from zero motion instead of starting from the previous frame's field. Warm starts follow the breathing and converge faster; a network that drifts from a good initial field accumulates that drift over the sequence, which a cold start avoids.]]></description>
      <longflag>coldStart</longflag>
      <default>false</default>
    </boolean>
    <boolean>
      <name>skipZeroMotionCalibration</name>
      <label>Skip the zero-motion calibration</label>
      <description><![CDATA[uraft: do not subtract the network's estimate for the reference frame registered to itself. That calibration removes the steady sub-pixel shift a trained network reports for a still pair, at the cost of one extra run of the network's update iterations per sequence.]]></description>
      <longflag>skipZeroMotionCalibration</longflag>
      <default>false</default>
    </boolean>
    <boolean>
      <name>skipFineUpdate</name>
      <label>Skip the fine update</label>
      <description><![CDATA[uraft: do not run the model's fine update, a learned correction of the network's field at the images' own resolution; with --fieldRefinement auto, dense inverse search refines the field instead, and with none the automatic network scale and residual passes are those of the network alone.]]></description>
      <longflag>skipFineUpdate</longflag>
      <default>false</default>
    </boolean>
    <string-enumeration>
      <name>fieldRefinement</name>
      <label>Field refinement</label>
      <description><![CDATA[uraft: how the network's field, estimated at 1/8 resolution, is refined at full resolution. auto (the default) runs the model's fine update, a learned correction at the images' own resolution, where the model has one and the network sees the images at half resolution or less (by default, images of at least 128 pixels on their shorter side), and dis otherwise; dis runs OpenCV's dense inverse search started from the network's field; none keeps the network's field, with the model's fine update where it has one.]]></description>
      <longflag>fieldRefinement</longflag>
      <default>auto</default>
      <element>auto</element>
      <element>dis</element>
      <element>none</element>
    </string-enumeration>
    <string-enumeration>
      <name>disPreset</name>
      <label>DIS preset</label>
      <description><![CDATA[uraft, where dense inverse search refines (--fieldRefinement dis, or auto for a model without a fine update): OpenCV's preset of dense inverse search, run with 8 gradient-descent iterations per patch. medium (the default) searches down to 1/2 resolution; fast and ultrafast stop at 1/4 resolution and skip or shorten the variational step, trading accuracy for speed.]]></description>
      <longflag>disPreset</longflag>
      <default>medium</default>
      <element>medium</element>
      <element>fast</element>
      <element>ultrafast</element>
    </string-enumeration>
    <double>
      <name>networkScale</name>
      <label>Network scale</label>
      <description><![CDATA[uraft: the fraction of the frames' resolution at which the network runs; its field is interpolated back and refined at full resolution. 0 (the default) is one half where a refinement or the model's fine update follows, and full resolution for the network alone.]]></description>
      <longflag>networkScale</longflag>
      <default>0</default>
      <constraints>
        <minimum>0</minimum>
        <maximum>1</maximum>
        <step>0.05</step>
      </constraints>
    </double>
    <integer>
      <name>residualPasses</name>
      <label>Residual passes</label>
      <description><![CDATA[uraft: passes of the network on what its field leaves: the moving image is warped by the field so far, and the network, seeing both images at twice their resolution, registers the rest, which is composed with the field. -1 (the default) is two for the network alone and none with a refinement: the passes make the network's own field more accurate, at one network run each, where no refinement follows. A model with a fine update runs it instead, at a fraction of their cost.]]></description>
      <longflag>residualPasses</longflag>
      <default>-1</default>
      <constraints>
        <minimum>-1</minimum>
        <maximum>8</maximum>
        <step>1</step>
      </constraints>
    </integer>
    <string-enumeration>
      <name>precision</name>
      <label>Precision</label>
      <description><![CDATA[uraft: arithmetic of the network: auto (bfloat16 on a CPU that computes it natively, float32 elsewhere), float32 or bfloat16.]]></description>
      <longflag>precision</longflag>
      <default>auto</default>
      <element>auto</element>
      <element>float32</element>
      <element>bfloat16</element>
    </string-enumeration>
    <string-enumeration>
      <name>device</name>
      <label>Device</label>
      <description><![CDATA[uraft: where the network runs: cpu, or cuda where LibTorch was built with CUDA.]]></description>
      <longflag>device</longflag>
      <default>cpu</default>
      <element>cpu</element>
      <element>cuda</element>
    </string-enumeration>
    <double>
      <name>fieldSmoothingSigma</name>
      <label>Field smoothing (pixels)</label>
      <description><![CDATA[Demons: standard deviation of the Gaussian smoothing of the field after each iteration, in pixels of each pyramid level; 0 turns it off.]]></description>
      <longflag>fieldSmoothingSigma</longflag>
      <default>2.0</default>
      <constraints>
        <minimum>0</minimum>
        <maximum>20</maximum>
        <step>0.1</step>
      </constraints>
    </double>
    <double>
      <name>speckleSmoothingSigma</name>
      <label>Speckle smoothing (pixels)</label>
      <description><![CDATA[Demons: standard deviation of the Gaussian pre-smoothing of both images, in pixels; 0 turns it off.]]></description>
      <longflag>speckleSmoothingSigma</longflag>
      <default>1.0</default>
      <constraints>
        <minimum>0</minimum>
        <maximum>10</maximum>
        <step>0.1</step>
      </constraints>
    </double>
    <integer>
      <name>threads</name>
      <label>Threads</label>
      <description><![CDATA[Number of threads; 0 uses all cores.]]></description>
      <longflag>threads</longflag>
      <default>0</default>
      <constraints>
        <minimum>0</minimum>
        <maximum>1024</maximum>
        <step>1</step>
      </constraints>
    </integer>
    <integer>
      <name>parallelFrames</name>
      <label>Frames at once</label>
      <description><![CDATA[Number of frames registered at the same time, each on threads / parallelFrames threads: the frames are split into this many consecutive runs, and the first frame of each run starts from zero instead of its neighbour's field. 0 (the default) is one frame per thread (up to 8) for uraft on the CPU, and one frame at a time for uraft on a GPU and for the demons, which spread each frame over all threads.]]></description>
      <longflag>parallelFrames</longflag>
      <default>0</default>
      <constraints>
        <minimum>0</minimum>
        <maximum>64</maximum>
        <step>1</step>
      </constraints>
    </integer>
  </parameters>

  <parameters advanced="true">
    <label>Adaptation</label>
    <description><![CDATA[Test-time adaptation of the model to the sequence.]]></description>
    <integer>
      <name>adaptationSteps</name>
      <label>Adaptation steps</label>
      <description><![CDATA[uraft: fine-tune a copy of the model for this many steps on the sequence's own frames (the network with the unsupervised training loss on pairs of frames and on frames warped by known fields, whose field it also learns; then its fine update, where it has one, on such warped frames), then compensate with it; 0 (the default) uses the model as it is. The model file is never changed.]]></description>
      <longflag>adaptationSteps</longflag>
      <default>0</default>
      <constraints>
        <minimum>0</minimum>
        <maximum>100000</maximum>
        <step>1</step>
      </constraints>
    </integer>
    <integer>
      <name>fineUpdateAdaptationSteps</name>
      <label>Fine-update adaptation steps</label>
      <description><![CDATA[uraft: steps of the fine update's adaptation on the sequence's frames warped by known fields; -1 (the default) takes --adaptationSteps, and with --adaptationSteps 0 a positive count adapts the fine update alone.]]></description>
      <longflag>fineUpdateAdaptationSteps</longflag>
      <default>-1</default>
      <constraints>
        <minimum>-1</minimum>
        <maximum>100000</maximum>
        <step>1</step>
      </constraints>
    </integer>
    <integer>
      <name>seed</name>
      <label>Seed</label>
      <description><![CDATA[Seed of the adaptation's pairs and augmentation: the same seed and threads give the same adapted network.]]></description>
      <longflag>seed</longflag>
      <default>1</default>
      <constraints>
        <minimum>0</minimum>
        <maximum>2147483647</maximum>
        <step>1</step>
      </constraints>
    </integer>
    <file fileExtensions=".pt">
      <name>outputModel</name>
      <label>Adapted model</label>
      <description><![CDATA[The adapted model as a model file, for later runs on the same scanner.]]></description>
      <channel>output</channel>
      <longflag>outputModel</longflag>
    </file>
  </parameters>

  <parameters advanced="true">
    <label>Analysis</label>
    <description><![CDATA[Respiratory band, signal and statistics.]]></description>
    <double>
      <name>minimumRate</name>
      <label>Lowest rate (breaths/min)</label>
      <description><![CDATA[Lower end of the band searched for the respiratory peak.]]></description>
      <longflag>minimumRate</longflag>
      <default>4</default>
      <constraints>
        <minimum>0</minimum>
        <maximum>200</maximum>
        <step>0.5</step>
      </constraints>
    </double>
    <double>
      <name>maximumRate</name>
      <label>Highest rate (breaths/min)</label>
      <description><![CDATA[Upper end of the band (clamped below the Nyquist rate of the sequence).]]></description>
      <longflag>maximumRate</longflag>
      <default>40</default>
      <constraints>
        <minimum>0.5</minimum>
        <maximum>600</maximum>
        <step>0.5</step>
      </constraints>
    </double>
    <string-enumeration>
      <name>signalMethod</name>
      <label>Respiratory signal</label>
      <description><![CDATA[principalComponent: score of the first principal component of the fields over time; meanAxial: mean axial displacement.]]></description>
      <longflag>signalMethod</longflag>
      <default>principalComponent</default>
      <element>principalComponent</element>
      <element>meanAxial</element>
    </string-enumeration>
    <integer>
      <name>borderMargin</name>
      <label>Border margin (pixels)</label>
      <description><![CDATA[Pixels along each edge left out of the mean displacements and the respiratory signal.]]></description>
      <longflag>borderMargin</longflag>
      <default>0</default>
      <constraints>
        <minimum>0</minimum>
        <maximum>1000</maximum>
        <step>1</step>
      </constraints>
    </integer>
    <boolean>
      <name>skipResidual</name>
      <label>Skip the residual registration</label>
      <description><![CDATA[Do not register the compensated frames again (halves the run time; no after values).]]></description>
      <longflag>skipResidual</longflag>
      <default>false</default>
    </boolean>
  </parameters>
</executable>
