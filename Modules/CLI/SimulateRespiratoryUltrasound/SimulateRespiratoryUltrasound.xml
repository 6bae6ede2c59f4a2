<?xml version="1.0" encoding="utf-8"?>
<executable>
  <category>Ultrasound.U-RAFT</category>
  <title>Simulate Respiratory Ultrasound</title>
  <description><![CDATA[Simulates a free-breathing 2D B-mode ultrasound sequence of the lung or the liver, with the exact displacement of every frame relative to the first one.

The tissue is a field of random point scatterers whose amplitudes follow an echogenicity map. Frames are formed from the scatterers' echoes through a depth-dependent point spread function (Gaussian-modulated 5 MHz pulse, beam widening away from the focus), envelope detection, time-gain compensation and log compression. The tissue moves with a Lujan breathing profile with cycle-to-cycle variability: a smooth, mostly axial deformation growing with depth, with lung sliding under the pleura, optional out-of-plane decorrelation and electronic noise.

The ground truth follows the ITK convention: for frame i, frame0(x) ~ frame_i(x + u_i(x)) on frame 0's grid, in mm.]]></description>
  <version>0.1.0</version>
  <documentation-url>https://example.org/uraft/modules/SimulateRespiratoryUltrasound</documentation-url>
  <license>BSD-3-Clause</license>
  <contributor>U-RAFT project</contributor>
  <acknowledgements>The breathing profile follows Lujan et al., Med. Phys. 26(5), 1999. The sequence files follow the PLUS toolkit's sequence metafile format.</acknowledgements>

  <parameters>
    <label>Outputs</label>
    <description>Simulated sequence and ground-truth motion.</description>
    <image fileExtensions=".mha,.nrrd">
      <name>outputSequence</name>
      <label>Output sequence</label>
      <description>The 2D+t sequence as one 3-D image (x, y, frame) of 8-bit gray levels with PLUS-style frame time stamps (.igs.mha).</description>
      <channel>output</channel>
      <longflag>outputSequence</longflag>
    </image>
    <image type="vector" fileExtensions=".mha,.nrrd">
      <name>outputDisplacementFieldSequence</name>
      <label>Output displacement fields</label>
      <description>Ground truth: for every frame, the displacement (mm) on frame 0's grid such that frame0(x) ~ frame(x + u(x)), stacked as one 3-D image of 2-D vectors.</description>
      <channel>output</channel>
      <longflag>outputDisplacementFieldSequence</longflag>
    </image>
    <double>
      <name>trueRespirationRate</name>
      <label>True respiration rate</label>
      <description>Mean respiration rate of the simulated sequence (breaths/min): the number of breathing cycles over its duration.</description>
      <channel>output</channel>
    </double>
  </parameters>

  <parameters>
    <label>Breathing</label>
    <description>Timing and motion.</description>
    <integer>
      <name>numberOfFrames</name>
      <label>Number of frames</label>
      <description>Frames to simulate.</description>
      <longflag>numberOfFrames</longflag>
      <default>240</default>
      <constraints><minimum>1</minimum><maximum>100000</maximum><step>1</step></constraints>
    </integer>
    <double>
      <name>frameRate</name>
      <label>Frame rate</label>
      <description>Frames per second.</description>
      <longflag>frameRate</longflag>
      <default>8</default>
      <constraints><minimum>0.1</minimum><maximum>200</maximum><step>0.5</step></constraints>
    </double>
    <double>
      <name>respirationRate</name>
      <label>Respiration rate</label>
      <description>Mean breathing rate (breaths/min).</description>
      <longflag>respirationRate</longflag>
      <default>15.3</default>
      <constraints><minimum>1</minimum><maximum>60</maximum><step>0.1</step></constraints>
    </double>
    <double>
      <name>amplitude</name>
      <label>Amplitude</label>
      <description>Largest tissue displacement in the view at the peak of a mean breath (mm).</description>
      <longflag>amplitude</longflag>
      <default>3</default>
      <constraints><minimum>0</minimum><maximum>20</maximum><step>0.1</step></constraints>
    </double>
    <double>
      <name>cycleVariability</name>
      <label>Cycle variability</label>
      <description>Relative standard deviation of each breath's period and amplitude.</description>
      <longflag>cycleVariability</longflag>
      <default>0.1</default>
      <constraints><minimum>0</minimum><maximum>0.5</maximum><step>0.01</step></constraints>
    </double>
    <double>
      <name>outOfPlane</name>
      <label>Out-of-plane decorrelation</label>
      <description>Fraction of the scatterers replaced at full breath (elevational motion), 0 to 1.</description>
      <longflag>outOfPlane</longflag>
      <default>0</default>
      <constraints><minimum>0</minimum><maximum>1</maximum><step>0.05</step></constraints>
    </double>
  </parameters>

  <parameters>
    <label>Imaging</label>
    <description>Tissue and image geometry.</description>
    <string-enumeration>
      <name>tissue</name>
      <label>Tissue</label>
      <description>lung: chest wall, pleural line at 40 % depth with A-lines, sliding lung; liver: parenchyma with vessels.</description>
      <longflag>tissue</longflag>
      <default>lung</default>
      <element>lung</element>
      <element>liver</element>
    </string-enumeration>
    <integer-vector>
      <name>size</name>
      <label>Image size</label>
      <description>Width (lateral) and height (depth) in pixels.</description>
      <longflag>size</longflag>
      <default>256,256</default>
    </integer-vector>
    <double>
      <name>spacing</name>
      <label>Pixel spacing</label>
      <description>Isotropic pixel spacing (mm).</description>
      <longflag>spacing</longflag>
      <default>0.2</default>
      <constraints><minimum>0.01</minimum><maximum>5</maximum><step>0.05</step></constraints>
    </double>
    <integer>
      <name>seed</name>
      <label>Random seed</label>
      <description>Seed of the tissue, breathing and noise; the same seed gives the same sequence.</description>
      <longflag>seed</longflag>
      <default>0</default>
      <constraints><minimum>0</minimum><maximum>2147483647</maximum><step>1</step></constraints>
    </integer>
  </parameters>
</executable>
