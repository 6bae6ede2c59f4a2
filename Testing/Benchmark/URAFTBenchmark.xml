<?xml version="1.0" encoding="utf-8"?>
<executable>
  <category>Registration.U-RAFT.Developer Tools</category>
  <title>U-RAFT Benchmark</title>
  <description><![CDATA[Accuracy, speed and memory of the registration methods on data with exact ground truth: simulated breathing sequences (every frame registered to frame 0) and PLUS recordings whose frames are warped by known smooth fields with speckle decorrelation and a gain change. Reports per method the mean end-point error (mm and pixels), the residual-motion reduction, the folding percentage, the respiration-rate error, the time per frame and the peak memory, as Markdown, CSV and an accuracy-versus-time plot; and the memory curve of one U-RAFT forward pass at several sizes in both correlation modes.]]></description>
  <version>0.1.0</version>
  <documentation-url>https://example.org/uraft/modules/URAFTBenchmark</documentation-url>
  <license>BSD-3-Clause</license>
  <contributor>U-RAFT project</contributor>
  <acknowledgements><![CDATA[Baselines from ITK (demons), OpenCV (DIS, Farneback) and, where installed, elastix (B-spline).]]></acknowledgements>

  <parameters>
    <label>Output</label>
    <description><![CDATA[Where the report goes.]]></description>
    <directory>
      <name>outputDirectory</name>
      <label>Output folder</label>
      <description><![CDATA[Folder (created if needed) receiving benchmark.md, benchmark.csv, memory.csv and accuracy-vs-time.png.]]></description>
      <channel>output</channel>
      <longflag>outputDirectory</longflag>
    </directory>
  </parameters>

  <parameters>
    <label>Methods</label>
    <description><![CDATA[Which methods run, and their models.]]></description>
    <string-vector>
      <name>methods</name>
      <label>Methods</label>
      <description><![CDATA[Comma-separated subset of: uraftSmall (the shipped model or --model), uraftFull (the shipped full model or --fullModel), demons, symmetricDemons, diffeomorphicDemons (ITK), dis (OpenCV DIS, preset medium), farneback (OpenCV), elastix (B-spline, when elastix and transformix are on PATH). Methods that cannot run are reported as not available.]]></description>
      <longflag>methods</longflag>
      <default>uraftSmall,uraftFull,demons,symmetricDemons,diffeomorphicDemons,dis,farneback,elastix</default>
    </string-vector>
    <file fileExtensions=".pt">
      <name>model</name>
      <label>U-RAFT small model</label>
      <description><![CDATA[Model file of uraftSmall; empty uses the model shipped with the project.]]></description>
      <channel>input</channel>
      <longflag>model</longflag>
    </file>
    <file fileExtensions=".pt">
      <name>fullModel</name>
      <label>U-RAFT full model</label>
      <description><![CDATA[Model file of uraftFull (a full-size RAFT); empty uses the full model shipped with the project, and without one uraftFull is reported as not available.]]></description>
      <channel>input</channel>
      <longflag>fullModel</longflag>
    </file>
    <integer>
      <name>iterations</name>
      <label>U-RAFT iterations</label>
      <description><![CDATA[Refinement iterations of the networks; 0 uses each model's default, and one iteration for the frames of a sequence that start from the previous frame's field (as RespiratoryMotionCompensation).]]></description>
      <longflag>iterations</longflag>
      <default>0</default>
      <constraints><minimum>0</minimum><maximum>10000</maximum><step>1</step></constraints>
    </integer>
    <string-enumeration>
      <name>device</name>
      <label>U-RAFT device</label>
      <description><![CDATA[Where the networks run: cpu, or cuda where LibTorch was built with CUDA (the report names the device; on a build without CUDA the U-RAFT methods report that CUDA is unavailable). Peak memory is the process's resident memory, not the GPU's.]]></description>
      <longflag>device</longflag>
      <default>cpu</default>
      <element>cpu</element>
      <element>cuda</element>
    </string-enumeration>
    <string-enumeration>
      <name>precision</name>
      <label>U-RAFT precision</label>
      <description><![CDATA[Arithmetic of the networks: auto (bfloat16 on a CPU that computes it natively, float32 elsewhere), float32 or bfloat16.]]></description>
      <longflag>precision</longflag>
      <default>auto</default>
      <element>auto</element>
      <element>float32</element>
      <element>bfloat16</element>
    </string-enumeration>
    <boolean>
      <name>skipZeroMotionCalibration</name>
      <label>Skip the zero-motion calibration</label>
      <description><![CDATA[Do not subtract the networks' estimate for the fixed image registered to itself.]]></description>
      <longflag>skipZeroMotionCalibration</longflag>
      <default>false</default>
    </boolean>
    <boolean>
      <name>skipFineUpdate</name>
      <label>Skip the fine update</label>
      <description><![CDATA[Where no refinement follows, do not run the models' fine update.]]></description>
      <longflag>skipFineUpdate</longflag>
      <default>false</default>
    </boolean>
    <boolean>
      <name>warmStart</name>
      <label>Warm start</label>
      <description><![CDATA[In sequences, start each frame from the previous frame's field (U-RAFT, demons, DIS, Farneback); --warmStart=false registers every frame from zero.]]></description>
      <longflag>warmStart</longflag>
      <default>true</default>
    </boolean>
    <boolean>
      <name>confidence</name>
      <label>Confidence calibration</label>
      <description><![CDATA[Also compute every field's confidence (untimed) and how well it ranks the true errors.]]></description>
      <longflag>confidence</longflag>
      <default>false</default>
    </boolean>
    <file fileExtensions=".pt">
      <name>confidenceModel</name>
      <label>Confidence model</label>
      <description><![CDATA[With --confidence: the confidence model that estimates it (URAFTTrainConfidence); default: the shipped one.]]></description>
      <longflag>confidenceModel</longflag>
      <channel>input</channel>
    </file>
    <boolean>
      <name>forwardBackwardConfidence</name>
      <label>Forward-backward confidence</label>
      <description><![CDATA[With --confidence: the forward-backward agreement times texture in place of the learned confidence.]]></description>
      <longflag>forwardBackwardConfidence</longflag>
      <default>false</default>
    </boolean>
    <string-enumeration>
      <name>fieldRefinement</name>
      <label>Field refinement</label>
      <description><![CDATA[How U-RAFT's fields are refined at full resolution, as the filter and the pipeline do: auto (the default: the model's fine update where it has one and the network sees the images at half resolution or less, by default from 128 pixels on their shorter side; dis otherwise), dis (dense inverse search started from the network's field) or none (the network alone, with its fine update where it has one).]]></description>
      <longflag>fieldRefinement</longflag>
      <default>auto</default>
      <element>auto</element>
      <element>dis</element>
      <element>none</element>
    </string-enumeration>
    <string-enumeration>
      <name>disPreset</name>
      <label>DIS preset</label>
      <description><![CDATA[OpenCV's preset of the dis refinement of U-RAFT's fields: medium (the default), fast or ultrafast.]]></description>
      <longflag>disPreset</longflag>
      <default>medium</default>
      <element>medium</element>
      <element>fast</element>
      <element>ultrafast</element>
    </string-enumeration>
    <double>
      <name>networkScale</name>
      <label>Network scale</label>
      <description><![CDATA[The fraction of the frames' resolution at which the networks run; their fields are interpolated back before the refinement. 0 (the default) is the pipeline's choice: one half with a refinement, full resolution with --fieldRefinement none.]]></description>
      <longflag>networkScale</longflag>
      <default>0</default>
      <constraints><minimum>0</minimum><maximum>1</maximum><step>0.05</step></constraints>
    </double>
    <integer>
      <name>residualPasses</name>
      <label>Residual passes</label>
      <description><![CDATA[Passes of the networks on what their fields leave, each seeing the frames at twice their resolution. -1 (the default) is the pipeline's choice: none with a refinement, two with --fieldRefinement none (none for a model with a fine update, which runs instead).]]></description>
      <longflag>residualPasses</longflag>
      <default>-1</default>
      <constraints><minimum>-1</minimum><maximum>8</maximum><step>1</step></constraints>
    </integer>
    <integer>
      <name>threads</name>
      <label>Threads</label>
      <description><![CDATA[Threads of every method (ITK, LibTorch, OpenCV, elastix); 0 uses all cores.]]></description>
      <longflag>threads</longflag>
      <default>2</default>
      <constraints><minimum>0</minimum><maximum>1024</maximum><step>1</step></constraints>
    </integer>
    <boolean>
      <name>isolate</name>
      <label>One process per run</label>
      <description><![CDATA[Run each method on each data set in a child process, so that its peak memory is its own; --isolate=false runs everything in this process (peaks then only grow).]]></description>
      <longflag>isolate</longflag>
      <default>true</default>
    </boolean>
  </parameters>

  <parameters>
    <label>Data</label>
    <description><![CDATA[Simulated sequences and recordings.]]></description>
    <string-vector>
      <name>datasets</name>
      <label>Data sets</label>
      <description><![CDATA[Comma-separated subset of: lung, liver (simulated sequences), recordings (the *.igs.mha files of --dataDirectory; skipped with a message when there are none).]]></description>
      <longflag>datasets</longflag>
      <default>lung,liver,recordings</default>
    </string-vector>
    <integer>
      <name>frames</name>
      <label>Simulated frames</label>
      <description><![CDATA[Frames of each simulated sequence (frame 0 is the reference).]]></description>
      <longflag>frames</longflag>
      <default>40</default>
      <constraints><minimum>2</minimum><maximum>2000</maximum><step>1</step></constraints>
    </integer>
    <integer>
      <name>size</name>
      <label>Simulated size</label>
      <description><![CDATA[Width and height of the simulated frames, pixels.]]></description>
      <longflag>size</longflag>
      <default>256</default>
      <constraints><minimum>32</minimum><maximum>2048</maximum><step>8</step></constraints>
    </integer>
    <double>
      <name>spacing</name>
      <label>Simulated spacing</label>
      <description><![CDATA[Pixel spacing of the simulated frames, mm.]]></description>
      <longflag>spacing</longflag>
      <default>0.2</default>
      <constraints><minimum>0.01</minimum><maximum>5</maximum><step>0.05</step></constraints>
    </double>
    <double>
      <name>frameRate</name>
      <label>Simulated frame rate</label>
      <description><![CDATA[Frames per second of the simulated sequences.]]></description>
      <longflag>frameRate</longflag>
      <default>8</default>
      <constraints><minimum>0.5</minimum><maximum>200</maximum><step>1</step></constraints>
    </double>
    <double>
      <name>outOfPlane</name>
      <label>Out-of-plane motion</label>
      <description><![CDATA[Fraction of scatterers replaced at full breath (elevational motion) in the simulations.]]></description>
      <longflag>outOfPlane</longflag>
      <default>0.1</default>
      <constraints><minimum>0</minimum><maximum>1</maximum><step>0.05</step></constraints>
    </double>
    <integer>
      <name>seed</name>
      <label>Seed</label>
      <description><![CDATA[First seed: lung uses it, liver the next, the recordings' fields the ones after. The default lies in a range kept out of training.]]></description>
      <longflag>seed</longflag>
      <default>7001</default>
      <constraints><minimum>0</minimum><maximum>2000000000</maximum><step>1</step></constraints>
    </integer>
    <directory>
      <name>dataDirectory</name>
      <label>Recordings folder</label>
      <description><![CDATA[Folder of PLUS *.igs.mha recordings; empty uses the project's shared data folder.]]></description>
      <channel>input</channel>
      <longflag>dataDirectory</longflag>
    </directory>
    <integer>
      <name>recordingFrames</name>
      <label>Frames per recording</label>
      <description><![CDATA[Frames taken from each recording (spread evenly over it); each gives one pair.]]></description>
      <longflag>recordingFrames</longflag>
      <default>8</default>
      <constraints><minimum>1</minimum><maximum>1000</maximum><step>1</step></constraints>
    </integer>
    <integer>
      <name>recordingSize</name>
      <label>Recording size</label>
      <description><![CDATA[Longer side of the cropped recording frames after downsampling, pixels.]]></description>
      <longflag>recordingSize</longflag>
      <default>256</default>
      <constraints><minimum>32</minimum><maximum>2048</maximum><step>8</step></constraints>
    </integer>
    <double>
      <name>recordingDisplacement</name>
      <label>Recording displacement</label>
      <description><![CDATA[Largest magnitude of the known smooth fields applied to the recordings, pixels.]]></description>
      <longflag>recordingDisplacement</longflag>
      <default>6</default>
      <constraints><minimum>0</minimum><maximum>50</maximum><step>0.5</step></constraints>
    </double>
  </parameters>

  <parameters advanced="true">
    <label>Memory curve</label>
    <description><![CDATA[Peak memory of one U-RAFT forward pass per correlation mode.]]></description>
    <boolean>
      <name>memoryCurve</name>
      <label>Memory curve</label>
      <description><![CDATA[Measure the peak memory and time of one forward pass of U-RAFT small (--memoryCurve=false skips it). Uses the uraftSmall model, or an untrained network of the same size when there is none: memory does not depend on the weights.]]></description>
      <longflag>memoryCurve</longflag>
      <default>true</default>
    </boolean>
    <integer-vector>
      <name>memoryCurveSizes</name>
      <label>Memory-curve sizes</label>
      <description><![CDATA[Square frame sizes (pixels) of the memory curve.]]></description>
      <longflag>memoryCurveSizes</longflag>
      <default>256,512,1024</default>
    </integer-vector>
  </parameters>
</executable>
