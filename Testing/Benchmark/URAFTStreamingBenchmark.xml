<?xml version="1.0" encoding="utf-8"?>
<executable>
  <category>Ultrasound.U-RAFT.Benchmarks</category>
  <title>Streaming Memory Benchmark</title>
  <description><![CDATA[Peak memory of RespiratoryMotionCompensation against the length of the sequence: simulated breathing sequences of each frame count are written, compensated by the module in a child process, and its peak resident memory and time are reported as CSV and as a plot.]]></description>
  <version>0.1.0</version>
  <documentation-url>https://example.org/uraft/modules/URAFTStreamingBenchmark</documentation-url>
  <license>BSD-3-Clause</license>
  <contributor>U-RAFT project</contributor>
  <acknowledgements><![CDATA[The breathing sequences come from the project's B-mode simulator.]]></acknowledgements>

  <parameters>
    <label>Benchmark</label>
    <description><![CDATA[The sequences and how they are compensated.]]></description>
    <directory>
      <name>outputDirectory</name>
      <label>Output folder</label>
      <description><![CDATA[Folder (created if needed) receiving sequence-memory.csv, sequence-memory.png and each run's log; the sequences and the module's outputs are deleted after each run.]]></description>
      <channel>output</channel>
      <longflag>outputDirectory</longflag>
    </directory>
    <integer-vector>
      <name>frameCounts</name>
      <label>Frame counts</label>
      <description><![CDATA[The lengths of the sequences compensated, in frames.]]></description>
      <longflag>frameCounts</longflag>
      <default>250,750,3000</default>
    </integer-vector>
    <integer-vector>
      <name>frameSize</name>
      <label>Frame size</label>
      <description><![CDATA[Width and height of the frames, pixels (those of the shared PLUS recordings by default).]]></description>
      <longflag>frameSize</longflag>
      <default>820,616</default>
    </integer-vector>
    <double>
      <name>frameRate</name>
      <label>Frame rate (frames/s)</label>
      <description><![CDATA[Frames per second of the simulated sequences; one breath of 15 breaths/min is simulated and repeated.]]></description>
      <longflag>frameRate</longflag>
      <default>20</default>
      <constraints>
        <minimum>1</minimum>
        <maximum>200</maximum>
        <step>1</step>
      </constraints>
    </double>
    <string-enumeration>
      <name>registrationMethod</name>
      <label>Registration method</label>
      <description><![CDATA[The module's --registrationMethod.]]></description>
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
    <boolean>
      <name>skipResidual</name>
      <label>Skip the residual</label>
      <description><![CDATA[Pass --skipResidual to the module (half the registrations).]]></description>
      <longflag>skipResidual</longflag>
      <default>false</default>
    </boolean>
    <boolean>
      <name>writeFields</name>
      <label>Write the fields</label>
      <description><![CDATA[Have the module write the displacement fields too (8 bytes a pixel a frame on disk).]]></description>
      <longflag>writeFields</longflag>
      <default>true</default>
    </boolean>
    <integer>
      <name>threads</name>
      <label>Threads</label>
      <description><![CDATA[The module's --threads; 0: every CPU thread.]]></description>
      <longflag>threads</longflag>
      <default>0</default>
      <constraints>
        <minimum>0</minimum>
        <maximum>256</maximum>
        <step>1</step>
      </constraints>
    </integer>
    <double>
      <name>largestPeak</name>
      <label>Peak of the longest sequence (MB)</label>
      <channel>output</channel>
      <description><![CDATA[Peak resident memory of the module on the longest sequence.]]></description>
    </double>
    <double>
      <name>peakRatio</name>
      <label>Peak ratio, 4x frames</label>
      <channel>output</channel>
      <description><![CDATA[Peak of the longest sequence over the peak of the one a quarter as long (0 when no count is a quarter of the largest).]]></description>
    </double>
  </parameters>
</executable>
