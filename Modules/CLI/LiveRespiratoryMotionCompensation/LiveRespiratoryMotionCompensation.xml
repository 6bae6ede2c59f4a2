<?xml version="1.0" encoding="utf-8"?>
<executable>
  <category>Ultrasound.U-RAFT</category>
  <title>Live Respiratory Motion Compensation</title>
  <description><![CDATA[Compensates respiratory motion live: takes the frames a PLUS server streams over OpenIGTLink, registers each to a reference frame starting from the previous frame's field, and serves the compensated frame, the displacement field, a tracked point's displacement and the respiration rate and phase to OpenIGTLink consumers such as Slicer. Displacement fields follow the ITK convention: on the reference grid, in mm, reference(x) ~ frame(x + u(x)).]]></description>
  <version>0.1.0</version>
  <documentation-url>https://example.org/uraft/modules/LiveRespiratoryMotionCompensation</documentation-url>
  <license>BSD-3-Clause</license>
  <contributor>U-RAFT project</contributor>
  <acknowledgements><![CDATA[Frames and results travel through OpenIGTLink (Tokuda et al., 2009).]]></acknowledgements>

  <parameters>
    <label>Connections</label>
    <description><![CDATA[Where the frames come from and where the results go.]]></description>
    <string>
      <name>inputServer</name>
      <label>Input server</label>
      <description><![CDATA[The OpenIGTLink server that streams the frames, as host:port.]]></description>
      <longflag>inputServer</longflag>
      <default>127.0.0.1:18944</default>
    </string>
    <string>
      <name>inputDevice</name>
      <label>Input device</label>
      <description><![CDATA[The device name of the IMAGE messages to take; empty takes every IMAGE message.]]></description>
      <longflag>inputDevice</longflag>
      <default></default>
    </string>
    <integer>
      <name>outputPort</name>
      <label>Output port</label>
      <description><![CDATA[The port on which the results are served to every consumer that connects.]]></description>
      <longflag>outputPort</longflag>
      <default>18945</default>
      <constraints>
        <minimum>0</minimum>
        <maximum>65535</maximum>
        <step>1</step>
      </constraints>
    </integer>
    <boolean>
      <name>reconnect</name>
      <label>Reconnect</label>
      <description><![CDATA[When the input server cannot be reached or goes away, try to connect to it again for up to 30 s instead of ending.]]></description>
      <longflag>reconnect</longflag>
      <default>false</default>
    </boolean>
    <integer>
      <name>maximumFrames</name>
      <label>Frames to process</label>
      <description><![CDATA[Stop after this many processed frames, the reference included; 0 runs until the input ends.]]></description>
      <longflag>maximumFrames</longflag>
      <default>0</default>
      <constraints>
        <minimum>0</minimum>
        <maximum>100000000</maximum>
        <step>1</step>
      </constraints>
    </integer>
    <integer>
      <name>maximumFramePixels</name>
      <label>Largest frame (pixels)</label>
      <description><![CDATA[IMAGE messages of more pixels are skipped as malformed.]]></description>
      <longflag>maximumFramePixels</longflag>
      <default>16777216</default>
      <constraints>
        <minimum>256</minimum>
        <maximum>268435456</maximum>
        <step>1</step>
      </constraints>
    </integer>
    <integer>
      <name>bufferedFrames</name>
      <label>Buffered frames</label>
      <description><![CDATA[Frames held while a registration runs: 1 registers the newest and drops the ones it missed; more absorb short stalls, at up to one frame interval of latency each.]]></description>
      <longflag>bufferedFrames</longflag>
      <default>1</default>
      <constraints>
        <minimum>1</minimum>
        <maximum>10000</maximum>
        <step>1</step>
      </constraints>
    </integer>
    <file fileExtensions=".igs.mha,.mha,.nrrd">
      <name>outputSequence</name>
      <label>Recorded sequence</label>
      <description><![CDATA[The compensated frames as a PLUS-style sequence with their time stamps, written when the run ends.]]></description>
      <channel>output</channel>
      <longflag>outputSequence</longflag>
    </file>
    <file fileExtensions=".mha,.nrrd,.h5">
      <name>outputDisplacementFieldSequence</name>
      <label>Recorded displacement fields</label>
      <description><![CDATA[The processed frames' fields as a 2D+t sequence of 2-component vectors in mm, written when the run ends.]]></description>
      <channel>output</channel>
      <longflag>outputDisplacementFieldSequence</longflag>
    </file>
    <integer>
      <name>framesReceived</name>
      <label>Frames received</label>
      <channel>output</channel>
      <description><![CDATA[IMAGE messages of the input device received whole.]]></description>
    </integer>
    <integer>
      <name>framesProcessed</name>
      <label>Frames processed</label>
      <channel>output</channel>
      <description><![CDATA[Frames registered and served, the reference included.]]></description>
    </integer>
    <integer>
      <name>framesDropped</name>
      <label>Frames dropped</label>
      <channel>output</channel>
      <description><![CDATA[Frames replaced by a newer one before they could be processed.]]></description>
    </integer>
    <integer>
      <name>messagesRejected</name>
      <label>Messages rejected</label>
      <channel>output</channel>
      <description><![CDATA[Malformed or oversized IMAGE messages skipped.]]></description>
    </integer>
    <double>
      <name>latencyP50</name>
      <label>Latency, median (ms)</label>
      <channel>output</channel>
      <description><![CDATA[Time from a frame's arrival to its results being sent, median over the processed frames.]]></description>
    </double>
    <double>
      <name>latencyP95</name>
      <label>Latency, 95th percentile (ms)</label>
      <channel>output</channel>
      <description><![CDATA[The same, 95th percentile.]]></description>
    </double>
    <double>
      <name>latencyP99</name>
      <label>Latency, 99th percentile (ms)</label>
      <channel>output</channel>
      <description><![CDATA[The same, 99th percentile.]]></description>
    </double>
  </parameters>

  <parameters>
    <label>Compensation</label>
    <description><![CDATA[Reference, tracked point and respiration.]]></description>
    <integer>
      <name>referenceFrame</name>
      <label>Reference frame</label>
      <description><![CDATA[Index, among the frames taken from the stream, of the reference frame; the frames before it are not processed.]]></description>
      <longflag>referenceFrame</longflag>
      <default>0</default>
      <constraints>
        <minimum>0</minimum>
        <maximum>1000000</maximum>
        <step>1</step>
      </constraints>
    </integer>
    <double-vector>
      <name>trackPoint</name>
      <label>Tracked point (mm)</label>
      <description><![CDATA[Physical point x,y (mm) whose displacement is served as the TrackedPoint transform; by default the centre of the image.]]></description>
      <longflag>trackPoint</longflag>
    </double-vector>
    <double>
      <name>windowSeconds</name>
      <label>Respiration window (s)</label>
      <description><![CDATA[The seconds of the respiratory signal over which the rate, phase and confidence are estimated.]]></description>
      <longflag>windowSeconds</longflag>
      <default>20</default>
      <constraints>
        <minimum>2</minimum>
        <maximum>600</maximum>
        <step>1</step>
      </constraints>
    </double>
  </parameters>

  <parameters>
    <label>Registration</label>
    <description><![CDATA[Method and settings, as in Respiratory Motion Compensation.]]></description>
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
      <description><![CDATA[uraft: how the network's field, estimated at 1/8 resolution, is refined at full resolution. dis (the default here) runs OpenCV's dense inverse search started from the network's field; auto runs the model's fine update, a learned correction at the images' own resolution, where the model has one and the network sees the images at half resolution or less (by default, images of at least 128 pixels on their shorter side), and dis otherwise: more accurate, but on two cores it doubles the latency and drops frames at 30 frames/s; none keeps the network's field, with the model's fine update where it has one.]]></description>
      <longflag>fieldRefinement</longflag>
      <default>dis</default>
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
  </parameters>
</executable>
